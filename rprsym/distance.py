"""Distance from a joint vector to the singularity surface (Section V.A, Eq. (7)).

The distance from Q0 in the weighted Chebyshev norm max_i |q_i - Q0_i| / w_i (w = (1, 1, 1):
the paper's cube; other w: a box of shape w):

- `sampled_distance` (the paper's Eq. (7)): the minimum over the points of a sampled
  surface: traced slices every `resolution` in rho1, their curves resampled every
  `resolution` in (rho2, rho3).  An upper bound of the true distance;
- `exact_distance`: the minimum over the continuous surface.  Seeds are the best sampled
  points of distinct regions; each is refined by SLSQP on
  min r  s.t.  S(rho1, theta1, alpha) = 0,  |q_i(rho1, theta1, alpha) - Q0_i| <= r w_i,
  a smooth form of min max_i |q_i - Q0_i| / w_i whose KKT points are exactly the face (one
  active bound), edge (two) and vertex (three) contacts of the growing box; the contact
  type is the number of active bounds.  That no contact anywhere is closer is then
  *proved*: rprsym.certify.box certifies the box of half-widths (d - CERTIFY_GAP) w; if it
  finds a singular witness instead, the witness seeds a new refinement and the loop
  repeats.  With status "certified" the distance is exact to CERTIFY_GAP and its witness
  is a singular configuration at distance d.

Lengths default to fractions of the robot's length scale L (`resolution` = L / 40, the seed
separation L / 20), and SLSQP works in units of L, so a robot in metres and the same robot in
millimetres give the same distances up to the unit.  Sampled surfaces are kept by the robot
(`Robot.cached`) and are read-only.
"""

import dataclasses
import math

import numpy as np
from scipy.optimize import minimize

from .certify import box as certify_box
from .errors import RprsymError
from .model import Robot

CERTIFY_GAP = 1e-6  # the box certified to prove a distance d is (d - CERTIFY_GAP) w
ACTIVE_TOL = 1e-7  # a bound |q_i - Q0_i| <= r w_i is active within this (relative to d)
RESOLUTION = 1 / 40  # default sampled-surface spacing, a fraction of L (0.521 for the paper's robot)
SEED_SEPARATION = 1 / 20  # seeds of the exact distance are this far apart (fraction of L)
SEEDS = 8
STATUSES = ("certified", "refuted", "undecided", "not tried")


class InvalidCubeError(RprsymError, ValueError):
    """Bad input to a distance, cube or box computation (the message names the value)."""


@dataclasses.dataclass(frozen=True)
class Distance:
    """Weighted Chebyshev distance from `center` to the singularity surface.

    center : the joint vector Q0; distance : d (length unit); witness : joint vector
    (rho1, rho2, rho3) of the closest singular point found; config : its (rho1, theta1,
    alpha); pose : (x, y, alpha); contact : "vertex", "edge" or "face"; method : "sampled"
    or "exact"; weights : the box shape w; status : of the proof that the box (d -
    CERTIFY_GAP) w is singularity-free: "certified", "refuted" (a closer singular point
    exists: d is only an upper bound), "undecided" (the certifier's budget ran out) or
    "not tried" (a sampled distance, certify=False, or a box reaching rho <= 0).
    """

    center: tuple
    distance: float
    witness: tuple
    config: tuple
    pose: tuple
    contact: str
    method: str
    weights: tuple = (1.0, 1.0, 1.0)
    status: str = "not tried"


def check_center(center):
    """The centre as a float array (3,); InvalidCubeError unless 3 finite leg lengths > 0."""
    try:
        c = np.asarray(center, dtype=float)
    except (TypeError, ValueError):
        raise InvalidCubeError(f"centre must be 3 finite leg lengths, got {center!r}") from None
    if c.shape != (3,) or not np.all(np.isfinite(c)):
        raise InvalidCubeError(f"centre must be 3 finite leg lengths, got {np.asarray(center).tolist()}")
    if np.any(c <= 0):
        raise InvalidCubeError(f"centre {c.tolist()} has a leg length <= 0")
    return c


def check_weights(weights):
    """Box shape weights as a float array (3,) (None: the cube, (1, 1, 1)); InvalidCubeError unless finite and > 0."""
    if weights is None:
        return np.ones(3)
    try:
        w = np.asarray(weights, dtype=float)
    except (TypeError, ValueError):
        raise InvalidCubeError(f"box shape weights must be 3 finite values > 0, got {weights!r}") from None
    if w.shape != (3,) or not np.all(np.isfinite(w)) or np.any(w <= 0):
        raise InvalidCubeError(f"box shape weights must be 3 finite values > 0, got {np.asarray(weights).tolist()}")
    return w


def _slice_samples(robot, k, resolution):
    """Points (n, 3) and configs (n, 3) of the traced slice rho1 = k x resolution, resampled every `resolution`."""
    from .slices import trace

    rho1 = k * resolution
    pts, cfg = [], []
    for b in trace(robot, rho1).branches:
        p = np.vstack([b.points, b.points[:1]])
        c = np.vstack([b.configs, b.configs[:1]])
        arc = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(p, axis=0).T))])
        t = np.arange(0.0, arc[-1], resolution)
        pts.append(np.column_stack([np.interp(t, arc, p[:, 0]), np.interp(t, arc, p[:, 1])]))
        cfg.append(np.column_stack([np.interp(t, arc, c[:, 0]), np.interp(t, arc, c[:, 1])]))
    if not pts:
        return np.zeros((0, 3)), np.zeros((0, 3))
    p, c = np.concatenate(pts), np.concatenate(cfg)
    r = np.full(len(p), rho1)
    return np.column_stack([r, p]), np.column_stack([r, c])


def sampled_surface(robot, rho1_range, resolution):
    """Points (n, 3) and configs (n, 3) of the surface sampled every `resolution` (length unit).

    The rho1 levels are the multiples k x resolution inside rho1_range; the arrays are
    read-only and kept by the robot (optimizers ask for the same windows many times).
    """
    robot = Robot.of(robot)
    lo, hi = rho1_range
    first, last = max(1, math.ceil(lo / resolution)), math.floor(hi / resolution)

    def stack():
        parts = [robot.cached("slice samples", (k, resolution), lambda k=k: _slice_samples(robot, k, resolution), limit=4096)
                 for k in range(first, last + 1)]
        if not parts:
            return np.zeros((0, 3)), np.zeros((0, 3))
        return np.concatenate([p for p, _ in parts]), np.concatenate([c for _, c in parts])

    return robot.cached("sampled surface", (first, last, resolution), stack, limit=256)


def _scaled(points, center, weights):
    return np.max(np.abs(points - center) / weights, axis=1)


def sampled_distance(robot, center, *, weights=None, resolution=None):
    """The paper's Eq. (7): min over sampled singular points of the (weighted) Chebyshev distance.

    Parameters
    ----------
    robot : Robot or Manipulator
    center : 3 leg lengths, the centre Q0
    weights : 3 values > 0, optional
        The box shape (default the cube, (1, 1, 1)).
    resolution : float, optional
        Spacing of the rho1 levels and of the points along each slice's curves (length
        unit; default RESOLUTION x L).

    Returns
    -------
    Distance (method "sampled", status "not tried")
    """
    robot = Robot.of(robot)
    c, w = check_center(center), check_weights(weights)
    resolution = robot.length(resolution, RESOLUTION, "resolution")
    radius = 0.25 * c.max()
    while True:
        pts, cfg = sampled_surface(robot, (c[0] - radius * w[0], c[0] + radius * w[0]), resolution)
        d = _scaled(pts, c, w) if len(pts) else np.array([math.inf])
        i = int(np.argmin(d))
        if d[i] <= radius or radius > 4 * c.max():
            break
        radius *= 2
    if not np.isfinite(d[i]):
        raise InvalidCubeError(f"no singular point found near {c.tolist()} (resolution {resolution:g})")
    return _record(robot, c, w, float(d[i]), pts[i], cfg[i], "sampled")


def _record(robot, c, w, d, q, cfg, method, status="not tried"):
    gaps = np.abs(np.asarray(q) - c) / w
    active = int(np.sum(gaps >= d * (1 - ACTIVE_TOL)))
    contact = {1: "face", 2: "edge", 3: "vertex"}.get(active, "face")
    pose = tuple(map(float, robot.pose_of(cfg)))
    return Distance(tuple(map(float, c)), float(d), tuple(map(float, q)), tuple(map(float, cfg)), pose, contact, method,
                    tuple(map(float, w)), status)


def _refine(robot, center, weights, config):
    """Local minimum of the weighted Chebyshev distance on the surface from a seed config (SLSQP).

    SLSQP works on z = (rho1 / L, theta1, alpha, r / L): the same problem for a robot in any
    unit.  Returns (distance, joint vector, config).
    """
    k, L = robot.kernels, robot.length_scale
    units = np.array([L, 1.0, 1.0])
    c0 = center / L

    def q_of(z):
        legs = k.slice_leg_lengths(z[0] * L, z[1], z[2])
        return np.array([z[0], legs[0] / L, legs[1] / L])

    def q_jac(z):
        J = np.zeros((3, 3))
        J[0, 0] = 1.0
        J[1:] = k.slice_leg_lengths_jacobian(z[0] * L, z[1], z[2]) * units / L
        return J

    def s_of(z):
        return k.slice_function(z[0] * L, z[1], z[2])

    scale = float(np.linalg.norm(k.slice_function_gradient(*config) * units)) or 1.0
    z0 = np.array([config[0] / L, config[1], config[2], float(np.max(np.abs(robot.joints_of(config) / L - c0) / weights))])
    w = weights[:, None]
    cons = [
        {
            "type": "eq",
            "fun": lambda z: np.array([s_of(z) / scale]),
            "jac": lambda z: np.append(k.slice_function_gradient(z[0] * L, z[1], z[2]) * units / scale, 0.0)[None, :],
        },
        {
            "type": "ineq",
            "fun": lambda z: np.concatenate([z[3] * weights - (q_of(z) - c0), z[3] * weights + (q_of(z) - c0)]),
            "jac": lambda z: np.block([[-q_jac(z), w], [q_jac(z), w]]),
        },
    ]
    res = minimize(lambda z: z[3], z0, jac=lambda z: np.array([0.0, 0.0, 0.0, 1.0]), constraints=cons, method="SLSQP",
                   options={"ftol": 1e-14, "maxiter": 200})
    # land exactly on S = 0 (SLSQP is feasible to ~1e-10) and measure the distance there
    rho1 = float(res.x[0]) * L
    theta, alpha = robot.project(rho1, res.x[1], res.x[2])
    cfg = np.array([rho1, float(theta), float(alpha)])
    q = robot.joints_of(cfg)
    return float(np.max(np.abs(q - center) / weights)), q, cfg


def _seeds(center, weights, pts, cfg, separation, count=SEEDS):
    """Configs of the best sampled points of distinct regions (at least `separation` apart)."""
    order = np.argsort(_scaled(pts, center, weights))
    chosen = []
    for i in order[: 50 * count]:
        if all(np.max(np.abs(pts[i] - pts[j])) > separation for j in chosen):
            chosen.append(i)
        if len(chosen) == count:
            break
    return [cfg[i] for i in chosen]


def exact_distance(robot, center, *, weights=None, resolution=None, certify=True, max_rounds=6):
    """The exact weighted Chebyshev distance (see the module docstring), with its certificate.

    Parameters
    ----------
    robot : Robot or Manipulator
    center : 3 leg lengths, the centre Q0
    weights : 3 values > 0, optional
        The box shape (default the cube, (1, 1, 1)).
    resolution : float, optional
        Spacing of the sampled surface that seeds the refinement (default RESOLUTION x L).
    certify : bool
        Prove the result with rprsym.certify.box (status "certified"); False skips the
        proof (status "not tried"), for optimizers that only compare values.
    max_rounds : int
        Refinement rounds from certifier witnesses before giving up (status "refuted").

    Returns
    -------
    Distance (method "exact")
    """
    robot = Robot.of(robot)
    c, w = check_center(center), check_weights(weights)
    resolution = robot.length(resolution, RESOLUTION, "resolution")
    first = sampled_distance(robot, c, weights=w, resolution=resolution)
    reach = (first.distance + 2 * resolution) * w[0]
    pts, cfg = sampled_surface(robot, (c[0] - reach, c[0] + reach), resolution)
    seeds = _seeds(c, w, pts, cfg, SEED_SEPARATION * robot.length_scale)
    best = (first.distance, np.array(first.witness), np.array(first.config))
    status = "not tried"
    for _ in range(max_rounds):
        for seed in seeds:
            d, q, z = _refine(robot, c, w, seed)
            on_surface = abs(robot.kernels.slice_function(*z)) <= 1e-9 * robot.slice_scale(z[0])
            if d < best[0] and on_surface:
                best = (d, q, z)
        if not certify:
            break
        half = (best[0] - CERTIFY_GAP) * w
        if np.any(c - half <= 0):
            status = "not tried"
            break
        cert = certify_box(robot, c, half)
        status = cert.status
        if status != "refuted":
            break
        # a singular point inside the box: refine from it
        seeds = [robot.config_of(cert.witness_pose)]
        best = (float(np.max(np.abs(np.array(cert.witness) - c) / w)), np.array(cert.witness), seeds[0])
    return _record(robot, c, w, *best, "exact", status)



def distance(robot, center, method="exact", *, weights=None, resolution=None, certify=True):
    """Chebyshev distance from `center` to the singularity surface by `method` ("exact" or "sampled")."""
    if method == "sampled":
        return sampled_distance(robot, center, weights=weights, resolution=resolution)
    if method == "exact":
        return exact_distance(robot, center, weights=weights, resolution=resolution, certify=certify)
    raise InvalidCubeError(f"unknown distance method {method!r}: use 'exact' or 'sampled'")
