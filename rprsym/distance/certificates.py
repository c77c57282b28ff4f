"""Certification that a joint-space box holds no singularity (ball arithmetic, branch and prune).

A pose is described by the slice coordinates (rho1, theta1, alpha): B1 = rho1 (cos
theta1, sin theta1), alpha the platform angle; rho2, rho3 follow by Eq. (6) and the
pose is singular iff S(rho1, theta1, alpha) = 0 (derivations/elimination.py).  The
preimage of the box B = prod [lo_i, hi_i] is covered by [lo1, hi1] x [-pi, pi]^2.
Each sub-box X of that cover is evaluated in ball arithmetic (python-flint's arb,
through the same generated kernels, which accept object arrays of balls), or, in batches of at least
INTERVAL_BATCH sub-boxes, in intervals on float arrays rounded outward (rprsym.core.intervals, compiled
where numba is: the same verdicts; the tests are rprsym.distance.subboxes).  Where a proof is written,
each sub-box the intervals prune is tested again in balls, the arithmetic `rprsym check` verifies in,
and a leaf only where balls prune it too (else it is split further: the intervals' bounds are a little
tighter than arb's about as often as wider), so every leaf verifies; the sub-boxes the intervals keep,
most of the balls' work in a search, are not evaluated in balls at all:

- pruned if the enclosure of rho2 or rho3 over X misses [lo_i, hi_i] (no pose of X
  has its leg lengths in B; directly, or by the mean-value form rho(m) + d rho/dz (X)
  (X - m)), or if the enclosure of S over X excludes 0 (no pose of X is singular).
  S is enclosed both directly and by the mean-value form S(m) + grad S(X) . (X - m),
  whose width shrinks quadratically with X;
- refuted if S changes sign between two points of X whose leg lengths are in B: the
  zero on the segment between them is located by bisection and verified in ball
  arithmetic (S of opposite certain signs at the ends of a tiny segment whose rho
  enclosures lie in B: a singular pose in B exists by the intermediate value theorem);
- pruned if a KKT aggregate of an edge contact (`contacts`: hints) is certainly > 0 on X
  (rprsym.distance.aggregates: an edge contact's sub-boxes then shrink to ~ sqrt(gap), not ~ gap);
- otherwise split along the coordinate that contributes most to the mean-value width.

Under a tolerance (every built robot at once) the geometry is a box of balls, and both tests also use
the mean-value form in the six lengths l, f(m; drawing) + df/dz (X) (X - m) + df/dg (X) dg/dl (l - drawing)
(derivations/geometry_sensitivity.py; g the kernels' geometry, dg/dl its `geometry_jacobian`): the naive
enclosure counts the tolerance once for every occurrence of a length, and a form in g itself counts it
about twice, since B3 = (b3x, b3y) moves with d1, d2, d3 and its balls hold their widths again (Example
1's robust lower bounds of d_delta: 2.25 first-order margins below d in g, about 1.1 in the lengths).  The
two tests still hold for the worst robot of each separately (S may vanish for one built robot and the legs
reach the box for another); rprsym.distance.robust halves the tolerance box where needed.

`certified` means every sub-box was pruned: arb's enclosures and the intervals are rigorous, so no
pose with leg lengths in B is singular.  Nothing on that path is a float comparison: the
box's bounds are rounded outwards, the cover of theta1 and alpha reaches past +/- pi (the
float pi is below pi), sub-boxes are balls holding their end points (arb union), the
mean-value offsets are X - m with m exact, the leg bounds are squared in arb, and the
platform point B3 is computed in arb from d1, d2, d3 -- so the certificate is about the
robot as given, at any magnitude the checks accept (centers within REACH x L).  The box is connected and free of
singularities, so its number of real assembly modes is constant: it is counted at
the center.  The budget (sub-boxes examined) ends the search as `undecided`, never
silently.
"""

import dataclasses

import numpy as np
from flint import arb

from ..core import compiled_intervals, proof_files
from ..core.checks import REACH, count, vector, within
from ..core.errors import InvalidBoxError
from ..core.intervals import check_arithmetic
from ..kinematics.direct import direct_kinematics
from ..model.balls import BallKernels
from ..model.robot import Robot, check_joint_vectors
from . import compiled_subboxes, cover_tree
from .subboxes import Subboxes, balls, certain
from .subboxes import intervals as intervals_of

INITIAL_SPLITS = 48  # of theta1 and of alpha
MAX_HALVINGS = 7  # a small batch's sub-boxes are split into up to 2^7 = INTERVAL_BATCH: then every batch is tested in intervals
INTERVAL_BATCH = 128  # sub-boxes from which a batch is tested in intervals: below, their fixed cost a batch exceeds the balls' per box
UNREACHABLE_SPLITS = 8  # of theta1 and of alpha, for a proof that a joint vector has no assembly mode
UNREACHABLE_BUDGET = 20_000  # its sub-boxes (about 1 s); a reachable joint vector uses all of them
MAX_SUBBOXES = 400_000
BUDGET_LIMIT = 10**8  # sub-boxes: about a day of work


@dataclasses.dataclass(frozen=True)
class Certificate:
    """The result of `rprsym.certify_box`: is the joint-space box free of singularities?

    Attributes
    ----------
    status : str
        "certified" (no singular configuration in the box, proved), "refuted" (a verified singular
        configuration in it: the witness) or "undecided" (the budget ran out).
    subboxes : int
        Sub-boxes examined.
    witness, witness_pose : tuple or None
        A verified singular configuration in the box: its joint vector and its pose (x, y, alpha).
    modes : int or None
        The number of real assembly modes, constant over a certified box.
    center, half_widths : tuple
        The box, length unit.
    proof : dict or None
        The rprsym-proof/1 object of a certified or refuted box (certify_box(proof=True)).
    """

    status: str
    subboxes: int
    witness: tuple
    witness_pose: tuple
    modes: int
    center: tuple
    half_widths: tuple
    proof: dict = dataclasses.field(default=None, repr=False, compare=False, metadata={"plain": False})


def check_box(robot, center, half_widths):
    """Center and half-widths as float arrays; InvalidBoxError naming a bad value (not 3 finite
    numbers, a half-width <= 0, a leg length <= 0 in the box, a corner beyond REACH x L)."""
    robot = Robot.of(robot)
    c = vector(center, "center", InvalidBoxError)
    h = vector(half_widths, "half-widths", InvalidBoxError)
    if c.shape != (3,) or h.shape != (3,):
        raise InvalidBoxError(f"center and half-widths need 3 values each, got {c.tolist()} and {h.tolist()}")
    if np.any(h <= 0):
        raise InvalidBoxError(f"half-widths {h.tolist()} must be > 0")
    if np.any(c - h <= 0):
        raise InvalidBoxError(f"box {c.tolist()} +/- {h.tolist()} reaches a leg length <= 0")
    within(c + h, REACH * robot.length_scale, f"box {c.tolist()} +/- {h.tolist()} with corner", InvalidBoxError)
    return c, h


def certify_box(robot, center, half_widths, max_subboxes=MAX_SUBBOXES, proof=False, tolerance=None, contacts=None,
                interval_batch=INTERVAL_BATCH):
    """Certify, refute or leave undecided that the box center +/- half_widths is singularity-free.

    Parameters
    ----------
    robot : Robot or Manipulator
    center, half_widths : sequences of 3 floats
        The joint-space box prod [c_i - h_i, c_i + h_i] (length unit), inside rho_i > 0 and
        within REACH x L of the base (L the robot's length scale).
    max_subboxes : int
        Budget of sub-boxes examined before giving up as "undecided" (1 to BUDGET_LIMIT).
    proof : bool
        Keep the evidence and return it as Certificate.proof (rprsym-proof/1, kind "free box": the
        cover, each leaf with its reason; or "singular point": the witness's segment), for
        `rprsym check`.
    tolerance : rprsym.model.tolerance.Tolerance, optional
        Prune on the enclosures over every built robot of its box too (the geometry as balls of its
        intervals): "certified" then holds for all of them; a witness is still the given robot's.
        (rprsym.distance.robust certifies under tolerance: it checks the box and subdivides it.)
        With `proof`, Certificate.proof is then only the cover's evidence (rho1, edges, cells), which
        rprsym.distance.robust assembles into a "robust free box" proof.
    contacts : sequence of rprsym.distance.contacts.Contact at the box's center, optional
        Hints (any keeps the certificate sound): the edge contacts' KKT aggregates prune around them,
        and the proof lists them (rprsym.distance.aggregates).  Not with a tolerance.
    interval_batch : int
        Batches of at least this many sub-boxes are tested in intervals on float arrays
        (rprsym.core.intervals), smaller ones in balls; with `proof`, each leaf the intervals find is
        confirmed in balls (the checker's arithmetic) before the proof lists it.  Either is a proof:
        the two enclosures differ in width only, so the cover, not the status, may differ.

    Returns
    -------
    Certificate

    Examples
    --------
    The cube (20, 20, 20) +- 1 of the paper's robot is free, with 4 assembly modes; +- 4 is refuted:

    >>> import rprsym
    >>> c = rprsym.certify_box(rprsym.Robot.paper(), (20, 20, 20), (1, 1, 1))
    >>> c.status, c.modes
    ('certified', 4)
    >>> c = rprsym.certify_box(rprsym.Robot.paper(), (20, 20, 20), (4, 4, 4))
    >>> c.status, [round(r, 3) for r in c.witness]
    ('refuted', [18.755, 20.737, 17.271])
    """
    robot = Robot.of(robot)
    c, h = check_box(robot, center, half_widths)
    max_boxes = count(max_subboxes, "max_subboxes", 1, BUDGET_LIMIT, InvalidBoxError)
    interval_batch = count(interval_batch, "interval_batch", 1, None, InvalidBoxError)
    if contacts is not None and tolerance is not None:
        raise InvalidBoxError("contact hints are for the robot as given, not with a tolerance")
    if contacts is not None and not isinstance(contacts, (list, tuple)):
        raise InvalidBoxError(f"contact hints must be a list of Contacts, got {contacts!r}")
    problem = Subboxes(robot, c, h, tolerance, contacts or ())
    lo, hi = problem.lo, problem.hi
    edges = np.linspace(-np.pi, np.pi, INITIAL_SPLITS + 1)
    edges[0], edges[-1] = np.nextafter(-np.pi, -np.inf), np.nextafter(np.pi, np.inf)  # |float pi| < pi: cover the seam
    T0, A0 = np.meshgrid(np.arange(INITIAL_SPLITS), np.arange(INITIAL_SPLITS), indexing="ij")
    box_lo = np.column_stack([np.full(T0.size, lo[0]), edges[T0.ravel()], edges[A0.ravel()]])
    box_hi = np.column_stack([np.full(T0.size, hi[0]), edges[T0.ravel() + 1], edges[A0.ravel() + 1]])
    cover = cover_tree.Cover(T0.size) if proof else None
    if not proof:  # a proof's leaves are confirmed in balls: the intervals' rounding cannot reach it
        check_arithmetic()
    examined = 0
    while len(box_lo):
        if examined + len(box_lo) > max_boxes:
            return Certificate("undecided", examined, None, None, None, tuple(c), tuple(h))
        examined += len(box_lo)
        # a batch of sub-boxes in intervals on float arrays where it is large enough to be cheaper (a
        # proof's leaves then confirmed in balls, the checker's arithmetic: see the module)
        in_intervals = len(box_lo) >= interval_batch
        box_lo, box_hi, mids, score = _tested(problem, box_lo, box_hi, in_intervals, cover)
        found = _refute(problem, box_lo, box_hi, mids)
        if found is not None:
            z, rho, segment = found
            pose = tuple(map(float, robot.pose_of(z)))
            evidence = {"segment": [proof_files.hexes(e) for e in segment]}
            return Certificate("refuted", examined, rho, pose, None, tuple(c), tuple(h),
                               _proof(robot, "singular point in box", c, h, evidence) if proof else None)
        halvings = 1 if proof else _halvings(len(box_lo), interval_batch)
        for _ in range(halvings):
            axis = np.argmax(score, axis=1) if len(score) else np.zeros(0, int)
            if cover:
                cover.split(axis)
            box_lo, box_hi = _split(box_lo, box_hi, axis)
            score = score.copy()
            score[np.arange(len(score)), axis] *= 0.5
            score = np.concatenate([score, score])
    modes = len(direct_kinematics(robot, c))
    evidence = {"rho1": proof_files.hexes([lo[0], hi[0]]), "edges": proof_files.hexes(edges), "cells": cover.trees(),
                **problem.aggregates.evidence()} if proof else None
    document = evidence if tolerance is not None or not proof else _proof(robot, "free box", c, h, evidence)
    return Certificate("certified", examined, None, None, modes, tuple(c), tuple(h), document)


def unreachable_cover(robot, rho, max_subboxes=UNREACHABLE_BUDGET):
    """A proof that the joint vector rho has no assembly mode, or None (not proved in the budget).

    The torus of (theta1, alpha) at rho1 is covered by cells (from UNREACHABLE_SPLITS^2, each halved
    along its longer angle side while needed) on each of which the enclosure of rho2^2 or of rho3^2
    misses the given one: no configuration has the leg lengths rho.  Returns the evidence
    {"edges", "cells"} of the proof format (docs/proof-format.md, "unreachable" leaves: L only).
    """
    robot = Robot.of(robot)
    q = check_joint_vectors(rho, robot)
    kernels = BallKernels(robot.manipulator)
    squared = [arb(float(v)) ** 2 for v in q[1:]]
    n = UNREACHABLE_SPLITS
    edges = np.linspace(-np.pi, np.pi, n + 1)
    edges[0], edges[-1] = np.nextafter(-np.pi, -np.inf), np.nextafter(np.pi, np.inf)
    T0, A0 = np.meshgrid(np.arange(n), np.arange(n), indexing="ij")
    box_lo = np.column_stack([np.full(T0.size, q[0]), edges[T0.ravel()], edges[A0.ravel()]])
    box_hi = np.column_stack([np.full(T0.size, q[0]), edges[T0.ravel() + 1], edges[A0.ravel() + 1]])
    cover, examined = cover_tree.Cover(T0.size), 0
    while len(box_lo):
        examined += len(box_lo)
        if examined > max_subboxes:
            return None
        legs = kernels.slice_leg_lengths_squared(*[balls(box_lo[:, j], box_hi[:, j]) for j in range(3)])
        out = np.zeros(len(box_lo), dtype=bool)
        for k in (0, 1):
            out |= certain(legs[:, k], lambda v, s=squared[k]: v < s or v > s)
        cover.leaves(out, "L")
        box_lo, box_hi = box_lo[~out], box_hi[~out]
        axis = 1 + np.argmax(box_hi[:, 1:] - box_lo[:, 1:], axis=1)
        cover.split(axis)
        box_lo, box_hi = _split(box_lo, box_hi, axis)
    return {"edges": proof_files.hexes(edges), "cells": cover.trees()}


def _proof(robot, kind, c, h, evidence):
    claim = {"kind": kind, "geometry": proof_files.geometry(robot.manipulator), "center": proof_files.hexes(c),
             "half_widths": proof_files.hexes(h)}
    return proof_files.document(claim, evidence)


def _halvings(n, interval_batch):
    """How many times a search without a proof halves each of n sub-boxes (its widest sides, again and
    again): enough for the next batch to reach interval_batch, and be tested in intervals, where at most
    MAX_HALVINGS do; else once (a proof's cover halves each sub-box once, as it records)."""
    needed = int(np.ceil(np.log2(interval_batch / n))) if n else 1
    return needed if 1 <= needed <= MAX_HALVINGS else 1


def _tested(problem, box_lo, box_hi, in_intervals, cover):
    """The sub-boxes no test prunes, their midpoints and split scores: test L, test S, the aggregates,
    in balls or in intervals (compiled where numba is: the same verdicts, rprsym.distance.compiled_subboxes);
    each pruned leaf with its reason in the cover (a proof's search: a leaf of the intervals' only where
    balls confirm it)."""
    mids = 0.5 * (box_lo + box_hi)
    verdicts = _verdicts(problem, box_lo, box_hi, mids, in_intervals)
    if cover:
        if in_intervals:
            verdicts = _confirmed(problem, box_lo, box_hi, mids, verdicts)
        for code, reason in ((compiled_subboxes.L, "L"), (compiled_subboxes.S, "S"), (compiled_subboxes.F, "F")):
            leaf = verdicts == code
            cover.leaves(leaf, reason)
            box_lo, box_hi, mids, verdicts = box_lo[~leaf], box_hi[~leaf], mids[~leaf], verdicts[~leaf]
    keep = verdicts == compiled_subboxes.KEPT
    box_lo, box_hi, mids = box_lo[keep], box_hi[keep], mids[keep]
    return box_lo, box_hi, mids, problem.split_scores(mids, box_hi - box_lo)


def _tests(problem):
    """The tests in their order, each with its verdict's code: L, S, then the aggregates (F)."""
    return ((compiled_subboxes.L, problem.legs_outside), (compiled_subboxes.S, problem.singular_free),
            (compiled_subboxes.F, problem.aggregates.positive))


def _verdicts(problem, box_lo, box_hi, mids, in_intervals):
    """Each sub-box's verdict (compiled_subboxes' codes: the first of test L, test S and the aggregates
    that prunes it, else KEPT), in intervals (compiled where enabled, else NumPy's: the same floats, so
    the same verdicts) or in balls."""
    if in_intervals and compiled_intervals.enabled():
        return compiled_subboxes.prune(problem, box_lo, box_hi, mids)
    batch = intervals_of if in_intervals else balls
    X = [batch(box_lo[:, j], box_hi[:, j]) for j in range(3)]
    M = problem.points(X, mids)
    out = np.full(len(box_lo), compiled_subboxes.KEPT, dtype=np.int8)
    rest = np.arange(len(box_lo))
    # in intervals an overflow or 0 x inf gives a NaN bound, an unknown that no test takes as certain:
    # not a warning for the user
    with np.errstate(invalid="ignore", over="ignore", divide="ignore"):
        for code, test in _tests(problem):
            if not len(rest):
                break
            hit = test([x[rest] for x in X], [m[rest] for m in M])
            out[rest[hit]] = code
            rest = rest[~hit]
    return out


def _confirmed(problem, box_lo, box_hi, mids, verdicts):
    """The verdicts with each pruned sub-box's test redone in balls (the arithmetic `rprsym check`
    verifies in); where balls do not confirm it (their enclosure is the wider one there), every test in
    balls decides (KEPT: split further)."""
    out = verdicts.copy()
    doubt = np.zeros(len(out), dtype=bool)
    for code, test in _tests(problem):
        rows = np.flatnonzero(verdicts == code)
        if len(rows):
            X = [balls(box_lo[rows, j], box_hi[rows, j]) for j in range(3)]
            doubt[rows[~test(X, problem.points(X, mids[rows]))]] = True
    if doubt.any():
        out[doubt] = _verdicts(problem, box_lo[doubt], box_hi[doubt], mids[doubt], in_intervals=False)
    return out


def _refute(problem, box_lo, box_hi, mids):
    """A verified singular configuration in one of the boxes, from sign changes of S among
    each box's center and corners that have their leg lengths in the joint box."""
    if not len(box_lo):
        return None
    corners = np.array([[i, j, k] for i in (0, 1) for j in (0, 1) for k in (0, 1)], dtype=float)
    pts = np.concatenate([mids[:, None, :], box_lo[:, None, :] + corners[None] * (box_hi - box_lo)[:, None, :]], axis=1)
    s, inside = problem.float_state(pts.reshape(-1, 3))
    s, inside = s.reshape(pts.shape[:2]), inside.reshape(pts.shape[:2])
    positive = np.any(inside & (s > 0), axis=1)
    negative = np.any(inside & (s < 0), axis=1)
    for b in np.flatnonzero(positive & negative)[:8]:
        p = pts[b][np.flatnonzero(inside[b] & (s[b] > 0))[0]]
        q = pts[b][np.flatnonzero(inside[b] & (s[b] < 0))[0]]
        found = problem.witness(p, q)
        if found is not None:
            return found
    return None


def _split(box_lo, box_hi, axis):
    """Halve each box along its axis."""
    mid = 0.5 * (box_lo + box_hi)
    rows = np.arange(len(box_lo))
    lo2, hi1 = box_lo.copy(), box_hi.copy()
    lo2[rows, axis] = mid[rows, axis]
    hi1[rows, axis] = mid[rows, axis]
    return np.concatenate([box_lo, lo2]), np.concatenate([hi1, box_hi])
