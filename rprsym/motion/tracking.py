"""Certified tracking of one assembly mode along a joint-space path.

A joint path is a list of waypoints q_0, ..., q_n (leg lengths) joined by straight segments; the
tracked configuration is the pose p(q) that starts at a chosen assembly mode of q_0 and moves
continuously with q.  Every step of the tracker is proved in ball arithmetic (python-flint):

- **Krawczyk test** on the loop-closure equations F(p, q) = 0 of Eq. (1) over a pose box X and the
  joint segment Q of the step: if K(X, Q) = m - Y F(m, Q) + (I - Y A(X)) (X - m) lies inside X
  (m the box's center, Y a float inverse of A(m), A = dF/dp the matrix of Eq. (2)), then for every
  q in Q exactly one pose in X closes the loop, and every matrix of A(X) is regular (Krawczyk,
  Moore; Neumaier, "Interval methods for systems of equations", Thm. 5.1.8).  So the tracked
  configuration cannot jump to another branch within the step, and det(A) != 0 on it; the
  enclosure of det(A) over X (which excludes 0) gives the sign and a lower bound of |det A|.
- **Links**: the enclosure of the solution at the step's end, K(X, {q_end}), must lie in the next
  step's box, so the boxes chain one solution branch from q_0 to q_n.

Steps adapt: doubled after a success, halved after a failure.  When the tracked configuration
itself becomes singular -- the joint path crosses a fold where the tracked mode merges with another
-- the tracker stops at the crossing: (p*, s*) solving F(p, q(s)) = 0, det A(p) = 0, proved unique
in a small box by a Krawczyk test on those four equations, the last certified pose inside the box
and two assembly modes in it just before s*, of opposite aspects (a double root: det(A) changes
sign across the fold).  Where neither a step nor a crossing can be proved within the budget the
status is "undecided" at that point, never a guess.

Path parameter: s in [0, 1], proportional to the Euclidean joint-space arc length.  Closeness to
singularity (a sample's `closeness`): the smallest singular value of the dimensionless inverse
Jacobian N = diag(1/(2 rho_i)) A diag(1, 1, 1/L), whose rows are the unit leg directions e_i and the
moments (B_i - B1) x e_i / L (L the robot's length scale); it is 1-ish far from singularities and
0 exactly where det(A) = 0, and is the same for a robot in any unit.  It is sampled at the
certified step ends; between them only det(A) != 0 is proved (and `det_a_bound`, a certified lower
bound of |det A| over the whole motion, in length unit^4).
"""

import dataclasses

import numpy as np
from flint import arb

from ..core.angles import wrap
from ..core.checks import count
from ..core.errors import InvalidPathError, RprsymError
from ..kinematics.direct import direct_kinematics
from ..kinematics.verified import BOX_RTOL, mode_box
from ..model.robot import Robot, check_joint_vectors, check_poses
from .crossings import Crossing, find_crossing
from .krawczyk import JointPath, Tracker, direction

MAX_STEPS = 200_000  # certified steps of one path (about 1 ms each)
FIRST_STEP = 0.02  # the first step, in units of L of joint-space length
MAX_STEP = 0.25  # the longest step, in units of L
MIN_STEP = 1e-10  # below this (units of L) a step that still fails makes the motion undecided
START_TOLERANCE = 1e-6  # a start pose must close the loop at q_0 to this fraction of L
START_BOX = 4 * BOX_RTOL  # the start pose's Krawczyk box: its pose +- this fraction of L (rad for alpha)
STATUSES = ("regular", "singular", "undecided")
MAX_WAYPOINTS = 100_000  # each segment takes at least one certified step (about 1 ms)


@dataclasses.dataclass(frozen=True)
class Sample:
    """The tracked configuration at the end of one certified step.

    Attributes
    ----------
    s : float
        The path parameter, in [0, 1].
    rho : ndarray (3,)
        The joint vector, length unit.
    pose : tuple
        (x, y, alpha), alpha in [-pi, pi).
    det_a : float
        det A, length unit^4.
    aspect : int
        Its sign.
    closeness : float
        sigma_min of the normalized Jacobian N (rprsym.motion.tracking): 0 at a singularity, dimensionless.
    """

    s: float
    rho: tuple
    pose: tuple
    det_a: float
    aspect: int
    closeness: float


@dataclasses.dataclass(frozen=True)
class Motion:
    """The result of `rprsym.track`: a joint-space path followed through the platform's poses.

    Attributes
    ----------
    status : str
        "regular" (every step certified to the end), "singular" (stopped at `crossing`) or "undecided"
        (a step that could not be certified, at ``samples[-1]``; `reason` says why).
    certified : bool
        True when the status is proved (regular, or singular with a verified crossing).
    start_mode, end_mode : int or None
        1-based mode numbers in the order of ``rprsym dk`` at the first and last waypoint, each proved
        (the mode's box lies in the Krawczyk box that holds the tracked configuration there); None where
        not proved; end_mode is None unless regular.
    end_pose : tuple
        The tracked pose at the end (or where it stopped).
    min_closeness : float
        The smallest sample closeness.
    det_a_bound : float
        A certified lower bound of ``|det A|`` over every certified step, length unit^4.
    crossing : Crossing or None
        The singular configuration where a singular motion stopped.
    samples : tuple of Sample
        One per certified step.
    waypoints : ndarray (n, 3)
        The joint path, length unit.
    steps, rejected : int
        Accepted and refused steps.
    reason : str or None
        Why undecided.
    end_box : tuple or None
        (mid, rad), the last certified step's pose box, which holds exactly one solution at the last
        waypoint (None unless regular).
    start_box, trail : tuple
        The start's Krawczyk box (mid, rad) and every certified step (segment k, t0, t1, mid, rad), kept
        for the motion's proof (rprsym.motion.evidence.motion_proof).
    """

    status: str
    certified: bool
    start_mode: int
    end_mode: int
    end_pose: tuple
    min_closeness: float
    det_a_bound: float
    crossing: Crossing
    samples: tuple
    waypoints: np.ndarray
    steps: int
    rejected: int
    reason: str
    end_box: tuple = None
    start_box: tuple = dataclasses.field(default=None, repr=False, compare=False, metadata={"plain": False})
    trail: tuple = dataclasses.field(default=(), repr=False, compare=False, metadata={"plain": False})


def check_waypoints(waypoints, robot=None):
    """Waypoints as a float array (n, 3), 2 <= n <= MAX_WAYPOINTS with at least two distinct ones;
    InvalidPathError otherwise."""
    try:
        w = check_joint_vectors(waypoints, robot)
    except RprsymError as exc:
        raise InvalidPathError(f"waypoints: {exc}") from None
    if w.ndim != 2 or len(w) < 2:
        raise InvalidPathError(f"a path needs at least two waypoints of 3 leg lengths, got shape {w.shape}")
    if len(w) > MAX_WAYPOINTS:
        raise InvalidPathError(f"the path has {len(w)} waypoints, above the limit {MAX_WAYPOINTS}: resample it")
    if not np.any(np.abs(np.diff(w, axis=0)) > 0):
        raise InvalidPathError("the path has zero length: every waypoint is the same joint vector")
    return w


def closeness(robot, rho, pose):
    """sigma_min of N = diag(1/(2 rho_i)) A diag(1, 1, 1/L) at a joint vector and its pose (dimensionless; 0 iff singular)."""
    robot = Robot.of(robot)
    rho, pose = check_joint_vectors(rho, robot), check_poses(pose, robot)
    if rho.shape != (3,) or pose.shape != (3,):
        raise InvalidPathError(f"closeness takes one joint vector and one pose, got shapes {rho.shape} and {pose.shape}")
    A = robot.kernels.jacobian_a(*pose)
    N = A / (2 * rho)[:, None] * np.array([1.0, 1.0, 1.0 / robot.length_scale])
    return float(np.linalg.svd(N, compute_uv=False)[-1])


def sample(robot, s, q, p):
    """The Sample at path parameter s: joint vector q, pose p."""
    det = float(robot.kernels.det_a(*p))
    pose = (float(p[0]), float(p[1]), float(wrap(p[2])))
    return Sample(s, tuple(map(float, q)), pose, det, int(np.sign(det)), closeness(robot, q, p))


def start_configuration(robot, w0, start_mode, start_pose):
    """(pose, mode index) of the start configuration at the first waypoint."""
    modes = direct_kinematics(robot, w0)
    if not modes:
        raise InvalidPathError(f"the first waypoint {w0.tolist()} has no assembly mode (the robot cannot reach it)")
    if (start_mode is None) == (start_pose is None):
        raise InvalidPathError("give the start configuration as a mode index or as a pose (one of them)")
    if start_mode is not None:
        k = count(start_mode, "start mode", 1, 10**6, InvalidPathError)
        if k > len(modes):
            raise InvalidPathError(f"start mode {k} does not exist: the first waypoint {w0.tolist()} has {len(modes)} assembly modes (1 to {len(modes)})")
        return np.array(modes[k - 1].pose), k
    pose = check_poses(start_pose, robot)
    if pose.shape != (3,):
        raise InvalidPathError(f"the start pose must be (x, y, alpha), got shape {pose.shape}")
    gap = np.max(np.abs(robot.kernels.leg_lengths(*pose) - w0))
    if gap > START_TOLERANCE * robot.length_scale:
        raise InvalidPathError(f"the start pose {pose.tolist()} is not at the first waypoint {w0.tolist()}: its leg lengths differ by {gap:.3g}")
    return pose, mode_index(robot, w0, pose, modes)


def holds(robot, rho, pose, box):
    """True when the ModeBox (rprsym.kinematics.verified) of a float pose at rho and the pose box
    (mid, rad) nest: each holds exactly one solution at rho (both proved by Krawczyk tests), so where
    one lies inside the other, the two are the same, the pose's mode within BOX_RTOL x L (rad for
    alpha) of it.  (A short last step's box, +-2e-11, is smaller than the mode's box: inside it.)"""
    mid, rad = box
    pose = np.array(pose, dtype=float)
    pose[2] = mid[2] + wrap(pose[2] - mid[2])  # the representative of alpha next to the box's
    b = mode_box(robot, rho, pose)
    if b is None:
        return False
    steps, modes = [arb(float(m), float(r)) for m, r in zip(mid, rad)], [arb(c, e) for c, e in zip(b.center, b.radius)]
    return all(s.contains(m) for s, m in zip(steps, modes)) or all(m.contains(s) for s, m in zip(steps, modes))


def proved_mode(robot, rho, box):
    """The 1-based index (rprsym dk's order) of the mode at rho proved to be the one solution a
    Krawczyk box (mid, rad) holds (the start's, or the last certified step's; see `holds`), or None."""
    return next((i + 1 for i, m in enumerate(direct_kinematics(robot, rho)) if holds(robot, rho, m.pose, box)), None)


def ends_at(robot, motion, pose):
    """True when it is proved that a regular Motion ends at `pose` (within BOX_RTOL x L and rad): the
    pose's ModeBox at the last waypoint lies in the last certified step's box."""
    return motion.status == "regular" and motion.end_box is not None and holds(Robot.of(robot), motion.waypoints[-1], pose,
                                                                               motion.end_box)


def mode_index(robot, rho, pose, modes=None):
    """The 1-based index (rprsym dk's order) of the assembly mode at rho nearest `pose`, or None."""
    robot = Robot.of(robot)
    rho, pose = check_joint_vectors(rho, robot), check_poses(pose, robot)
    if rho.shape != (3,) or pose.shape != (3,):
        raise InvalidPathError(f"mode_index takes one joint vector and one pose, got shapes {rho.shape} and {pose.shape}")
    modes = direct_kinematics(robot, rho) if modes is None else modes
    if not modes:
        return None
    units = np.array([robot.length_scale, robot.length_scale, 1.0])
    gaps = [np.max(np.abs(np.array([m.x - pose[0], m.y - pose[1], wrap(m.alpha - pose[2])])) / units) for m in modes]
    return int(np.argmin(gaps)) + 1


def track(robot, waypoints, *, start_mode=None, start_pose=None, max_steps=MAX_STEPS, progress=False):
    """Follow one assembly mode along a joint path, every step certified (see the module rprsym.motion.tracking).

    Parameters
    ----------
    robot : Robot or Manipulator
    waypoints : array_like (n, 3)
        Joint vectors (rho1, rho2, rho3), n >= 2, joined by straight segments (length unit).
    start_mode : int, optional
        The assembly mode at waypoints[0], 1-based in the order of `rprsym dk`.
    start_pose : (x, y, alpha), optional
        Instead of start_mode: a pose at waypoints[0] (its leg lengths within 1e-6 L of it).
    max_steps : int
        Certified steps before the motion is undecided.
    progress : bool
        Show a tqdm bar of the path parameter s certified so far.

    Returns
    -------
    Motion

    Examples
    --------
    >>> import rprsym
    >>> motion = rprsym.track(rprsym.Robot.paper(), [(20, 20, 20), (22, 20, 21)], start_mode=1)
    >>> motion.status, motion.start_mode, motion.end_mode
    ('regular', 1, 2)

    The mode's number changes (modes are numbered by alpha at each joint vector, as `rprsym dk` prints
    them): the motion is regular, the platform stays in one aspect.
    """
    from tqdm import tqdm

    robot = Robot.of(robot)
    w = check_waypoints(waypoints, robot)
    max_steps = count(max_steps, "max_steps", 1, 10**8, InvalidPathError)
    p, start_index = start_configuration(robot, w[0], start_mode, start_pose)
    with tqdm(total=1.0, desc="tracking", bar_format="{l_bar}{bar}| s = {n:.4f} [{elapsed}]", disable=not progress) as bar:
        return _Run(robot, JointPath(w), max_steps, bar, by_index=start_mode is not None).go(p, start_index)


class _Run:
    """One tracking run: the state between certified steps."""

    def __init__(self, robot, path, max_steps, bar, by_index):
        self.tr, self.path, self.max_steps, self.bar, self.by_index = Tracker(robot), path, max_steps, bar, by_index
        self.robot, self.L = robot, robot.length_scale
        self.samples, self.steps, self.rejected, self.bound = [], 0, 0, np.inf
        self.start_box, self.trail = None, []

    def go(self, p, start_index):
        tr, path = self.tr, self.path
        polished = tr.newton(p, path.w[0])  # None at a double root, where Newton does not converge
        if polished is not None and np.max(np.abs(polished - p) / tr.units) <= START_TOLERANCE:
            p = polished  # near a singular pose Newton may reach another mode: then keep the pose given
        # the start's enclosure: a point Krawczyk test at q_0 around the polished start pose
        d0 = direction(path, 0)
        ok, link = tr.krawczyk(p, START_BOX * tr.units, path.w[0], d0, 0.0, 0.0, arb(0))
        if not ok:
            return self._unproved_start(p, start_index)
        # a start given as a pose is the mode whose ModeBox (a quarter of the start's box) lies in it
        self.start_box = (tuple(map(float, p)), tuple(map(float, START_BOX * tr.units)))
        proved = proved_mode(self.robot, path.w[0], (p, START_BOX * tr.units))
        start_index = start_index if self.by_index and proved is None else proved
        link = tr.tighten(p, link, path.w[0], d0, 0.0)
        self.samples.append(sample(self.robot, 0.0, path.w[0], p))
        h, box = FIRST_STEP * self.L, None
        for k in range(len(path.w) - 1):
            t, dq = 0.0, path.w[k + 1] - path.w[k]
            seg = path.lengths[k]
            while t < 1.0:
                if self.steps >= self.max_steps:
                    return self._stop("undecided", p, path.s(k, t), path.q(k, t), start_index, f"the step budget ({self.max_steps}) ran out")
                t1 = 1.0 if h / seg >= 1.0 - t else t + h / seg
                step = self._step(p, k, t, t1, dq, link)
                if step is None:
                    self.rejected += 1
                    h /= 2
                    if h < MIN_STEP * self.L:
                        return self._blocked(p, k, t, dq, start_index)
                    continue
                self.trail.append((k, t, t1, *(tuple(map(float, v)) for v in step[2])))
                p, link, box, t = *step, t1
                self.steps += 1
                self.samples.append(sample(self.robot, path.s(k, t), path.q(k, t), p))
                self.bar.update(min(self.samples[-1].s, 1.0) - self.bar.n)  # s may pass 1 by rounding
                h = min(1.5 * h, MAX_STEP * self.L)
        end = proved_mode(self.robot, path.w[-1], box)
        reason = "" if end is not None else "the end configuration is not proved to be one of rprsym dk's modes"
        return self._result("regular", True, start_index, end, p, None, reason, box)

    def _step(self, p, k, t, t1, dq, link):
        """(pose at the step end, its enclosure, the step's pose box (mid, rad)) when the step [t, t1]
        of segment k is certified, else None."""
        tr, path = self.tr, self.path
        q0, q1 = path.q(k, t), path.q(k, t1)
        p1 = tr.newton(p + (t1 - t) * tr.tangent(p, q0, dq), q1)
        if p1 is None:
            return None
        pm = tr.newton(0.5 * (p + p1), path.q(k, 0.5 * (t + t1)))
        if pm is None:
            return None
        spread = np.maximum(np.abs(p1 - pm), np.abs(p - pm))
        rad = 1.5 * spread + 0.25 * np.max(spread / tr.units) * tr.units + 1e-12 * tr.units
        w0, d = path.w[k], direction(path, k)
        # the step's parameters in balls: t_mid + tau half with tau in [-1, 1] holds exactly [t, t1]
        t_mid, half = (arb(t) + arb(t1)) / 2, (arb(t1) - arb(t)) / 2
        ok, _ = tr.krawczyk(pm, rad, w0, d, t_mid, half, arb(0, 1))
        if not ok or not all(arb(float(m), float(r)).contains(v) for m, r, v in zip(pm, rad, link)):
            return None
        det = tr.det_enclosure(pm, rad)
        if det.contains(0):
            return None
        ok, end = tr.krawczyk(pm, rad, w0, d, t1, 0.0, arb(0))
        if not ok:
            return None
        end = tr.tighten(p1, end, w0, d, t1)
        self.bound = min(self.bound, float(abs(det).lower()))
        return p1, end, (pm, rad)

    def _unproved_start(self, p, start_index):
        """The start pose's Krawczyk test failed: a verified fold of the start mode at s >= 0 makes the
        motion singular there; otherwise it is undecided (no float test decides it)."""
        path = self.path
        crossing = find_crossing(self.tr, path, p, 0, 0.0, path.w[1] - path.w[0])
        if crossing is not None:
            return self._stop("singular", p, crossing.s, path.w[0], start_index, "the start configuration is at a fold of its mode",
                              crossing)
        return self._stop("undecided", p, 0.0, path.w[0], start_index,
                          "the start configuration could not be certified (singular or nearly so: no Krawczyk test "
                          "of its pose and no crossing proved)")

    def _blocked(self, p, k, t, dq, start_index):
        """No step is certifiable from (k, t): a verified crossing of the tracked mode's fold, or undecided."""
        crossing = find_crossing(self.tr, self.path, p, k, t, dq)
        q = self.path.q(k, t)
        if crossing is not None:
            return self._result("singular", True, start_index, None, p, crossing, "the tracked configuration becomes singular")
        return self._stop("undecided", p, self.path.s(k, t), q, start_index, f"no step certified at s = {self.path.s(k, t):.9g} "
                          f"down to {MIN_STEP:g} L and no crossing proved there")

    def _stop(self, status, p, s, q, start_index, reason, crossing=None):
        if not self.samples:
            self.samples.append(sample(self.robot, s, q, p))
        return self._result(status, crossing is not None, start_index, None, p, crossing, reason)

    def _result(self, status, certified, start_index, end, p, crossing, reason, box=None):
        samples = tuple(self.samples)
        box = None if box is None else tuple(tuple(map(float, v)) for v in box)
        return Motion(status, certified, start_index, end, (float(p[0]), float(p[1]), float(wrap(p[2]))),
                      min(x.closeness for x in samples), float(self.bound) if self.steps else 0.0, crossing, samples,
                      self.path.w, self.steps, self.rejected, reason, box, self.start_box, tuple(self.trail))
