"""Local contacts of a growing box with the singularity surface, their KKT multipliers and gradients.

A contact is a local minimum of the weighted Chebyshev distance on the surface: SLSQP on
min r  s.t.  S(rho1, theta1, alpha) = 0,  |q_i(rho1, theta1, alpha) - c_i| <= r w_i,
a smooth form of min max_i |q_i - c_i| / w_i whose KKT points are exactly the face (one active
bound), edge (two) and vertex (three) contacts.  The KKT multipliers of the active bounds give the
gradient of the distance in the center and in the box's shape.  Seeds come from the surface index
(rprsym.distance.index); `follow` moves known contacts to many new centers at once by Newton.
SLSQP works in units of L, so a robot in any unit takes the same steps.
"""

import dataclasses

import numpy as np
from scipy.optimize import minimize

from ..core.checks import vector
from ..core.errors import InvalidCubeError
from ..model.robot import Robot
from . import index, kkt, kkt_newton
from .chebyshev import check_center, check_config, check_weights, chebyshev, contact_kind

SEED_SEPARATION = 1 / 20  # seeds of the exact distance are this far apart (fraction of L)
SEED_WINDOW = 2  # seeds lie within the index's upper bound + this many index spacings
SEEDS = 8
TIE = 5e-9  # contacts nearer than the nearest + TIE x L are equally near (an optimizer's last digits order them)
TIE_QUANTUM = 1e-6  # equally near contacts are ordered by where they are, on a grid of TIE_QUANTUM x L


@dataclasses.dataclass(frozen=True)
class Contact:
    """A local contact: the singular point nearest to a center near a seed, and how its distance moves.

    Attributes
    ----------
    kind : str
        "face", "edge" or "vertex" (1, 2 or 3 active bounds).
    distance : float
        t, the weighted Chebyshev distance ``max_i |q_i - c_i| / w_i``, length unit.
    witness : ndarray (3,)
        The singular joint vector q, length unit.
    config : ndarray (3,)
        Its (rho1, theta1, alpha).
    active : tuple of int
        The axes i with ``|q_i - c_i| = t w_i``.
    signs : tuple of int
        sign(q_i - c_i) on them.
    multipliers : tuple of float
        The KKT multipliers lambda_i of the active bounds (sum lambda_i w_i = 1).
    gradient : ndarray (3,) or None
        dt/dc (dimensionless), = -lambda_i s_i on the active axes.
    weight_gradient : ndarray (3,) or None
        dt/dw (length unit), = -lambda_i t.
    geometry_gradient : ndarray (6,) or None
        dt/d(a2x, a3x, a3y, d1, d2, d3) (dimensionless).
    surface_multiplier : float or None
        mu of the stationarity ``sum_i lambda_i s_i grad q_i = mu grad S`` (in S's own units).

    Notes
    -----
    Where the contact is degenerate (the multipliers do not solve the KKT conditions), the gradients and
    surface_multiplier are None.
    """

    kind: str
    distance: float
    witness: tuple
    config: tuple
    active: tuple
    signs: tuple
    multipliers: tuple
    gradient: tuple
    weight_gradient: tuple
    geometry_gradient: tuple
    surface_multiplier: float


def local_contact(robot, center, config, weights=None, newton=None):
    """The local minimum of the weighted Chebyshev distance on the surface from a seed config, with its
    KKT multipliers and the gradients of the distance in the center and the weights.

    Newton on the KKT system (rprsym.distance.kkt_newton, compiled: where numba is installed) where it
    reaches a strict local minimum near the seed (kkt_newton's conditions), no farther than the seed and
    with regular multipliers; else SLSQP, on z = (rho1 / L, theta1, alpha, r / L).  Both work in units
    of L: the same problem for a robot in any unit.  newton: True or False to choose (None:
    kkt_newton.enabled(), where numba is, unless RPRSYM_CONTACTS=slsqp).  Returns a Contact.
    """
    robot = Robot.of(robot)
    center, weights = check_center(center, robot), check_weights(weights)
    config = check_config(config, "seed configuration (rho1, theta1, alpha)")
    if newton is None:
        newton = kkt_newton.enabled()
    if newton:
        contact = _newton_contact(robot, center, weights, config)
        if contact is not None:
            return contact
    return _slsqp_contact(robot, center, weights, config)


def _newton_contact(robot, center, weights, config):
    """local_contact by Newton: kkt_newton.newton_contact's contact as a Contact (landed on S = 0 as
    SLSQP's), or None where Newton did not reach one, its multipliers are not regular, or it lies
    farther from the center than the seed."""
    found = kkt_newton.newton_contact(robot, center, weights, config)
    if found is None:
        return None
    contact = contact_at(robot, center, weights, found)
    seed_distance = float(np.max(np.abs(robot.joints_of(config) - center) / weights))
    return contact if contact.gradient is not None and contact.distance <= seed_distance else None


def _slsqp_contact(robot, center, weights, config):
    """local_contact by SLSQP."""
    k, L = robot.kernels, robot.length_scale
    units = np.array([L, 1.0, 1.0])
    c0, w = center / L, weights[:, None]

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

    def bounds(z):  # r w_i -+ (q_i - c_i) >= 0
        gap = q_of(z) - c0
        return np.concatenate([z[3] * weights - gap, z[3] * weights + gap])

    def bounds_jacobian(z):
        J = q_jac(z)
        return np.block([[-J, w], [J, w]])

    scale = float(np.linalg.norm(k.slice_function_gradient(*config) * units)) or 1.0
    z0 = np.array([config[0] / L, config[1], config[2], float(np.max(np.abs(robot.joints_of(config) / L - c0) / weights))])
    cons = [
        {
            "type": "eq",
            "fun": lambda z: np.array([s_of(z) / scale]),
            "jac": lambda z: np.append(k.slice_function_gradient(z[0] * L, z[1], z[2]) * units / scale, 0.0)[None, :],
        },
        {"type": "ineq", "fun": bounds, "jac": bounds_jacobian},
    ]
    res = minimize(lambda z: z[3], z0, jac=lambda z: np.array([0.0, 0.0, 0.0, 1.0]), constraints=cons, method="SLSQP",
                   options={"ftol": 1e-14, "maxiter": 200})
    # land exactly on S = 0 (SLSQP is feasible to ~1e-10) and measure the distance there
    rho1 = float(res.x[0]) * L
    theta, alpha = robot.project(rho1, res.x[1], res.x[2])
    cfg = np.array([rho1, float(theta), float(alpha)])
    return contact_at(robot, center, weights, cfg)


def contact_at(robot, center, weights, cfg):
    """The Contact at configuration cfg: active bounds, KKT multipliers, gradients (rprsym.distance.kkt's
    kkt_point: least-squares multipliers of the stationarity, in units of L)."""
    q, t, active, signs, lam, mu, regular, geometry = kkt.kkt_point(robot, center, weights, cfg)
    gradient = weight_gradient = geometry_gradient = surface = None
    if regular:
        g, gw = np.zeros(3), np.zeros(3)
        g[active], gw[active] = -lam * signs, -lam * t
        gradient, weight_gradient = tuple(map(float, g)), tuple(map(float, gw))
        surface, geometry_gradient = float(mu), tuple(map(float, geometry))
    return Contact(contact_kind(len(active)), float(t), tuple(map(float, q)), tuple(map(float, cfg)), tuple(int(i) for i in active),
                   tuple(float(x) for x in signs), tuple(float(x) for x in lam), gradient, weight_gradient, geometry_gradient, surface)


def follow(robot, centers, contacts, steps=12):
    """Singular points near known contacts, for many centers at once: upper bounds of the distance.

    A contact found at center c (witness q, distance t, active axes A with signs s) is followed to
    a new center c' along the same geometry: the singular point q' = c' + o + t' d, d = sum over A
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
    c = np.atleast_2d(vector(centers, "centers", InvalidCubeError))
    m, K = len(c), len(contacts)
    if not K:
        return np.zeros((m, 0)), np.zeros((m, 0, 3))
    d, o = np.zeros((K, 3)), np.zeros((K, 3))
    for k, ct in enumerate(contacts):
        d[k, list(ct.active)] = ct.signs
        free = np.ones(3, dtype=bool)
        free[list(ct.active)] = False
        center = np.array(ct.witness) - ct.distance * d[k]  # the contact's own center, on its active axes
        o[k, free] = (np.array(ct.witness) - center)[free]
    z = np.tile(np.array([ct.config for ct in contacts]), (m, 1))
    t = np.tile(np.array([ct.distance for ct in contacts]), m)
    bound, configs = _newton_follow(robot, np.repeat(c, K, axis=0), np.tile(d, (m, 1)), np.tile(o, (m, 1)), z, t, steps)
    return bound.reshape(m, K), configs.reshape(m, K, 3)


def follow_jacobian(robot, u, d):
    """d/du of the follow system G(u; c) = (q(z) - c - o - t d, S(z)), u = (rho1, theta1, alpha, t): (n, 4, 4)
    for points u (n, 4) and directions d (n, 3) (length units; rprsym.distance.first_order proves it over a box)."""
    k = robot.kernels
    J = np.zeros((len(u), 4, 4))
    J[:, 0, 0] = 1.0
    J[:, 1:3, :3] = k.slice_leg_lengths_jacobian(*u[:, :3].T)
    J[:, :3, 3] = -d
    J[:, 3, :3] = k.slice_function_gradient(*u[:, :3].T)
    return J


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
        J = follow_jacobian(robot, ua, da)
        J[:, :3] /= L
        J[:, 3, :3] /= scale[active, None]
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


def seeds(robot, center, weights, spacing, upper):
    """Configs of the index points that may lie near a closer contact than `upper`: within
    upper + SEED_WINDOW x spacing (weighted), of distinct regions (SEED_SEPARATION x L apart),
    nearest first, at most SEEDS."""
    window = upper + SEED_WINDOW * spacing / weights.min()
    pts, cfg = index.neighbours(robot, center, window * weights.max(), spacing)
    d = chebyshev(pts, center, weights) if len(pts) else np.zeros(0)
    order = np.argsort(d, kind="stable")
    order = order[d[order] <= window]
    chosen = []
    separation = SEED_SEPARATION * robot.length_scale
    points = pts[order].tolist()  # Python floats: a few of them at a time, where NumPy's calls cost more
    for i, p in zip(order, points):
        if all(max(abs(p[0] - o[0]), abs(p[1] - o[1]), abs(p[2] - o[2])) > separation for _, o in chosen):
            chosen.append((i, p))
        if len(chosen) == SEEDS:
            break
    return [cfg[i] for i, _ in chosen]


def nearby_contacts(robot, center, *, weights=None, spacing=None, known=()):
    """The distinct local contacts around a center, nearest first: the seeds of the surface index
    (rprsym.distance.index) refined by `local_contact`.  The first is the exact distance's contact.

    known : contacts already solved at this center; seeds within SEED_SEPARATION x L of their
    witnesses are not refined again (they lead to them), and they join the result.
    Returns a list of Contact (at least one); InvalidCubeError when the index holds no point.
    """
    robot = Robot.of(robot)
    c, w = check_center(center, robot), check_weights(weights)
    spacing = index.check_spacing(robot, spacing)
    upper, point, config = index.nearest(robot, c, spacing, w)
    if not np.isfinite(upper[0]):
        raise InvalidCubeError(f"no singular point found near {c.tolist()}")
    found = list(known)
    separation = SEED_SEPARATION * robot.length_scale
    witnesses = [np.array(k.witness) for k in known]
    refined = []
    for seed in seeds(robot, c, w, spacing, min([k.distance for k in found] + [float(np.max(np.abs(point[0] - c) / w))])):
        if any(np.max(np.abs(robot.joints_of(seed) - q)) <= separation for q in witnesses):
            continue
        refined.append(local_contact(robot, c, seed, w))
    on_surface = np.zeros(0, dtype=bool)
    if refined:  # the residuals all at once: slice_scale's cost is mostly per call
        z = np.array([k.config for k in refined])
        on_surface = np.abs(robot.kernels.slice_function(*z.T)) <= 1e-9 * robot.slice_scale(z[:, 0])
    for contact, landed in zip(refined, on_surface):
        if landed and not any(same_contact(contact, f, robot.length_scale) for f in found):
            found.append(contact)
    return sorted(found or [contact_at(robot, c, w, config[0])], key=lambda k: k.distance)


def nearest_first(contacts, center, L):
    """The contacts by distance; those within TIE x L of the nearest first, ordered by their witnesses
    (lexicographically, on a grid of TIE_QUANTUM x L from the center): the same contact leads on every
    machine where two are equally near, e.g. at a maximal box, whose distance several contacts share.
    For what a result reports; a search steps on the nearest (`nearby_contacts`' order)."""
    ordered = sorted(contacts, key=lambda k: k.distance)
    tied = [k for k in ordered if k.distance <= ordered[0].distance + TIE * L]
    tied.sort(key=lambda k: tuple(np.round((np.asarray(k.witness) - center) / (TIE_QUANTUM * L))))
    return tied + ordered[len(tied):]


def same_contact(a, b, L):
    """Two contacts at the same singular configuration (rho1 / L and the angles within 1e-6)."""
    d = np.abs(np.array(a.config) - np.array(b.config)) / np.array([L, 1.0, 1.0])
    d[1:] = np.abs(np.mod(d[1:] + np.pi, 2 * np.pi) - np.pi)
    return float(d.max()) <= 1e-6
