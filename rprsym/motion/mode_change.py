"""Non-singular assembly-mode changes: closed joint paths that take one assembly mode to another.

Two modes K, L of one joint vector q with different aspects (signs of det A) cannot be joined by a
regular motion: det A would have to vanish on the way.  For modes of one aspect the planner
searches closed joint paths from q that encircle a cusp point of the joint-space singularity
surface (McAree and Daniel 1999; Zein, Wenger and Chablat, Mech. Mach. Theory 2008): in the slice
rho1 = q1 (rprsym.singular finds its cusps), then in neighbouring slices rho1 = q1 +- delta (a
3-D loop: along rho1 to the slice, around its cusp, back).  Candidate loops -- circles about each
cusp, nearest cusps first, both senses, through q or closer to the cusp -- are screened by the
fast nearest-root continuation (rprsym.motion.continuation) and the first that takes K to L is
certified by rprsym.motion.tracking; the result is "found" only when the certified tracker says
regular and ends in L, "undecided" when the search ends without such a loop.  `connections` does
this for every pair of a joint vector's modes; loops compose, so a pair reached through a third
mode is found too (the loops concatenated, certified again).
"""

import dataclasses

import numpy as np

from ..core.checks import count, vector
from ..core.errors import InvalidPlanError
from ..kinematics.direct import direct_kinematics
from ..kinematics.verified import disjoint, mode_box
from ..model.robot import Robot, check_joint_vectors
from ..singular.tracer import trace_slice
from . import continuation, tracking

LOOP_POINTS = 72  # waypoints of one turn around a cusp
RADII = (1.0, 0.6, 0.3)  # loop radii as fractions of the distance from q to the cusp (1: through q)
LEVELS = (0.0, 0.05, -0.05, 0.15, -0.15)  # slices searched: rho1 = q1 + LEVEL x L
MAX_CUSPS = 6  # nearest cusps tried per slice
MIN_LEG = 0.02  # loops keep every leg longer than this fraction of L
MAX_LEVEL = 1.0  # slices searched lie within q1 +- this fraction of L
STATUSES = ("found", "impossible", "undecided")


@dataclasses.dataclass(frozen=True)
class ModeChange:
    """status: found | impossible | undecided; reason: why (the det signs, or what was searched);
    rho: the joint vector; from_mode, to_mode: 1-based (rprsym dk order); aspects: their det signs,
    proved (rprsym.kinematics.verified.mode_box; 0 where not);
    loop: the description of the loop found; waypoints: (n, 3) or None; motion: the certified
    tracking (rprsym.motion.tracking.Motion) of the loop, or None; searched: loops screened;
    boxes: the two modes' ModeBoxes (rprsym.kinematics.verified), for the proof of "impossible"
    (rprsym.motion.evidence.mode_change_proof), not part of the plain result."""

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
    boxes: tuple = dataclasses.field(default=(), repr=False, compare=False, metadata={"plain": False})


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


def candidate_loops(robot, rho, levels=LEVELS, radii=RADII, max_cusps=MAX_CUSPS):
    """(description, waypoints) of the loops the planner tries, in order (see the module docstring)."""
    robot = Robot.of(robot)
    rho = check_joint_vectors(rho, robot)
    L = robot.length_scale
    for level in levels:
        r1 = rho[0] + level * L
        if r1 <= MIN_LEG * L:
            continue
        cusps = [np.array(c.rho[1:]) for c in trace_slice(robot, r1).cusps]
        cusps.sort(key=lambda c: np.linalg.norm(c - rho[1:]))
        for c in cusps[:max_cusps]:
            for f in radii:
                for sense in (1, -1):
                    w = circle(r1, c, rho, f, sense)
                    if np.all(w > MIN_LEG * L):
                        where = f"slice rho1 = {r1:.6g}" + ("" if level == 0 else f" (q1 {level:+g} L)")
                        yield (f"around the cusp (rho2, rho3) = ({c[0]:.4f}, {c[1]:.4f}) of the {where}, radius {f:g} x its "
                               f"distance to q, {'counter-clockwise' if sense > 0 else 'clockwise'}"), w


class _Search:
    """The loops screened so far and the mode changes they make (by the fast continuation), shared
    by the pairs of one joint vector; `route(K, L)` screens further loops until K reaches L."""

    def __init__(self, robot, rho, modes, levels, radii, max_cusps):
        self.robot, self.modes = robot, modes
        self.loops = candidate_loops(robot, rho, levels, radii, max_cusps)
        self.edges, self.screened = {}, 0  # (a, b) -> (description, waypoints)

    def route(self, K, L):
        while True:
            chain = _route(self.edges, K, L)
            if chain is not None:
                return chain
            loop = next(self.loops, None)
            if loop is None:
                return None
            self.screened += 1
            ends = continuation.follow_all(self.robot, loop[1], [m.pose for m in self.modes])
            for a, c in enumerate(ends, 1):
                if c.status == "followed" and c.end_mode != a:
                    self.edges.setdefault((a, c.end_mode), loop)


def mode_change(robot, rho, from_mode, to_mode, *, levels=LEVELS, radii=RADII, max_cusps=MAX_CUSPS, max_steps=tracking.MAX_STEPS,
                search=None):
    """A closed joint path from rho to rho taking mode `from_mode` to `to_mode` without a singular motion.

    Parameters
    ----------
    robot : Robot or Manipulator
    rho : (rho1, rho2, rho3), length unit
    from_mode, to_mode : 1-based indices of the modes at rho, in the order of `rprsym dk`
    levels, radii, max_cusps : the search (see the module docstring)
    max_steps : the certified tracker's budget per loop

    Returns
    -------
    ModeChange
    """
    robot = Robot.of(robot)
    rho = check_joint_vectors(rho, robot)
    levels, radii, max_cusps = check_search(levels, radii, max_cusps)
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
    search = search or _Search(robot, rho, modes, levels, radii, max_cusps)
    while (chain := search.route(from_mode, to_mode)) is not None:
        found = _certify(robot, chain, search.edges, from_mode, to_mode, max_steps)
        if found is not None:
            return ModeChange("found", "the certified tracker follows the loop, regular, from the first mode to the second",
                              loop=found[0], waypoints=found[1], motion=found[2], searched=search.screened, **base)
        for a, b in zip(chain[:-1], chain[1:]):
            search.edges.pop((a, b), None)  # the screening was wrong about one of them: search on
    return ModeChange("undecided", f"no loop found around the {max_cusps} nearest cusps of the slices rho1 = q1 + "
                      f"{', '.join(f'{v:g}' for v in levels)} L (radii {', '.join(map(str, radii))} of the cusp distance, "
                      "both senses), nor a composition of such loops", loop=None, waypoints=None, motion=None,
                      searched=search.screened, **base)


def _route(edges, K, L):
    """The shortest chain of modes K -> ... -> L along known loops (breadth first), or None."""
    frontier, seen = [[K]], {K}
    while frontier:
        nxt = []
        for chain in frontier:
            for (a, b) in edges:
                if a == chain[-1] and b not in seen:
                    if b == L:
                        return chain + [b]
                    seen.add(b)
                    nxt.append(chain + [b])
        frontier = nxt
    return None


def _certify(robot, route, edges, K, L, max_steps):
    legs = [edges[a, b] for a, b in zip(route[:-1], route[1:])]
    w = np.concatenate([legs[0][1]] + [x[1][1:] for x in legs[1:]])
    motion = tracking.track(robot, w, start_mode=K, max_steps=max_steps)
    if motion.status != "regular" or motion.end_mode != L:
        return None
    desc = legs[0][0] if len(legs) == 1 else " then ".join(f"({x[0]})" for x in legs) + f" (through mode{'s' if len(route) > 3 else ''} " \
        f"{', '.join(map(str, route[1:-1]))})"
    return desc, w, motion


def connections(robot, rho, *, levels=LEVELS, radii=RADII, max_cusps=MAX_CUSPS, max_steps=tracking.MAX_STEPS):
    """Every pair (K, L), K < L, of the modes at rho: its ModeChange (see mode_change), one search shared."""
    robot = Robot.of(robot)
    rho = check_joint_vectors(rho, robot)
    levels, radii, max_cusps = check_search(levels, radii, max_cusps)
    modes = _modes(robot, rho)
    search = _Search(robot, rho, modes, levels, radii, max_cusps)
    return [mode_change(robot, rho, k, l, max_steps=max_steps, search=search)
            for k in range(1, len(modes) + 1) for l in range(k + 1, len(modes) + 1)]
