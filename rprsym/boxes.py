"""Maximal singularity-free cubes and boxes in the joint space (Section V.A, Eqs. (8)-(9)).

A cube of centre c is free of singularities up to the exact Chebyshev distance d(c) from c
to the singularity surface (rprsym.distance); the paper optimizes c by Hooke and Jeeves'
pattern search, subtracts a security margin s and takes the joint limits of Eq. (9).
Here:

- `optimize_cube`: the paper's procedure ("hooke-jeeves", a local search), or a global
  search (differential evolution on the sampled distance, polished by Hooke-Jeeves on the
  exact one); the result's cube of half-width d - s is certified (rprsym.certify);
- `optimize_box`: the box of largest volume with unequal half-widths, at a given centre or
  with a free one.

Every length setting defaults to a fraction of the robot's length scale L: the margin
MARGIN x L (0.104 for the paper's robot, whose paper value s = 0.1 the report passes
explicitly), the steps STEP x L and FINAL_STEP x L.
"""

import dataclasses
import math

import numpy as np
from scipy.optimize import differential_evolution

from .certify import box as certify_box
from .distance import RESOLUTION, InvalidCubeError, check_center, exact_distance, sampled_distance
from .kinematics import direct_kinematics
from .model import Robot
from .pattern_search import hooke_jeeves

MARGIN = 0.005  # security value s of Eq. (9), a fraction of L
STEP = 0.05  # Hooke-Jeeves initial step, a fraction of L
FINAL_STEP = 5e-5  # Hooke-Jeeves final step, a fraction of L
POLISH_STEP = 0.025  # initial step of the global search's Hooke-Jeeves polish, a fraction of L
CANDIDATE_SEPARATION = 0.05  # polished starts of the global search are this far apart (fraction of L)
# A Hooke-Jeeves move must raise the distance by more than this fraction of L: far above the
# exact distance's rounding (~1e-13 L), so ties on the plateaus of the max-min distance are
# never decided by the last bits of the arithmetic.
MIN_GAIN = 1e-9
BOX_STEP = 0.2  # optimize_box: initial step in log(shape) (and in centre / L)
BOX_FINAL_STEP = 1e-3


@dataclasses.dataclass(frozen=True)
class SafeBox:
    """A singularity-free box: centre, exact distance (shape-weighted), half-widths, joint limits.

    start : the optimizer's initial centre; distance : the exact Distance at `center`
    (before the margin); half_widths : (d - s) w; joint_limits : Eq. (9); certificate :
    rprsym.certify.Certificate of the box (its status says whether it is proved free);
    optimizer : "hooke-jeeves" or "global"; shape : "cube" or "box".
    """

    start: tuple
    center: tuple
    distance: object
    half_widths: tuple
    margin: float
    joint_limits: tuple
    certificate: object
    optimizer: str
    shape: str


def joint_limits(center, half_widths):
    """Eq. (9): rho_i in [rho_i0 - h_i, rho_i0 + h_i]."""
    return tuple((float(c - h), float(c + h)) for c, h in zip(center, half_widths))


def check_margin(robot, margin):
    """The security margin s (length unit): MARGIN x L by default; InvalidCubeError unless finite and >= 0."""
    if margin is None:
        return MARGIN * robot.length_scale
    if isinstance(margin, bool) or not isinstance(margin, (int, float)) or not math.isfinite(margin) or margin < 0:
        raise InvalidCubeError(f"margin s = {margin!r} must be a finite number >= 0")
    return float(margin)


def objective(robot, method, resolution, weights=None, bounds=None):
    """The optimizers' objective: the (weighted) distance of a candidate centre by `method`
    ("exact", uncertified, or "sampled"), and 0 where the centre leaves rho > 0 or `bounds`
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
        return exact_distance(robot, c, weights=weights, resolution=resolution, certify=False).distance

    return f


def _finish(robot, start, center, weights, margin, optimizer, shape, resolution):
    d = exact_distance(robot, center, weights=weights, resolution=resolution)
    if margin >= d.distance:
        raise InvalidCubeError(f"margin s = {margin} must be smaller than the distance d = {d.distance:.6g}")
    half = (d.distance - margin) * np.asarray(weights)
    cert = certify_box(robot, center, half)
    return SafeBox(tuple(map(float, start)), tuple(map(float, center)), d, tuple(map(float, half)), margin,
                   joint_limits(center, half), cert, optimizer, shape)


def _global_centre(robot, c0, bounds, resolution, reduction, final_step, seed, starts=3, maxiter=60, popsize=12):
    """Differential evolution on the sampled distance over `bounds` (default c0 +- 50%;
    `maxiter` generations of `popsize` x 3 members), then Hooke-Jeeves on the exact
    distance from the best `starts` distinct members of the final population and from
    c0; the best polished centre wins."""
    L = robot.length_scale
    bounds = bounds or [(0.5 * v, 1.5 * v) for v in c0]
    sampled = objective(robot, "sampled", resolution, np.ones(3), bounds)
    exact = objective(robot, "exact", resolution, np.ones(3), bounds)
    de = differential_evolution(lambda c: -sampled(c), bounds, seed=seed, tol=1e-8, maxiter=maxiter, popsize=popsize,
                                polish=False, init="sobol")
    order = np.argsort(de.population_energies)
    candidates = [c0]
    for i in order:
        if all(np.max(np.abs(de.population[i] - c)) > CANDIDATE_SEPARATION * L for c in candidates):
            candidates.append(de.population[i])
        if len(candidates) > starts:
            break
    polished = [hooke_jeeves(exact, c, step=POLISH_STEP * L, reduction=reduction, final_step=final_step, min_gain=MIN_GAIN * L)
                for c in candidates]
    return max(polished, key=lambda r: r.value).x


def optimize_cube(robot, start, optimizer="hooke-jeeves", method="exact", *, margin=None, step=None, reduction=0.5,
                  final_step=None, resolution=None, bounds=None, seed=0, search=None):
    """Maximal singularity-free cube: optimize the centre, subtract the margin, certify (Section V.A).

    Parameters
    ----------
    robot : Robot or Manipulator
    start : 3 leg lengths, the initial centre Q0
    optimizer : "hooke-jeeves" or "global"
        "hooke-jeeves": the paper's local pattern search from `start` on the `method`
        distance ("exact" or "sampled"); "global": differential evolution on the sampled
        distance over `bounds` (default start +- 50%), polished by Hooke-Jeeves on the
        exact distance (`search`: optional dict of starts, maxiter, popsize).
    margin : float, optional
        The security value s of Eq. (9) (default MARGIN x L).
    step, final_step : float, optional
        Hooke-Jeeves initial and final steps (default STEP x L, FINAL_STEP x L).
    reduction : float
        Hooke-Jeeves step reduction factor.
    resolution : float, optional
        Sampled-surface spacing (default rprsym.distance.RESOLUTION x L).
    seed : int
        Seed of the differential evolution.

    Returns
    -------
    SafeBox: the exact distance of the optimized centre before the margin, half-width d - s,
    the joint limits of Eq. (9) and the cube's certificate.
    """
    robot = Robot.of(robot)
    c0 = check_center(start)
    margin = check_margin(robot, margin)
    step = robot.length(step, STEP, "step")
    final_step = robot.length(final_step, FINAL_STEP, "final step")
    resolution = robot.length(resolution, RESOLUTION, "resolution")
    w = np.ones(3)
    if optimizer == "hooke-jeeves":
        if method not in ("exact", "sampled"):
            raise InvalidCubeError(f"unknown distance method {method!r}: use 'exact' or 'sampled'")
        best = hooke_jeeves(objective(robot, method, resolution, w), c0, step=step, reduction=reduction, final_step=final_step,
                            min_gain=MIN_GAIN * robot.length_scale).x
    elif optimizer == "global":
        best = _global_centre(robot, c0, bounds, resolution, reduction, final_step, seed, **(search or {}))
    else:
        raise InvalidCubeError(f"unknown optimizer {optimizer!r}: use 'hooke-jeeves' or 'global'")
    return _finish(robot, c0, best, w, margin, optimizer, "cube", resolution)


def optimize_box(robot, start, free_center=False, *, margin=None, resolution=None, final_step=BOX_FINAL_STEP):
    """Maximal-volume axis-aligned box (unequal half-widths) around `start`, or with a free centre.

    The box of shape w (prod w = 1) and centre c is free up to the weighted distance
    t(c, w), so its volume is 8 t^3: maximize t over w (and c) by Hooke-Jeeves in
    (log w1, log w2[, c / L]) on the exact weighted distance (initial step BOX_STEP,
    final step `final_step`, both dimensionless); then margin and certificate.
    """
    robot = Robot.of(robot)
    c0 = check_center(start)
    margin = check_margin(robot, margin)
    resolution = robot.length(resolution, RESOLUTION, "resolution")
    L = robot.length_scale

    def shape(v):
        return np.exp(np.array([v[0], v[1], -v[0] - v[1]]))

    def centre(v):
        return v[2:] * L if free_center else c0

    def weighted_distance(v):
        c = centre(v)
        if np.any(c <= 0):
            return 0.0
        return exact_distance(robot, c, weights=shape(v), resolution=resolution, certify=False).distance

    v0 = np.concatenate([[0.0, 0.0], c0 / L]) if free_center else np.zeros(2)
    v = hooke_jeeves(weighted_distance, v0, step=BOX_STEP, reduction=0.5, final_step=final_step, min_gain=MIN_GAIN * L).x
    return _finish(robot, c0, centre(v), shape(v), margin, "hooke-jeeves", "box", resolution)
