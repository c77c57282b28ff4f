"""Maximal singularity-free cubes and boxes in the joint space (Section V.A, Eqs. (8)-(9)).

A cube of center c is free of singularities up to the exact Chebyshev distance d(c) from c to the
singularity surface (rprsym.distance); the paper optimizes c by Hooke and Jeeves' pattern search,
subtracts a security margin s and takes the joint limits of Eq. (9).  `optimize_cube` offers three
optimizers of the center:

- "hooke-jeeves": the paper's local pattern search, on the exact or the sampled distance;
- "ascent" (the default): the local max-min ascent (rprsym.cubes.ascent), which follows the ridges
  where several contacts balance and stops at a KKT point;
- "global": the certified largest cube over a joint range (rprsym.cubes.optimum), with its proved
  upper bound and gap.

Then the cube of half-width d - s is certified (rprsym.distance.certificates).  `optimize_box` finds the box of
largest volume with unequal half-widths by the same ascent over its center and shape (a local
result).  Every length setting defaults to a fraction of the robot's length scale L: the margin
MARGIN x L (0.104 for the paper's robot, whose paper value s = 0.1 the report passes explicitly),
the Hooke-Jeeves steps STEP x L and FINAL_STEP x L, the joint range rprsym.model.robot.JOINT_RANGE x L.
"""

import dataclasses

import numpy as np

from ..core.checks import number
from ..core.errors import InvalidCubeError
from ..distance.certificates import certify_box
from ..distance.chebyshev import check_center
from ..distance.contacts import nearby_contacts
from ..distance.exact import exact_distance
from ..distance.sampled import RESOLUTION, sampled_distance
from ..kinematics.direct import direct_kinematics
from ..model.robot import Robot
from . import ascent, optimum
from .pattern_search import hooke_jeeves

MARGIN = 0.005  # security value s of Eq. (9), a fraction of L
MAX_MARGIN = 10.0  # beyond it no cube of the joint space is left
STEP = 0.05  # Hooke-Jeeves initial step, a fraction of L
FINAL_STEP = 5e-5  # Hooke-Jeeves final step, a fraction of L
# A Hooke-Jeeves move must raise the distance by more than this fraction of L: far above the
# exact distance's rounding (~1e-13 L), so ties on the plateaus of the max-min distance are
# never decided by the last bits of the arithmetic.
MIN_GAIN = 1e-9
OPTIMIZERS = ("hooke-jeeves", "ascent", "global")


@dataclasses.dataclass(frozen=True)
class Optimality:
    """What is known of a box's optimality.

    Attributes
    ----------
    status : str
        "certified" (the largest over the range, to `gap`), "undecided" (the search's budget ran out;
        both bounds are proved) or "local" (a local optimizer: no claim).
    upper_bound : float or None
        The proved upper bound of the largest cube's distance d over the range, length unit.
    gap : float or None
        upper_bound - d, length unit.
    center_boxes : int or None
        The certified search's boxes of centers.
    stop : str or None
        The local optimizer's stop: "kkt", "trust_region", "iterations", or "lattice" (Hooke-Jeeves).
    path : tuple
        The ascent's accepted steps ((center, weights, t), ...); empty for the other optimizers.
    bounds : tuple or None
        The center's joint range ((lo, hi),) * 3 (None for Hooke-Jeeves without one).
    proof : dict or None
        The rprsym-proof/1 object of a certified largest cube (optimize_cube(proof=True)).
    """

    status: str
    upper_bound: object = None
    gap: object = None
    center_boxes: int = 0
    stop: str = ""
    path: tuple = ()
    bounds: object = None
    proof: dict = dataclasses.field(default=None, repr=False, compare=False, metadata={"plain": False})


@dataclasses.dataclass(frozen=True)
class SafeBox:
    """A singularity-free box of joint limits: the center, its distance, the margin and Eq. (9).

    Attributes
    ----------
    status : str
        What the user may take as proved: "certified" when the joint limits are proved free (the
        certificate) and, for the "global" optimizer, the cube is proved the largest to the gap;
        "refuted" when the certificate found a singular point in the box; "undecided" otherwise.
    start : tuple
        The optimizer's initial center, length unit.
    center : tuple
        The box's center Q0, length unit.
    distance : Distance
        The exact, certified distance at the center (before the margin).
    half_widths : tuple
        (d - s) w, length unit; the distance's proved free box, d.lower w, where s is smaller than
        what the distance leaves unproved (s = 0: the cube of half-width d touches the surface).
    margin : float
        The security value s of Eq. (9), length unit.
    joint_limits : tuple
        Eq. (9): ((rho1 min, rho1 max), (rho2 ...), (rho3 ...)), length unit.
    certificate : Certificate
        The box's certificate.
    optimizer : str
        One of OPTIMIZERS ("ascent", "hooke-jeeves", "global").
    shape : str
        "cube" or "box".
    optimality : Optimality
        What is known of its optimality.
    contacts : tuple of Contact
        The active contacts at the center.
    """

    status: str
    start: tuple
    center: tuple
    distance: object
    half_widths: tuple
    margin: float
    joint_limits: tuple
    certificate: object
    optimizer: str
    shape: str
    optimality: Optimality
    contacts: tuple


def joint_limits(center, half_widths):
    """Eq. (9): rho_i in [rho_i0 - h_i, rho_i0 + h_i]."""
    return tuple((float(c - h), float(c + h)) for c, h in zip(center, half_widths))


def check_margin(robot, margin):
    """The security margin s (length unit): MARGIN x L by default; InvalidCubeError unless a
    finite number in [0, MAX_MARGIN x L] (any real: int, float, NumPy scalar; not a bool)."""
    robot = Robot.of(robot)
    if margin is None:
        return MARGIN * robot.length_scale
    s = number(margin, "margin s", InvalidCubeError)
    if s < 0:
        raise InvalidCubeError(f"margin s = {s!r} must be >= 0")
    if s > MAX_MARGIN * robot.length_scale:
        raise InvalidCubeError(f"margin s = {s!r} is above the supported {MAX_MARGIN:g} L = {MAX_MARGIN * robot.length_scale:.4g}")
    return s


def objective(robot, method, resolution, weights=None, bounds=None):
    """Hooke-Jeeves' objective: the (weighted) distance of a candidate center by `method`
    ("exact", uncertified, or "sampled"), and 0 where the center leaves rho > 0 or `bounds`
    ([(lo, hi)] * 3), or has no assembly mode (an unreachable cube is trivially free of
    singularities and useless: the search would drift out of the reachable joint space)."""
    robot = Robot.of(robot)
    lo, hi = (np.array(bounds, dtype=float).T if bounds is not None else (np.zeros(3), np.full(3, np.inf)))

    def f(c):
        c = np.asarray(c, dtype=float)
        if np.any(c <= 0) or np.any(c < lo) or np.any(c > hi) or not direct_kinematics(robot, c):
            return 0.0
        if method == "sampled":
            return sampled_distance(robot, c, weights=weights, resolution=resolution).distance
        return exact_distance(robot, c, weights=weights, certify=False).distance

    return f


def _finish(robot, start, center, weights, margin, optimizer, shape, optimality, limit=np.inf, d=None, spacing=None, proof=False):
    """The certified Distance (d if given), the box after the margin (its half-width at most `limit`
    before the margin: the range's faces for a cube that must lie inside) and its certificate, the
    active contacts (from the surface index of `spacing`, the one the optimizer used); with `proof`,
    the distance and the certificate carry their proofs.

    A margin smaller than what the distance leaves unproved (d - d.lower, about CERTIFY_GAP L; a margin
    of 0 above all) would ask to certify a box that touches the surface, which no budget can: the box is
    then the distance's proved free box, of half-width d.lower, certified as the distance certified it
    (its contacts' aggregates given to the certificate)."""
    d = d or exact_distance(robot, center, weights=weights, spacing=spacing, proof=proof)
    size = min(d.distance, limit)
    if margin >= size:
        raise InvalidCubeError(f"margin s = {margin} must be smaller than the distance d = {size:.6g}")
    nearby = nearby_contacts(robot, center, weights=weights, spacing=spacing)
    touching = d.lower is not None and size - margin > d.lower
    half_widths = (d.lower if touching else size - margin) * np.asarray(weights)
    cert = certify_box(robot, center, half_widths, proof=proof, contacts=nearby if touching else None)
    active = tuple(k for k in nearby if k.distance <= d.distance * (1 + ascent.ACTIVE))
    return SafeBox(box_status(cert.status, optimality.status), tuple(map(float, start)), tuple(map(float, center)), d,
                   tuple(map(float, half_widths)), margin, joint_limits(center, half_widths), cert, optimizer, shape, optimality, active)


def box_status(certificate, optimality):
    """The one status of a SafeBox from its certificate's and its optimality's (see SafeBox)."""
    if certificate != "certified":
        return certificate
    return "undecided" if optimality == "undecided" else "certified"


def optimize_cube(robot, start, optimizer="ascent", method="exact", *, margin=None, step=None, reduction=0.5,
                  final_step=None, resolution=None, spacing=None, bounds=None, inside=False, tolerance=None,
                  max_center_boxes=optimum.BUDGET, progress=False, proof=False):
    """Maximal singularity-free cube: optimize the center, subtract the margin, certify (Section V.A).

    Parameters
    ----------
    robot : Robot or Manipulator
    start : 3 leg lengths, the initial center Q0 ("global": optional, default a reachable
        center of the range)
    optimizer : "hooke-jeeves", "ascent" or "global" (see the module rprsym.cubes.boxes)
    method : "exact" or "sampled"
        The distance Hooke-Jeeves climbs.
    margin : float, optional
        The security value s of Eq. (9) (default MARGIN x L).
    step, final_step : float, optional
        Hooke-Jeeves initial and final steps (default STEP x L, FINAL_STEP x L).
    reduction : float
        Hooke-Jeeves step reduction factor.
    resolution : float, optional
        Hooke-Jeeves on the sampled distance: its spacing (default rprsym.distance.sampled.RESOLUTION x L).
    spacing : float, optional
        "global": the surface index's spacing (default rprsym.distance.index.SPACING x L).
    bounds : [(lo, hi)] * 3, optional
        The joint range of the center (default rprsym.model.robot.JOINT_RANGE x L; Hooke-Jeeves:
        none unless given), which holds the start.
    inside : bool
        "global": the whole cube must lie inside the range.
    tolerance, max_center_boxes :
        "global": the gap to prove (default rprsym.cubes.optimum.TOLERANCE x L) and the boxes of
        centers allowed.
    progress : bool
        "global": show the search's progress bars.
    proof : bool
        Keep the proofs (rprsym-proof/1) of what is proved: the certified distance's
        (SafeBox.distance.proof), the certificate's (SafeBox.certificate.proof) and, "global", the
        largest cube's (SafeBox.optimality.proof).

    Returns
    -------
    SafeBox: the exact distance of the optimized center before the margin, half-width d - s,
    the joint limits of Eq. (9), the cube's certificate and what is known of its optimality.

    Examples
    --------
    Joint limits by Eq. (9) from the ascent's cube at (20, 20, 20), with the default margin s = L/200:

    >>> import rprsym
    >>> b = rprsym.optimize_cube(rprsym.Robot.paper(), (20, 20, 20))
    >>> b.status, b.optimality.status
    ('certified', 'local')
    >>> [(round(lo, 3), round(hi, 3)) for lo, hi in b.joint_limits]
    [(15.671, 20.272), (19.339, 23.941), (21.897, 26.499)]
    """
    robot = Robot.of(robot)
    margin = check_margin(robot, margin)
    if start is None and optimizer == "global":
        start = optimum.reachable_start(robot, robot.joint_range(bounds))
    c0 = check_center(start, robot)
    w = np.ones(3)
    if bounds is not None:
        b = robot.joint_range(bounds)
        if np.any(c0 < b[:, 0]) or np.any(c0 > b[:, 1]):
            raise InvalidCubeError(f"start {c0.tolist()} lies outside the joint range {b.tolist()}")
    if optimizer not in OPTIMIZERS:
        raise InvalidCubeError(f"unknown optimizer {optimizer!r}: use one of {', '.join(OPTIMIZERS)}")
    if method not in ("exact", "sampled"):
        raise InvalidCubeError(f"unknown distance method {method!r}: use 'exact' or 'sampled'")
    step = robot.length(step, STEP, "step", high=1.0)
    final_step = robot.length(final_step, FINAL_STEP, "final step", low=1e-9, high=1.0)
    if optimizer == "hooke-jeeves":
        resolution = robot.length(resolution, RESOLUTION, "resolution")
        hj = hooke_jeeves(objective(robot, method, resolution, w, bounds), c0, step=step, reduction=reduction,
                          final_step=final_step, min_gain=MIN_GAIN * robot.length_scale)
        limits = None if bounds is None else tuple(map(tuple, robot.joint_range(bounds)))
        return _finish(robot, c0, hj.x, w, margin, optimizer, "cube", Optimality("local", stop="lattice", bounds=limits), proof=proof)
    if optimizer == "ascent":
        a = ascent.ascend(robot, c0, bounds=bounds, certify=False)
        optimality = Optimality("local", stop=a.stop, path=a.path, bounds=tuple(map(tuple, robot.joint_range(bounds))))
        return _finish(robot, c0, a.center, w, margin, optimizer, "cube", optimality, proof=proof)
    o = optimum.largest_cube(robot, c0, bounds=bounds, inside=inside, tolerance=tolerance, max_center_boxes=max_center_boxes,
                             spacing=spacing, progress=progress, proof=proof)
    optimality = Optimality(o.status, o.upper_bound, o.gap, o.center_boxes, bounds=o.bounds, proof=o.proof)
    b = np.array(o.bounds)
    limit = float(np.min(np.minimum(np.array(o.center) - b[:, 0], b[:, 1] - np.array(o.center)))) if inside else np.inf
    return _finish(robot, c0, o.center, w, margin, optimizer, "cube", optimality, limit, o.distance, spacing, proof)


def optimize_box(robot, start, *, margin=None, bounds=None, proof=False):
    """Maximal-volume axis-aligned box (unequal half-widths t w, prod w = 1): the ascent over its
    center and shape from `start` (rprsym.cubes.ascent with shape=True: a local optimum, said so in
    its Optimality); then margin and certificate.  Its volume is 8 (t - s)^3.

    Parameters
    ----------
    robot : Robot or Manipulator
    start : 3 leg lengths
        The ascent's initial center, length unit.
    margin : float, optional
        The security value s of Eq. (9), length unit (default MARGIN x L).
    bounds : [(lo, hi)] * 3, optional
        The joint range of the center (default rprsym.model.robot.JOINT_RANGE x L).
    proof : bool
        Keep the distance's and the certificate's proofs.

    Returns
    -------
    SafeBox
        Shape "box", optimality "local".

    Examples
    --------
    The box (unequal half-widths) of joint limits from (20, 20, 20), with the default margin s = L/200:

    >>> import rprsym
    >>> b = rprsym.optimize_box(rprsym.Robot.paper(), (20, 20, 20))
    >>> b.status, b.shape, [round(h, 3) for h in b.half_widths]
    ('certified', 'box', [3.855, 1.853, 1.931])
    """
    robot = Robot.of(robot)
    c0 = check_center(start, robot)
    margin = check_margin(robot, margin)
    a = ascent.ascend(robot, c0, shape=True, bounds=bounds, certify=False)
    optimality = Optimality("local", stop=a.stop, path=a.path, bounds=tuple(map(tuple, robot.joint_range(bounds))))
    return _finish(robot, c0, a.center, np.array(a.weights), margin, "ascent", "box", optimality, proof=proof)
