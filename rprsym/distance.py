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
  *proved*: rprsym.certify.box certifies the box of half-widths (d - CERTIFY_GAP L) w; if it
  finds a singular witness instead, the witness seeds a new refinement and the loop
  repeats.  With status "certified" the distance is exact to CERTIFY_GAP L (1.04e-6 for the
  paper's robot) and its witness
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

from . import surface_index
from .certify import box as certify_box
from .checks import vector, within
from .errors import RprsymError
from .model import SEARCH_REACH, Robot

CERTIFY_GAP = 5e-8  # the box certified to prove a distance d is (d - CERTIFY_GAP x L) w
ACTIVE_TOL = 1e-7  # a bound |q_i - Q0_i| <= r w_i is active within this (relative to d)
RESOLUTION = 1 / 40  # default sampled-surface spacing, a fraction of L (0.521 for the paper's robot)
SEED_SEPARATION = 1 / 20  # seeds of the exact distance are this far apart (fraction of L)
SEED_WINDOW = 2  # seeds lie within the index's upper bound + this many index spacings
SEEDS = 8
STATUSES = ("certified", "refuted", "undecided", "not tried")
MAX_WEIGHT_RATIO = 1e6
# The sampled distance's spacing (fractions of L): the cost grows as its inverse square.
RESOLUTION_RANGE = (1 / 2000, 1.0)


class InvalidCubeError(RprsymError, ValueError):
    """Bad input to a distance, cube or box computation (the message names the value)."""


@dataclasses.dataclass(frozen=True)
class Distance:
    """Weighted Chebyshev distance from `center` to the singularity surface.

    center : the joint vector Q0; distance : d (length unit); witness : joint vector
    (rho1, rho2, rho3) of the closest singular point found; config : its (rho1, theta1,
    alpha); pose : (x, y, alpha); contact : "vertex", "edge" or "face"; method : "sampled"
    or "exact"; weights : the box shape w; status : of the proof that the box (d -
    CERTIFY_GAP L) w is singularity-free: "certified", "refuted" (a closer singular point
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


def check_center(center, robot=None):
    """The centre as a float array (3,); InvalidCubeError unless 3 finite leg lengths > 0 and, given
    the robot, within rprsym.model.SEARCH_REACH x L."""
    c = vector(center, "centre", InvalidCubeError)
    if c.shape != (3,):
        raise InvalidCubeError(f"centre must be 3 finite leg lengths, got {np.asarray(center).tolist()}")
    if np.any(c <= 0):
        raise InvalidCubeError(f"centre {c.tolist()} has a leg length <= 0")
    if robot is not None:
        within(c, SEARCH_REACH * robot.length_scale, "centre", InvalidCubeError)
    return c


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
    c, w = check_center(center, robot), check_weights(weights)
    resolution = robot.length(resolution, RESOLUTION, "resolution", *RESOLUTION_RANGE)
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


@dataclasses.dataclass(frozen=True)
class Contact:
    """A local contact: the singular point nearest to a centre near a seed, and how its distance moves.

    distance : t, the weighted Chebyshev distance max_i |q_i - c_i| / w_i (length unit); witness :
    q; config : its (rho1, theta1, alpha); active : the axes i with |q_i - c_i| = t w_i (1 a face,
    2 an edge, 3 a vertex contact); signs : sign(q_i - c_i) on them; multipliers : the KKT
    multipliers lambda_i of the active bounds (sum lambda_i w_i = 1); gradient : dt/dc (3,),
    = -lambda_i s_i on the active axes; weight_gradient : dt/dw (3,), = -lambda_i t.
    Where the contact is degenerate (the multipliers do not solve the KKT conditions), the
    gradients are None.
    """

    distance: float
    witness: tuple
    config: tuple
    active: tuple
    signs: tuple
    multipliers: tuple
    gradient: tuple
    weight_gradient: tuple

    @property
    def kind(self):
        return {1: "face", 2: "edge", 3: "vertex"}.get(len(self.active), "face")


def local_contact(robot, center, config, weights=None):
    """The local minimum of the weighted Chebyshev distance on the surface from a seed config (SLSQP),
    with its KKT multipliers and the gradients of the distance in the centre and the weights.

    SLSQP works on z = (rho1 / L, theta1, alpha, r / L): the same problem for a robot in any unit.
    Returns a Contact.
    """
    robot = Robot.of(robot)
    center, weights = np.asarray(center, dtype=float), check_weights(weights)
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
    return _contact(robot, center, weights, cfg)


def _contact(robot, center, weights, cfg):
    """The Contact at configuration cfg: active bounds, KKT multipliers, gradients."""
    q = robot.joints_of(cfg)
    gaps = np.abs(q - center) / weights
    t = float(np.max(gaps))
    active = np.flatnonzero(gaps >= t * (1 - ACTIVE_TOL))
    signs = np.sign(q - center)[active]
    # stationarity: sum_i lambda_i s_i grad_z q_i = mu grad_z S, and sum_i lambda_i w_i = 1, in the
    # units of SLSQP (rho1 / L, theta1, alpha; q / L) so that its residual means the same at every scale
    units = np.array([1.0, 1.0 / robot.length_scale, 1.0 / robot.length_scale])
    dq = np.vstack([[1.0, 0.0, 0.0], robot.kernels.slice_leg_lengths_jacobian(*cfg)]) * units
    ds = robot.kernels.slice_function_gradient(*cfg) * units
    scale = np.linalg.norm(ds) or 1.0
    M = np.vstack([np.column_stack([dq[active].T * signs, -ds / scale]), np.append(weights[active], 0.0)])
    rhs = np.zeros(4)
    rhs[3] = 1.0
    solution, *_ = np.linalg.lstsq(M, rhs, rcond=None)
    lam = solution[:-1]
    residual = np.linalg.norm(M @ solution - rhs)
    gradient = weight_gradient = None
    if residual <= 1e-6 and np.all(lam >= -1e-9):
        g, gw = np.zeros(3), np.zeros(3)
        g[active], gw[active] = -lam * signs, -lam * t
        gradient, weight_gradient = tuple(map(float, g)), tuple(map(float, gw))
    return Contact(t, tuple(map(float, q)), tuple(map(float, cfg)), tuple(int(i) for i in active), tuple(float(x) for x in signs),
                   tuple(float(x) for x in lam), gradient, weight_gradient)


def follow(robot, centers, contacts, steps=12):
    """Singular points near known contacts, for many centres at once: upper bounds of the distance.

    A contact found at centre c (witness q, distance t, active axes A with signs s) is followed to
    a new centre c' along the same geometry: the singular point q' = c' + o + t' d, d = sum over A
    of s_i e_i and o = q - c - t d (its offsets on the other axes, kept), found by Newton on
    (rho1, theta1, alpha, t') from the contact's configuration, all pairs at once.  Then
    max(|t'|, |o|) >= d(c') (q' is a singular point), and it is d(c') to second order in c' - c
    for the contact that is closest.

    Parameters
    ----------
    centers : (m, 3) joint vectors
    contacts : sequence of K Contact (cubes: unit weights)

    Returns
    -------
    bounds : (m, K) upper bounds of the distance (inf where Newton did not land on S = 0)
    configs : (m, K, 3) the singular configurations
    """
    robot = Robot.of(robot)
    c = np.atleast_2d(np.asarray(centers, dtype=float))
    m, K = len(c), len(contacts)
    if not K:
        return np.zeros((m, 0)), np.zeros((m, 0, 3))
    d, o = np.zeros((K, 3)), np.zeros((K, 3))
    for k, ct in enumerate(contacts):
        d[k, list(ct.active)] = ct.signs
        free = np.ones(3, dtype=bool)
        free[list(ct.active)] = False
        centre = np.array(ct.witness) - ct.distance * d[k]  # the contact's own centre, on its active axes
        o[k, free] = (np.array(ct.witness) - centre)[free]
    z = np.tile(np.array([ct.config for ct in contacts]), (m, 1))
    t = np.tile(np.array([ct.distance for ct in contacts]), m)
    bound, configs = _newton_follow(robot, np.repeat(c, K, axis=0), np.tile(d, (m, 1)), np.tile(o, (m, 1)), z, t, steps)
    return bound.reshape(m, K), configs.reshape(m, K, 3)


def _newton_follow(robot, c, d, o, z, t, steps):
    """Newton on q(rho1, theta1, alpha) = c + o + t d and S = 0, vectorized; (bounds, configs)."""
    k, L = robot.kernels, robot.length_scale
    units = np.array([L, 1.0, 1.0, L])
    scale = np.linalg.norm(k.slice_function_gradient(*z.T) * units[:3], axis=1)
    scale = np.where(scale > 0, scale, 1.0)
    u = np.column_stack([z, t])
    active = np.arange(len(u))
    for _ in range(steps):
        if not active.size:
            break
        ua, ca, da, oa = u[active], c[active], d[active], o[active]
        legs = k.slice_leg_lengths(*ua[:, :3].T)
        q = np.column_stack([ua[:, 0], legs])
        F = np.column_stack([(q - ca - oa - ua[:, 3:] * da) / L, k.slice_function(*ua[:, :3].T) / scale[active]])
        J = np.zeros((len(ua), 4, 4))
        J[:, 0, 0] = 1.0
        J[:, 1:3, :3] = k.slice_leg_lengths_jacobian(*ua[:, :3].T)
        J[:, :3, 3] = -da
        J[:, :3] /= L
        J[:, 3, :3] = k.slice_function_gradient(*ua[:, :3].T) / scale[active, None]
        J = J * units  # unknowns in units (rho1 / L, theta1, alpha, t / L)
        ok = np.abs(np.linalg.det(J)) > 1e-14
        J[~ok] = np.eye(4)
        step = np.linalg.solve(J, -F[..., None])[..., 0]
        step[~ok] = 0.0
        u[active] = ua + step * units
        active = active[ok & (np.max(np.abs(step), axis=1) > 1e-13)]
    z, t = u[:, :3], u[:, 3]
    residual = np.abs(k.slice_function(*z.T)) / robot.slice_scale(z[:, 0])
    q = robot.joints_of(z)
    landed = (residual <= 1e-10) & np.all(np.abs(q - c - o - t[:, None] * d) <= 1e-9 * L, axis=1)
    return np.where(landed, np.max(np.abs(q - c), axis=1), np.inf), z


def _seeds(robot, center, weights, spacing, upper):
    """Configs of the index points that may lie near a closer contact than `upper`: within
    upper + SEED_WINDOW x spacing (weighted), of distinct regions (SEED_SEPARATION x L apart),
    nearest first, at most SEEDS."""
    window = upper + SEED_WINDOW * spacing / weights.min()
    pts, cfg = surface_index.neighbours(robot, center, window * weights.max(), spacing)
    d = _scaled(pts, center, weights) if len(pts) else np.zeros(0)
    order = np.argsort(d, kind="stable")
    chosen = []
    separation = SEED_SEPARATION * robot.length_scale
    for i in order:
        if d[i] > window:
            break
        if all(np.max(np.abs(pts[i] - pts[j])) > separation for j in chosen):
            chosen.append(i)
        if len(chosen) == SEEDS:
            break
    return [cfg[i] for i in chosen]


def nearby_contacts(robot, center, *, weights=None, resolution=None, known=()):
    """The distinct local contacts around a centre, nearest first: the seeds of the surface index
    (rprsym.surface_index) refined by `local_contact`.  The first is the exact distance's contact.

    known : contacts already solved at this centre; seeds within SEED_SEPARATION x L of their
    witnesses are not refined again (they lead to them), and they join the result.
    Returns a list of Contact (at least one); InvalidCubeError when the index holds no point.
    """
    robot = Robot.of(robot)
    c, w = check_center(center, robot), check_weights(weights)
    spacing = robot.length(resolution, surface_index.SPACING, "resolution", *surface_index.SPACING_RANGE)
    upper, point, config = surface_index.nearest(robot, c, spacing, w)
    if not np.isfinite(upper[0]):
        raise InvalidCubeError(f"no singular point found near {c.tolist()}")
    found = list(known)
    separation = SEED_SEPARATION * robot.length_scale
    witnesses = [np.array(k.witness) for k in known]
    for seed in _seeds(robot, c, w, spacing, min([k.distance for k in found] + [float(np.max(np.abs(point[0] - c) / w))])):
        if any(np.max(np.abs(robot.joints_of(seed) - q)) <= separation for q in witnesses):
            continue
        contact = local_contact(robot, c, seed, w)
        z = np.array(contact.config)
        on_surface = abs(robot.kernels.slice_function(*z)) <= 1e-9 * robot.slice_scale(z[0])
        if on_surface and not any(same_contact(contact, f, robot.length_scale) for f in found):
            found.append(contact)
    return sorted(found or [_contact(robot, c, w, config[0])], key=lambda k: k.distance)


def same_contact(a, b, L):
    """Two contacts at the same singular configuration (rho1 / L and the angles within 1e-6)."""
    d = np.abs(np.array(a.config) - np.array(b.config)) / np.array([L, 1.0, 1.0])
    d[1:] = np.abs(np.mod(d[1:] + np.pi, 2 * np.pi) - np.pi)
    return float(d.max()) <= 1e-6


def exact_distance(robot, center, *, weights=None, resolution=None, certify=True, max_rounds=6):
    """The exact weighted Chebyshev distance (see the module docstring), with its certificate.

    Parameters
    ----------
    robot : Robot or Manipulator
    center : 3 leg lengths, the centre Q0
    weights : 3 values > 0, optional
        The box shape (default the cube, (1, 1, 1)).
    resolution : float, optional
        Spacing of the surface index that seeds the refinement (default
        rprsym.surface_index.SPACING x L).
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
    c, w = check_center(center, robot), check_weights(weights)
    best = nearby_contacts(robot, c, weights=w, resolution=resolution)[0]
    best = (best.distance, np.array(best.witness), np.array(best.config))
    status = "not tried"
    for _ in range(max_rounds if certify else 0):
        half = (best[0] - CERTIFY_GAP * robot.length_scale) * w
        if best[0] <= CERTIFY_GAP * robot.length_scale:
            # on (or within the gap of) the surface: 0 <= d <= the witness's distance < the gap, which
            # proves d to the gap once the witness is a true singular point
            ok, _ = surface_index.verify(robot, [best[2]])
            status = "certified" if ok[0] else "undecided"
            break
        if np.any(c - half <= 0):
            break
        cert = certify_box(robot, c, half)
        status = cert.status
        if status != "refuted":
            break
        # a singular point inside the box: refine from it
        contact = local_contact(robot, c, robot.config_of(cert.witness_pose), w)
        witness = (float(np.max(np.abs(np.array(cert.witness) - c) / w)), np.array(cert.witness), robot.config_of(cert.witness_pose))
        best = min(witness, (contact.distance, np.array(contact.witness), np.array(contact.config)), key=lambda b: b[0])
    return _record(robot, c, w, *best, "exact", status)


def distance(robot, center, method="exact", *, weights=None, resolution=None, certify=True):
    """Chebyshev distance from `center` to the singularity surface by `method` ("exact" or "sampled")."""
    if method == "sampled":
        return sampled_distance(robot, center, weights=weights, resolution=resolution)
    if method == "exact":
        return exact_distance(robot, center, weights=weights, resolution=resolution, certify=certify)
    raise InvalidCubeError(f"unknown distance method {method!r}: use 'exact' or 'sampled'")
