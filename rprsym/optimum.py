"""The largest singularity-free cube over a joint range, proved: branch and bound on the distance.

The distance d(c) from a centre c to the singularity surface is 1-Lipschitz in the Chebyshev norm,
so over a box B of centres (centre c, half-width r) no centre holds a cube larger than
U(c) + r, for any rigorous upper bound U(c) >= d(c):

- the distance to a verified singular point: the nearest point of the surface index
  (rprsym.surface_index, verified in ball arithmetic), or the witness of the exact distance at c
  once it is verified the same way (rprsym.surface_index.verify);
- 0 when c provably has no assembly mode (rprsym.certify.unreachable): every reachable centre of
  B is then within r of c, and the segment between them crosses the boundary of the reachable
  joint space, which is singular, so the bound of B is r.

With `inside` the cube must also lie in the range: the objective is min(d(c), the distance from
c to the range's faces), 1-Lipschitz too.  The lower bound is a certified cube (rprsym.certify) at
the best centre found, by the local ascent (rprsym.ascent) from the start and from every box
whose centre beats the lower bound.  Boxes are split in eight, the one of largest upper bound
first; a box whose bound is within `tolerance` of the lower bound is set aside (its bound still
counts in the proved upper bound).  The search ends when the proved upper bound is within
`tolerance` of the lower bound -- status "certified", the gap proved -- or when `budget` boxes
have been examined: status "undecided", with both bounds, never a gap that was not proved.
Lengths default to fractions of the robot's length scale L: the tolerance TOLERANCE x L (0.002
for the paper's robot), the joint range rprsym.model.JOINT_RANGE x L.
"""

import dataclasses
import heapq

import numpy as np

from . import ascent, distance, surface_index
from .certify import box as certify_box
from .certify import unreachable
from .checks import count
from .distance import CERTIFY_GAP, InvalidCubeError, check_center, exact_distance
from .errors import RprsymError
from .kinematics import direct_kinematics, direct_kinematics_batch
from .model import Robot

TOLERANCE = 1e-4  # the default gap to prove, a fraction of L
BUDGET = 100_000  # boxes examined before the search ends undecided (about 1.4 ms each)
MAX_BUDGET = 10**7  # about four hours
REDISCOVER = 2  # halvings of a kept box after which its contacts are searched for again


class InvalidSearchError(RprsymError, ValueError):
    """A bad tolerance or budget for the certified search."""


@dataclasses.dataclass(frozen=True)
class Optimum:
    """The result of the certified search for the largest cube.

    center : the best centre found; distance : the exact, certified Distance there; objective :
    the proved lower bound of the largest cube's half-width over the range (the certified cube:
    d - CERTIFY_GAP x L, or with `inside` the smaller distance to the range's faces); upper_bound :
    the proved upper bound; gap : upper_bound - objective; status : "certified" (gap <= tolerance)
    or "undecided" (the budget ran out, or the lower bound could not be certified); boxes : boxes
    examined; exact : exact distances computed; ascents : local ascents run; contacts : the
    active contacts at the centre; bounds : the joint range ((lo, hi),) * 3; inside : whether the
    cube had to lie inside it; tolerance : the gap asked for.
    """

    center: tuple
    distance: object
    objective: float
    upper_bound: float
    gap: float
    status: str
    boxes: int
    exact: int
    ascents: int
    contacts: tuple
    bounds: tuple
    inside: bool
    tolerance: float


class _Search:
    """The state of a branch and bound: the lower bound, its centre, the counters, and the bounds of boxes."""

    def __init__(self, robot, bounds, inside, tolerance, spacing):
        self.robot, self.range, self.inside, self.tolerance, self.spacing = robot, bounds, inside, tolerance, spacing
        self.L = robot.length_scale
        self.lower, self.best = 0.0, None
        self.exact = self.ascents = 0

    def faces(self, c):
        """The distance from centres (n, 3) to the range's faces (inf unless `inside`)."""
        if not self.inside:
            return np.full(len(c), np.inf)
        return np.min(np.minimum(c - self.range[:, 0], self.range[:, 1] - c), axis=1)

    def in_range(self, c):
        return np.all((c >= self.range[:, 0]) & (c <= self.range[:, 1]), axis=1)

    def centre_bounds(self, c, contacts):
        """Rigorous upper bounds of the objective at centres (n, 3), and each centre's followed
        contacts: the nearest verified index point, the followed contacts (the closest one's
        singular point verified in ball arithmetic), 0 where the centre provably has no assembly
        mode, and the distance to the range's faces (with `inside`)."""
        upper, _, _ = surface_index.nearest(self.robot, c, self.spacing)
        kept = [[] for _ in c]
        if contacts:
            followed, configs = distance.follow(self.robot, c, contacts)
            rows = np.arange(len(c))
            k = np.argmin(followed, axis=1)
            landed = rows[np.isfinite(followed[rows, k])]
            ok, slack = surface_index.verify(self.robot, configs[landed, k[landed]])
            good = landed[ok]
            upper[good] = np.minimum(upper[good], followed[good, k[good]] + surface_index.SLACK_FACTOR * slack[ok])
            for i, j in zip(*np.nonzero(np.isfinite(followed))):
                q = self.robot.joints_of(configs[i, j])
                kept[i].append(dataclasses.replace(contacts[j], distance=float(followed[i, j]), witness=tuple(map(float, q)),
                                                   config=tuple(map(float, configs[i, j]))))
        positive = np.all(c > 0, axis=1)
        if positive.any():
            modes = direct_kinematics_batch(self.robot, c[positive], threads=1).count
            for i in np.flatnonzero(positive)[modes == 0]:
                if unreachable(self.robot, c[i]):
                    upper[i] = 0.0
        return np.minimum(upper, self.faces(c)), kept

    def discover(self, c, kept):
        """The exact distance at a centre: its contacts join the kept ones.  Returns (the objective
        there, a rigorous upper bound of it: the exact contact's point verified, else inf)."""
        self.exact += 1
        found = distance.nearby_contacts(self.robot, c, resolution=self.spacing, known=kept)
        kept[:] = found
        faces = float(self.faces(c[None])[0])
        ok, slack = surface_index.verify(self.robot, [found[0].config])
        bound = found[0].distance + surface_index.SLACK_FACTOR * float(slack[0]) if ok[0] else np.inf
        return min(found[0].distance, faces), min(bound, faces)

    def improve(self, c):
        """Ascend from c; when it ends higher, its (uncertified) distance is the lower bound the
        search prunes with.  That is safe: every pruned box's bound is kept (set aside), so the
        proved upper bound never depends on it; only the final lower bound must be proved (`prove`)."""
        self.ascents += 1
        try:
            a = ascent.ascend(self.robot, c, bounds=self.range, inside=self.inside, resolution=self.spacing, certify=False)
        except InvalidCubeError:
            return
        half = a.objective - CERTIFY_GAP * self.L
        if half > self.lower and np.all(np.array(a.center) - half > 0):
            self.lower, self.best = half, a

    def prove(self):
        """The proved lower bound at the best centre: (lower, its certified Distance).  The exact
        distance there is certified (its cube of half-width d - CERTIFY_GAP x L is free); failing
        that, the cube a tolerance smaller; failing that too, 0."""
        a = self.best
        d = exact_distance(self.robot, a.center, resolution=self.spacing)
        limit = float(self.faces(np.array([a.center]))[0])
        if d.status == "certified":
            return min(d.distance, limit) - CERTIFY_GAP * self.L, d
        half = min(d.distance, limit) - self.tolerance
        cert = certify_box(self.robot, a.center, [half] * 3) if half > 0 and np.all(np.array(a.center) - half > 0) else None
        return (half if cert is not None and cert.status == "certified" else 0.0), d


def reachable_start(robot, bounds, samples=9):
    """A centre of the range with an assembly mode: the range's centre if it has one, else the
    reachable point of a samples^3 grid over the range nearest to it; InvalidCubeError if none."""
    b = np.asarray(bounds, dtype=float)
    centre = b.mean(axis=1)
    grid = np.stack(np.meshgrid(*[np.linspace(lo, hi, samples) for lo, hi in b], indexing="ij"), axis=-1).reshape(-1, 3)
    grid = np.vstack([centre, grid[np.argsort(np.max(np.abs(grid - centre), axis=1), kind="stable")]])
    counts = direct_kinematics_batch(robot, grid, threads=1).count
    if not counts.any():
        raise InvalidCubeError(f"no centre of the joint range {b.tolist()} has an assembly mode")
    return grid[int(np.argmax(counts > 0))]


def _children(c, r):
    offsets = np.array([[i, j, k] for i in (-1, 1) for j in (-1, 1) for k in (-1, 1)], dtype=float)
    return c + offsets * (r / 2), r / 2


def largest_cube(robot, start=None, *, bounds=None, inside=False, tolerance=None, budget=BUDGET, resolution=None, progress=False):
    """The certified largest singularity-free cube over a joint range (see the module docstring).

    Parameters
    ----------
    robot : Robot or Manipulator
    start : 3 leg lengths, optional
        Where the first ascent starts (default: the range's centre).
    bounds : [(lo, hi)] * 3, optional
        The joint range the centre lies in (default rprsym.model.JOINT_RANGE x L).  A range that
        is not a cube is covered by cubes of its largest side.
    inside : bool
        The whole cube must lie inside the range.
    tolerance : float, optional
        The gap to prove (default TOLERANCE x L).
    budget : int
        Boxes examined before ending undecided.
    resolution : float, optional
        The surface index's spacing (default rprsym.surface_index.SPACING x L): coarser is
        cheaper to build and bounds less tightly.

    Returns
    -------
    Optimum
    """
    from tqdm import tqdm

    robot = Robot.of(robot)
    b = robot.joint_range(bounds)
    tolerance = robot.length(tolerance, TOLERANCE, "tolerance", low=1e-9, high=1.0)
    budget = count(budget, "budget (boxes)", 1, MAX_BUDGET, InvalidSearchError)
    c0 = reachable_start(robot, b) if start is None else check_center(start, robot)
    if np.any(c0 < b[:, 0]) or np.any(c0 > b[:, 1]):
        raise InvalidCubeError(f"start {c0.tolist()} lies outside the joint range {b.tolist()}")
    if not direct_kinematics(robot, c0):
        raise InvalidCubeError(f"start {c0.tolist()} has no assembly mode: choose a reachable start")
    spacing = robot.length(resolution, surface_index.SPACING, "resolution")
    search = _Search(robot, b, inside, tolerance, spacing)
    search.improve(c0)
    if search.best is None:
        raise InvalidCubeError(f"the ascent from {c0.tolist()} found no cube inside the joint range")
    surface_index.build(robot, tuple(b[0]), spacing)  # on every core; tiles beyond are built when first needed
    half = float(np.max(b[:, 1] - b[:, 0])) / 2
    root = (b[:, 0] + b[:, 1]) / 2
    heap, set_aside, examined, order = [], 0.0, 0, 0
    bar = tqdm(total=budget, desc="largest cube", unit="box", disable=not progress)

    def push(centres, r, contacts, discovered):
        """Bound boxes of half-width r around centres, improve the lower bound where a centre may
        beat it, and queue the boxes that may hold a cube larger than lower + tolerance.

        A box's contacts are followed from its parent's; the exact distance at its centre (which
        finds every nearby contact) runs where the centre may beat the lower bound, where the index
        sees a point nearer than every known contact, and at least every REDISCOVER halvings of a
        kept box (a contact nobody knew of may have become the closest)."""
        nonlocal set_aside, examined, order
        examined += len(centres)
        bar.update(len(centres))
        upper, kept = search.centre_bounds(centres, contacts)
        searchable = search.in_range(centres) & np.all(centres > 0, axis=1)
        for i, c in enumerate(centres):
            u, found_at = upper[i], discovered
            if u + r <= search.lower + tolerance:
                set_aside = max(set_aside, u + r)
                continue
            known = min((k.distance for k in kept[i]), default=np.inf)
            stale = r <= discovered * 0.5**REDISCOVER
            if searchable[i] and (stale or u > search.lower + tolerance or known > u + 1e-9 * search.L):
                value, bound = search.discover(c, kept[i])
                u, found_at = min(u, bound), r
                if value > search.lower + tolerance:
                    search.improve(c)
            if u + r <= search.lower + tolerance:
                set_aside = max(set_aside, u + r)
                continue
            reach = min((k.distance for k in kept[i]), default=np.inf) + 2 * r
            order += 1
            heapq.heappush(heap, (-(u + r), order, tuple(c), r, tuple(k for k in kept[i] if k.distance <= reach), found_at))

    push(root[None], half, [], np.inf)
    while heap and examined < budget:
        bound, _, c, r, contacts, discovered = heap[0]
        if -bound <= search.lower + tolerance:
            break
        heapq.heappop(heap)
        centres, rc = _children(np.array(c), r)
        meets = np.all(centres - rc < b[:, 1], axis=1) & np.all(centres + rc > b[:, 0], axis=1)
        push(centres[meets], rc, list(contacts), discovered)
    bar.close()
    lower, d = search.prove()
    upper = max(lower, set_aside, max((-h[0] for h in heap), default=0.0))
    gap = upper - lower
    status = "certified" if gap <= tolerance else "undecided"
    a = search.best
    return Optimum(a.center, d, float(lower), float(upper), float(gap), status, examined, search.exact, search.ascents, a.contacts,
                   tuple(map(tuple, b)), inside, tolerance)
