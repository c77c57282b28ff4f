"""The weighted Chebyshev distance from a joint vector to the singularity surface: its record and checks.

The distance from a center c in the weighted norm max_i |q_i - c_i| / w_i (w = (1, 1, 1): the
paper's cube, Eq. (7); other w: a box of shape w) to the nearest singular joint vector q.
"""

import dataclasses

import numpy as np

from ..core.checks import vector, within
from ..core.errors import InvalidCubeError
from ..model.robot import SEARCH_REACH

ACTIVE_TOL = 1e-7  # a bound |q_i - Q0_i| <= r w_i is active within this (relative to d)
MAX_WEIGHT_RATIO = 1e6
STATUSES = ("certified", "refuted", "undecided", "uncertified")
CONTACT_KINDS = {1: "face", 2: "edge", 3: "vertex"}


def contact_kind(active):
    """The kind of a contact with `active` active bounds: "face" (1), "edge" (2) or "vertex" (3)."""
    return CONTACT_KINDS.get(active, "face")


@dataclasses.dataclass(frozen=True)
class Distance:
    """The weighted Chebyshev distance d from a joint vector to the singularity surface.

    d is the half-width of the largest box ``center +- d * weights`` free of singular joint vectors (with
    the weights (1, 1, 1), the largest cube; the paper's distance, Section 4).

    Attributes
    ----------
    center : tuple
        The joint vector Q0 (rho1, rho2, rho3), length unit.
    distance : float
        d, length unit.
    witness : tuple
        The joint vector of the nearest singular point found, length unit.
    config : tuple
        Its configuration (rho1, theta1, alpha), length unit and rad.
    pose : tuple
        Its pose (x, y, alpha), length unit and rad.
    contact : str
        "vertex", "edge" or "face": how many of the box's bounds the witness touches (3, 2 or 1).
    method : str
        "sampled" or "exact".
    weights : tuple
        The box's shape w (dimensionless).
    status : str
        The proof that the box of half-width (d - CERTIFY_GAP L) w is free: "certified", "refuted" (a
        nearer singular point exists, d is only an upper bound), "undecided" (the certifier's budget ran
        out) or "uncertified" (no proof tried: a sampled distance, certify=False, or a box reaching
        rho <= 0).
    lower, upper : float or None
        Proved bounds of the true distance, rounded outwards (None where not proved): lower the certified
        box's half-width, upper the distance to the witness once it is verified singular. "certified"
        means both hold and upper - lower <= CERTIFY_GAP L plus rounding.
    proof : dict or None
        The rprsym-proof/1 object (exact_distance(proof=True)), else None.
    """

    center: tuple
    distance: float
    witness: tuple
    config: tuple
    pose: tuple
    contact: str
    method: str
    weights: tuple = (1.0, 1.0, 1.0)
    status: str = "uncertified"
    lower: float = None
    upper: float = None
    proof: dict = dataclasses.field(default=None, repr=False, compare=False, metadata={"plain": False})


def check_center(center, robot=None):
    """The center as a float array (3,); InvalidCubeError unless 3 finite leg lengths > 0 and, given
    the robot, within rprsym.model.robot.SEARCH_REACH x L."""
    c = vector(center, "center", InvalidCubeError)
    if c.shape != (3,):
        raise InvalidCubeError(f"center must be 3 finite leg lengths, got {np.asarray(center).tolist()}")
    if np.any(c <= 0):
        raise InvalidCubeError(f"center {c.tolist()} has a leg length <= 0")
    if robot is not None:
        within(c, SEARCH_REACH * robot.length_scale, "center", InvalidCubeError)
    return c


def check_config(config, what="configuration (rho1, theta1, alpha)"):
    """A configuration as a float array (3,): rho1 (length unit), theta1, alpha (rad); InvalidCubeError
    unless 3 finite values."""
    z = vector(config, what, InvalidCubeError)
    if z.shape != (3,):
        raise InvalidCubeError(f"{what} must be 3 finite values, got {np.asarray(config).tolist()}")
    return z


def check_weights(weights):
    """Box shape weights as a float array (3,) (None: the cube, (1, 1, 1)); InvalidCubeError unless
    finite, > 0 and within a ratio of MAX_WEIGHT_RATIO of each other."""
    if weights is None:
        return np.ones(3)
    w = vector(weights, "box shape weights", InvalidCubeError)
    if w.shape != (3,) or np.any(w <= 0):
        raise InvalidCubeError(f"box shape weights must be 3 finite values > 0, got {np.asarray(weights).tolist()}")
    if w.max() > MAX_WEIGHT_RATIO * w.min():
        raise InvalidCubeError(f"box shape weights {w.tolist()} differ by more than the supported ratio {MAX_WEIGHT_RATIO:g}")
    return w


def chebyshev(points, center, weights):
    """Weighted Chebyshev distances max_i |q_i - c_i| / w_i of points (n, 3) from a center (3,)."""
    return np.max(np.abs(points - center) / weights, axis=1)


def record(robot, c, w, d, q, cfg, method, status="uncertified", bounds=(None, None), proof=None):
    """The Distance d from center c (weights w) with witness q at configuration cfg, proved
    bounds (lower, upper) and their proof object."""
    gaps = np.abs(np.asarray(q) - c) / w
    contact = contact_kind(int(np.sum(gaps >= d * (1 - ACTIVE_TOL))))
    pose = tuple(map(float, robot.pose_of(cfg)))
    return Distance(tuple(map(float, c)), float(d), tuple(map(float, q)), tuple(map(float, cfg)), pose, contact, method,
                    tuple(map(float, w)), status, *(None if b is None else float(b) for b in bounds), proof)
