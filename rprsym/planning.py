"""Motion planning: non-singular assembly-mode changes, and regular motions between two poses.

**Assembly-mode change** (`mode_change`).  Two modes K, L of one joint vector q with different
aspects (signs of det A) cannot be joined by a regular motion: det A would have to vanish on the
way (the det signs are the proof).  For modes of one aspect the planner searches closed joint paths
from q that encircle a cusp point of the joint-space singularity surface (McAree and Daniel 1999;
Zein, Wenger and Chablat, Mech. Mach. Theory 2008): in the slice rho1 = q1 (rprsym.slices finds its
cusps), then in neighbouring slices rho1 = q1 +- delta (a 3-D loop: along rho1 to the slice, around
its cusp, back).  Candidate loops -- circles about each cusp, nearest cusps first, both senses,
through q or closer to the cusp -- are screened by the fast nearest-root continuation
(rprsym.continuation) and the first that takes K to L is certified by rprsym.tracking; the result is
"found" only when the certified tracker says regular and ends in L.  `connections` does this for
every pair of a joint vector's modes; loops compose, so a pair reached through a third mode is
found too (the loops concatenated, certified again).

**Point to point** (`point_to_point`).  Two poses of one aspect are joined by a path in pose space
-- straight if that stays in the aspect and within the joint limits, otherwise the shortest path
through a grid of the pose space restricted to the aspect and the limits -- whose leg lengths are
the joint path; the tracker certifies the motion and that it ends at the goal pose.
"""

import dataclasses

import numpy as np

from . import continuation, slices, tracking
from .angles import wrap
from .checks import count
from .errors import RprsymError
from .kinematics import direct_kinematics
from .model import Robot, check_joint_vectors, check_poses

LOOP_POINTS = 72  # waypoints of one turn around a cusp
RADII = (1.0, 0.6, 0.3)  # loop radii as fractions of the distance from q to the cusp (1: through q)
LEVELS = (0.0, 0.05, -0.05, 0.15, -0.15)  # slices searched: rho1 = q1 + LEVEL x L
MAX_CUSPS = 6  # nearest cusps tried per slice
MIN_LEG = 0.02  # loops keep every leg longer than this fraction of L
STATUSES = ("found", "impossible", "not-found")


class InvalidPlanError(RprsymError, ValueError):
    """A planning request that cannot be posed (the message names the value)."""


@dataclasses.dataclass(frozen=True)
class ModeChange:
    """status: found | impossible | not-found; reason: why (the det signs, or what was searched);
    rho: the joint vector; from_mode, to_mode: 1-based (rprsym dk order); aspects: their det signs;
    loop: the description of the loop found; waypoints: (n, 3) or None; motion: the certified
    tracking (rprsym.tracking.Motion) of the loop, or None; searched: loops screened."""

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
    return np.array(out)


def candidate_loops(robot, rho, levels=LEVELS, radii=RADII, max_cusps=MAX_CUSPS):
    """(description, waypoints) of the loops the planner tries, in order (see the module docstring)."""
    L = robot.length_scale
    for level in levels:
        r1 = rho[0] + level * L
        if r1 <= MIN_LEG * L:
            continue
        cusps = [np.array(c.rho[1:]) for c in slices.trace(robot, r1).cusps]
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
    modes = _modes(robot, rho, from_mode, to_mode)
    if from_mode == to_mode:
        raise InvalidPlanError(f"from and to are the same mode ({from_mode}): nothing to change")
    aspects = (modes[from_mode - 1].det_sign, modes[to_mode - 1].det_sign)
    base = dict(rho=tuple(map(float, rho)), from_mode=from_mode, to_mode=to_mode, aspects=aspects)
    if aspects[0] != aspects[1]:
        return ModeChange("impossible", f"modes {from_mode} and {to_mode} have different aspects (det A signs {aspects[0]:+d}, "
                          f"{aspects[1]:+d}): a motion between them would pass det A = 0", loop=None, waypoints=None, motion=None,
                          searched=0, **base)
    search = search or _Search(robot, rho, modes, levels, radii, max_cusps)
    while (chain := search.route(from_mode, to_mode)) is not None:
        found = _certify(robot, chain, search.edges, from_mode, to_mode, max_steps)
        if found is not None:
            return ModeChange("found", "the certified tracker follows the loop, regular, from the first mode to the second",
                              loop=found[0], waypoints=found[1], motion=found[2], searched=search.screened, **base)
        for a, b in zip(chain[:-1], chain[1:]):
            search.edges.pop((a, b), None)  # the screening was wrong about one of them: search on
    return ModeChange("not-found", f"no loop found around the {max_cusps} nearest cusps of the slices rho1 = q1 + "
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
    modes = _modes(robot, rho)
    search = _Search(robot, rho, modes, levels, radii, max_cusps)
    return [mode_change(robot, rho, k, l, max_steps=max_steps, search=search)
            for k in range(1, len(modes) + 1) for l in range(k + 1, len(modes) + 1)]


# --- point to point ---------------------------------------------------------------------------

GRID = 16  # pose-grid points per axis of the point-to-point search
CHECKS = 8  # samples per straight pose segment checked for aspect and joint limits


@dataclasses.dataclass(frozen=True)
class PoseMotion:
    """status: found | impossible | not-found; reason; poses (m, 3): the pose path; waypoints (n, 3):
    its joint path; motion: the certified tracking from the start pose (None unless tried)."""

    status: str
    reason: str
    poses: np.ndarray
    waypoints: np.ndarray
    motion: object


def _admissible(robot, poses, aspect, limits):
    """Poses (..., 3) in the aspect and with every leg within the limits."""
    rho = robot.kernels.leg_lengths(poses[..., 0], poses[..., 1], poses[..., 2])
    ok = np.sign(robot.kernels.det_a(poses[..., 0], poses[..., 1], poses[..., 2])) == aspect
    return ok & np.all((rho >= limits[:, 0]) & (rho <= limits[:, 1]), axis=-1)


def _segment_ok(robot, a, b, aspect, limits, n=CHECKS):
    t = np.linspace(0, 1, n + 1)[:, None]
    return bool(np.all(_admissible(robot, a + t * (b - a), aspect, limits)))


def point_to_point(robot, start_pose, goal_pose, limits=None, grid=GRID, max_steps=tracking.MAX_STEPS):
    """A regular motion from `start_pose` to `goal_pose` (one aspect) within joint `limits` ([(lo, hi)] * 3,
    default rprsym.model.JOINT_RANGE x L); see the module docstring.  Returns a PoseMotion."""
    robot = Robot.of(robot)
    p0, p1 = (check_poses(p, robot) for p in (start_pose, goal_pose))
    if p0.shape != (3,) or p1.shape != (3,):
        raise InvalidPlanError("start and goal must each be one pose (x, y, alpha)")
    lim = np.array(robot.joint_range(limits), dtype=float)
    p1 = np.array([p1[0], p1[1], p0[2] + wrap(p1[2] - p0[2])])  # the nearer way round in alpha
    a0, a1 = (int(np.sign(robot.kernels.det_a(*p))) for p in (p0, p1))
    if a0 != a1:
        return PoseMotion("impossible", f"the poses have different aspects (det A signs {a0:+d}, {a1:+d})", None, None, None)
    for name, p in (("start", p0), ("goal", p1)):
        if not _admissible(robot, p, a0, lim):
            raise InvalidPlanError(f"the {name} pose {p.tolist()} is singular or outside the joint limits {lim.tolist()}")
    poses = _pose_path(robot, p0, p1, a0, lim, count(grid, "grid", 4, 64, InvalidPlanError))
    if poses is None:
        return PoseMotion("not-found", f"no path in the aspect within the limits on a {grid}^3 pose grid", None, None, None)
    dense = np.concatenate([a + np.linspace(0, 1, CHECKS, endpoint=False)[:, None] * (b - a) for a, b in zip(poses[:-1], poses[1:])] + [poses[-1:]])
    w = robot.kernels.leg_lengths(dense[:, 0], dense[:, 1], dense[:, 2])
    motion = tracking.track(robot, w, start_pose=p0, max_steps=max_steps)
    end = np.array(motion.end_pose)
    arrived = motion.status == "regular" and np.max(np.abs(np.r_[end[:2] - p1[:2], wrap(end[2] - p1[2])])) <= 1e-6 * robot.length_scale
    status = "found" if arrived else "not-found"
    reason = "the certified tracker follows the path, regular, to the goal pose" if arrived else \
        f"the pose path's joint path was not certified to the goal ({motion.status}: {motion.reason})"
    return PoseMotion(status, reason, poses, w, motion)


def _pose_path(robot, p0, p1, aspect, lim, grid):
    """Pose waypoints p0, ..., p1: straight, or the shortest path through the admissible grid."""
    if _segment_ok(robot, p0, p1, aspect, lim):
        return np.array([p0, p1])
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import dijkstra

    L = robot.length_scale
    reach = lim[:, 1].min() + max(robot.manipulator.d1, robot.manipulator.d3)
    axes = [np.linspace(-reach, reach + robot.manipulator.a2x, grid), np.linspace(-reach, reach + robot.manipulator.a3y, grid),
            np.linspace(p0[2] - np.pi, p0[2] + np.pi, grid)]
    nodes = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 3)
    nodes = np.concatenate([[p0, p1], nodes[_admissible(robot, nodes, aspect, lim)]])
    units = np.array([L, L, 1.0])
    step = np.array([axes[0][1] - axes[0][0], axes[1][1] - axes[1][0], axes[2][1] - axes[2][0]])
    rows, cols, costs = [], [], []
    for i, a in enumerate(nodes):
        near = np.flatnonzero(np.all(np.abs(nodes - a) <= step * 1.01, axis=1))
        for j in near[near > i]:
            if _segment_ok(robot, a, nodes[j], aspect, lim, 4):
                rows.append(i), cols.append(j), costs.append(np.linalg.norm((nodes[j] - a) / units))
    graph = coo_matrix((costs, (rows, cols)), shape=(len(nodes),) * 2)
    dist, pred = dijkstra(graph, directed=False, indices=0, return_predecessors=True)
    if not np.isfinite(dist[1]):
        return None
    chain, i = [1], 1
    while i != 0:
        i = pred[i]
        chain.append(i)
    return nodes[chain[::-1]]

