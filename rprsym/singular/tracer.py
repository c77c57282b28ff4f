"""Joint-space singular curves of a slice rho1 = const (Section IV, Steps 1-3, Fig. 3).

The singular set of the slice is the zero set of the slice function
S(theta1, alpha) = rho2 rho3 Eq4 = -det(A)/(8 rho1) (derivations/elimination.py) on
the torus of (theta1, alpha), mapped to (rho2, rho3) by Eq. (6).  For fixed theta1,
S is a trigonometric polynomial of degree 2 in alpha, so its <= 4 real roots are
found exactly (rprsym.singular.function).  The tracer is a sweep in theta1:

1. Turning points (S = dS/dalpha = 0, where two alpha-roots merge and the curve
   folds back in theta1) are located by bisection on the exact root count between
   samples, then polished by Newton on (S, S_alpha).  A loop narrower than the
   sample spacing holds an extremum of S; extrema are the sign changes of
   dS/dtheta1 along the tracks of alpha-critical points, and their theta1 join the
   samples, so such a loop changes the count and is found too.
2. Between consecutive turning points the count is constant and the roots, sorted
   around the circle, keep their cyclic order: tracks follow by cyclic matching.
   Samples cluster towards the turning points, where roots move like a square root.
3. Tracks join at turning points (the merging pair) or pass across them; the
   result is a set of closed curves on the torus, each a branch.
4. Every segment whose image in (rho2, rho3) deviates from its chord by more than
   CHORD_RTOL x L (L the robot's length scale) is split at its midpoint, projected onto
   S = 0 (Robot.project).
5. Cusps (three assembly modes coalesce, a triple root of the DK polynomial) are
   where the image velocity J T (T the tangent of the curve, J = d(rho2, rho3)/
   d(theta1, alpha)) vanishes and reverses: sign changes of J T . J T_previous; each is
   proved a triple root (rprsym.singular.cusps).
6. The slice is then proved complete (rprsym.singular.completeness): a cover of the torus in
   ball arithmetic shows that every singular configuration lies on an arc that a traced vertex
   lies on.  Where it is not -- the sweep's samples stepped over a narrow feature -- the theta1
   ranges it names are sampled densely (MISSED_SAMPLES), the whole circle four times more
   densely than before, and the slice traced again, up to RETRACES times; a slice whose proof still fails is returned "undecided", with the proof's
   undecided area and missed ranges.

Units: lengths in the robot's unit, angles in radians.  Traced slices are kept by the
robot (`Robot.cached`): tracing the same slice of the same Robot twice costs nothing, and
the arrays of a Slice are read-only.
"""

import dataclasses

import numpy as np

from ..core.angles import wrap
from ..core.checks import REACH, number
from ..core.errors import InvalidSliceError
from ..model.geometry import Manipulator
from ..model.robot import Robot
from . import completeness
from .cusps import cusp_record, find_cusps
from .function import SliceFunction
from .turning import critical_thetas, turning_points

SAMPLES = 360  # initial theta1 samples over the circle
# Max distance of a curve point from its polyline chord in (rho2, rho3), as a fraction of L
# (about 1e-3 for the paper's robot, L = 20.84).
CHORD_RTOL = 5e-5
RESIDUAL_RTOL = 1e-10  # |S| / (coefficient scale of S) on every vertex
RETRACES = 4  # traces again after a completeness proof names what the sweep missed
MISSED_SAMPLES = 256  # theta1 samples added across each missed range (widened by MISSED_PAD rad each side)
MISSED_PAD = 0.02


@dataclasses.dataclass(frozen=True)
class Branch:
    """One closed singular curve of a slice.

    Attributes
    ----------
    configs : ndarray (n, 2)
        Its vertices' configurations (theta1, alpha), rad, alpha unwrapped along the curve.
    points : ndarray (n, 2)
        Their images (rho2, rho3) by Eq. (6), length unit; the polyline closes from the last vertex
        back to the first.
    closed : bool
        Always True: every singular curve of a slice is closed on the torus.
    """

    configs: np.ndarray
    points: np.ndarray
    closed: bool = True


@dataclasses.dataclass(frozen=True)
class Slice:
    """All singular curves of the slice rho1 = const of a manipulator (the paper's Fig. 4).

    Attributes
    ----------
    manipulator : Manipulator
        The robot.
    rho1 : float
        The slice's leg length, length unit.
    branches : tuple of Branch
        The closed singular curves.
    cusps : tuple of Cusp
        The cusps on them.
    turning_points : ndarray (k, 2)
        The (theta1, alpha) where a curve folds back in theta1, rad.
    completeness : Completeness or None
        The proof that no singular configuration of the slice escapes the branches.
    status : str
        "complete" (proved) or "undecided" (a property, from `completeness`).
    points : ndarray (n, 2)
        Every branch's vertices (rho2, rho3) as one array (a property), length unit.
    """

    manipulator: Manipulator
    rho1: float
    branches: tuple
    cusps: tuple
    turning_points: np.ndarray
    completeness: object = None

    @property
    def status(self):
        """"complete" (proved: no singular configuration of the slice escapes the branches) or "undecided"."""
        return self.completeness.status if self.completeness is not None else "undecided"

    @property
    def points(self):
        """All vertices as one (n, 2) array of (rho2, rho3)."""
        return np.concatenate([b.points for b in self.branches]) if self.branches else np.zeros((0, 2))


def check_rho1(rho1, robot=None):
    """rho1 as a float: finite, > 0 and, given the robot, at most REACH x L."""
    value = number(rho1, "rho1", InvalidSliceError)
    if value <= 0:
        raise InvalidSliceError(f"rho1 = {value} must be finite and > 0")
    if robot is not None and value > REACH * robot.length_scale:
        raise InvalidSliceError(f"rho1 = {value} is above the supported {REACH:g} L = {REACH * robot.length_scale:.4g}")
    return value


def interval_samples(a, b, per_radian=60):
    """theta1 samples (m,) of the open interval (a, b), clustered towards both ends (turning points)."""
    m = max(8, int(per_radian * (b - a)))
    u = np.linspace(0, 1, m + 2)[1:-1]
    u = np.concatenate([[2e-3], u, [1 - 2e-3]])
    return a + (b - a) * (1 - np.cos(np.pi * u)) / 2


def interval_tracks(theta, roots, count):
    """Tracks (list of (m, 2) arrays of (theta1, alpha), alpha unwrapped) of one interval between
    turning points, from its samples theta (interval_samples) and their alpha-roots (SliceFunction.roots)."""
    keep = [i for i, r in enumerate(roots) if len(r) == count]
    if count == 0 or not keep:
        return []
    theta = theta[keep]
    R = np.array([roots[i] for i in keep])  # (m, count), each row sorted
    # Between samples the roots keep their cyclic order: position p continues at (p + shift) % count.
    costs = np.stack([np.sum(np.abs(wrap(np.roll(R[1:], -s, axis=1) - R[:-1])), axis=1) for s in range(count)], axis=1)
    shift = np.concatenate([[0], np.cumsum(np.argmin(costs, axis=1))])
    labels = (np.arange(count)[None, :] + shift[:, None]) % count
    tracks = []
    for k in range(count):
        alpha = np.unwrap(R[np.arange(len(theta)), labels[:, k]])
        tracks.append(np.column_stack([theta, alpha]))
    return tracks


def join_tracks(tracks_by_interval, turning, intervals):
    """Join track ends into closed curves on the torus.

    Each track has a start end (at its interval's left turning point) and a finish end.
    At a turning point, two ends on the same side within the fold are joined through
    the fold vertex; the others are joined across by nearest alpha.
    """
    tracks = [t for ts in tracks_by_interval for t in ts]
    owner = [i for i, ts in enumerate(tracks_by_interval) for _ in ts]
    link = {}
    fold_vertex = {}
    n_int = len(intervals)
    for j in range(n_int):
        left_ends = [(k, "finish") for k, o in enumerate(owner) if o == (j - 1) % n_int]
        right_ends = [(k, "start") for k, o in enumerate(owner) if o == j]
        fold = turning[j] if turning is not None else None

        def alpha_at(end):
            k, side = end
            return tracks[k][-1 if side == "finish" else 0, 1]

        left_ends = sorted(left_ends, key=alpha_at)
        right_ends = sorted(right_ends, key=alpha_at)
        if fold is not None and len(left_ends) != len(right_ends):
            bigger = left_ends if len(left_ends) > len(right_ends) else right_ends
            gaps = np.abs(wrap(np.array([alpha_at(e) for e in bigger]) - fold[1]))
            pair = [bigger[i] for i in np.argsort(gaps)[:2]]
            link[pair[0]], link[pair[1]] = pair[1], pair[0]
            fold_vertex[pair[0]] = fold_vertex[pair[1]] = tuple(fold)
            bigger[:] = [e for e in bigger if e not in pair]
        used = set()
        for e in left_ends:
            a = alpha_at(e)
            options = [r for r in right_ends if r not in used]
            if not options:
                break
            r = min(options, key=lambda r: abs(wrap(alpha_at(r) - a)))
            used.add(r)
            link[e], link[r] = r, e
    return tracks, link, fold_vertex


def walk(tracks, link, fold_vertex):
    """Closed polylines (theta1, alpha) from tracks and their end links."""
    seen, curves = set(), []
    for k0 in range(len(tracks)):
        if k0 in seen:
            continue
        pieces, k, side = [], k0, "start"
        while True:
            seen.add(k)
            body = tracks[k] if side == "start" else tracks[k][::-1]
            pieces.append(body)
            exit_end = (k, "finish" if side == "start" else "start")
            if exit_end in fold_vertex:
                pieces.append(np.array([fold_vertex[exit_end]]))
            nxt = link.get(exit_end)
            if nxt is None or nxt[0] == k0 and nxt[1] == "start":
                break
            k, side = nxt
            if k in seen:
                break
        curve = np.concatenate(pieces)
        curve[:, 1] = np.unwrap(curve[:, 1])
        curve[:, 0] = np.unwrap(curve[:, 0])
        curves.append(curve)
    return curves


def refine(f, curve):
    """Insert projected midpoints until every image chord is within CHORD_RTOL x L.

    Only the segments split in the previous round (the new halves) are examined again.
    """
    tolerance = CHORD_RTOL * f.robot.length_scale
    active = np.ones(len(curve), dtype=bool)  # segment i runs from vertex i to vertex i+1
    for _ in range(30):
        idx = np.flatnonzero(active)
        if idx.size == 0:
            break
        a, b = curve[idx], curve[(idx + 1) % len(curve)]
        mt, ma = f.project(*(a + wrap(b - a) / 2).T)
        p, q, r = f.image(a[:, 0], a[:, 1]), f.image(b[:, 0], b[:, 1]), f.image(mt, ma)
        chord = q - p
        length2 = np.sum(chord**2, axis=1)
        along = np.clip(np.sum((r - p) * chord, axis=1) / np.where(length2 > 0, length2, 1.0), 0, 1)
        bad = np.hypot(*(r - p - along[:, None] * chord).T) > tolerance
        split = np.zeros(len(curve), dtype=bool)
        split[idx[bad]] = True
        inserted = np.full((len(curve), 2), np.nan)
        inserted[idx[bad]] = np.column_stack([mt, ma])[bad]
        # interleave vertex i and, where split, the midpoint of segment i
        out = np.column_stack([curve, inserted]).reshape(-1, 2)
        keep = np.column_stack([np.ones(len(curve), dtype=bool), split]).ravel()
        curve = out[keep]
        active = np.column_stack([split, split]).ravel()[keep]
    return curve


def trace_slice(robot, rho1, prove=True):
    """All singular curves of the slice rho1 = const, their turning points and cusps, proved complete.

    Parameters
    ----------
    robot : Robot or Manipulator
    rho1 : float
        Length of leg 1, > 0.
    prove : bool
        Prove the slice complete (and trace again where the proof names what the sweep missed).
        False returns the sweep's slice unproved (its status "undecided"), even where a proved one
        is kept (its branches hold more vertices: what a caller gets must not depend on what ran
        before in the process).  The surface index and the sampled surface take only its branches
        (`trace_branches`, which skips the cusps).

    Returns
    -------
    Slice
        branches: closed polylines in (rho2, rho3) (and their (theta1, alpha)), every
        vertex on S = 0 to RESIDUAL_RTOL and chords within CHORD_RTOL x L; cusps, each proved;
        the completeness proof (status "complete", or "undecided" with what it could not show).
        Kept by the robot: the same Robot returns the same (read-only) Slice again.

    Examples
    --------
    The paper's slice rho1 = 17 (its Fig. 4), proved complete:

    >>> import rprsym
    >>> s = rprsym.trace_slice(rprsym.Robot.paper(), 17.0)
    >>> s.status, len(s.branches), len(s.cusps)
    ('complete', 1, 6)
    """
    robot = Robot.of(robot)
    rho1 = check_rho1(rho1, robot)
    if prove:
        return robot.cached("slice", rho1, lambda: complete(robot, rho1))
    return robot.cached("traced slice", rho1, lambda: traced(robot, rho1))


def trace_branches(robot, rho1):
    """The branches of the slice rho1 = const as the sweep traces them, unproved and without cusps.

    The branches of ``trace_slice(robot, rho1, prove=False)``, the very same numbers (the cusps are
    found on the curves, they do not move them), without locating and proving the cusps: for the surface
    index and the sampled surface, which trace hundreds of slices and read only their curves.

    Parameters
    ----------
    robot : Robot or Manipulator
    rho1 : float
        Length of leg 1, > 0, length unit.

    Returns
    -------
    tuple of Branch
        Kept by the robot, read-only.

    Examples
    --------
    >>> import rprsym
    >>> from rprsym.singular.tracer import trace_branches
    >>> len(trace_branches(rprsym.Robot.paper(), 17.0))
    1
    """
    robot = Robot.of(robot)
    rho1 = check_rho1(rho1, robot)
    if robot.is_cached("traced slice", rho1):
        return trace_slice(robot, rho1, prove=False).branches
    return robot.cached("traced branches", rho1, lambda: traced(robot, rho1, cusps=False).branches)


def complete(robot, rho1):
    """The slice traced, proved complete, and traced again with denser samples where the proof names
    a missed range (see the module rprsym.singular.tracer)."""
    extra = np.zeros(0)
    for attempt in range(RETRACES + 1):
        s = traced(robot, rho1, extra)
        proof = completeness.prove(robot, s)
        if proof.status == "complete" or not proof.missed:
            break
        # where the proof says, densely; and everywhere, four times denser each time (a feature the
        # sweep stepped over may spoil tracks far from it)
        dense = [wrap(np.linspace(lo - MISSED_PAD, hi + MISSED_PAD, MISSED_SAMPLES)) for lo, hi in merged(proof.missed)]
        extra = np.concatenate([extra, np.linspace(-np.pi, np.pi, SAMPLES * 4 ** (attempt + 1), endpoint=False), *dense])
    f = SliceFunction(robot, rho1)
    branches = tuple(Branch(np.unwrap(c, axis=0), f.image(c[:, 0], c[:, 1])) for c in proof.branches)
    return dataclasses.replace(s, branches=branches, completeness=proof)


def merged(ranges):
    """Overlapping (lo, hi) ranges of theta1 merged (each lo in [-pi, pi), hi >= lo)."""
    out = []
    for lo, hi in sorted(ranges):
        if out and lo <= out[-1][1] + MISSED_PAD:
            out[-1] = (out[-1][0], max(out[-1][1], hi))
        else:
            out.append((lo, hi))
    return out


def traced(robot, rho1, extra=(), cusps=True):
    """The Slice of rho1 traced afresh, not yet proved complete; `extra`: more theta1 samples;
    `cusps` False: none sought (the Slice's cusps empty)."""
    f = SliceFunction(robot, rho1)
    theta = np.linspace(-np.pi, np.pi, SAMPLES, endpoint=False)
    extra = np.concatenate([critical_thetas(f, theta), wrap(np.asarray(extra, dtype=float))])
    theta = np.unique(np.concatenate([theta, extra])) if extra.size else theta
    counts = f.root_counts(theta)
    turning = turning_points(f, theta, counts)
    if len(turning):
        order = np.argsort(turning[:, 0])
        turning = turning[order]
        edges = np.concatenate([turning[:, 0], turning[:1, 0] + 2 * np.pi])
        intervals = list(zip(edges[:-1], edges[1:]))
        mids = np.array([0.5 * (a + b) for a, b in intervals])
        interval_counts = f.root_counts(wrap(mids))
        folds = turning
    else:
        intervals, interval_counts, folds = [(-np.pi, np.pi)], counts[:1], None
    # every interval's samples in one batch of roots (a batch costs ~1.5 ms however small)
    samples = [interval_samples(a, b) for a, b in intervals]
    roots = f.roots(wrap(np.concatenate(samples)))
    starts = np.cumsum([0] + [len(t) for t in samples])
    tracks = [interval_tracks(t, roots[i:i + len(t)], int(c)) for t, i, c in zip(samples, starts, interval_counts)]
    tracks, link, fold_vertex = join_tracks(tracks, folds, intervals)
    curves = [refine(f, c) for c in walk(tracks, link, fold_vertex)]
    branches, found = [], []
    for c in curves:
        for t, a in find_cusps(f, c) if cusps else ():
            found.append(cusp_record(f, t, a))
        branches.append(Branch(c, f.image(c[:, 0], c[:, 1])))
    return Slice(robot.manipulator, rho1, tuple(branches), tuple(found), turning)


def slice_residuals(slice_):
    """|S| / scale on every vertex of every branch (the tracer's RESIDUAL_RTOL check)."""
    robot = Robot(slice_.manipulator)
    if not slice_.branches:
        return np.zeros(0)
    c = np.concatenate([b.configs for b in slice_.branches])
    return np.abs(robot.kernels.slice_function(slice_.rho1, c[:, 0], c[:, 1])) / robot.slice_scale(slice_.rho1)
