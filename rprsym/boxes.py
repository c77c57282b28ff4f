"""Maximal singularity-free cubes and boxes in the joint space (Section V, Eqs. (7)-(9)).

Distance from a joint vector Q0 to the singularity surface, in the Chebyshev norm:

- `sampled` (the paper's Eq. (7)): the minimum of max_i |rho_i0 - rho_is| over the
  points of a sampled surface: traced slices every `resolution` in rho1, their
  curves resampled every `resolution` in (rho2, rho3);
- `exact`: the minimum over the continuous surface.  Seeds are the best sampled
  points of distinct regions; each is refined by SLSQP on
  min r  s.t.  S(rho1, theta1, alpha) = 0,  |q_i(rho1, theta1, alpha) - Q0_i| <= r,
  a smooth reformulation of min max_i |q_i - Q0_i| whose KKT points are exactly the
  face (one active bound), edge (two) and vertex (three) contacts of the growing
  cube; the contact type is the number of active bounds.  Exactness of the
  minimum over all contacts is then *proved*: rprsym.certify.box certifies the
  cube of half-width d - CERTIFY_GAP (no singular point closer than that), and if
  it instead finds a witness, the witness seeds a new refinement and the loop
  repeats.  So the returned distance is within CERTIFY_GAP of the true minimum when
  `certified` is True, and the witness is a singular configuration at distance d.
"""

import dataclasses
import functools
import math

import numpy as np
from scipy.optimize import minimize
from scipy.spatial import cKDTree

from . import certify as _certify
from . import slices as _slices
from ._generated import slice as _slice
from .errors import RprsymError

CERTIFY_GAP = 1e-6  # half-width below d of the cube certified to prove d exact
ACTIVE_TOL = 1e-7  # a bound |q_i - Q0_i| <= r is active within this


class InvalidCubeError(RprsymError, ValueError):
    """Bad input to a distance, cube or box computation (the message names the value)."""


@dataclasses.dataclass(frozen=True)
class Distance:
    """Chebyshev distance from `center` to the singularity surface.

    witness : joint vector (rho1, rho2, rho3) of the closest singular point found;
    config : its (rho1, theta1, alpha); pose : (x, y, alpha); contact : "vertex",
    "edge" or "face"; certified : True if the cube of half-width distance -
    CERTIFY_GAP is certified singularity-free (exact method), None if not tried.
    """

    center: tuple
    distance: float
    witness: tuple
    config: tuple
    pose: tuple
    contact: str
    method: str
    certified: object = None


def check_center(center):
    c = np.asarray(center, dtype=float)
    if c.shape != (3,) or not np.all(np.isfinite(c)):
        raise InvalidCubeError(f"centre must be 3 finite leg lengths, got {np.asarray(center).tolist()}")
    if np.any(c <= 0):
        raise InvalidCubeError(f"centre {c.tolist()} has a leg length <= 0")
    return c


@functools.lru_cache(maxsize=512)
def _slice_samples(manipulator, rho1, resolution):
    """Points (n, 3) and configs (n, 3) of one traced slice, resampled every `resolution`."""
    s = _slices.trace(manipulator, rho1)
    pts, cfg = [], []
    for b in s.branches:
        p = np.vstack([b.points, b.points[:1]])
        c = np.vstack([b.configs, b.configs[:1]])
        step = np.hypot(*np.diff(p, axis=0).T)
        arc = np.concatenate([[0.0], np.cumsum(step)])
        t = np.arange(0.0, arc[-1], resolution)
        pts.append(np.column_stack([np.interp(t, arc, p[:, 0]), np.interp(t, arc, p[:, 1])]))
        cfg.append(np.column_stack([np.interp(t, arc, c[:, 0]), np.interp(t, arc, c[:, 1])]))
    if not pts:
        return np.zeros((0, 3)), np.zeros((0, 3))
    p, c = np.concatenate(pts), np.concatenate(cfg)
    r = np.full(len(p), rho1)
    return np.column_stack([r, p]), np.column_stack([r, c])


def sampled_surface(manipulator, rho1_range, resolution):
    """Points and configs of the surface sampled every `resolution` (rho1 levels on a fixed grid)."""
    lo, hi = rho1_range
    levels = resolution * np.arange(max(1, math.ceil(lo / resolution)), math.floor(hi / resolution) + 1)
    parts = [_slice_samples(manipulator, float(round(r, 12)), resolution) for r in levels if r > 0]
    if not parts:
        return np.zeros((0, 3)), np.zeros((0, 3))
    return np.concatenate([p for p, _ in parts]), np.concatenate([c for _, c in parts])


def _sampled_min(manipulator, center, resolution, radius):
    pts, cfg = sampled_surface(manipulator, (center[0] - radius, center[0] + radius), resolution)
    if not len(pts):
        return math.inf, None, None, pts, cfg
    d = np.max(np.abs(pts - center), axis=1)
    i = int(np.argmin(d))
    return float(d[i]), pts[i], cfg[i], pts, cfg


def sampled_distance(manipulator, center, resolution=0.5, radius=None):
    """The paper's Eq. (7): min over sampled singular points of the Chebyshev distance.

    resolution : spacing of the rho1 levels and of the points along each slice's curves.
    radius : search only rho1 in [Q1 - radius, Q1 + radius] (default: grown until it
    covers the distance found).
    """
    c = check_center(center)
    radius = radius or 0.25 * c.max()
    while True:
        d, q, cfg, _, _ = _sampled_min(manipulator, c, resolution, radius)
        if d <= radius or radius > 4 * c.max():
            break
        radius *= 2
    if q is None:
        raise InvalidCubeError(f"no singular point found within {radius:g} of {c.tolist()}")
    return _record(manipulator, c, d, q, cfg, "sampled")


def _record(manipulator, c, d, q, cfg, method, certified=None):
    gaps = np.abs(np.asarray(q) - c)
    active = int(np.sum(gaps >= d - max(ACTIVE_TOL, 1e-9 * d)))
    contact = {1: "face", 2: "edge", 3: "vertex"}.get(active, "face")
    r1, t1, a = cfg
    pose = (r1 * math.cos(t1), r1 * math.sin(t1), float(np.mod(a + np.pi, 2 * np.pi) - np.pi))
    return Distance(tuple(map(float, c)), float(d), tuple(map(float, q)), tuple(map(float, cfg)), pose, contact, method, certified)


def _refine(manipulator, center, config):
    """Local minimum of the Chebyshev distance on the surface from a seed config (SLSQP)."""
    geo = manipulator.kernel_geometry

    def q_of(z):
        legs = _slice.slice_leg_lengths(z[0], z[1], z[2], **geo)
        return np.array([z[0], legs[0], legs[1]])

    def q_jac(z):
        J = np.zeros((3, 3))
        J[0, 0] = 1.0
        J[1:] = _slice.slice_leg_lengths_jacobian(z[0], z[1], z[2], **geo)
        return J

    g0 = _slice.slice_function_gradient(*config, **geo)
    scale = float(np.linalg.norm(g0)) or 1.0
    r0 = float(np.max(np.abs(q_of(config) - center)))
    z0 = np.array([*config, r0])
    cons = [
        {
            "type": "eq",
            "fun": lambda z: np.array([_slice.slice_function(z[0], z[1], z[2], **geo) / scale]),
            "jac": lambda z: np.append(_slice.slice_function_gradient(z[0], z[1], z[2], **geo) / scale, 0.0)[None, :],
        },
        {
            "type": "ineq",
            "fun": lambda z: np.concatenate([z[3] - (q_of(z) - center), z[3] + (q_of(z) - center)]),
            "jac": lambda z: np.block([[-q_jac(z), np.ones((3, 1))], [q_jac(z), np.ones((3, 1))]]),
        },
    ]
    res = minimize(lambda z: z[3], z0, jac=lambda z: np.array([0.0, 0.0, 0.0, 1.0]), constraints=cons, method="SLSQP", options={"ftol": 1e-14, "maxiter": 200})
    z = res.x
    # land exactly on S = 0 (SLSQP's feasibility is ~1e-10) and recompute the distance there
    theta, alpha = _slices._SliceFunction(manipulator, float(z[0])).project(np.array([z[1]]), np.array([z[2]]))
    cfg = np.array([z[0], theta[0], alpha[0]])
    q = q_of(cfg)
    return float(np.max(np.abs(q - center))), q, cfg


def _seeds(center, pts, cfg, count=8, separation=1.0):
    """The best sampled points of distinct regions (at least `separation` apart)."""
    d = np.max(np.abs(pts - center), axis=1)
    order = np.argsort(d)
    chosen = []
    for i in order[: 50 * count]:
        if all(np.max(np.abs(pts[i] - pts[j])) > separation for j in chosen):
            chosen.append(i)
        if len(chosen) == count:
            break
    return [cfg[i] for i in chosen]


def exact_distance(manipulator, center, resolution=0.5, certify=True, max_rounds=6):
    """The exact Chebyshev distance (see the module docstring), with its certificate."""
    c = check_center(center)
    first = sampled_distance(manipulator, c, resolution)
    _, _, _, pts, cfg = _sampled_min(manipulator, c, resolution, first.distance + 2 * resolution)
    seeds = _seeds(c, pts, cfg)
    best = (first.distance, np.array(first.witness), np.array(first.config))
    certified = None
    for _ in range(max_rounds):
        for seed in seeds:
            d, q, z = _refine(manipulator, c, seed)
            if d < best[0] and abs(_slice.slice_function(*z, **manipulator.kernel_geometry)) <= 1e-9 * _slices._SliceFunction(manipulator, float(z[0])).scale:
                best = (d, q, z)
        if not certify:
            break
        cert = _certify.box(manipulator, c, [best[0] - CERTIFY_GAP] * 3)
        if cert.status != "refuted":
            certified = cert.status == "certified"
            break
        # a singular point inside: refine from it
        w = np.array(cert.witness)
        r1, x_y = cert.witness_pose[0:2], None
        pose = cert.witness_pose
        seeds = [np.array([w[0], math.atan2(pose[1], pose[0]), pose[2]])]
        best = (float(np.max(np.abs(w - c))), w, seeds[0])
    return _record(manipulator, c, *best, "exact", certified)


def distance(manipulator, center, method="exact", resolution=0.5, certify=True):
    """Chebyshev distance from `center` to the singularity surface by `method` ("exact" or "sampled")."""
    if method == "sampled":
        return sampled_distance(manipulator, center, resolution)
    if method == "exact":
        return exact_distance(manipulator, center, resolution, certify=certify)
    raise InvalidCubeError(f"unknown distance method {method!r}: use 'exact' or 'sampled'")
