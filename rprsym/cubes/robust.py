"""Cubes free for every built robot: the ascent's and the largest cube under manufacturing tolerances.

A built robot differs from its drawing within a Tolerance (rprsym.model.tolerance); d_delta(c), the
distance from c to the singularity surface of any built robot, is bounded by
rprsym.distance.robust.robust_distance.  Here the center is optimized and the cube's half-width is
that distance's proved lower bound h minus the margin s (which is then left for the joint sensors):

- "ascent": the drawing's local max-min ascent (rprsym.cubes.ascent) gives the center; a local optimum
  of d, said so, within O(delta) of one of d_delta.
- "global": bounds of the largest cube free for every built robot over the range.  d_delta <= d_R for
  every built robot R, so the proved upper bound of R's largest cube (rprsym.cubes.optimum) bounds it:
  the drawing's, and the witness robot's of the robust distance at the drawing's best center (the
  built robot that the first-order prediction makes worst there); the lower bound is the largest
  robust-certified cube at either robot's best center (with `inside`, also at most the distance to the
  range's faces).  Status "certified" when the proved gap is within the tolerance asked for, else
  "undecided" with both bounds; the gap is at least the looseness of the robust distance's lower bound
  (rprsym.distance.certificates, under a tolerance).
"""

import dataclasses

import numpy as np

from ..core.bounds import down, up
from ..core.errors import InvalidCubeError
from ..distance.chebyshev import check_center
from ..distance.robust import check_tolerance, robust_distance
from ..model.robot import Robot
from . import ascent, optimum
from .boxes import check_margin, joint_limits

OPTIMIZERS = ("ascent", "global")


@dataclasses.dataclass(frozen=True)
class RobustCube:
    """The cube c +- (h - s) of joint limits, free for every built robot within a tolerance.

    Attributes
    ----------
    status : str
        "certified" (free for every built robot and, "global", the optimum proved within the gap) or
        "undecided" (h not proved above s, or the gap not closed).
    optimizer : str
        "ascent" or "global".
    start, center : tuple
        The initial and the final center, length unit.
    distance : RobustDistance
        At the center: h = distance.lower, and the drawing's d.
    margin : float
        s, length unit.
    half_width : float or None
        h - s (None when h <= s), length unit.
    joint_limits : tuple or None
        Eq. (9), length unit.
    lower_bound, upper_bound, gap : float or None
        "global": the proved bounds of the largest cube free for every built robot over the range, and
        their difference rounded up, length unit; else None.
    optima : dict or None
        "global": {robot name: (its proved upper bound, its best center)} for the drawing and the
        witness robot.
    reason : str or None
        Why undecided.
    """

    status: str
    optimizer: str
    start: tuple
    center: tuple
    distance: object
    margin: float
    half_width: float
    joint_limits: tuple
    lower_bound: float = None
    upper_bound: float = None
    gap: float = None
    optima: dict = None
    reason: str = ""


def robust_cube(robot, start, tolerance, optimizer="ascent", *, margin=None, bounds=None, inside=False, gap=None,
                max_center_boxes=optimum.BUDGET, progress=False):
    """The cube free for every built robot (see the module rprsym.cubes.robust).

    Parameters
    ----------
    robot : Robot or Manipulator
    start : 3 leg lengths, the ascent's start ("global": optional, where the drawing's first ascent starts)
    tolerance : Tolerance or float (every length +- it), checked (every built robot valid)
    optimizer : "ascent" or "global"
    margin : float, optional
        s of Eq. (9) (default rprsym.cubes.boxes.MARGIN x L): what is left for the joint sensors.
    bounds, inside, gap, max_center_boxes, progress :
        "global": the joint range, the cube inside it, the gap to prove (default
        rprsym.cubes.optimum.TOLERANCE x L), the boxes of centers of each branch and bound, progress bars.

    Returns
    -------
    RobustCube

    Examples
    --------
    >>> import rprsym
    >>> from rprsym.cubes.robust import robust_cube
    >>> cube = robust_cube(rprsym.Robot.paper(), (20, 20, 20), 0.01)
    >>> cube.status, round(cube.half_width, 3)
    ('certified', 2.276)
    """
    robot = Robot.of(robot)
    t = check_tolerance(robot, tolerance)
    s = check_margin(robot, margin)
    if optimizer not in OPTIMIZERS:
        raise InvalidCubeError(f"unknown optimizer {optimizer!r} under a tolerance: use one of {', '.join(OPTIMIZERS)}")
    if optimizer == "ascent":
        c0 = check_center(start, robot)
        center = ascent.ascend(robot, c0, bounds=bounds, certify=False).center
        return _cube(robot, c0, center, robust_distance(robot, center, t), s, "ascent")
    return _largest(robot, start, t, s, bounds, inside, gap, max_center_boxes, progress)


def _largest(robot, start, t, s, bounds, inside, gap, budget, progress):
    """The "global" RobustCube: both robots' branch and bounds, the robust distance at both best centers."""
    options = {"bounds": bounds, "inside": inside, "tolerance": gap, "max_center_boxes": budget, "progress": progress}
    drawing = optimum.largest_cube(robot, start, **options)
    found = [(drawing, robust_distance(robot, drawing.center, t))]
    witness = found[0][1].witness_robot
    if witness is not None and witness != robot.manipulator:
        other = optimum.largest_cube(Robot(witness), None, **options)
        found.append((other, robust_distance(robot, other.center, t)))
    b = np.array(drawing.bounds)
    lowers = [_lower(rd.lower, np.array(o.center), b, inside) for o, rd in found]
    best = int(np.argmax(lowers))
    o, rd = found[best]
    lower = lowers[best]
    upper = min(f.upper_bound for f, _ in found)
    gap_proved = float(up(upper - lower))
    optima = {("drawing" if k == 0 else "witness robot"): {"upper_bound": f.upper_bound, "center": f.center, "status": f.status,
                                                           "center_boxes": f.center_boxes}
              for k, (f, _) in enumerate(found)}
    cube = _cube(robot, None if start is None else check_center(start, robot), o.center, rd, s, "global", lower)
    closed = lower > 0 and gap_proved <= drawing.tolerance
    reason = cube.reason or ("" if closed else f"the proved gap {gap_proved:.3g} is above the tolerance {drawing.tolerance:.3g}")
    return dataclasses.replace(cube, status="certified" if cube.status == "certified" and closed else "undecided", lower_bound=lower,
                               upper_bound=upper, gap=gap_proved, optima=optima, reason=reason)


def _lower(h, c, b, inside):
    """The robust cube's half-width h, with `inside` at most the distance to the range's faces (rounded down)."""
    if not inside:
        return h
    return float(min(h, down(np.min(np.minimum(c - b[:, 0], b[:, 1] - c)))))


def _cube(robot, start, center, rd, s, optimizer, h=None):
    """The RobustCube c +- (h - s), h the robust distance's proved lower bound unless given."""
    start = None if start is None else tuple(map(float, start))
    h = rd.lower if h is None else h
    if h <= s:
        reason = (f"the proved lower bound of d_delta, {h:.6g}, is not above the margin s = {s:.6g}" if h > 0 else
                  "no cube at the center was proved free for every built robot")
        return RobustCube("undecided", optimizer, start, tuple(map(float, center)), rd, s, None, None, reason=reason)
    half = float(down(h - s))
    return RobustCube("certified", optimizer, start, tuple(map(float, center)), rd, s, half,
                      joint_limits(center, [half] * 3))
