"""A local contact by Newton on its KKT system, compiled with numba (the optional extra ``rprsym[fast]``).

The contact of rprsym.distance.contacts is a local minimum of

    min t  s.t.  S(z) = 0,  s_i (q_i(z) - c_i) <= t w_i  (i = 1, 2, 3),

z = (rho1, theta1, alpha) and q(z) = (rho1, rho2, rho3) by Eq. (6).  For the active bounds A and
their signs s, its KKT conditions are a square system in (z, t, lambda_A, mu):

    S(z) = 0,   s_i (q_i(z) - c_i) - t w_i = 0  (i in A),
    sum_A lambda_i s_i grad q_i(z) - mu grad S(z) = 0,   sum_A lambda_i w_i = 1,

which `newton_contact` solves by Newton from the seed, with the exact second derivatives
(slice_function_hessian, slice_leg_lengths_hessian), all three bounds active at first, in the units of SLSQP (rho1 / L, theta1, alpha;
q / L, S over its gradient's norm at the seed): the same steps for a robot in any unit.  A bound that
its solution violates joins A and a negative multiplier leaves it, up to MAX_CHANGES times; the
solution is kept only if it is a strict local minimum: every multiplier > 0, every other bound
slack, the Lagrangian's Hessian positive definite on the active constraints' tangent space (the
second-order sufficient condition); and only if it is clearly the seed's (every lambda_i w_i at least
MIN_MULTIPLIER, every coordinate within MAX_TRAVEL of the seed's: Newton is no descent, and may
otherwise reach a farther minimum than SLSQP's).  Otherwise the caller uses SLSQP; so this only ever replaces
SLSQP by a faster route to a contact of the same kind, checked the same way (contacts.contact_at).

Where numba is not installed, or RPRSYM_CONTACTS=slsqp, rprsym.distance.contacts uses SLSQP alone
(`enabled`).
"""

import contextlib
import math
import os
import pathlib

import numpy as np

from ..core import jit
from ..model import compiled_scalars as cs
from ..model.robot import Robot
from .chebyshev import check_center, check_config, check_weights

SOURCES = cs.SOURCES + (pathlib.Path(__file__).resolve(),)  # compiled into `_contact`
ENVIRONMENT = "RPRSYM_CONTACTS"
MAX_STEPS = 30  # Newton steps for one active set; quadratic convergence needs a handful
MAX_CHANGES = 4  # active-set changes
MAX_STEP = 0.1  # largest step of a coordinate (rho1 / L, rad, t / L): a longer one is shortened to it
CONVERGED = 1e-12  # |Newton step| in those units at which a solution is taken
RESIDUAL = 1e-11  # and its largest residual
CURVATURE = 1e-9  # smallest eigenvalue of the reduced Hessian, relative to its largest |entry| + 1
SLACK = 1e-9  # an inactive bound must hold with this margin (relative to t)
# Newton is not a descent: from a seed it may reach another local minimum than SLSQP's descent, a
# farther one, which an uncertified distance would then report.  It is kept only where the contact is
# clearly one (every multiplier lambda_i w_i >= MIN_MULTIPLIER, of a sum of 1) and near its seed (every
# coordinate within MAX_TRAVEL, in rho1 / L and rad).  Without them the uncertified exact distance
# differed from SLSQP's alone at 14 of 6000 random centers of two robots (the paper's, one in mm), by
# up to 0.7% of L; with them at none of 8000 others, nor of `benchmarks/run.py --only contacts`' 4000.
MIN_MULTIPLIER = 0.1
MAX_TRAVEL = 0.2
FLIPS = (0, 1, 2)  # the attempts' numbers of flipped signs (see _contact)
# newton_contact's outcomes
FOUND, DIVERGED, NOT_MINIMUM, CHANGES, FAR = 0, 1, 2, 3, 4

compiled = jit.njit(SOURCES)


@contextlib.contextmanager
def slsqp_unless_chosen():
    """The block with RPRSYM_CONTACTS=slsqp unless the environment already chooses (a non-empty value),
    restored after; processes started inside inherit it.  For results that must not depend on whether
    numba is installed, to their last printed digit (`rprsym reproduce`)."""
    previous = os.environ.get(ENVIRONMENT)
    chosen = bool((previous or "").strip())
    if not chosen:
        os.environ[ENVIRONMENT] = "slsqp"
    try:
        yield
    finally:
        if not chosen:
            if previous is None:
                os.environ.pop(ENVIRONMENT, None)
            else:
                os.environ[ENVIRONMENT] = previous


def enabled():
    """True where local contacts come from `newton_contact` first, by the environment variable
    RPRSYM_CONTACTS: unset or empty, where numba is installed; "newton", always (MissingExtraError
    without numba); "slsqp", never (SLSQP alone, as without numba).  InvalidValueError for any other
    value.  Where both reach the same contact it agrees to ~1e-13 L, not to the last float: a result
    built on many contacts may differ in its last printed digit."""
    return jit.chosen(ENVIRONMENT, "newton", "slsqp")


@compiled
def _model(u, g, L, scale, q, dq, hq, s):
    """At u = (rho1 / L, theta1, alpha): q (3,) = q / L; dq (3, 3) its gradients in u; hq (3, 3, 3) their
    Hessians; s (4 + 9,) = S / scale, its gradient and Hessian in u.  All in place."""
    rho1, theta1 = u[0] * L, u[1]
    ca, sa = math.cos(u[2]), math.sin(u[2])
    units = (L, 1.0, 1.0)
    legs = cs.slice_leg_lengths(rho1, theta1, ca, sa, g[0], g[1], g[2], g[3], g[4], g[5])
    jac = cs.slice_leg_lengths_jacobian(rho1, theta1, ca, sa, g[0], g[1], g[2], g[3], g[4], g[5])
    hes = cs.slice_leg_lengths_hessian(rho1, theta1, ca, sa, g[0], g[1], g[2], g[3], g[4], g[5])
    grad = cs.slice_function_gradient(rho1, theta1, ca, sa, g[0], g[1], g[2], g[3], g[4], g[5])
    hs = cs.slice_function_hessian(rho1, theta1, ca, sa, g[0], g[1], g[2], g[3], g[4], g[5])
    q[0] = u[0]
    q[1], q[2] = legs[0] / L, legs[1] / L
    s[0] = cs.slice_function(rho1, theta1, ca, sa, g[0], g[1], g[2], g[3], g[4], g[5]) / scale
    for i in range(3):
        dq[0, i] = 1.0 if i == 0 else 0.0
        s[1 + i] = grad[i] * units[i] / scale
        for k in range(2):
            dq[1 + k, i] = jac[3 * k + i] * units[i] / L
        for j in range(3):
            hq[0, i, j] = 0.0
            s[4 + 3 * i + j] = hs[3 * i + j] * units[i] * units[j] / scale
            for k in range(2):
                hq[1 + k, i, j] = hes[9 * k + 3 * i + j] * units[i] * units[j] / L


@compiled
def _solve(A, b, n):
    """Solve A[:n, :n] x = b[:n] in place (x into b) by Gaussian elimination with partial pivoting;
    False where a pivot vanishes (relative to the largest entry)."""
    big = 0.0
    for i in range(n):
        for j in range(n):
            big = max(big, abs(A[i, j]))
    if not big > 0.0:
        return False
    for col in range(n):
        pivot = col
        for row in range(col + 1, n):
            if abs(A[row, col]) > abs(A[pivot, col]):
                pivot = row
        if not abs(A[pivot, col]) > 1e-14 * big:
            return False
        if pivot != col:
            for j in range(n):
                A[col, j], A[pivot, j] = A[pivot, j], A[col, j]
            b[col], b[pivot] = b[pivot], b[col]
        for row in range(col + 1, n):
            factor = A[row, col] / A[col, col]
            for j in range(col, n):
                A[row, j] -= factor * A[col, j]
            b[row] -= factor * b[col]
    for row in range(n - 1, -1, -1):
        acc = b[row]
        for j in range(row + 1, n):
            acc -= A[row, j] * b[j]
        b[row] = acc / A[row, row]
    return True


@compiled
def _system(x, active, signs, m, c, w, q, dq, hq, s, F, A):
    """The KKT residual F and its Jacobian A at x = (u, t, lambda_A, mu) (m active bounds)."""
    n = 5 + m
    for i in range(n):
        F[i] = 0.0
        for j in range(n):
            A[i, j] = 0.0
    t, mu = x[3], x[4 + m]
    F[0] = s[0]
    for j in range(3):
        A[0, j] = s[1 + j]
    for k in range(m):
        i, sk = active[k], signs[k]
        F[1 + k] = sk * (q[i] - c[i]) - t * w[i]
        for j in range(3):
            A[1 + k, j] = sk * dq[i, j]
        A[1 + k, 3] = -w[i]
    for j in range(3):
        row = 1 + m + j
        acc = -mu * s[1 + j]
        for k in range(m):
            acc += x[4 + k] * signs[k] * dq[active[k], j]
            A[row, 4 + k] = signs[k] * dq[active[k], j]
        F[row] = acc
        for l in range(3):
            h = -mu * s[4 + 3 * j + l]
            for k in range(m):
                h += x[4 + k] * signs[k] * hq[active[k], j, l]
            A[row, l] = h
        A[row, 4 + m] = -s[1 + j]
    acc = -1.0
    for k in range(m):
        acc += x[4 + k] * w[active[k]]
        A[4 + m, 4 + k] = w[active[k]]
    F[4 + m] = acc


@compiled
def _multipliers(x, active, signs, m, w, dq, s):
    """Least-squares lambda_A and mu at x's configuration (the KKT rows linear in them), into x."""
    n = m + 1
    M = np.zeros((4, n))
    rhs = np.zeros(4)
    for j in range(3):
        for k in range(m):
            M[j, k] = signs[k] * dq[active[k], j]
        M[j, m] = -s[1 + j]
    for k in range(m):
        M[3, k] = w[active[k]]
    rhs[3] = 1.0
    N = M.T @ M
    b = M.T @ rhs
    if _solve(N, b, n):
        for k in range(n):
            x[4 + k] = b[k]


@compiled
def _newton(x, active, signs, m, c, w, g, L, scale, q, dq, hq, s, F, A, b):
    """Newton on the KKT system of the active set (in place on x); True where it converged."""
    n = 5 + m
    for _ in range(MAX_STEPS):
        _model(x[:3], g, L, scale, q, dq, hq, s)
        _system(x, active, signs, m, c, w, q, dq, hq, s, F, A)
        for i in range(n):
            b[i] = -F[i]
        if not _solve(A, b, n):
            return False
        longest = 0.0
        for i in range(4):
            longest = max(longest, abs(b[i]))
        shrink = MAX_STEP / longest if longest > MAX_STEP else 1.0
        for i in range(n):
            x[i] += shrink * b[i]
        if longest <= CONVERGED:
            _model(x[:3], g, L, scale, q, dq, hq, s)
            _system(x, active, signs, m, c, w, q, dq, hq, s, F, A)
            residual = 0.0
            for i in range(n):
                residual = max(residual, abs(F[i]))
            return residual <= RESIDUAL
        if not (np.isfinite(longest) and abs(x[0]) < 1e6):
            return False
    return False


@compiled
def _strict_minimum(x, active, signs, m, dq, hq, s):
    """The second-order sufficient condition: the Lagrangian's Hessian in (u, t) is positive definite
    on the tangent space of the active constraints (S and the m bounds; strict complementarity holds)."""
    C = np.zeros((1 + m, 4))
    W = np.zeros((4, 4))
    for j in range(3):
        C[0, j] = s[1 + j]
        for k in range(m):
            C[1 + k, j] = signs[k] * dq[active[k], j]
        for l in range(3):
            h = -x[4 + m] * s[4 + 3 * j + l]
            for k in range(m):
                h += x[4 + k] * signs[k] * hq[active[k], j, l]
            W[j, l] = h
    for k in range(m):
        C[1 + k, 3] = -1.0  # times w_i: only the span matters, and w_i > 0
    _, sv, vt = np.linalg.svd(C)
    rank = 0
    for v in sv:
        if v > 1e-10 * sv[0]:
            rank += 1
    if rank < 1 + m:
        return False  # the active constraints' gradients are dependent: degenerate
    if rank == 4:
        return True  # a vertex: no tangent direction
    Z = vt[rank:].T.copy()
    R = Z.T @ W @ Z
    big = 0.0
    for i in range(R.shape[0]):
        for j in range(R.shape[1]):
            big = max(big, abs(R[i, j]))
    return np.linalg.eigvalsh(R)[0] > CURVATURE * (big + 1.0)


@compiled
def _contact(u0, c, w, g, L, scale):
    """The compiled search (see newton_contact): (outcome, u, t).  All three bounds start active: a
    vertex's Newton converges from farther than a face's or an edge's, and a bound that is not active
    at the solution leaves with its negative multiplier.  Their signs: the seed's sides of the center,
    else with the nearest one or two flipped (a seed near the plane q_i = c_i may lie across it from
    the contact)."""
    q = np.zeros(3)
    _model(u0, g, L, scale, q, np.zeros((3, 3)), np.zeros((3, 3, 3)), np.zeros(13))
    order = np.argsort(np.abs(q - c) / w)
    signs0 = np.where(q >= c, 1.0, -1.0)
    outcome, u, t = DIVERGED, u0.copy(), 0.0
    for flips in range(len(FLIPS)):
        signs = signs0.copy()
        for k in range(FLIPS[flips]):
            signs[order[k]] = -signs[order[k]]
        outcome, u, t = _attempt(u0, c, w, g, L, scale, signs)
        if outcome == FOUND:
            break
    return outcome, u, t


@compiled
def _attempt(u0, c, w, g, L, scale, signs0):
    """One search of _contact from the signs signs0 of the three bounds: (outcome, u, t)."""
    q, dq, hq, s = np.zeros(3), np.zeros((3, 3)), np.zeros((3, 3, 3)), np.zeros(13)
    F, A, b = np.zeros(8), np.zeros((8, 8)), np.zeros(8)
    x = np.zeros(8)
    active, signs = np.arange(3), signs0.copy()
    m = 3
    x[:3] = u0
    _model(x[:3], g, L, scale, q, dq, hq, s)
    t = 0.0
    for i in range(3):
        t = max(t, abs(q[i] - c[i]) / w[i])
    x[3] = t
    _multipliers(x, active, signs, m, w, dq, s)
    for _ in range(MAX_CHANGES + 1):
        if m == 0:
            return DIVERGED, x[:3].copy(), x[3]
        if not _newton(x, active, signs, m, c, w, g, L, scale, q, dq, hq, s, F, A, b):
            return DIVERGED, x[:3].copy(), x[3]
        t = x[3]
        worst, at = 0.0, -1  # the most negative multiplier: it leaves
        for k in range(m):
            if x[4 + k] < worst:
                worst, at = x[4 + k], k
        if at >= 0:
            for k in range(at, m - 1):
                active[k], signs[k], x[4 + k] = active[k + 1], signs[k + 1], x[5 + k]
            m -= 1
            _multipliers(x, active, signs, m, w, dq, s)
            continue
        worst, at = 0.0, -1  # the most violated other bound: it joins
        for i in range(3):
            member = False
            for k in range(m):
                member = member or active[k] == i
            excess = abs(q[i] - c[i]) / w[i] - t
            if not member and excess > -SLACK * t and excess > worst - SLACK * t:
                worst, at = excess, i
        if at >= 0:
            active[m], signs[m] = at, 1.0 if q[at] >= c[at] else -1.0
            m += 1
            _multipliers(x, active, signs, m, w, dq, s)
            continue
        if not t > 0.0:
            return NOT_MINIMUM, x[:3].copy(), t
        for k in range(m):
            if not x[4 + k] * w[active[k]] >= MIN_MULTIPLIER:
                return NOT_MINIMUM, x[:3].copy(), t
        for i in range(3):
            step = x[i] - u0[i] if i == 0 else (x[i] - u0[i] + math.pi) % (2 * math.pi) - math.pi
            if not abs(step) <= MAX_TRAVEL:
                return FAR, x[:3].copy(), t
        if not _strict_minimum(x, active, signs, m, dq, hq, s):
            return NOT_MINIMUM, x[:3].copy(), t
        return FOUND, x[:3].copy(), t
    return CHANGES, x[:3].copy(), x[3]


def newton_contact(robot, center, weights, config):
    """The contact near a seed by Newton on its KKT system, or None (then SLSQP: see the module).

    Parameters
    ----------
    robot : rprsym.Robot or Manipulator
    center : ndarray (3,)
        The joint vector c (length unit).
    weights : ndarray (3,)
        The weights w (> 0).
    config : ndarray (3,)
        The seed (rho1, theta1, alpha): length unit, rad.

    Returns
    -------
    ndarray (3,) or None
        The strict local minimum's configuration (rho1, theta1, alpha), where Newton reached one, moved
        onto S = 0 at its rho1 (Robot.project).

    Examples
    --------
    Example 1's center Q0 = (35, 25, 45) of the paper's robot, from a seed near its vertex contact: the
    cube of half-width 5.234 (SLSQP's contact, the same point):

    >>> import numpy as np, rprsym
    >>> from rprsym.distance import kkt_newton
    >>> robot = rprsym.Robot.paper()
    >>> cfg = kkt_newton.newton_contact(robot, np.array([35.0, 25, 45]), np.ones(3), np.array([30.3, -0.24, 0.1]))
    >>> [round(float(v), 3) for v in robot.joints_of(cfg)]
    [29.766, 30.234, 39.766]
    """
    robot = Robot.of(robot)
    center, weights = check_center(center, robot), check_weights(weights)
    config = check_config(config, "seed configuration (rho1, theta1, alpha)")
    L = float(robot.length_scale)
    g = cs.geometry(robot)
    c = center / L
    units = np.array([L, 1.0, 1.0])
    scale = float(np.linalg.norm(robot.kernels.slice_function_gradient(*config) * units)) or 1.0
    u0 = np.array([config[0] / L, config[1], config[2]])
    outcome, u, _ = _contact(u0, c, np.asarray(weights, dtype=float), g, L, scale)
    if outcome != FOUND:
        return None
    theta1, alpha = cs.project(u[0] * L, u[1], u[2], g)  # exactly onto S = 0, as SLSQP's contacts land
    return np.array([u[0] * L, theta1, alpha])
