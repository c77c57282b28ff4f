"""Real roots of real trigonometric polynomials, f(x) = a0 + sum_{k=1}^{n} a_k cos kx + b_k sin kx.

Coefficients are arrays (..., 2n + 1) laid out (a0, a1, b1, ..., a_n, b_n).

`real_roots_batch` solves many polynomials of small degree at once (the DK
polynomial, n = 3; a slice's alpha polynomial, n = 2).  The critical points of f are the eigenvalues
  of the companion matrix of f' written in the half-angle chart t = tan((x - psi +
  pi)/2), psi the sample angle where |f'| is largest, so no critical point sits at
  the chart's infinity; between consecutive critical points f is monotone, so a sign
  change brackets exactly one root (safeguarded Newton); a critical point where |f|
  is at rounding level is a double root.  Extra partition points (real parts of
  complex eigenvalues) are harmless.
"""

import functools

import numpy as np

from ..core.angles import wrap

# |f| at a critical point below this fraction of the coefficient size is a double root.
DOUBLE_ROOT_RTOL = 1e-12


def degree(coefficients):
    return (np.shape(coefficients)[-1] - 1) // 2


def harmonics(n, x):
    """cos(kx), sin(kx) for k = 1..n, from one cos and one sin (angle-addition recurrence)."""
    c1, s1 = np.cos(x), np.sin(x)
    out = [(c1, s1)]
    for _ in range(n - 1):
        c, s = out[-1]
        out.append((c * c1 - s * s1, s * c1 + c * s1))
    return out


def combine(c, h, order):
    """The order-th derivative of f from its coefficients and harmonics(n, x).

    d^j/dx^j [a cos kx + b sin kx] = k^j [a cos(kx + j pi/2) + b sin(kx + j pi/2)].
    Lets a caller evaluate several polynomials (or orders) at the same x for one cos/sin.
    """
    out = c[..., 0] * (order == 0)
    turn = order % 4
    for k, (ck, sk) in enumerate(h, start=1):
        # cos(kx + j pi/2), sin(kx + j pi/2): only the pair used is formed (each is an array op)
        cos_j = ck if turn == 0 else -sk if turn == 1 else -ck if turn == 2 else sk
        sin_j = sk if turn == 0 else ck if turn == 1 else -sk if turn == 2 else -ck
        out = out + k**order * (c[..., 2 * k - 1] * cos_j + c[..., 2 * k] * sin_j)
    return out


def evaluate(coefficients, x, order=0):
    """The `order`-th derivative of f at x (broadcasting coefficients (..., 2n+1) against x)."""
    c = np.asarray(coefficients, dtype=float)
    x = np.asarray(x, dtype=float)
    return combine(c, harmonics(degree(c), x), order) + np.zeros(np.broadcast_shapes(c.shape[:-1], x.shape))


def value_and_slope(coefficients, x):
    """f(x) and f'(x), sharing the harmonics."""
    c = np.asarray(coefficients, dtype=float)
    h = harmonics(degree(c), np.asarray(x, dtype=float))
    return combine(c, h, 0), combine(c, h, 1)


def derivative(coefficients):
    """Coefficients of f'."""
    c = np.asarray(coefficients, dtype=float)
    out = np.zeros_like(c)
    for k in range(1, degree(c) + 1):
        out[..., 2 * k - 1] = k * c[..., 2 * k]
        out[..., 2 * k] = -k * c[..., 2 * k - 1]
    return out


def rotate(coefficients, phi):
    """Coefficients of g(x) = f(x + phi); phi broadcasts against the leading axes."""
    c = np.asarray(coefficients, dtype=float)
    phi = np.asarray(phi, dtype=float)
    out = c.copy()
    for k in range(1, degree(c) + 1):
        ck, sk = np.cos(k * phi), np.sin(k * phi)
        a, b = c[..., 2 * k - 1], c[..., 2 * k]
        out[..., 2 * k - 1] = a * ck + b * sk
        out[..., 2 * k] = b * ck - a * sk
    return out


@functools.lru_cache(maxsize=8)
def half_angle_matrix(n):
    """(2n+1) x (2n+1) integer matrix T: (1 + t^2)^n f(2 arctan t) = sum_j (T @ c)_j t^j.

    With cos x = (1 - t^2)/(1 + t^2), sin x = 2t/(1 + t^2): cos kx and sin kx are the
    real and imaginary parts of ((1 + i t)/(1 - i t))^k, so (1 + t^2)^n times them is
    Re/Im of (1 + i t)^(2k) (1 + t^2)^(n - k), exact in floating point for small n.
    """
    P = np.polynomial.polynomial
    cols = [P.polypow([1.0, 0.0, 1.0], n)]
    for k in range(1, n + 1):
        z = P.polymul(P.polypow([1.0, 1j], 2 * k), P.polypow([1.0, 0.0, 1.0], n - k))
        cols += [z.real, z.imag]
    T = np.zeros((2 * n + 1, 2 * n + 1))
    for j, col in enumerate(cols):
        T[: len(col), j] = col
    T.setflags(write=False)
    return T


def half_angle_polynomial(coefficients, phi=0.0):
    """Polynomial S(t), ascending, with (1 + t^2)^n f(phi + 2 arctan t) = S(t)."""
    c = np.asarray(coefficients, dtype=float)
    return np.einsum("...j,kj->...k", rotate(c, phi), half_angle_matrix(degree(c)))  # no BLAS: see Robot.dk_coefficients


def _critical_points(coefficients):
    """(m, 2n) angles in [-pi, pi), sorted, including every real critical point of each row."""
    n = degree(coefficients)
    d = derivative(coefficients)
    samples = np.linspace(-np.pi, np.pi, 4 * n, endpoint=False)
    psi = samples[np.argmax(np.abs(evaluate(d[:, None, :], samples[None, :])), axis=1)]
    phi = psi - np.pi  # t = infinity <=> x = psi, where |f'| is largest
    poly = half_angle_polynomial(d, phi)
    lead = poly[:, -1:]
    flat = lead[:, 0] == 0  # f' = 0: f constant
    companion = np.zeros((len(poly), 2 * n, 2 * n))
    companion[:, 0, :] = -poly[:, -2::-1] / np.where(flat[:, None], 1.0, lead)
    companion[:, np.arange(1, 2 * n), np.arange(2 * n - 1)] = 1.0
    angles = phi[:, None] + 2 * np.arctan(np.linalg.eigvals(companion).real)
    angles[flat] = np.linspace(-np.pi, np.pi, 2 * n, endpoint=False)
    return np.sort(wrap(angles), axis=1)


def _bracketed(coefficients, left, right):
    """The root of row i in [left_i, right_i] (f changes sign there), by safeguarded Newton.

    A row is done when its Newton step is below 1e-14 rad or |f| is at rounding level
    (8 ulps of its coefficient scale), where further steps only chase noise.
    """
    f_left = evaluate(coefficients, left)
    f_right = evaluate(coefficients, right)
    noise = 8 * np.finfo(float).eps * coefficient_scale(coefficients)
    x = left - f_left * (right - left) / (f_right - f_left)  # regula falsi start
    active = np.arange(len(x))
    for _ in range(60):
        if active.size == 0:
            break
        c, xa, la, ra, fla = coefficients[active], x[active], left[active], right[active], f_left[active]
        f, df = value_and_slope(c, xa)
        same = np.sign(f) == np.sign(fla)
        la, fla = np.where(same, xa, la), np.where(same, f, fla)
        ra = np.where(same, ra, xa)
        with np.errstate(divide="ignore", invalid="ignore"):
            newton = xa - f / df
        inside = (newton > la) & (newton < ra)
        at_noise = np.abs(f) <= noise[active]  # xa is as good as rounding allows
        new = np.where(at_noise, xa, np.where(inside, newton, 0.5 * (la + ra)))
        x[active], left[active], right[active], f_left[active] = new, la, ra, fla
        active = active[~(at_noise | (np.abs(new - xa) <= 1e-14 * (1 + np.abs(xa))))]
    return x


def real_roots_batch(coefficients, touch=DOUBLE_ROOT_RTOL):
    """All real roots of each row of coefficients (m, 2n+1).

    A critical point where |f| <= touch x (largest coefficient) is returned as a
    (double) root; callers with a better test of a root (the DK's leg-length residual)
    pass a looser `touch` and filter.  Returns (row, x): row indices and roots in
    [-pi, pi] (unsorted; a double root may appear twice, once from each adjacent
    bracket or as a touching critical point: callers merge duplicates at their own
    tolerance).
    """
    c = np.asarray(coefficients, dtype=float)
    if len(c) == 0:
        return np.zeros(0, dtype=int), np.zeros(0)
    crit = _critical_points(c)
    right = np.concatenate([crit[:, 1:], crit[:, :1] + 2 * np.pi], axis=1)
    scale = np.max(np.abs(c), axis=1, keepdims=True)
    f_crit = evaluate(c[:, None, :], crit)
    f_right = np.concatenate([f_crit[:, 1:], f_crit[:, :1]], axis=1)
    change = f_crit * f_right < 0  # arc from critical point j to j + 1 holds one root
    row_b, col_b = np.nonzero(change)
    roots = _bracketed(c[row_b], crit[row_b, col_b], right[row_b, col_b])
    # A critical point between two sign changes sits between two close simple roots.
    isolated = ~change & ~np.roll(change, 1, axis=1)
    row_t, col_t = np.nonzero((np.abs(f_crit) <= touch * scale) & isolated)
    x = np.concatenate([roots, crit[row_t, col_t]])
    return np.concatenate([row_b, row_t]), wrap(x)


def coefficient_scale(coefficients):
    """sum |coefficients| along the last axis: bounds max |f|, the scale of relative residuals."""
    return np.sum(np.abs(coefficients), axis=-1)


__all__ = [
    "DOUBLE_ROOT_RTOL",
    "coefficient_scale",
    "combine",
    "degree",
    "derivative",
    "evaluate",
    "value_and_slope",
    "half_angle_matrix",
    "half_angle_polynomial",
    "harmonics",
    "real_roots_batch",
    "rotate",
]
