"""A contact's KKT numbers at a configuration: active bounds, multipliers, gradients of the distance.

A singular configuration z is a contact of the box center c +- t w (rprsym.distance.contacts) where
t = max_i |q_i(z) - c_i| / w_i is a local minimum on the surface; its active bounds are those within
ACTIVE_TOL of t, with signs s_i = sign(q_i - c_i), and its multipliers solve the stationarity

    sum_i lambda_i s_i grad q_i = mu grad S,   sum_i lambda_i w_i = 1

(least squares, in units of L: its residual means the same at every scale).  By the envelope theorem
dt/dc_i = -lambda_i s_i, dt/dw_i = -lambda_i t and dt/dg = sum_i lambda_i s_i dq_i/dg - mu dS/dg
(derivations/geometry_sensitivity.py).  One point at a time on the compiled scalar kernels
(rprsym.model.compiled_scalars; plain Python without numba).
"""

import math
import pathlib

import numpy as np

from ..core import jit
from ..model import compiled_scalars as cs
from ..model.robot import Robot
from .chebyshev import ACTIVE_TOL, check_center, check_config, check_weights

HERE = pathlib.Path(__file__).resolve()
SOURCES = cs.SOURCES + (HERE, HERE.parent / "chebyshev.py")  # compiled into `_point` (ACTIVE_TOL: a constant there)
compiled = jit.njit(SOURCES)


@compiled
def _point(cfg, center, weights, g, L, G):
    """kkt_point's numbers (see there), compiled where numba is."""
    rho1, theta1 = cfg[0], cfg[1]
    ca, sa = math.cos(cfg[2]), math.sin(cfg[2])
    legs = cs.slice_leg_lengths(rho1, theta1, ca, sa, g[0], g[1], g[2], g[3], g[4], g[5])
    jac = cs.slice_leg_lengths_jacobian(rho1, theta1, ca, sa, g[0], g[1], g[2], g[3], g[4], g[5])
    grad = cs.slice_function_gradient(rho1, theta1, ca, sa, g[0], g[1], g[2], g[3], g[4], g[5])
    q = np.array([rho1, legs[0], legs[1]])
    gaps = np.abs(q - center) / weights
    t = np.max(gaps)
    active = np.flatnonzero(gaps >= t * (1 - ACTIVE_TOL))
    signs = np.sign(q - center)[active]
    # the stationarity sum_i lambda_i s_i grad_z q_i = mu grad_z S and sum_i lambda_i w_i = 1, in SLSQP's
    # units (rho1 / L, theta1, alpha; q / L): its residual means the same at every scale
    units = np.array([1.0, 1.0 / L, 1.0 / L])
    dq = np.zeros((3, 3))
    dq[0, 0] = 1.0
    for j in range(3):
        dq[1, j], dq[2, j] = jac[j] * units[j], jac[3 + j] * units[j]
    ds = np.array([grad[0], grad[1], grad[2]]) * units
    scale = np.sqrt(np.sum(ds**2))
    scale = scale if scale > 0 else 1.0
    m = len(active)
    M = np.zeros((4, m + 1))
    for k in range(m):
        M[:3, k] = dq[active[k]] * signs[k]
        M[3, k] = weights[active[k]]
    M[:3, m] = -ds / scale
    rhs = np.zeros(4)
    rhs[3] = 1.0
    solution = np.linalg.lstsq(M, rhs, 4 * np.finfo(np.float64).eps)[0]
    lam = solution[:m]
    residual = np.sqrt(np.sum((M @ solution - rhs) ** 2))
    regular = residual <= 1e-6 and np.all(lam >= -1e-9)
    mu = solution[m] / scale
    dt = np.zeros(6)  # dt/d(kernel geometry): sum_i lambda_i s_i dq_i/dg - mu dS/dg (q_1 = rho1 does not move)
    geometry = cs.slice_leg_lengths_geometry_jacobian(rho1, theta1, ca, sa, g[0], g[1], g[2], g[3], g[4], g[5])
    dsg = cs.slice_function_geometry_gradient(rho1, theta1, ca, sa, g[0], g[1], g[2], g[3], g[4], g[5])
    for j in range(6):
        acc = 0.0
        for k in range(m):
            if active[k] > 0:
                acc += lam[k] * signs[k] * geometry[6 * (active[k] - 1) + j]
        dt[j] = acc - mu * dsg[j]
    return q, t, active, signs, lam, mu, regular, dt @ G


def kkt_point(robot, center, weights, cfg):
    """The KKT numbers of the configuration cfg as a contact of the box center +- t weights.

    Parameters
    ----------
    robot : rprsym.Robot or Manipulator
    center, weights : ndarray (3,)
        The joint vector c (length unit) and the weights w (> 0).
    cfg : ndarray (3,)
        A singular configuration (rho1, theta1, alpha): length unit, rad.

    Returns
    -------
    q : ndarray (3,)
        Its joint vector (length unit).
    t : float
        max_i |q_i - c_i| / w_i (length unit).
    active : ndarray of int
        The bounds within ACTIVE_TOL of t; signs: sign(q_i - c_i) on them.
    lam : ndarray
        Least-squares multipliers of the active bounds in the stationarity
        sum_i lambda_i s_i grad q_i = mu grad S, sum_i lambda_i w_i = 1 (units of L).
    mu : float
        The multiplier of S = 0, in S's own units.
    regular : bool
        The multipliers solve it (residual <= 1e-6) and are >= -1e-9: the gradients below mean something.
    geometry_gradient : ndarray (6,)
        dt/d(a2x, a3x, a3y, d1, d2, d3), sum_i lambda_i s_i dq_i/dg - mu dS/dg through geometry_jacobian.

    Compiled where numba is; the same steps in Python otherwise (rprsym.distance.contacts.contact_at).

    Examples
    --------
    The vertex contact of the cube at (20, 20, 20) of the paper's robot: its multipliers sum to 1
    (unit weights), all three > 0:

    >>> import numpy as np, rprsym
    >>> from rprsym.distance import kkt
    >>> robot = rprsym.Robot.paper()
    >>> cfg = np.array([14.579718823119727, 1.558115815384302, 0.6804406062719855])
    >>> q, t, active, signs, lam, mu, regular, _ = kkt.kkt_point(robot, np.full(3, 20.0), np.ones(3), cfg)
    >>> round(float(t), 6), active.tolist(), signs.tolist(), round(float(lam.sum()), 12), regular
    (5.420281, [0, 1, 2], [-1.0, 1.0, 1.0], 1.0, True)
    """
    robot = Robot.of(robot)
    center, weights, cfg = check_center(center, robot), check_weights(weights), check_config(cfg)
    L = float(robot.length_scale)
    g = cs.geometry(robot)
    G = np.ascontiguousarray(robot.kernels.geometry_jacobian(), dtype=float)
    q, t, active, signs, lam, mu, regular, geometry = _point(cfg, center, weights, g, L, G)
    return q, float(t), active, signs, lam, float(mu), bool(regular), geometry  # the same types without numba

