"""Regular motions between two poses of one aspect.

The poses are joined by a path in pose space -- straight if that stays in the aspect and within
the joint limits, otherwise the shortest path through a grid of the pose space restricted to the
aspect and the limits -- whose leg lengths are the joint path; the tracker certifies the motion
and that it ends at the goal pose (the goal's Krawczyk box at the last waypoint lies in the last
certified step's box).  "impossible" rests on det A's signs at the two poses, proved in ball
arithmetic.
"""

import dataclasses

import numpy as np
from flint import arb

from ..core.angles import wrap
from ..core.checks import count
from ..core.errors import InvalidPlanError
from ..kinematics.verified import BOX_RTOL
from ..model.robot import Robot, check_poses
from . import tracking

GRID = 16  # pose-grid points per axis of the point-to-point search
CHECKS = 8  # samples per straight pose segment checked for aspect and joint limits


@dataclasses.dataclass(frozen=True)
class PoseMotion:
    """status: found | impossible | undecided; reason; poses (m, 3): the pose path; waypoints (n, 3):
    its joint path; motion: the certified tracking from the start pose (None unless tried)."""

    status: str
    reason: str
    poses: np.ndarray
    waypoints: np.ndarray
    motion: object


def proved_aspect(robot, pose):
    """The sign of det A at a float pose, proved in ball arithmetic on the exact geometry (0 when not certain)."""
    det = Robot.of(robot).balls.det_a(*(arb(float(v)) for v in pose))
    det = np.asarray(det).item()
    return 1 if det > 0 else -1 if det < 0 else 0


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
    default rprsym.model.robot.JOINT_RANGE x L); see the module docstring.  Returns a PoseMotion."""
    robot = Robot.of(robot)
    p0, p1 = (check_poses(p, robot) for p in (start_pose, goal_pose))
    if p0.shape != (3,) or p1.shape != (3,):
        raise InvalidPlanError("start and goal must each be one pose (x, y, alpha)")
    lim = np.array(robot.joint_range(limits), dtype=float)
    p1 = np.array([p1[0], p1[1], p0[2] + wrap(p1[2] - p0[2])])  # the nearer way round in alpha
    a0, a1 = (proved_aspect(robot, p) for p in (p0, p1))
    for name, p, a in (("start", p0, a0), ("goal", p1, a1)):
        if a == 0:
            raise InvalidPlanError(f"the {name} pose {p.tolist()} is singular or nearly so (the sign of det A is not certain)")
    if a0 != a1:
        return PoseMotion("impossible", f"the poses have different aspects (det A signs {a0:+d}, {a1:+d}, proved in ball "
                          "arithmetic)", None, None, None)
    for name, p in (("start", p0), ("goal", p1)):
        if not _admissible(robot, p, a0, lim):
            raise InvalidPlanError(f"the {name} pose {p.tolist()} is outside the joint limits {lim.tolist()}")
    if np.array_equal(p0, p1):
        return PoseMotion("found", "the start is the goal: no motion", np.array([p0]), robot.kernels.leg_lengths(*p0)[None], None)
    poses = _pose_path(robot, p0, p1, a0, lim, count(grid, "grid", 4, 64, InvalidPlanError))
    if poses is None:
        return PoseMotion("undecided", f"no path in the aspect within the limits on a {grid}^3 pose grid", None, None, None)
    dense = np.concatenate([a + np.linspace(0, 1, CHECKS, endpoint=False)[:, None] * (b - a) for a, b in zip(poses[:-1], poses[1:])] + [poses[-1:]])
    w = robot.kernels.leg_lengths(dense[:, 0], dense[:, 1], dense[:, 2])
    motion = tracking.track(robot, w, start_pose=p0, max_steps=max_steps)
    arrived = motion.status == "regular" and tracking.ends_at(robot, motion, p1)
    status = "found" if arrived else "undecided"
    reason = (f"the certified tracker follows the path, regular, to the goal pose (within {BOX_RTOL:g} L and rad, proved)" if arrived else
              f"the pose path's joint path was not certified to the goal ({motion.status}: {motion.reason})")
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

