"""A local max-min ascent of the distance to the singularity surface: the cube (or box) that the
paper's Step 3 optimizes, without a lattice.

The distance d(c) from a center c to the singularity surface is the minimum, over the local
contacts k (rprsym.distance.contacts.local_contact), of smooth functions d_k(c), each with a gradient from
its KKT multipliers.  At the optimum several contacts are active at once and d grows only along
directions that keep them balanced (a ridge), where every axis move of Hooke-Jeeves fails.  The
ascent is a trust-region method on the bundle of contacts:

1. at the current center, every contact of the working set is re-solved from its last
   configuration (value and gradient);
2. a linear program (scipy's HiGHS) maximizes t subject to t <= d_k + g_k . delta for every
   contact, |delta| <= Delta (Chebyshev), inside the joint range;
3. the step is tried with the exact distance, which also finds the closest contact there (added
   to the working set); the step is accepted when it gains at least ACCEPT of the predicted gain,
   and Delta grows or shrinks accordingly;
4. it stops at a KKT point of the max-min (a predicted gain below GAIN_RTOL x L: no direction
   raises every active contact), or when Delta falls below STEP_RTOL x L, or after
   max_iterations (reported, with where it ended).

Units: the center is measured in L, the robot's length scale, and the objective is t / L, so the
same robot in any unit takes the same steps.  For boxes (half-widths t w, prod w = 1) the
variables are the center and log w1, log w2, and the objective is the weighted distance t (the
box's volume is 8 t^3).  With `inside`, the cube must also lie in the joint range: its distance to
the range's faces joins the contacts.  Every evaluation is deterministic and gains are compared
with tolerances far above rounding, so the result is the same with any thread count and under
tiny perturbations of the start.  A local method: the certified global optimum is rprsym.cubes.optimum.
"""

import dataclasses

import numpy as np
from scipy.optimize import linprog

from ..core.checks import count
from ..core.errors import InvalidCubeError
from ..distance.chebyshev import check_center
from ..distance.contacts import local_contact, nearby_contacts, same_contact
from ..distance.exact import exact_distance
from ..kinematics.direct import direct_kinematics, direct_kinematics_batch
from ..model.robot import Robot

TRUST = 0.05  # initial trust radius, a fraction of L (log-weights: the same number)
MAX_TRUST = 0.25
STEP_RTOL = 1e-9  # stop when the trust radius is below this (fraction of L)
GAIN_RTOL = 1e-10  # stop when the predicted gain is below this (fraction of L): a KKT point
ACCEPT = 0.1  # accept a step that gains at least this fraction of the predicted gain
ACTIVE = 1e-7  # a contact within this (relative) of the distance is active at the end
MAX_ITERATIONS = 200
SURFACE_RTOL = 1e-9  # a start within this fraction of L of the surface is on it
GRID_STEPS = 16  # a start without an assembly mode: the grid (spacing L/16, out to L) of the nearest with one


@dataclasses.dataclass(frozen=True)
class Ascent:
    """Where the max-min ascent of the distance ended (a local method: no claim of optimality).

    Attributes
    ----------
    start, center : tuple
        The initial and the final center, length unit.
    weights : tuple
        The box's shape ((1, 1, 1) for a cube).
    distance : Distance
        The exact distance at the center, weighted by the shape (certified when asked).
    objective : float
        t: the distance or, with `inside`, the largest half-width inside the joint range too, length unit.
    contacts : tuple of Contact
        The active contacts at the end.
    gain : float
        The last predicted gain, length unit: how far from a KKT point.
    stop : str
        Why it stopped: "kkt" (a KKT point), "trust_region" (the trust radius fell below STEP_RTOL L),
        "degenerate" (no contact has KKT multipliers) or "iterations" (the limit).
    iterations, evaluations : int
        Iterations, and exact distances computed.
    path : tuple
        ((center, weights, t), ...) of the accepted steps, the start first.
    """

    start: tuple
    center: tuple
    weights: tuple
    distance: object
    objective: float
    contacts: tuple
    gain: float
    stop: str
    iterations: int
    evaluations: int
    path: tuple


def _weights(v):
    return np.exp(np.array([v[0], v[1], -v[0] - v[1]]))


class _Problem:
    """The variables x (center / L, and log w1, log w2 for a box), their map to (center, weights),
    and the value (t / L) and gradient in x of each contact and of the range's faces."""

    def __init__(self, robot, shape, bounds, inside, spacing):
        self.robot, self.shape, self.L, self.spacing = robot, shape, robot.length_scale, spacing
        self.lo, self.hi = np.asarray(bounds, dtype=float).T
        self.inside = inside
        self.evaluations = 0

    def unpack(self, x):
        """(center, weights) of x.  x = c / L and back moves c by an ulp or two: a center that many
        ulps past a face of the range is put on it (a step to the face was refused, or not, by the
        last bit of L: one ulp of the geometry led a maximal box to another local optimum)."""
        c = x[:3] * self.L
        inside = np.clip(c, self.lo, self.hi)
        c = np.where(np.abs(c - inside) <= 4 * np.spacing(np.abs(c)), inside, c)
        return c, (_weights(x[3:]) if self.shape else np.ones(3))

    def reachable(self, x):
        """The center of x lies in the range and has an assembly mode (the test of every trial step)."""
        c, _ = self.unpack(x)
        return bool(np.all(c > 0) and np.all(c >= self.lo) and np.all(c <= self.hi) and direct_kinematics(self.robot, c))

    def unreachable(self, x):
        """Why the start x cannot start the ascent (outside the range, or no assembly mode), or None;
        only for the start: it searches for a joint vector with a mode, which a trial step needs not."""
        if self.reachable(x):
            return None
        c, _ = self.unpack(x)
        out = [i for i in range(3) if not 0 < c[i] or not self.lo[i] <= c[i] <= self.hi[i]]
        if out:
            return "leaves the joint range: " + ", ".join(f"rho{i + 1} = {c[i]:.6g} not in [{self.lo[i]:.6g}, {self.hi[i]:.6g}]" for i in out)
        near = nearest_assembled(self.robot, c, self.lo, self.hi)
        where = ("no joint vector with one within L" if near is None else
                 f"the nearest that has one, on a grid of L/{GRID_STEPS} steps around it: {[round(float(v), 6) for v in near]}")
        return f"has no assembly mode (the platform cannot be assembled there); {where}"

    def linear(self, contact, w):
        """(value, gradient in x) of a contact, or None where it is degenerate."""
        if contact.gradient is None:
            return None
        g = np.array(contact.gradient)
        if self.shape:
            gw = np.array(contact.weight_gradient) * w / self.L  # d(t/L)/d log w_i
            g = np.concatenate([g, [gw[0] - gw[2], gw[1] - gw[2]]])
        return contact.distance / self.L, g

    def faces(self, x):
        """(value, gradient) of the distances to the range's faces, (c_i - lo_i) / (L w_i) and
        (hi_i - c_i) / (L w_i), where `inside` asks for them."""
        if not self.inside:
            return []
        c, w = self.unpack(x)
        out = []
        for i in range(3):
            for gap, sign in ((c[i] - self.lo[i], 1.0), (self.hi[i] - c[i], -1.0)):
                g = np.zeros(len(x))
                g[i] = sign / w[i]
                if self.shape:  # d/d log w of gap / w_i: -gap / w_i on w_i, and w3 = 1 / (w1 w2)
                    dlog = np.array([[1.0, 0.0], [0.0, 1.0], [-1.0, -1.0]])[i]
                    g[3:] = -gap / (self.L * w[i]) * dlog
                out.append((gap / (self.L * w[i]), g))
        return out

    def closest(self, x):
        """The exact distance's closest contact at x (one evaluation)."""
        c, w = self.unpack(x)
        self.evaluations += 1
        return nearby_contacts(self.robot, c, weights=w, spacing=self.spacing)[0]


def nearest_assembled(robot, c, lo, hi):
    """About the nearest joint vector to c (Chebyshev) inside [lo, hi] that has an assembly mode: the first
    found on the shells of a grid of spacing L / GRID_STEPS around c, out to L; None if none."""
    h = robot.length_scale / GRID_STEPS
    for k in range(1, GRID_STEPS + 1):
        ticks = np.arange(-k, k + 1) * h
        grid = c + np.stack(np.meshgrid(ticks, ticks, ticks, indexing="ij"), axis=-1).reshape(-1, 3)
        shell = grid[(np.max(np.abs(grid - c), axis=1) >= k * h - h / 2) & np.all((grid > 0) & (grid >= lo) & (grid <= hi), axis=1)]
        if len(shell):
            found = shell[direct_kinematics_batch(robot, shell).count > 0]
            if len(found):
                return found[np.argmin(np.linalg.norm(found - c, axis=1))]
    return None


def _step(problem, models, x, trust):
    """The LP step: (delta, predicted objective) maximizing min_k (f_k + g_k . delta) within the trust region and the range."""
    n = len(x)
    A = np.array([np.append(-g, 1.0) for _, g in models])
    b = np.array([f for f, _ in models])
    bounds = [(-trust, trust)] * n + [(None, None)]
    for i in range(3):
        lo = max(-trust, problem.lo[i] / problem.L - x[i])
        hi = min(trust, problem.hi[i] / problem.L - x[i])
        bounds[i] = (lo, max(lo, hi))
    cost = np.zeros(n + 1)
    cost[-1] = -1.0
    res = linprog(cost, A_ub=A, b_ub=b, bounds=bounds, method="highs")
    if res.status != 0:
        return np.zeros(n), min(b)
    return res.x[:n], float(res.x[n])


def ascend(robot, start, *, shape=False, bounds=None, inside=False, max_iterations=MAX_ITERATIONS, spacing=None, certify=True):
    """The local max-min ascent from `start` (see the module rprsym.cubes.ascent).

    Parameters
    ----------
    robot : Robot or Manipulator
    start : 3 leg lengths, the initial center
    shape : bool
        Optimize a box (unequal half-widths, the volume) rather than a cube.
    bounds : [(lo, hi)] * 3, optional
        The joint range the center stays in (default rprsym.model.robot.JOINT_RANGE x L: a ridge of
        the distance may climb without end, as Example 2's does).
    inside : bool
        The whole cube (box) must lie inside `bounds`.
    max_iterations : int
        Trust-region iterations before stopping with stop "iterations".
    spacing : float, optional
        The surface index's spacing for the exact distances (rprsym.distance.exact.exact_distance).
    certify : bool
        Prove the final distance (rprsym.distance.exact.exact_distance).

    Returns
    -------
    Ascent

    Examples
    --------
    >>> import rprsym
    >>> a = rprsym.ascend(rprsym.Robot.paper(), (20, 20, 20))
    >>> a.stop, round(a.objective, 3), [round(v, 3) for v in a.center]
    ('kkt', 2.405, [17.971, 21.64, 24.198])
    """
    robot = Robot.of(robot)
    c0 = check_center(start, robot)
    max_iterations = count(max_iterations, "max_iterations", 1, 10**6, InvalidCubeError)
    problem = _Problem(robot, shape, robot.joint_range(bounds), inside, spacing)
    x = np.concatenate([c0 / robot.length_scale, [0.0, 0.0]]) if shape else c0 / robot.length_scale
    why = problem.unreachable(x)
    if why is not None:
        raise InvalidCubeError(f"start {c0.tolist()} {why}: the ascent needs a center with an assembly mode inside the range")
    contacts = [problem.closest(x)]
    if contacts[0].distance <= SURFACE_RTOL * robot.length_scale:
        raise InvalidCubeError(f"start {c0.tolist()} lies on the singularity surface (distance {contacts[0].distance:.3g}): "
                               "no cube is centered there; start off the surface")
    path = [(tuple(map(float, c0)), (1.0, 1.0, 1.0), contacts[0].distance)]
    trust, stop, gain, iterations = TRUST, "iterations", np.inf, 0
    while iterations < max_iterations:
        iterations += 1
        c, w = problem.unpack(x)
        contacts = _resolve(robot, contacts, c, w)
        models = [m for m in (problem.linear(k, w) for k in contacts) if m is not None] + problem.faces(x)
        if not models:  # every contact degenerate (no KKT multipliers): no direction is known to gain
            stop = "degenerate"
            break
        value = min(f for f, _ in models)
        delta, predicted = _step(problem, models, x, trust)
        gain = predicted - value
        if gain <= GAIN_RTOL:
            stop = "kkt"
            break
        trial = x + delta
        found = problem.closest(trial) if problem.reachable(trial) else None
        if found is not None:
            ct, wt = problem.unpack(trial)
            trial_models = [problem.linear(found, wt)] + problem.faces(trial)
            actual = min(m[0] for m in trial_models if m is not None)
            if not any(same_contact(found, k, robot.length_scale) for k in contacts):
                contacts.append(found)
        else:
            actual = -np.inf
        ratio = (actual - value) / gain
        if ratio >= ACCEPT:
            x = trial
            path.append((tuple(map(float, ct)), tuple(map(float, wt)), actual * robot.length_scale))
            if ratio > 0.75 and np.max(np.abs(delta)) >= 0.99 * trust:
                trust = min(2 * trust, MAX_TRUST)
        else:
            trust *= 0.25
        if trust < STEP_RTOL:
            stop = "trust_region"
            break
    c, w = problem.unpack(x)
    contacts = _resolve(robot, contacts, c, w)
    d = exact_distance(robot, c, weights=w, spacing=spacing, certify=certify)
    objective = min([d.distance] + [f * robot.length_scale for f, _ in problem.faces(x)])
    active = tuple(k for k in contacts if k.distance <= d.distance * (1 + ACTIVE))
    return Ascent(tuple(map(float, c0)), tuple(map(float, c)), tuple(map(float, w)), d, objective, active,
                  float(max(gain, 0.0) * robot.length_scale), stop, iterations, problem.evaluations, tuple(path))


def _resolve(robot, contacts, c, w):
    """Every contact re-solved locally at (c, w), duplicates merged (those that slid onto another)."""
    out = []
    for k in contacts:
        k = local_contact(robot, c, k.config, w)
        if not any(same_contact(k, o, robot.length_scale) for o in out):
            out.append(k)
    return out
