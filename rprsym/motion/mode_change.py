"""Non-singular assembly-mode changes: closed joint paths that take one assembly mode to another.

Two modes K, L of one joint vector q with different aspects (signs of det A) cannot be joined by a
regular motion: det A would have to vanish on the way ("impossible", proved by the two modes'
Krawczyk boxes).  For modes of one aspect the planner tries, in order of cost (`STRATEGIES`):

1. **cusp loops**: closed joint paths from q that encircle a cusp point of the slice rho1 = q1
   (McAree and Daniel 1999; Zein, Wenger and Chablat, Mech. Mach. Theory 2008): circles about its
   nearest cusps, both senses, through q or closer to the cusp, screened by the fast nearest-root
   continuation (rprsym.motion.continuation);
2. **a pose path**: a path in pose space from mode K's pose to mode L's that stays in their aspect and
   within the joint limits (rprsym.motion.pose_paths: straight, else the shortest path through a
   pose grid, finer grids where the tracker refuses); its leg lengths form a closed joint path, since
   both poses have the leg lengths q.  This is the way that works for robots whose cusps are far or
   whose loops leave the limits;
3. **loops in neighbouring slices** rho1 = q1 +- delta (a 3-D loop: along rho1 to the slice, around its
   cusp, back);
4. **compositions**: a chain K -> M -> ... -> L through third modes of the aspect, along the loops the
   screening found and pose paths between the modes, concatenated.

Every "found" is certified by rprsym.motion.tracking (regular, ending in L; its proof file is the
tracker's chained Krawczyk boxes, rprsym.motion.evidence.mode_change_proof), every joint waypoint
within the limits (the path between waypoints is straight, so within them too); "undecided" only when
every strategy ran out, its reason naming what was tried and what to try next.  `connections` does
this for every pair of a joint vector's modes, one search shared (the mode graph of `rprsym modes`).
"""

import dataclasses

import numpy as np

from ..core.angles import wrap
from ..core.checks import count, vector
from ..core.errors import InvalidPlanError
from ..kinematics.direct import direct_kinematics
from ..kinematics.verified import disjoint, mode_box
from ..model.robot import Robot, check_joint_vectors
from ..singular.tracer import trace_slice
from . import continuation, pose_paths, tracking

LOOP_POINTS = 72  # waypoints of one turn around a cusp
RADII = (1.0, 0.6, 0.3)  # loop radii as fractions of the distance from q to the cusp (1: through q)
LEVELS = (0.0, 0.05, -0.05, 0.15, -0.15)  # slices searched: rho1 = q1 + LEVEL x L (0 first: strategy 1)
MAX_CUSPS = 6  # nearest cusps tried per slice
MIN_LEG = 0.02  # loops keep every leg longer than this fraction of L
MAX_LEVEL = 1.0  # slices searched lie within q1 +- this fraction of L
STATUSES = ("found", "impossible", "undecided")
STRATEGIES = ("cusp loop", "pose path", "neighbouring slice", "composition")
POSE_STEPS = 20_000  # the certified tracker's budget for one pose path (a refused path is tried on a finer grid)


@dataclasses.dataclass(frozen=True)
class ModeChange:
    """The answer to "can mode `from_mode` of rho change to `to_mode` without a singularity?".

    Attributes
    ----------
    status : str
        "found" (a certified regular motion), "impossible" (different aspects, proved) or "undecided".
    reason : str
        Why: the det signs, the certificate, or what was tried and what to try.
    rho : tuple
        The joint vector (length unit).
    from_mode, to_mode : int
        1-based, in the order of `rprsym dk`.
    aspects : tuple
        Their det A signs, proved (rprsym.kinematics.verified.mode_box; 0 where not).
    loop : str or None
        The path found, in words.
    waypoints : (n, 3) array or None
        Its closed joint path (first and last waypoint exactly rho).
    motion : Motion or None
        Its certified tracking (rprsym.motion.tracking).
    searched : int
        Cusp loops screened.
    strategy : str or None
        The strategy that found it (one of STRATEGIES).
    tried : tuple of str
        What was tried, in order.
    boxes : tuple
        The two modes' ModeBoxes, for the proof of "impossible" (not part of the plain result).
    """

    status: str
    reason: str
    rho: tuple
    from_mode: int
    to_mode: int
    aspects: tuple
    loop: str
    waypoints: np.ndarray
    motion: object
    searched: int
    strategy: str = None
    tried: tuple = ()
    boxes: tuple = dataclasses.field(default=(), repr=False, compare=False, metadata={"plain": False})


@dataclasses.dataclass(frozen=True)
class Leg:
    """A joint path from mode `start` to mode `end` of rho (closed: it starts and ends at rho)."""

    start: int
    end: int
    strategy: str
    description: str
    waypoints: np.ndarray


def _modes(robot, rho, *indices):
    modes = direct_kinematics(robot, rho)
    if not modes:
        raise InvalidPlanError(f"the joint vector {rho.tolist()} has no assembly mode (the robot cannot reach it)")
    for name, k in zip(("from", "to"), indices):
        if count(k, f"{name} mode", 1, 10**6, InvalidPlanError) > len(modes):
            raise InvalidPlanError(f"{name} mode {k} does not exist: rho = {rho.tolist()} has {len(modes)} assembly modes (1 to {len(modes)})")
    return modes


def circle(center_rho1, cusp, start, radius_fraction, sense, points=LOOP_POINTS):
    """Waypoints (n, 3) of a closed loop from `start` (rho1, rho2, rho3): along rho1 to the slice
    rho1 = center_rho1, towards the cusp (rho2, rho3) to the circle of radius f |start - cusp|
    about it, one turn in `sense` (+1 counter-clockwise in (rho2, rho3)), and back the same way."""
    c = np.asarray(cusp, dtype=float)
    q = np.asarray(start, dtype=float)
    v = q[1:] - c
    r = radius_fraction * np.linalg.norm(v)
    a0 = np.arctan2(v[1], v[0])
    ang = a0 + sense * np.linspace(0.0, 2 * np.pi, points + 1)
    ring = np.column_stack([np.full(points + 1, center_rho1), c[0] + r * np.cos(ang), c[1] + r * np.sin(ang)])
    lead = [q] + ([np.array([center_rho1, q[1], q[2]])] if center_rho1 != q[0] else [])
    way = lead + list(ring) + lead[::-1]
    out = [way[0]]
    for w in way[1:]:  # consecutive points that differ by rounding only (a circle through q) are one
        if np.max(np.abs(w - out[-1])) > 1e-12 * np.max(np.abs(q)):
            out.append(w)
    out[-1] = way[-1]  # the loop closes exactly at start (the ring's last point is start up to rounding)
    return np.array(out)


def check_search(levels, radii, max_cusps):
    """The search's settings, checked: levels (fractions of L, within +-MAX_LEVEL), radii (fractions of
    the cusp distance, in (0, 1]), max_cusps (1 to 1000); InvalidPlanError naming a bad one."""
    levels = vector(levels, "levels", InvalidPlanError, length=None)
    radii = vector(radii, "radii", InvalidPlanError, length=None)
    if not len(levels) or np.any(np.abs(levels) > MAX_LEVEL):
        raise InvalidPlanError(f"levels {levels.tolist()} must be fractions of L within +-{MAX_LEVEL:g}, at least one")
    if not len(radii) or np.any((radii <= 0) | (radii > 1)):
        raise InvalidPlanError(f"radii {radii.tolist()} must be fractions of the cusp distance in (0, 1], at least one")
    return tuple(map(float, levels)), tuple(map(float, radii)), count(max_cusps, "max_cusps", 1, 1000, InvalidPlanError)


def search_limits(robot, rho, limits, loops=False):
    """The joint limits every waypoint keeps, (3, 2): `limits` checked (rho must lie inside them), or by
    default the default joint range widened to hold rho (and for cusp loops, legs of at least MIN_LEG x L
    with no upper limit: a loop about a cusp stays near it)."""
    robot = Robot.of(robot)
    if limits is not None:
        lim = np.array(robot.joint_range(limits), dtype=float)
        if not np.all((rho >= lim[:, 0]) & (rho <= lim[:, 1])):
            raise InvalidPlanError(f"the joint vector {rho.tolist()} is outside the joint limits {lim.tolist()}")
        return lim
    if loops:
        return np.array([[MIN_LEG * robot.length_scale, np.inf]] * 3)
    default = robot.joint_range()
    return np.column_stack([np.minimum(default[:, 0], 0.5 * rho), np.maximum(default[:, 1], 1.5 * rho)])


def candidate_loops(robot, rho, levels=LEVELS, radii=RADII, max_cusps=MAX_CUSPS, limits=None):
    """(description, waypoints) of the cusp loops the planner tries, in order (see the module
    docstring), each with every waypoint within `limits` ((3, 2); default search_limits)."""
    robot = Robot.of(robot)
    rho = check_joint_vectors(rho, robot)
    lim = search_limits(robot, rho, limits, loops=True)
    L = robot.length_scale
    for level in levels:
        r1 = rho[0] + level * L
        if not lim[0, 0] <= r1 <= lim[0, 1]:
            continue
        cusps = [np.array(c.rho[1:]) for c in trace_slice(robot, r1).cusps]
        cusps.sort(key=lambda c: np.linalg.norm(c - rho[1:]))
        for c in cusps[:max_cusps]:
            for f in radii:
                for sense in (1, -1):
                    w = circle(r1, c, rho, f, sense)
                    if np.all((w >= lim[:, 0]) & (w <= lim[:, 1])):
                        where = f"slice rho1 = {r1:.6g}" + ("" if level == 0 else f" (q1 {level:+g} L)")
                        yield (f"around the cusp (rho2, rho3) = ({c[0]:.4f}, {c[1]:.4f}) of the {where}, radius {f:g} x its "
                               f"distance to q, {'counter-clockwise' if sense > 0 else 'clockwise'}"), w


class _Search:
    """What one joint vector's pairs share: the legs found so far between its modes ((a, b) -> Leg, from
    the screened cusp loops, which take every mode somewhere, and the pose paths, which go both ways),
    the loops left to screen, and what was tried."""

    def __init__(self, robot, rho, modes, aspects, limits, levels, radii, max_cusps, max_steps):
        self.robot, self.rho, self.modes, self.aspects = robot, rho, modes, aspects
        self.limits, self.max_steps = search_limits(robot, rho, limits), max_steps  # the pose paths' limits
        here = [v for v in levels if v == 0]
        self.loops = {"cusp loop": candidate_loops(robot, rho, here, radii, max_cusps, limits),
                      "neighbouring slice": candidate_loops(robot, rho, [v for v in levels if v != 0], radii, max_cusps, limits)}
        self.screened = {"cusp loop": 0, "neighbouring slice": 0}
        self.levels, self.max_cusps = levels, max_cusps
        self.legs, self.pose_tries = {}, {}  # (a, b) -> Leg; (a, b) -> what the pose path's search said

    def leg(self, strategy, K, L):
        """A certified leg K -> L by one strategy, or None (that strategy ran out for this pair)."""
        if strategy == "pose path":
            return self.pose_leg(K, L)
        while True:
            known = self.legs.get((K, L))
            if known is not None and known.strategy == strategy:
                certified = self.certify([known])
                if certified is not None:
                    return certified
                self.legs.pop((K, L))  # the screening was wrong about it: a later loop may make it again
            if not self.screen(strategy):
                return None

    def screen(self, strategy):
        """Screen the strategy's next cusp loop: record every mode change it makes; False when none are left."""
        loop = next(self.loops[strategy], None)
        if loop is None:
            return False
        self.screened[strategy] += 1
        ends = continuation.follow_all(self.robot, loop[1], [m.pose for m in self.modes])
        for a, c in enumerate(ends, 1):
            if c.status == "followed" and c.end_mode != a:
                self.legs.setdefault((a, c.end_mode), Leg(a, c.end_mode, strategy, loop[0], loop[1]))
        return True

    def pose_leg(self, K, L):
        """A pose path from mode K's pose to mode L's (rprsym.motion.pose_paths: coarse grids first, denser
        joint waypoints where the tracker refuses), certified; recorded both ways."""
        if (K, L) in self.pose_tries:
            known = self.legs.get((K, L))
            return known if known is not None and known.strategy == "pose path" else None
        p0, p1 = (np.asarray(self.modes[k - 1].pose, dtype=float) for k in (K, L))
        p1[2] = p0[2] + wrap(p1[2] - p0[2])  # the nearer way round in alpha
        aspect, tried = self.aspects[K - 1], 0
        for grid, poses in pose_paths.candidates(self.robot, p0, p1, aspect, self.limits):
            for dense in (pose_paths.DENSE, pose_paths.DENSER):
                tried += 1
                w = pose_paths.joint_path(self.robot, poses, dense)
                w[0] = w[-1] = self.rho  # closed exactly: both poses have the leg lengths rho
                if not np.all((w >= self.limits[:, 0]) & (w <= self.limits[:, 1])):
                    continue
                screen = continuation.follow(self.robot, w, self.modes[K - 1].pose)
                if screen.status != "followed" or screen.end_mode != L:  # the fast screen first: certify only a likely path
                    continue
                how = "straight" if len(poses) == 2 else f"{len(poses)} pose waypoints, from a {grid}^3 pose grid"
                sign = "det A > 0" if aspect > 0 else "det A < 0"
                describe = f"a path in pose space inside the aspect ({sign}) from mode {{}}'s pose to mode {{}}'s ({how})"
                leg = Leg(K, L, "pose path", describe.format(K, L), w)
                certified = self.certify([leg], min(self.max_steps, POSE_STEPS))
                if certified is not None:
                    self.pose_tries[(K, L)] = self.pose_tries[(L, K)] = "found"
                    self.legs[(K, L)] = leg
                    self.legs.setdefault((L, K), Leg(L, K, "pose path", describe.format(L, K), w[::-1].copy()))
                    return certified
        grids = ", ".join(f"{g}^3" for g in pose_paths.GRIDS)
        self.pose_tries[(K, L)] = self.pose_tries[(L, K)] = (
            f"{tried} pose paths refused by the certified tracker" if tried else f"no path within the limits on the pose grids {grids}")
        return None

    def certify(self, legs, max_steps=None):
        """The legs concatenated and tracked from the first's start mode: (Leg of the whole, Motion) when
        regular and ending at the last's end mode, else None."""
        w = np.concatenate([legs[0].waypoints] + [x.waypoints[1:] for x in legs[1:]])
        motion = tracking.track(self.robot, w, start_mode=legs[0].start, max_steps=max_steps or self.max_steps)
        if motion.status != "regular" or motion.end_mode != legs[-1].end:
            return None
        if len(legs) == 1:
            return legs[0], motion
        through = [x.end for x in legs[:-1]]
        text = (" then ".join(f"({x.description})" for x in legs)
                + f" (through mode{'s' if len(through) > 1 else ''} {', '.join(map(str, through))})")
        return Leg(legs[0].start, legs[-1].end, "composition", text, w), motion

    def composition(self, K, L):
        """A chain K -> ... -> L of known legs (pose paths tried between the aspect's modes first), certified."""
        same = [m for m in range(1, len(self.modes) + 1) if self.aspects[m - 1] == self.aspects[K - 1]]
        for a in same:
            for b in same:
                if a != b and (a, b) not in self.legs:
                    self.pose_leg(a, b)
        chain = _route(self.legs, K, L)
        if chain is None or len(chain) < 3:
            return None
        return self.certify([self.legs[a, b] for a, b in zip(chain[:-1], chain[1:])])

    def tried(self, K, L):
        """What was tried for K -> L, in words."""
        out = [f"{self.screened['cusp loop']} loops around the {self.max_cusps} nearest cusps of the slice rho1 = q1"]
        if (K, L) in self.pose_tries:
            out.append(f"paths in pose space inside the aspect ({self.pose_tries[K, L]})")
        others = [v for v in self.levels if v != 0]
        if others:
            out.append(f"{self.screened['neighbouring slice']} loops in the slices rho1 = q1 {', '.join(f'{v:+g}' for v in others)} L")
        out.append("compositions through the aspect's other modes")
        return tuple(out)


def mode_change(robot, rho, from_mode, to_mode, *, limits=None, levels=LEVELS, radii=RADII, max_cusps=MAX_CUSPS,
                max_steps=tracking.MAX_STEPS, search=None):
    """A closed joint path from rho to rho taking mode `from_mode` to `to_mode` without a singular motion.

    Parameters
    ----------
    robot : Robot or Manipulator
    rho : (rho1, rho2, rho3)
        The joint vector, length unit.
    from_mode, to_mode : int
        1-based indices of the modes at rho, in the order of `rprsym dk`.
    limits : [(lo, hi)] * 3, optional
        Joint limits every waypoint keeps (length unit; rho must lie within them); default legs of at
        least MIN_LEG x L (search_limits).
    levels, radii, max_cusps : the cusp loops searched (see the module rprsym.motion.mode_change)
    max_steps : int
        The certified tracker's budget per path.

    Returns
    -------
    ModeChange

    Examples
    --------
    >>> from rprsym import Robot, mode_change
    >>> c = mode_change(Robot.paper(), (17.0, 16.2, 16.6), 2, 3)
    >>> c.status, c.strategy
    ('found', 'cusp loop')
    """
    robot = Robot.of(robot)
    rho = check_joint_vectors(rho, robot)
    levels, radii, max_cusps = check_search(levels, radii, max_cusps)
    search_limits(robot, rho, limits)  # checked before the work
    modes = _modes(robot, rho, from_mode, to_mode)
    if from_mode == to_mode:
        raise InvalidPlanError(f"from and to are the same mode ({from_mode}): nothing to change")
    boxes = [mode_box(robot, rho, modes[k - 1].pose) for k in (from_mode, to_mode)]
    aspects = tuple(b.aspect if b is not None else 0 for b in boxes)
    base = dict(rho=tuple(map(float, rho)), from_mode=from_mode, to_mode=to_mode, aspects=aspects, boxes=tuple(boxes))
    if 0 in aspects or not disjoint(*boxes):
        return ModeChange("undecided", f"modes {from_mode} and {to_mode} are not proved distinct modes of certain aspects (a "
                          "Krawczyk box with det A of one sign each, disjoint): rho is singular or nearly so", loop=None,
                          waypoints=None, motion=None, searched=0, **base)
    if aspects[0] != aspects[1]:
        return ModeChange("impossible", f"modes {from_mode} and {to_mode} have different aspects (det A signs {aspects[0]:+d}, "
                          f"{aspects[1]:+d}, proved in ball arithmetic on a Krawczyk box of each): a motion between them "
                          "would pass det A = 0", loop=None, waypoints=None, motion=None, searched=0, **base)
    search = search or _Search(robot, rho, modes, [m.det_sign for m in modes], limits, levels, radii, max_cusps, max_steps)
    for strategy in STRATEGIES:
        found = search.composition(from_mode, to_mode) if strategy == "composition" else search.leg(strategy, from_mode, to_mode)
        if found is not None:
            leg, motion = found
            return ModeChange("found", f"the certified tracker follows the {leg.strategy}, regular, from mode {from_mode} to mode "
                              f"{to_mode}", loop=leg.description, waypoints=leg.waypoints, motion=motion,
                              searched=sum(search.screened.values()), strategy=leg.strategy,
                              tried=search.tried(from_mode, to_mode), **base)
    tried = search.tried(from_mode, to_mode)
    return ModeChange("undecided", "tried " + "; ".join(tried) + ": none was certified. Try wider joint limits (--range), more "
                      "cusps (max_cusps) or slices (levels), or a joint path of your own with `rprsym path`", loop=None,
                      waypoints=None, motion=None, searched=sum(search.screened.values()), tried=tried, **base)


def _route(legs, K, L):
    """The shortest chain of modes K -> ... -> L along known legs (breadth first), or None."""
    frontier, seen = [[K]], {K}
    while frontier:
        nxt = []
        for chain in frontier:
            for (a, b) in legs:
                if a == chain[-1] and b not in seen:
                    if b == L:
                        return chain + [b]
                    seen.add(b)
                    nxt.append(chain + [b])
        frontier = nxt
    return None


def connections(robot, rho, *, limits=None, levels=LEVELS, radii=RADII, max_cusps=MAX_CUSPS, max_steps=tracking.MAX_STEPS,
                first=False):
    """Every pair (K, L), K < L, of the modes at rho: its ModeChange (see mode_change), one search shared;
    with `first`, only the pairs of one aspect, up to the first found."""
    robot = Robot.of(robot)
    rho = check_joint_vectors(rho, robot)
    levels, radii, max_cusps = check_search(levels, radii, max_cusps)
    search_limits(robot, rho, limits)
    modes = _modes(robot, rho)
    search = _Search(robot, rho, modes, [m.det_sign for m in modes], limits, levels, radii, max_cusps, max_steps)
    out = []
    for k in range(1, len(modes) + 1):
        for l in range(k + 1, len(modes) + 1):
            if first and modes[k - 1].det_sign != modes[l - 1].det_sign:
                continue
            out.append(mode_change(robot, rho, k, l, limits=limits, max_steps=max_steps, search=search))
            if first and out[-1].status == "found":
                return out
    return out
