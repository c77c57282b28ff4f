"""Regular motions between two poses of one aspect.

The poses are joined by a path in pose space -- straight if that stays in the aspect and within
the joint limits, otherwise the shortest path through a grid of the pose space restricted to the
aspect and the limits, finer grids where the tracker refuses (rprsym.motion.pose_paths) -- whose leg
lengths are the joint path; the tracker certifies the motion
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
from . import pose_paths, tracking

GRID = 16  # the first pose grid tried (points per axis); finer ones follow where the tracker refuses (pose_paths.GRIDS)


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


def point_to_point(robot, start_pose, goal_pose, limits=None, grid=GRID, max_steps=tracking.MAX_STEPS):
    """A regular motion from `start_pose` to `goal_pose` (one aspect) within joint `limits`.

    Parameters
    ----------
    robot : Robot or Manipulator
    start_pose, goal_pose : (x, y, alpha)
        Poses of B1 (length unit) and the platform angle (rad), of one aspect.
    limits : [(lo, hi)] * 3, optional
        The joint limits every waypoint keeps (length unit; default rprsym.model.robot.JOINT_RANGE x L).
    grid : int
        The first pose grid's points per axis, 4 to the finest of pose_paths.GRIDS (32); the finer
        ones of pose_paths.GRIDS follow.  The work grows as grid^3.
    max_steps : int
        The certified tracker's budget.

    Returns
    -------
    PoseMotion
        "found" when the tracker certifies the motion, regular, to the goal pose; "impossible" when the
        poses' aspects (det A signs, proved) differ; else "undecided".

    Examples
    --------
    >>> from rprsym import Robot, direct_kinematics, point_to_point
    >>> robot = Robot.paper()
    >>> m = direct_kinematics(robot, (17.0, 16.2, 16.6))
    >>> [mode.det_sign for mode in m]
    [-1, 1, 1, -1, -1, 1]
    >>> point_to_point(robot, m[1].pose, m[2].pose).status   # modes 2 and 3: one aspect
    'found'
    >>> point_to_point(robot, m[0].pose, m[2].pose).status   # modes 1 and 3: proved apart
    'impossible'
    """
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
        if not pose_paths.admissible(robot, p, a0, lim):
            raise InvalidPlanError(f"the {name} pose {p.tolist()} is outside the joint limits {lim.tolist()}")
    if np.array_equal(p0, p1):
        return PoseMotion("found", "the start is the goal: no motion", np.array([p0]), robot.kernels.leg_lengths(*p0)[None], None)
    first = count(grid, "grid", 4, max(pose_paths.GRIDS), InvalidPlanError)
    last = None
    for _, poses in pose_paths.candidates(robot, p0, p1, a0, lim, first):
        for dense in (pose_paths.DENSE, pose_paths.DENSER):  # straight joint segments between denser waypoints
            w = pose_paths.joint_path(robot, poses, dense)  # follow the pose path more closely
            if not np.all((w >= lim[:, 0]) & (w <= lim[:, 1])):  # the waypoints, hence the straight joint path between them
                continue
            motion = tracking.track(robot, w, start_pose=p0, max_steps=max_steps)
            if motion.status == "regular" and tracking.ends_at(robot, motion, poses[-1]):
                return PoseMotion("found", f"the certified tracker follows the path, regular, to the goal pose (within {BOX_RTOL:g} L "
                                  "and rad, proved)", poses, w, motion)
            last = PoseMotion("undecided", f"the pose path's joint path was not certified to the goal ({motion.status}: "
                              f"{motion.reason})", poses, w, motion)
    grids = ", ".join(f"{g}^3" for g in [first] + [g for g in pose_paths.GRIDS if g > first])
    return last if last is not None else PoseMotion("undecided", f"no path in the aspect within the limits on the pose grids {grids}",
                                                    None, None, None)
