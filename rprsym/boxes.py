"""Maximal singularity-free cubes and boxes in the joint space (Section V, Eqs. (7)-(9)).

Distance from a joint vector Q0 to the singularity surface in the (weighted)
Chebyshev norm max_i |q_i - Q0_i| / w_i (w = (1, 1, 1): the paper's cube; other w:
a box of shape w):

- `sampled` (the paper's Eq. (7)): the minimum over the points of a sampled
  surface: traced slices every `resolution` in rho1, their curves resampled every
  `resolution` in (rho2, rho3);
- `exact`: the minimum over the continuous surface.  Seeds are the best sampled
  points of distinct regions; each is refined by SLSQP on
  min r  s.t.  S(rho1, theta1, alpha) = 0,  |q_i(rho1, theta1, alpha) - Q0_i| <= r w_i,
  a smooth form of min max_i |q_i - Q0_i| / w_i whose KKT points are exactly the
  face (one active bound), edge (two) and vertex (three) contacts of the growing
  box; the contact type is the number of active bounds.  That no contact anywhere
  is closer is then *proved*: rprsym.certify.box certifies the box of half-widths
  (d - CERTIFY_GAP) w, and if it finds a singular witness instead, the witness
  seeds a new refinement and the loop repeats.  With `certified` True the distance
  is exact to CERTIFY_GAP and its witness is a singular configuration at distance d.
"""

import dataclasses
import functools
import math

import numpy as np
from scipy.optimize import differential_evolution, minimize

from . import certify as _certify
from . import slices as _slices
from ._generated import slice as _slice
from .errors import RprsymError

CERTIFY_GAP = 1e-6  # the box certified to prove a distance d is (d - CERTIFY_GAP) w
ACTIVE_TOL = 1e-7  # a bound |q_i - Q0_i| <= r w_i is active within this (relative to d)
DEFAULT_MARGIN = 0.1  # the paper's security value s, Eq. (9)


class InvalidCubeError(RprsymError, ValueError):
    """Bad input to a distance, cube or box computation (the message names the value)."""


@dataclasses.dataclass(frozen=True)
class Distance:
    """Weighted Chebyshev distance from `center` to the singularity surface.

    witness : joint vector (rho1, rho2, rho3) of the closest singular point found;
    config : its (rho1, theta1, alpha); pose : (x, y, alpha); contact : "vertex",
    "edge" or "face"; certified : True if the box (distance - CERTIFY_GAP) * weights
    is certified singularity-free, False/None if refuted-undecided/not tried.
    """

    center: tuple
    distance: float
    witness: tuple
    config: tuple
    pose: tuple
    contact: str
    method: str
    weights: tuple = (1.0, 1.0, 1.0)
    certified: object = None


def check_center(center):
    c = np.asarray(center, dtype=float)
    if c.shape != (3,) or not np.all(np.isfinite(c)):
        raise InvalidCubeError(f"centre must be 3 finite leg lengths, got {np.asarray(center).tolist()}")
    if np.any(c <= 0):
        raise InvalidCubeError(f"centre {c.tolist()} has a leg length <= 0")
    return c


def check_weights(weights):
    w = np.asarray(weights, dtype=float)
    if w.shape != (3,) or not np.all(np.isfinite(w)) or np.any(w <= 0):
        raise InvalidCubeError(f"box shape weights must be 3 finite values > 0, got {np.asarray(weights).tolist()}")
    return w


@functools.lru_cache(maxsize=2048)
def _slice_samples(manipulator, rho1, resolution):
    """Points (n, 3) and configs (n, 3) of one traced slice, resampled every `resolution`."""
    s = _slices.trace(manipulator, rho1)
    pts, cfg = [], []
    for b in s.branches:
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


def sampled_surface(manipulator, rho1_range, resolution):
    """Points and configs of the surface sampled every `resolution` (rho1 on the grid k * resolution)."""
    lo, hi = rho1_range
    return _sampled_levels(manipulator, max(1, math.ceil(lo / resolution)), math.floor(hi / resolution), resolution)


@functools.lru_cache(maxsize=256)
def _sampled_levels(manipulator, first, last, resolution):
    """Slices k * resolution for k = first..last, stacked once (the optimizers ask for the same
    windows many times)."""
    parts = [_slice_samples(manipulator, float(round(k * resolution, 12)), resolution) for k in range(first, last + 1)]
    if not parts:
        return np.zeros((0, 3)), np.zeros((0, 3))
    return np.concatenate([p for p, _ in parts]), np.concatenate([c for _, c in parts])


def _scaled(points, center, weights):
    return np.max(np.abs(points - center) / weights, axis=1)


def sampled_distance(manipulator, center, resolution=0.5, weights=(1.0, 1.0, 1.0)):
    """The paper's Eq. (7): min over sampled singular points of the (weighted) Chebyshev distance.

    resolution : spacing of the rho1 levels and of the points along each slice's curves.
    """
    c, w = check_center(center), check_weights(weights)
    radius = 0.25 * c.max()
    while True:
        pts, cfg = sampled_surface(manipulator, (c[0] - radius * w[0], c[0] + radius * w[0]), resolution)
        d = _scaled(pts, c, w) if len(pts) else np.array([math.inf])
        i = int(np.argmin(d))
        if d[i] <= radius or radius > 4 * c.max():
            break
        radius *= 2
    if not np.isfinite(d[i]):
        raise InvalidCubeError(f"no singular point found near {c.tolist()}")
    return _record(c, w, float(d[i]), pts[i], cfg[i], "sampled")


def _record(c, w, d, q, cfg, method, certified=None):
    gaps = np.abs(np.asarray(q) - c) / w
    active = int(np.sum(gaps >= d * (1 - ACTIVE_TOL)))
    contact = {1: "face", 2: "edge", 3: "vertex"}.get(active, "face")
    r1, t1, a = cfg
    pose = (float(r1 * math.cos(t1)), float(r1 * math.sin(t1)), float(np.mod(a + np.pi, 2 * np.pi) - np.pi))
    return Distance(tuple(map(float, c)), float(d), tuple(map(float, q)), tuple(map(float, cfg)), pose, contact, method, tuple(map(float, w)), certified)


def _refine(manipulator, center, weights, config):
    """Local minimum of the weighted Chebyshev distance on the surface from a seed config (SLSQP)."""
    geo = manipulator.kernel_geometry

    def q_of(z):
        legs = _slice.slice_leg_lengths(z[0], z[1], z[2], **geo)
        return np.array([z[0], legs[0], legs[1]])

    def q_jac(z):
        J = np.zeros((3, 3))
        J[0, 0] = 1.0
        J[1:] = _slice.slice_leg_lengths_jacobian(z[0], z[1], z[2], **geo)
        return J

    scale = float(np.linalg.norm(_slice.slice_function_gradient(*config, **geo))) or 1.0
    z0 = np.array([*config, float(np.max(np.abs(q_of(config) - center) / weights))])
    w = weights[:, None]
    cons = [
        {
            "type": "eq",
            "fun": lambda z: np.array([_slice.slice_function(z[0], z[1], z[2], **geo) / scale]),
            "jac": lambda z: np.append(_slice.slice_function_gradient(z[0], z[1], z[2], **geo) / scale, 0.0)[None, :],
        },
        {
            "type": "ineq",
            "fun": lambda z: np.concatenate([z[3] * weights - (q_of(z) - center), z[3] * weights + (q_of(z) - center)]),
            "jac": lambda z: np.block([[-q_jac(z), w], [q_jac(z), w]]),
        },
    ]
    res = minimize(lambda z: z[3], z0, jac=lambda z: np.array([0.0, 0.0, 0.0, 1.0]), constraints=cons, method="SLSQP", options={"ftol": 1e-14, "maxiter": 200})
    # land exactly on S = 0 (SLSQP is feasible to ~1e-10) and measure the distance there
    theta, alpha = _slices._SliceFunction(manipulator, float(res.x[0])).project(np.array([res.x[1]]), np.array([res.x[2]]))
    cfg = np.array([res.x[0], theta[0], alpha[0]])
    q = q_of(cfg)
    return float(np.max(np.abs(q - center) / weights)), q, cfg


def _seeds(center, weights, pts, cfg, count=8, separation=1.0):
    """Configs of the best sampled points of distinct regions (at least `separation` apart)."""
    order = np.argsort(_scaled(pts, center, weights))
    chosen = []
    for i in order[: 50 * count]:
        if all(np.max(np.abs(pts[i] - pts[j])) > separation for j in chosen):
            chosen.append(i)
        if len(chosen) == count:
            break
    return [cfg[i] for i in chosen]


def exact_distance(manipulator, center, weights=(1.0, 1.0, 1.0), resolution=0.5, certify=True, max_rounds=6):
    """The exact weighted Chebyshev distance (see the module docstring), with its certificate."""
    c, w = check_center(center), check_weights(weights)
    first = sampled_distance(manipulator, c, resolution, w)
    reach = (first.distance + 2 * resolution) * w[0]
    pts, cfg = sampled_surface(manipulator, (c[0] - reach, c[0] + reach), resolution)
    seeds = _seeds(c, w, pts, cfg)
    best = (first.distance, np.array(first.witness), np.array(first.config))
    certified = None
    for _ in range(max_rounds):
        for seed in seeds:
            d, q, z = _refine(manipulator, c, w, seed)
            on_surface = abs(_slice.slice_function(*z, **manipulator.kernel_geometry)) <= 1e-9 * _slices._SliceFunction(manipulator, float(z[0])).scale
            if d < best[0] and on_surface:
                best = (d, q, z)
        if not certify:
            break
        half = (best[0] - CERTIFY_GAP) * w
        if np.any(c - half <= 0):
            certified = None
            break
        cert = _certify.box(manipulator, c, half)
        if cert.status != "refuted":
            certified = cert.status == "certified"
            break
        # a singular point inside the box: refine from it
        x, y, a = cert.witness_pose
        seeds = [np.array([cert.witness[0], math.atan2(y, x), a])]
        best = (float(np.max(np.abs(np.array(cert.witness) - c) / w)), np.array(cert.witness), seeds[0])
    return _record(c, w, *best, "exact", certified)


def distance(manipulator, center, method="exact", resolution=0.5, weights=(1.0, 1.0, 1.0), certify=True):
    """Chebyshev distance from `center` to the singularity surface by `method` ("exact" or "sampled")."""
    if method == "sampled":
        return sampled_distance(manipulator, center, resolution, weights)
    if method == "exact":
        return exact_distance(manipulator, center, weights, resolution, certify=certify)
    raise InvalidCubeError(f"unknown distance method {method!r}: use 'exact' or 'sampled'")


@dataclasses.dataclass(frozen=True)
class PatternSearch:
    """Result of `hooke_jeeves`: the best point, its value, the final step and the evaluation count."""

    x: np.ndarray
    value: float
    step: float
    evaluations: int


def hooke_jeeves(f, start, step=1.0, reduction=0.5, final_step=1e-3):
    """Maximize f by Hooke and Jeeves' pattern search (the paper's ref. [10]).

    Exploratory moves +-step along each axis from the base point; a success is
    followed by pattern moves x + (x - x_old) while they keep improving; a failure
    multiplies the step by `reduction` until it falls below `final_step`.  The
    result is a point that no exploratory move of the last step size improves.
    """
    if not (0 < reduction < 1) or step <= 0 or final_step <= 0:
        raise InvalidCubeError(f"Hooke-Jeeves needs step > 0, 0 < reduction < 1, final step > 0; got {step}, {reduction}, {final_step}")
    count = 0

    def value(x):
        nonlocal count
        count += 1
        return f(x)

    def explore(x, fx, h):
        x = x.copy()
        for i in range(len(x)):
            for sign in (1.0, -1.0):
                trial = x.copy()
                trial[i] += sign * h
                ft = value(trial)
                if ft > fx:
                    x, fx = trial, ft
                    break
        return x, fx

    x = np.asarray(start, dtype=float)
    fx = value(x)
    last = step
    while step >= final_step:
        last = step
        y, fy = explore(x, fx, step)
        if fy > fx:
            while True:  # pattern moves
                z = y + (y - x)
                x, fx = y, fy
                y, fy = explore(z, value(z), step)
                if fy <= fx:
                    break
        else:
            step *= reduction
    return PatternSearch(x, fx, last, count)


@dataclasses.dataclass(frozen=True)
class SafeBox:
    """A singularity-free box: centre, exact distance (shape-weighted), half-widths, joint limits."""

    start: tuple
    center: tuple
    distance: Distance
    half_widths: tuple
    margin: float
    joint_limits: tuple
    certificate: object
    optimizer: str
    shape: str

    @property
    def certified(self):
        return None if self.certificate is None else self.certificate.status == "certified"


def joint_limits(center, half_widths):
    """Eq. (9): rho_i in [rho_i0 - h_i, rho_i0 + h_i]."""
    return tuple((float(c - h), float(c + h)) for c, h in zip(center, half_widths))


def _objective(manipulator, method, resolution, weights, bounds=None):
    """Distance of a candidate centre for the optimizers: 0 where the centre leaves rho > 0 or
    `bounds`, and where it has no assembly mode (an unreachable cube is trivially free of
    singularities and useless: the search would drift out of the reachable joint space)."""
    from .kinematics import direct_kinematics

    lo, hi = (np.array(bounds, dtype=float).T if bounds is not None else (np.zeros(3), np.full(3, np.inf)))

    def f(c):
        c = np.asarray(c, dtype=float)
        if np.any(c <= 0) or np.any(c < lo) or np.any(c > hi) or not direct_kinematics(manipulator, c):
            return 0.0
        if method == "sampled":
            return sampled_distance(manipulator, c, resolution, weights).distance
        return exact_distance(manipulator, c, weights, resolution, certify=False).distance

    return f


def check_margin(margin):
    if not (isinstance(margin, (int, float)) and math.isfinite(margin) and margin >= 0):
        raise InvalidCubeError(f"margin s = {margin!r} must be a finite number >= 0")
    return float(margin)


def _finish(manipulator, start, center, weights, margin, optimizer, shape, resolution):
    d = exact_distance(manipulator, center, weights, resolution)
    if margin >= d.distance:
        raise InvalidCubeError(f"margin s = {margin} must be smaller than the distance d = {d.distance:.6g}")
    half = (d.distance - margin) * np.asarray(weights)
    cert = _certify.box(manipulator, center, half)
    return SafeBox(tuple(map(float, start)), tuple(map(float, center)), d, tuple(map(float, half)), margin, joint_limits(center, half), cert, optimizer, shape)


def _global_centre(manipulator, c0, bounds, resolution, reduction, final_step, seed, starts=3, maxiter=60, popsize=12):
    """Differential evolution on the sampled distance over `bounds` (default c0 +- 50%;
    `maxiter` generations of `popsize` x 3 members), then Hooke-Jeeves on the exact
    distance from the best `starts` distinct members of the final population and from
    c0; the best polished centre wins."""
    bounds = bounds or [(0.5 * v, 1.5 * v) for v in c0]
    sampled = _objective(manipulator, "sampled", resolution, np.ones(3), bounds)
    exact = _objective(manipulator, "exact", resolution, np.ones(3), bounds)
    de = differential_evolution(lambda c: -sampled(c), bounds, seed=seed, tol=1e-8, maxiter=maxiter, popsize=popsize, polish=False, init="sobol")
    order = np.argsort(de.population_energies)
    candidates = [c0]
    for i in order:
        if all(np.max(np.abs(de.population[i] - c)) > 1.0 for c in candidates):
            candidates.append(de.population[i])
        if len(candidates) > starts:
            break
    polished = [hooke_jeeves(exact, c, step=0.5, reduction=reduction, final_step=final_step) for c in candidates]
    return max(polished, key=lambda r: r.value).x


def optimize_cube(manipulator, start, optimizer="hooke-jeeves", method="exact", margin=DEFAULT_MARGIN, step=1.0, reduction=0.5, final_step=1e-3, resolution=0.5, bounds=None, seed=0, search=None):
    """Maximal singularity-free cube: optimize the centre, subtract the margin, certify (Section V.A).

    optimizer "hooke-jeeves": the paper's local pattern search from `start` with the
    `method` distance; "global": differential evolution on the sampled distance over
    `bounds` (default: start +- 50%), polished by Hooke-Jeeves on the exact distance
    (`search`: optional dict of starts, maxiter, popsize for the global search).
    The result's distance is the exact (certified) distance of the optimized centre
    before the margin; half-width d - s; joint limits by Eq. (9).
    """
    c0 = check_center(start)
    margin = check_margin(margin)
    w = np.ones(3)
    if optimizer == "hooke-jeeves":
        best = hooke_jeeves(_objective(manipulator, method, resolution, w), c0, step, reduction, final_step).x
    elif optimizer == "global":
        best = _global_centre(manipulator, c0, bounds, resolution, reduction, final_step, seed, **(search or {}))
    else:
        raise InvalidCubeError(f"unknown optimizer {optimizer!r}: use 'hooke-jeeves' or 'global'")
    return _finish(manipulator, c0, best, w, margin, optimizer, "cube", resolution)


def optimize_box(manipulator, start, free_center=False, margin=DEFAULT_MARGIN, resolution=0.5, final_step=1e-3):
    """Maximal-volume axis-aligned box (unequal half-widths) around `start`, or with a free centre.

    The box of shape w (prod w = 1) and centre c is free up to the weighted distance
    t(c, w), so its volume is 8 t^3: maximize t over w (and c) by Hooke-Jeeves in
    (log w1, log w2[, c]) on the exact weighted distance; then margin and certificate.
    """
    c0 = check_center(start)
    margin = check_margin(margin)

    def shape(v):
        lw = np.array([v[0], v[1], -v[0] - v[1]])
        return np.exp(lw)

    def objective(v):
        c = v[2:] if free_center else c0
        if np.any(c <= 0):
            return 0.0
        return exact_distance(manipulator, c, shape(v), resolution, certify=False).distance

    v0 = np.concatenate([[0.0, 0.0], c0]) if free_center else np.zeros(2)
    v = hooke_jeeves(objective, v0, step=0.2, reduction=0.5, final_step=final_step).x
    c = v[2:] if free_center else c0
    return _finish(manipulator, c0, c, shape(v), margin, "hooke-jeeves", "box", resolution)


EXAMPLE_STEPS = ("sampled_at_q0", "exact_at_q0", "hooke_jeeves_sampled", "hooke_jeeves_exact", "global", "published_cube", "exact_at_published_center")


def example_steps(published=None):
    """The steps of an example: the last two need the paper's published cube."""
    return EXAMPLE_STEPS if published is not None else EXAMPLE_STEPS[:5]


def example_step(manipulator, q0, step, published=None, margin=DEFAULT_MARGIN, paper_resolution=1.0, global_radius=10.0):
    """One computation of a Section V.B example (see `example`); steps are independent, so they
    can run in parallel.  "hooke_jeeves_sampled" returns (PatternSearch, exact Distance of its centre)."""
    q0 = check_center(q0)
    if step == "sampled_at_q0":
        return sampled_distance(manipulator, q0, paper_resolution)
    if step == "exact_at_q0":
        return exact_distance(manipulator, q0)
    if step == "hooke_jeeves_sampled":
        hj = hooke_jeeves(_objective(manipulator, "sampled", paper_resolution, np.ones(3)), q0, 1.0, 0.5, paper_resolution / 8)
        return hj, exact_distance(manipulator, hj.x)
    if step == "hooke_jeeves_exact":
        return optimize_cube(manipulator, q0, "hooke-jeeves", "exact", margin)
    if step == "global":
        bounds = [(max(v - global_radius, 1.0), v + global_radius) for v in q0]
        return optimize_cube(manipulator, q0, "global", margin=margin, bounds=bounds)
    if step in ("published_cube", "exact_at_published_center") and published is not None:
        centre, d_min = published
        if step == "published_cube":
            return _certify.box(manipulator, centre, [d_min - margin] * 3)
        return exact_distance(manipulator, centre)
    raise InvalidCubeError(f"unknown example step {step!r} (or no published cube given): use one of {', '.join(EXAMPLE_STEPS)}")


def example(manipulator, q0, published=None, margin=DEFAULT_MARGIN, paper_resolution=1.0, global_radius=10.0):
    """One of Section V.B's examples, every way: a dict step -> result for the comparison table.

    q0 : the example's initial centre.  published : optional (centre, d_min) of the
    paper's optimized cube, whose cube (half-width d_min - margin) is certified or
    refuted here.  paper_resolution : the sampled surface's spacing for the
    paper-style columns.  The global search runs over q0 +- global_radius.
    """
    return {step: example_step(manipulator, q0, step, published, margin, paper_resolution, global_radius) for step in example_steps(published)}
