"""The largest singularity-free cube over a joint range, proved: branch and bound on the distance.

The distance d(c) from a center c to the singularity surface is 1-Lipschitz in the Chebyshev norm,
so over a box B of centers (center c, half-width r) no center holds a cube larger than
U(c) + r, for any rigorous upper bound U(c) >= d(c):

- the distance to a verified singular point: the nearest point of the surface index
  (rprsym.distance.index, verified in ball arithmetic), or the witness of the exact distance at c
  once it is verified the same way (rprsym.distance.index.verify);
- 0 when c provably has no assembly mode (rprsym.distance.certificates.unreachable_cover): every reachable center of
  B is then within r of c, and the segment between them crosses the boundary of the reachable
  joint space, which is singular, so the bound of B is r.

Where U(c) + r misses the lower bound + `tolerance` but U(c) alone does not, the first-order bound
of rprsym.distance.first_order follows the box's contacts over all of B (a parametric Krawczyk
test each) and weighs their slopes so that they cancel: along the flat ridges around the optimum,
where d stays within a few hundredths of d*, it sets aside boxes several times larger than r ~
d* - d(c), and the search examines 5.5x fewer boxes (3393 against 18553 at the default range).

With `inside` the cube must also lie in the range: the objective is min(d(c), the distance from
c to the range's faces), 1-Lipschitz too.  The lower bound is a certified cube (rprsym.distance.certificates) at
the best center found, by the local ascent (rprsym.cubes.ascent) from the start and from every box
whose center beats the lower bound.  Boxes are split in eight, the one of largest upper bound
first; a box whose bound is within `tolerance` of the lower bound is set aside (its bound still
counts in the proved upper bound).  The search ends when the proved upper bound is within
`tolerance` of the lower bound -- status "certified", the gap proved -- or when `max_center_boxes` boxes
have been examined: status "undecided", with both bounds, never a gap that was not proved.
With `proof`, the tree of boxes is kept (rprsym.cubes.evidence) and the result carries the
rprsym-proof/1 file of kind "largest cube" that `rprsym check` verifies.
Lengths default to fractions of the robot's length scale L: the tolerance TOLERANCE x L (0.002
for the paper's robot), the joint range rprsym.model.robot.JOINT_RANGE x L.
"""

import dataclasses
import heapq

import numpy as np

from ..core import proof_files
from ..core.bounds import down, up
from ..core.checks import count
from ..core.errors import InvalidCubeError, InvalidRangeError, InvalidSearchError
from ..distance import first_order, index
from ..distance.certificates import certify_box, unreachable_cover
from ..distance.chebyshev import check_center
from ..distance.contacts import follow, nearby_contacts
from ..distance.exact import CERTIFY_GAP, exact_distance
from ..kinematics.direct import direct_kinematics, direct_kinematics_batch
from ..kinematics.verified import mode_box
from ..model.balls import BallKernels
from ..model.robot import Robot
from . import ascent
from .evidence import OFFSETS, Tree

TOLERANCE = 1e-4  # the default gap to prove, a fraction of L
MAX_SIDE = 5.0  # the widest side of a range the search covers, in L: its cost grows with the range's volume
MIN_TOLERANCE = 2 * CERTIFY_GAP  # the least gap that can be proved: twice what a distance leaves unproved
BUDGET, MAX_BUDGET = 100_000, 10**7  # boxes examined before the search ends undecided, default and largest
MAX_SAMPLES = 100  # per axis of reachable_start's grid
REDISCOVER = 2  # halvings of a kept box after which its contacts are searched for again


@dataclasses.dataclass(frozen=True)
class Optimum:
    """The result of the certified search for the largest singularity-free cube over a joint range.

    Attributes
    ----------
    center : tuple
        The best center found, length unit.
    distance : Distance
        The exact, certified distance there.
    lower_bound : float
        Proved lower bound of the largest cube's half-width over the range (the certified cube at the
        center or, with `inside`, the smaller distance to the range's faces), rounded down, length unit.
    upper_bound : float
        Proved upper bound (every operation rounded up), length unit.
    gap : float
        upper_bound - lower_bound, rounded up, length unit.
    status : str
        "certified" (gap <= tolerance) or "undecided" (the budget ran out, or the lower bound could not
        be certified).
    center_boxes, exact_distances, ascents : int
        Boxes of centers examined, exact distances computed, local ascents run.
    contacts : tuple of Contact
        The active contacts at the center.
    bounds : tuple
        The joint range ((lo, hi),) * 3, length unit.
    inside : bool
        Whether the cube had to lie inside the range.
    tolerance : float
        The gap asked for, length unit.
    proof : dict or None
        The rprsym-proof/1 object of a certified result (largest_cube(proof=True)).
    """

    center: tuple
    distance: object
    lower_bound: float
    upper_bound: float
    gap: float
    status: str
    center_boxes: int
    exact_distances: int
    ascents: int
    contacts: tuple
    bounds: tuple
    inside: bool
    tolerance: float
    proof: dict = dataclasses.field(default=None, repr=False, compare=False, metadata={"plain": False})


class _Search:
    """The state of a branch and bound: the lower bound, its center, the counters, and the bounds of boxes."""

    def __init__(self, robot, bounds, inside, tolerance, spacing):
        self.robot, self.range, self.inside, self.tolerance, self.spacing = robot, bounds, inside, tolerance, spacing
        self.L = robot.length_scale
        self.balls = BallKernels(robot.manipulator)
        self.lower, self.best = 0.0, None
        self.exact = self.ascents = 0

    def faces(self, c, rounding=up):
        """The distance from centers (n, 3) to the range's faces (inf unless `inside`), each
        subtraction rounded by `rounding` (up: for upper bounds; down: for the proved lower bound)."""
        if not self.inside:
            return np.full(len(c), np.inf)
        return np.min(np.minimum(rounding(c - self.range[:, 0]), rounding(self.range[:, 1] - c)), axis=1)

    def in_range(self, c):
        return np.all((c >= self.range[:, 0]) & (c <= self.range[:, 1]), axis=1)

    def center_bounds(self, c, contacts):
        """Rigorous upper bounds of the objective at centers (n, 3), each center's followed contacts,
        and the reason of each bound (see rprsym.cubes.evidence.Tree.settle): the nearest verified
        index point, the followed contacts (the closest one's singular point verified in ball
        arithmetic), 0 where the center provably has no assembly mode, and the distance to the
        range's faces (with `inside`)."""
        upper, _, nearest = index.nearest(self.robot, c, self.spacing)
        why = [("W", z) if np.isfinite(u) else None for u, z in zip(upper, nearest)]
        kept = [[] for _ in c]
        if contacts:
            followed, configs = follow(self.robot, c, contacts)
            rows = np.arange(len(c))
            k = np.argmin(followed, axis=1)
            landed = rows[np.isfinite(followed[rows, k])]
            bound = index.witness_upper(self.robot, configs[landed, k[landed]], c[landed])
            for i in landed[bound < upper[landed]]:
                why[i] = ("W", configs[i, k[i]])
            upper[landed] = np.minimum(upper[landed], bound)
            for i, j in zip(*np.nonzero(np.isfinite(followed))):
                q = self.robot.joints_of(configs[i, j])
                kept[i].append(dataclasses.replace(contacts[j], distance=float(followed[i, j]), witness=tuple(map(float, q)),
                                                   config=tuple(map(float, configs[i, j]))))
        positive = np.all(c > 0, axis=1)
        if positive.any():
            modes = direct_kinematics_batch(self.robot, c[positive], threads=1).count
            for i in np.flatnonzero(positive)[modes == 0]:
                cover = unreachable_cover(self.robot, c[i])
                if cover is not None:
                    upper[i], why[i] = 0.0, ("U", cover)
        faces = self.faces(c)
        for i in np.flatnonzero(faces < upper):
            why[i] = ("F",)
        return np.minimum(upper, faces), kept, why

    def discover(self, c, kept):
        """The exact distance at a center: its contacts join the kept ones.  Returns (the objective
        there, a rigorous upper bound of it: the exact contact's point verified, else inf, and the
        bound's reason)."""
        self.exact += 1
        found = nearby_contacts(self.robot, c, spacing=self.spacing, known=kept)
        kept[:] = found
        faces = float(self.faces(c[None])[0])
        bound = index.witness_upper(self.robot, [found[0].config], [c])[0]
        why = ("F",) if faces < bound else ("W", found[0].config) if np.isfinite(bound) else None
        return min(found[0].distance, faces), min(bound, faces), why

    def improve(self, c, first=False):
        """Ascend from c; when it ends higher, its (uncertified) distance is the lower bound the
        search prunes with.  That is safe: every pruned box's bound is kept (set aside), so the
        proved upper bound never depends on it; only the final lower bound must be proved (`prove`).
        A center the ascent cannot start from is skipped, except the first (the user's start)."""
        self.ascents += 1
        try:
            a = ascent.ascend(self.robot, c, bounds=self.range, inside=self.inside, spacing=self.spacing, certify=False)
        except InvalidCubeError:
            if first:
                raise
            return
        half = a.objective - CERTIFY_GAP * self.L
        if half > self.lower and np.all(np.array(a.center) - half > 0):
            self.lower, self.best = half, a

    def prove(self, proof=False):
        """The proved lower bound at the best center: (lower, its Distance, the free box's
        (half-widths, proof) or None).  The exact distance's proved lower bound there (its certified
        cube), capped by the faces (rounded down); failing a certified distance, the cube a
        tolerance smaller certified on its own; failing that, 0."""
        a = self.best
        d = exact_distance(self.robot, a.center, spacing=self.spacing, proof=proof)
        limit = float(self.faces(np.array([a.center]), rounding=down)[0])
        if d.status == "certified" and d.lower > 0:
            free = (d.proof["evidence"]["half_widths"], d.proof["evidence"]["free_box"]) if proof else None
            return min(d.lower, limit), d, free
        half = min(d.distance, limit) - self.tolerance
        cert = certify_box(self.robot, a.center, [half] * 3, proof=proof) if half > 0 and np.all(np.array(a.center) - half > 0) else None
        if cert is None or cert.status != "certified":
            return 0.0, d, None
        return half, d, (proof_files.hexes([half] * 3), cert.proof["evidence"]) if proof else None


def check_range(robot, bounds):
    """The joint range of a certified search (Robot.joint_range), each side at most MAX_SIDE x L (the
    index is built over it and boxes of centers tile it: the cost grows with its volume, and over sides
    of many L no budget is a useful limit), else InvalidRangeError naming the widest side."""
    b = Robot.of(robot).joint_range(bounds)
    side, L = b[:, 1] - b[:, 0], Robot.of(robot).length_scale
    i = int(np.argmax(side))
    if side[i] > MAX_SIDE * L:
        raise InvalidRangeError(f"the certified search covers joint ranges of sides up to {MAX_SIDE:g} L = {MAX_SIDE * L:.6g}; "
                                f"rho{i + 1}'s spans {side[i]:.6g} ({side[i] / L:.3g} L): its cost grows with the range's "
                                "volume. Search parts of it, or use the local ascent")
    return b


def reachable_start(robot, bounds, samples=9):
    """A center of the range with an assembly mode: the range's center if it has one, else the
    reachable point of a samples^3 grid over the range nearest to it; InvalidCubeError if none."""
    robot = Robot.of(robot)
    b = robot.joint_range(bounds)
    samples = count(samples, "samples per axis", 2, MAX_SAMPLES, InvalidSearchError)
    center = b.mean(axis=1)
    grid = np.stack(np.meshgrid(*[np.linspace(lo, hi, samples) for lo, hi in b], indexing="ij"), axis=-1).reshape(-1, 3)
    grid = np.vstack([center, grid[np.argsort(np.max(np.abs(grid - center), axis=1), kind="stable")]])
    counts = direct_kinematics_batch(robot, grid, threads=1).count
    if not counts.any():
        raise InvalidCubeError(f"no center of the joint range {b.tolist()} has an assembly mode")
    return grid[int(np.argmax(counts > 0))]


def _children(c, r, pad):
    """The eight boxes (centers (8, 3), half-width) covering the box c +/- r: the float centers
    c +/- r/2 are rounded (by at most half an ulp), so the half-width is r/2 + pad, rounded up, pad
    the ulp of the largest coordinate any box reaches (r/2 itself is exact).  It depends on r
    only: every box of a depth has the same half-width (the proof's `radii`)."""
    return c + OFFSETS * (r / 2), float(up(r / 2 + pad))


def _meets(centers, r, b):
    """Boxes centers (n, 3) +/- r that may meet the range b (3, 2): a box is dropped only when
    one of its exact faces lies beyond the range (each bound rounded towards the range)."""
    return np.all(down(centers - r) <= b[:, 1], axis=1) & np.all(up(centers + r) >= b[:, 0], axis=1)


def largest_cube(robot, start=None, *, bounds=None, inside=False, tolerance=None, max_center_boxes=BUDGET, spacing=None, progress=False,
                 proof=False):
    """The certified largest singularity-free cube over a joint range (see the module rprsym.cubes.optimum).

    Parameters
    ----------
    robot : Robot or Manipulator
    start : 3 leg lengths, optional
        Where the first ascent starts (default: the range's center).
    bounds : [(lo, hi)] * 3, optional
        The joint range the center lies in (default rprsym.model.robot.JOINT_RANGE x L), each side at
        most MAX_SIDE x L (see `check_range`).  A range that is not a cube is covered by cubes of its
        largest side.
    inside : bool
        The whole cube must lie inside the range.
    tolerance : float, optional
        The gap to prove (default TOLERANCE x L), at least MIN_TOLERANCE x L: the lower bound is a cube
        certified at d - tolerance, d itself proved to CERTIFY_GAP L only: a smaller gap is out of reach.
    max_center_boxes : int
        Boxes of centers examined before ending undecided.
    spacing : float, optional
        The surface index's spacing (default rprsym.distance.index.SPACING x L): coarser is
        cheaper to build and bounds less tightly.
    progress : bool
        Show tqdm progress bars (the surface index's build, then the boxes of centers).
    proof : bool
        Keep the tree of boxes and return the proof of a certified result as Optimum.proof
        (rprsym-proof/1, kind "largest cube"), for `rprsym check`.

    Returns
    -------
    Optimum

    Examples
    --------
    The largest free cube centered in [15, 25]^3, proved to 0.05:

    >>> import rprsym
    >>> o = rprsym.largest_cube(rprsym.Robot.paper(), bounds=[(15, 25)] * 3, tolerance=0.05)
    >>> o.status, round(o.lower_bound, 3), o.gap <= 0.05
    ('certified', 2.405, True)
    """
    from tqdm import tqdm

    robot = Robot.of(robot)
    b = check_range(robot, bounds)
    tolerance = robot.length(tolerance, TOLERANCE, "tolerance", low=MIN_TOLERANCE, high=1.0)
    budget = count(max_center_boxes, "max_center_boxes", 1, MAX_BUDGET, InvalidSearchError)
    c0 = reachable_start(robot, b) if start is None else check_center(start, robot)
    if np.any(c0 < b[:, 0]) or np.any(c0 > b[:, 1]):
        raise InvalidCubeError(f"start {c0.tolist()} lies outside the joint range {b.tolist()}")
    if not direct_kinematics(robot, c0):
        raise InvalidCubeError(f"start {c0.tolist()} has no assembly mode: choose a reachable start")
    spacing = index.check_spacing(robot, spacing)
    search = _Search(robot, b, inside, tolerance, spacing)
    search.improve(c0, first=True)
    if search.best is None:
        raise InvalidCubeError(f"the ascent from {c0.tolist()} found no cube inside the joint range")
    index.build(robot, tuple(b[0]), spacing, progress=progress)  # on every core; tiles beyond are built when first needed
    root = (b[:, 0] + b[:, 1]) / 2
    half = float(np.max(np.maximum(up(b[:, 1] - root), up(root - b[:, 0]))))  # the root box holds the range
    pad = float(np.spacing(np.max(np.abs(root)) + 2 * half))  # no box of centers reaches beyond root +- 2 half
    tree = Tree() if proof else None
    heap, set_aside, examined, order = [], 0.0, 0, 0
    # the proved gap closing towards the tolerance, and the boxes queued: the budget is only a limit
    bar = tqdm(desc="largest cube", unit=" boxes", disable=not progress,
               bar_format="{desc}: {n} boxes of centers [{elapsed}, {rate_fmt}]{postfix}")

    def show():
        upper = max(set_aside, -heap[0][0] if heap else 0.0, search.lower)
        rate = bar.format_dict.get("rate") or (bar.n / bar.format_dict["elapsed"] if bar.format_dict["elapsed"] > 0 else 0)
        limit = f", budget spent in <= {tqdm.format_interval((budget - bar.n) / rate)} at this rate" if rate else ""
        bar.set_postfix_str(f"lower {search.lower:.6g}, upper {upper:.6g}, gap {upper - search.lower:.3g} "
                            f"-> {tolerance:.3g}, {len(heap)} queued{limit}", refresh=False)

    def bounded(c, r, u, contacts, why):
        """The box c +- r's bound and its reason: U(c) + r (u = U(c), reason `why`), or where that misses
        the lower bound + tolerance and u does not, the first-order bound of `contacts` if lower."""
        box, target = float(up(u + r)), search.lower + tolerance
        if box > target and u <= target and contacts:
            bound, followed = first_order.box_bound(robot, search.balls, c, r, contacts, target)
            if bound < box:
                return bound, ("K", followed)
        return box, why

    def push(centers, r, contacts, discovered, nodes):
        """Bound boxes of half-width r around centers, improve the lower bound where a center may
        beat it, and queue the boxes that may hold a cube larger than lower + tolerance (nodes:
        their places in the proof's tree, or Nones).

        A box's contacts are followed from its parent's; where their bounds (`bounded`) do not set the
        box aside, the exact distance at its center (which finds every nearby contact) runs where the
        center may beat the lower bound, where the index sees a point nearer than every known contact,
        and at least every REDISCOVER halvings of a kept box (a contact nobody knew of may have become
        the closest), and the box is bounded again with the contacts found."""
        nonlocal set_aside, examined, order
        examined += len(centers)
        show()
        bar.update(len(centers))
        upper, kept, why = search.center_bounds(centers, contacts)
        searchable = search.in_range(centers) & np.all(centers > 0, axis=1)
        for i, c in enumerate(centers):
            u, found_at = upper[i], discovered
            box, why[i] = bounded(c, r, u, kept[i], why[i])
            if box > search.lower + tolerance:
                known = min((k.distance for k in kept[i]), default=np.inf)
                stale = r <= discovered * 0.5**REDISCOVER
                if searchable[i] and (stale or u > search.lower + tolerance or known > u + 1e-9 * search.L):
                    value, bound, reason = search.discover(c, kept[i])
                    if bound < u:
                        u, why[i] = bound, reason
                    found_at = r
                    if value > search.lower + tolerance:
                        search.improve(c)
                    box, why[i] = bounded(c, r, u, kept[i], why[i])
            if tree is not None:
                tree.settle(nodes[i], why[i])
            if box <= search.lower + tolerance:
                set_aside = max(set_aside, box)
                continue
            reach = min((k.distance for k in kept[i]), default=np.inf) + 2 * r
            order += 1
            heapq.heappush(heap, (-box, order, tuple(c), r, tuple(k for k in kept[i] if k.distance <= reach), found_at,
                                  nodes[i]))

    try:
        push(root[None], half, [], np.inf, tree.new(1, 0, half) if tree else [None])
        while heap and examined < budget:
            bound, _, c, r, contacts, discovered, node = heap[0]
            if -bound <= search.lower + tolerance:
                break
            heapq.heappop(heap)
            centers, rc = _children(np.array(c), r, pad)
            meets = _meets(centers, rc, b)
            nodes = [None] * int(meets.sum())
            if tree is not None:
                nodes = tree.new(len(nodes), tree.depth[node] + 1, rc)
                kids = iter(nodes)
                tree.split(node, [next(kids) if m else None for m in meets])
            push(centers[meets], rc, list(contacts), discovered, nodes)
    finally:  # closed on every way out (an interrupt too): the next line starts clean
        bar.close()
    lower, d, free = search.prove(proof)
    upper = max(lower, set_aside, max((-h[0] for h in heap), default=0.0))
    gap = float(up(upper - lower))
    status = "certified" if gap <= tolerance else "undecided"
    a = search.best
    evidence = None
    if tree is not None and status == "certified":
        evidence = _proof(robot, b, inside, a.center, lower, upper, tree.evidence(robot, root), free)
    return Optimum(a.center, d, float(lower), float(upper), float(gap), status, examined, search.exact, search.ascents, a.contacts,
                   tuple(map(tuple, b)), inside, tolerance, evidence)


def _proof(robot, b, inside, center, lower, upper, tree, free):
    """The rprsym-proof/1 object of a certified largest cube: the tree's evidence for the upper
    bound and, when lower > 0, the free box (half-widths, cover) around the center for the lower."""
    claim = {"kind": "largest cube", "geometry": proof_files.geometry(robot.manipulator), "bounds": [proof_files.hexes(r) for r in b],
             "inside": bool(inside), "center": proof_files.hexes(center), "lower": float(lower).hex(), "upper": float(upper).hex()}
    if free is not None:
        mode = next((box for box in (mode_box(robot, center, m.pose) for m in direct_kinematics(robot, center)) if box is not None), None)
        if mode is None:  # the center's assembly mode, part of the lower bound's claim, is not proved: no proof
            return None
        tree.update(half_widths=list(free[0]), free_box=free[1], mode=[proof_files.hexes(mode.center), proof_files.hexes(mode.radius)])
    return proof_files.document(claim, tree)
