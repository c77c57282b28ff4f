"""The direct kinematics as one compiled loop (numba; the optional extra ``rprsym[fast]``).

`direct_kinematics_batch(..., backend="numba")` runs this instead of the NumPy pipeline of
rprsym.kinematics.direct: the same steps, one joint vector at a time, with the same constants
(passed in by direct).  P's coefficients are the robot's Fourier matrix times the monomials of
rho^2; its real roots come from rprsym.kinematics.compiled_roots (a derivative-sequence isolation
in place of the eigenvalue problem); then, as in direct: B1 = (X/D, Y/D) from the generated
kernels' scalar twins, or the intersection of circles 1 and 2 near D = 0; Newton on Eq. (1) with
A, a step kept only where it lowers the leg-length residual, a pose kept only where that residual
meets DK_TOLERANCE; duplicates merged; sorted by alpha; aspects from det(A).

Both back-ends return the same modes (tests/test_compiled_dk.py): the same counts and aspects,
poses equal to rounding, but within rounding of the singularity surface, where a double root may
come out as one mode or as two ~sqrt(rounding) L apart, and a pose is determined to that only.
Each chunk runs without the GIL (nogil), on the caller's threads.
"""

import math

import numpy as np

from ..core.errors import MissingExtraError
from ..kernels import (
    RHO_MONOMIALS,
    constraint_residuals_scalar,
    det_a_scalar,
    jacobian_a_scalar,
    leg_lengths_scalar,
    platform_position_scalar,
)
from .compiled_roots import DEGREE, compiled, compiled_nogil, numba, real_roots, wrap
from .trigpoly import half_angle_matrix


def available():
    """True when numba is installed (``pip install 'rprsym[fast]'``)."""
    return numba is not None


def require():
    """Raise MissingExtraError unless numba is installed."""
    if numba is None:
        raise MissingExtraError("backend 'numba' needs numba: pip install 'rprsym[fast]'")


def solve_chunk(robot, rho, dk_tolerance, touch, duplicate_rtol, max_modes):
    """All real assembly modes of joint vectors rho (n, 3): (poses (n, max_modes, 3), signs, count).

    The constants are rprsym.kinematics.direct's (passed in, so the two back-ends share them).
    """
    require()
    geometry = np.array(list(robot.manipulator.kernel_geometry.values()), dtype=float)
    exponents = RHO_MONOMIALS.astype(np.int64)
    return _solve(
        np.ascontiguousarray(rho, dtype=float), geometry, np.ascontiguousarray(robot.fourier_matrix), exponents,
        np.ascontiguousarray(half_angle_matrix(3)), float(robot.length_scale), dk_tolerance, touch, duplicate_rtol,
        max_modes,
    )


_position = compiled(platform_position_scalar)
_residuals = compiled(constraint_residuals_scalar)
_jacobian = compiled(jacobian_a_scalar)
_legs = compiled(leg_lengths_scalar)
_det_a = compiled(det_a_scalar)


@compiled
def _circle_fallback(g, alpha, ca, sa, r, tol, out, at):
    """Poses at alpha (ca, sa its cos and sin) from circles 1 and 2 (direct._circle_fallback); how many."""
    cx, cy = g[0] - g[3] * ca, -g[3] * sa
    dist = math.hypot(cx, cy)
    if dist == 0:
        return 0
    along = (r[0] ** 2 - r[1] ** 2 + dist**2) / (2 * dist)
    h2 = r[0] ** 2 - along**2
    if h2 < -tol**2:
        return 0
    h = math.sqrt(max(h2, 0.0))
    ux, uy = cx / dist, cy / dist
    for k, s in enumerate((1.0, -1.0)):
        out[at + k, 0] = along * ux + s * h * (-uy)
        out[at + k, 1] = along * uy + s * h * ux
        out[at + k, 2], out[at + k, 3], out[at + k, 4] = alpha, ca, sa
    return 2


@compiled
def _residual(g, x, y, ca, sa, r):
    """max_i |rho_i(pose) - r_i|, (ca, sa) = (cos, sin) alpha: the leg-length test of direct._newton_polish."""
    l1, l2, l3 = _legs(x, y, ca, sa, g[0], g[1], g[2], g[3], g[4], g[5])
    return max(abs(l1 - r[0]), abs(l2 - r[1]), abs(l3 - r[2]))


@compiled
def _newton_step(J, F):
    """-J^-1 F into F, by Gaussian elimination with partial pivoting (J, F overwritten)."""
    for col in range(3):
        pivot = col
        for row in range(col + 1, 3):
            if abs(J[row, col]) > abs(J[pivot, col]):
                pivot = row
        if pivot != col:
            for j in range(3):
                J[col, j], J[pivot, j] = J[pivot, j], J[col, j]
            F[col], F[pivot] = F[pivot], F[col]
        for row in range(col + 1, 3):
            factor = J[row, col] / J[col, col]
            for j in range(col, 3):
                J[row, j] -= factor * J[col, j]
            F[row] -= factor * F[col]
    for row in range(2, -1, -1):
        acc = -F[row]
        for j in range(row + 1, 3):
            acc -= J[row, j] * F[j]
        F[row] = acc / J[row, row]


@compiled
def _polish(g, q, r, tol, J, F):
    """direct._newton_polish for one pose q = (x, y, alpha, cos alpha, sin alpha), in place.

    Returns its residual.  J (3, 3) and F (3,) are scratch.  A step is kept only where it lowers
    the residual.
    """
    goal = 1e-5 * tol
    res = _residual(g, q[0], q[1], q[3], q[4], r)
    for _ in range(8):
        if res <= goal:
            break
        F[0], F[1], F[2] = _residuals(q[0], q[1], q[3], q[4], r[0], r[1], r[2], g[0], g[1], g[2], g[3], g[4], g[5])
        (J[0, 0], J[0, 1], J[0, 2], J[1, 0], J[1, 1], J[1, 2],
         J[2, 0], J[2, 1], J[2, 2]) = _jacobian(q[0], q[1], q[3], q[4], g[0], g[1], g[2], g[3], g[4], g[5])
        det = (J[0, 0] * (J[1, 1] * J[2, 2] - J[1, 2] * J[2, 1]) - J[0, 1] * (J[1, 0] * J[2, 2] - J[1, 2] * J[2, 0])
               + J[0, 2] * (J[1, 0] * J[2, 1] - J[1, 1] * J[2, 0]))
        if not abs(det) > 1e-300:
            break
        _newton_step(J, F)
        x, y, alpha = q[0] + F[0], q[1] + F[1], q[2] + F[2]
        ca, sa = math.cos(alpha), math.sin(alpha)
        trial = _residual(g, x, y, ca, sa, r)
        if not trial < res:
            break
        q[0], q[1], q[2], q[3], q[4], res = x, y, alpha, ca, sa, trial
    return res


@compiled
def _same(a, b, L, duplicate_rtol):
    """Two poses (x, y, alpha, ...) that are one assembly mode (direct._collect's test)."""
    gap = max(abs(a[0] - b[0]), abs(a[1] - b[1]), L * abs(wrap(abs(a[2] - b[2]))))
    return gap <= duplicate_rtol * L


@compiled
def _coefficients(r, M, exponents, c):
    """P's Fourier coefficients at the joint vector r into c (7,): M @ monomials of r^2 (Robot.dk_coefficients)."""
    for k in range(7):
        c[k] = 0.0
    for j in range(exponents.shape[0]):
        v = 1.0
        for i in range(3):
            for _ in range(exponents[j, i]):
                v *= r[i] * r[i]
        for k in range(7):
            c[k] += M[k, j] * v


@compiled
def _modes(g, r, alphas, roots, L, tol, duplicate_rtol, found, J, F, poses, signs):
    """Poses of the roots alphas (roots,), polished, sorted by alpha, merged: direct._collect.

    found (>= 2 roots, 5) is scratch: rows (x, y, alpha, cos alpha, sin alpha), one sine and cosine
    per alpha for every kernel of its pose.
    """
    kept = 0
    for j in range(roots):
        a = alphas[j]
        ca, sa = math.cos(a), math.sin(a)
        X, Y, D = _position(ca, sa, r[0], r[1], r[2], g[0], g[1], g[2], g[3], g[4], g[5])
        if abs(D) <= 1e-6 * L * L:  # X/D loses digits: intersect circles 1 and 2
            kept += _circle_fallback(g, a, ca, sa, r, tol, found, kept)
        else:
            found[kept, 0], found[kept, 1], found[kept, 2], found[kept, 3], found[kept, 4] = X / D, Y / D, a, ca, sa
            kept += 1
    good = 0
    for j in range(kept):
        if _polish(g, found[j], r, tol, J, F) <= tol:
            x, y, a, ca, sa = found[j, 0], found[j, 1], wrap(found[j, 2]), found[j, 3], found[j, 4]
            at = good  # insertion sort by alpha, stable
            while at > 0 and found[at - 1, 2] > a:
                found[at] = found[at - 1]
                at -= 1
            found[at, 0], found[at, 1], found[at, 2], found[at, 3], found[at, 4] = x, y, a, ca, sa
            good += 1
    count = 0
    max_modes = poses.shape[0]
    for j in range(good):
        duplicate = False  # the same mode as any earlier pose (direct._collect's rule)
        for i in range(j):
            duplicate = duplicate or _same(found[j], found[i], L, duplicate_rtol)
        if not duplicate and count < max_modes:
            x, y, a, ca, sa = found[j, 0], found[j, 1], found[j, 2], found[j, 3], found[j, 4]
            poses[count, 0], poses[count, 1], poses[count, 2] = x, y, a
            signs[count] = int(np.sign(_det_a(x, y, ca, sa, g[0], g[1], g[2], g[3], g[4], g[5])))
            count += 1
    return count


@compiled_nogil
def _solve(rho, g, M, exponents, T, L, dk_tolerance, touch, duplicate_rtol, max_modes):
    """All modes of rho (n, 3): poses (n, max_modes, 3), signs (n, max_modes), counts (n,)."""
    n = rho.shape[0]
    poses = np.full((n, max_modes, 3), np.nan)
    signs = np.zeros((n, max_modes), dtype=np.int64)
    counts = np.zeros(n, dtype=np.int64)
    c = np.empty(7)
    p = np.empty((DEGREE + 1, DEGREE + 1))
    scratch = np.empty((12, 2 * DEGREE + 2))
    alphas = np.empty(4 * DEGREE)
    found = np.empty((8 * DEGREE, 5))
    J = np.empty((3, 3))
    F = np.empty(3)
    for row in range(n):
        r = rho[row]
        _coefficients(r, M, exponents, c)
        roots = real_roots(c, p, T, scratch, touch, alphas)
        tol = dk_tolerance * max(L, r.max())
        counts[row] = _modes(g, r, alphas, roots, L, tol, duplicate_rtol, found, J, F, poses[row], signs[row])
    return poses, signs, counts
