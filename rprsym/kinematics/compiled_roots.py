"""Real roots of the direct-kinematics polynomial P(alpha), one joint vector at a time, compiled.

The compiled direct kinematics (rprsym.kinematics.compiled) takes its roots from here, without an
eigenvalue problem.  In the half-angle chart t = tan((alpha - phi) / 2), rotated so that t =
infinity is where |P| is largest over 12 samples, (1 + t^2)^3 P = s(t) is a sextic whose leading
coefficient is that largest value (alpha = pi is an ordinary point).  Its real roots are isolated
by the derivative sequence: the roots of s^(k+1) split [-B, B] (B Cauchy's bound of s, which
bounds the roots of every derivative too, Gauss-Lucas) into intervals where s^(k) is monotone, so
a sign change of s^(k) on one brackets exactly one root, found by safeguarded Newton (the
quadratic level in closed form).  For s itself the roots of s'' split too, as the real parts of
complex eigenvalues do in the NumPy path: two close critical points that the signs of s' miss
(near a triple root, a cusp) still have a point between them.  A split point where |P| is at
the `touch` level, between two intervals without a root, is a double-root candidate: the caller's
leg-length test decides.

Without numba the functions stay plain Python (never called: compiled.require stops first).
"""

import math
import pathlib

import numpy as np

from ..core import jit

numba = jit.load()  # None without the extra: the functions below stay plain Python

SAMPLES = 12  # 4 n sample angles for psi, as trigpoly's critical points
DEGREE = 6  # the sextic s(t) of P, P of degree 3
EPS = float(np.finfo(float).eps)
SPLIT_RTOL = 1e-10  # relative accuracy of the roots of s's derivatives (see _real_roots)


def _harmonics():
    """(1, cos x, sin x, cos 2x, sin 2x, cos 3x, sin 3x) at the samples x = -pi + 2 pi i / SAMPLES."""
    x = -np.pi + 2 * np.pi * np.arange(SAMPLES) / SAMPLES
    table = np.column_stack([np.ones(SAMPLES)] + [f(k * x) for k in (1, 2, 3) for f in (np.cos, np.sin)])
    table.setflags(write=False)  # numba compiles a global array in as a constant
    return table


HARMONICS = _harmonics()

# Every source compiled into the direct kinematics' loop.  numba's cache checks only the file of
# each function, so a cached caller would keep a changed callee's old code: the cache directory is
# keyed by all of them instead.
HERE = pathlib.Path(__file__).resolve().parent
SOURCES = (HERE / "compiled_roots.py", HERE / "compiled.py", HERE.parent / "_generated" / "pose.py",
           HERE.parent / "_generated" / "direct_kinematics.py")


def cache_dir():
    """numba's cache of the compiled loop: ~/.cache/rprsym/numba-<hash of SOURCES> (XDG_CACHE_HOME)."""
    return jit.cache_dir(SOURCES)


def _jit(**options):
    """numba.njit, cached in cache_dir(); plain Python functions without numba (never called:
    compiled.require stops first)."""
    return jit.njit(SOURCES, **options)


compiled = _jit()
inlined = _jit(inline="always")
compiled_nogil = _jit(nogil=True)


@compiled
def wrap(x):
    """An angle (rad) shifted by a multiple of 2 pi into [-pi, pi) (rprsym.core.angles.wrap)."""
    return ((x + math.pi) % (2 * math.pi)) - math.pi


@inlined
def _horner(p, n, t):
    """p(t), p'(t) and sum |p_i| |t|^i (the scale of p's rounding at t), p ascending of degree n."""
    v, dv, size = p[n], 0.0, abs(p[n])
    for i in range(n - 1, -1, -1):
        dv = dv * t + v
        v = v * t + p[i]
        size = size * abs(t) + abs(p[i])
    return v, dv, size


@inlined
def _polynomial_root(p, n, lo, hi, v_lo, x, exact):
    """The root of p (degree n) in [lo, hi], where p changes sign (p(lo) = v_lo), from x inside.

    Newton, with a bisection wherever a step would leave the bracket.  exact (the roots of s
    itself): stops where |p| is at rounding level (8 ulps of sum |p_i| |t|^i), as trigpoly's
    bracketed Newton does, or at a step below 1e-15 (1 + |t|).  Otherwise (a derivative's roots,
    which only split): at an error of SPLIT_RTOL (1 + |t|), estimated from the last two Newton
    steps d1, d2 as d2^3 / d1^2 (quadratic convergence), which saves the confirming evaluation.
    Returns the root and p' at the last point evaluated (the next level's curvature there).
    """
    previous = 0.0  # the last Newton step; 0 before one (no estimate yet)
    dv = 0.0
    for _ in range(100):
        v, dv, size = _horner(p, n, x)
        if exact and abs(v) <= 8 * EPS * size:
            return x, dv
        if (v < 0.0) == (v_lo < 0.0):
            lo, v_lo = x, v
        else:
            hi = x
        new = x - v / dv if dv != 0.0 else lo
        newton = lo < new < hi
        if not newton:
            new = 0.5 * (lo + hi)
        step, scale = abs(new - x), 1.0 + abs(x)
        if exact:
            if step <= 1e-15 * scale:
                return new, dv
        elif step <= SPLIT_RTOL * scale or (newton and step**3 <= SPLIT_RTOL * scale * previous**2):
            return new, dv
        previous = step if newton else 0.0
        x = new
    return x, dv


@inlined
def _start(end, v, slope, curvature, lo, hi):
    """A first guess in (lo, hi) for the root of a polynomial in that bracket, from its end `end`.

    The root of the quadratic model v + slope h + curvature h^2 / 2 (the polynomial and its first
    two derivatives at `end`) on the bracket's side, or the midpoint where it has none there.
    """
    side = 1.0 if end == lo else -1.0
    a, b = 0.5 * curvature, side * slope  # v + b h + a h^2 = 0 for h > 0, x = end + side h
    disc = b * b - 4.0 * a * v
    if disc >= 0.0 and (a != 0.0 or b != 0.0):
        q = -0.5 * (b + math.copysign(math.sqrt(disc), b))
        for h in (q / a if a != 0.0 else math.inf, v / q if q != 0.0 else math.inf):
            x = end + side * h
            if h > 0.0 and lo < x < hi:
                return x
    return 0.5 * (lo + hi)


@compiled
def _real_roots(p, k, bound, splits, count, out, values):
    """Roots of p[k] (degree 6 - k) in (-bound, bound), split by the sorted splits[0] (count,).

    splits[0] holds the roots of p[k + 1] (and maybe more), so p[k] is monotone between
    consecutive points and a sign change brackets exactly one root; splits[1] and splits[2] hold
    p[k + 1] and p[k + 2] there (each root starts from the quadratic model at its bracket's end
    nearer by |p[k]|).  Writes the roots into out[0] and p[k + 1] at them into out[1] (for the
    next level), and p[k] at -bound, the splits and bound into values (count + 2,); at +-bound
    only its sign is needed, the leading term's (no root beyond the bound).  The roots of the
    derivatives (k > 0) only split: p[k - 1] is flat at them, so an error e moves its values by
    O(e^2): SPLIT_RTOL.
    """
    n = p.shape[0] - 1 - k
    q = p[k]
    if n == 2:  # closed form, the stable one (no cancellation)
        disc = q[1] * q[1] - 4.0 * q[2] * q[0]
        if disc < 0.0:
            return 0
        h = -0.5 * (q[1] + math.copysign(math.sqrt(disc), q[1]))
        if h == 0.0:
            out[0, 0], out[1, 0] = 0.0, q[1]
            return 1
        a, b = h / q[2], q[0] / h
        out[0, 0], out[0, 1] = min(a, b), max(a, b)
        for i in range(2):
            out[1, i] = 2 * q[2] * out[0, i] + q[1]
        return 2
    found = 0
    lo = -bound
    v_lo = q[n] if n % 2 == 0 else -q[n]
    values[0] = v_lo
    for j in range(count + 1):
        hi = splits[0, j] if j < count else bound
        v_hi = _horner(q, n, hi)[0] if j < count else q[n]
        values[j + 1] = v_hi
        if v_lo == 0.0:
            out[0, found], out[1, found] = lo, splits[1, j - 1]
            found += 1
        elif v_lo * v_hi < 0.0:
            if j == count or (j > 0 and abs(v_lo) < abs(v_hi)):  # never from +-bound
                x = _start(lo, v_lo, splits[1, j - 1], splits[2, j - 1], lo, hi) if j > 0 else 0.5 * (lo + hi)
            else:
                x = _start(hi, v_hi, splits[1, j], splits[2, j], lo, hi)
            out[0, found], out[1, found] = _polynomial_root(q, n, lo, hi, v_lo, x, k == 0)
            found += 1
        lo, v_lo = hi, v_hi
    return found


@compiled
def _merge(a, na, b, nb, out):
    """The columns of a (3, na) and b (3, nb), sorted by their first rows, merged into out; how many."""
    i, j = 0, 0
    while i < na or j < nb:
        take_a = j >= nb or (i < na and a[0, i] <= b[0, j])
        for row in range(3):
            out[row, i + j] = a[row, i] if take_a else b[row, j]
        if take_a:
            i += 1
        else:
            j += 1
    return na + nb


@compiled
def _chart(c, p, T):
    """s(t) = (1 + t^2)^3 P(phi + 2 arctan t) into p[0] and its derivatives into p[1:]; phi.

    t = infinity is alpha = psi, the sample where |P| is largest: s's leading coefficient.
    """
    best, sample = -1.0, 0
    for i in range(SAMPLES):
        f = 0.0
        for j in range(7):
            f += c[j] * HARMONICS[i, j]
        if abs(f) > best:
            best, sample = abs(f), i
    phi = -math.pi + 2 * math.pi * sample / SAMPLES - math.pi
    for i in range(DEGREE + 1):
        p[0, i] = T[i, 0] * c[0]
    for k in range(1, 4):  # P rotated by phi, in the chart; cos k phi = (-1)^k cos k psi
        sign = -1.0 if k % 2 else 1.0
        ck, sk = sign * HARMONICS[sample, 2 * k - 1], sign * HARMONICS[sample, 2 * k]
        a, b = c[2 * k - 1], c[2 * k]
        ra, rb = a * ck + b * sk, b * ck - a * sk
        for i in range(DEGREE + 1):
            p[0, i] += T[i, 2 * k - 1] * ra + T[i, 2 * k] * rb
    for k in range(1, DEGREE):
        for i in range(DEGREE - k + 1):
            p[k, i] = (i + 1) * p[k - 1, i + 1]
    return phi


@compiled
def real_roots(c, p, T, scratch, touch, alphas):
    """The real roots of P (c (7,), Fourier coefficients) and its touching critical points.

    Writes their angles (rad, in [-pi, pi), unsorted) into alphas (>= 24,); returns how many.
    p (7, 7) and scratch (12, 14) are work space: no allocation per joint vector.
    """
    phi = _chart(c, p, T)
    lead = p[0, DEGREE]
    if lead == 0.0:  # P = 0 at 12 samples: P = 0, every alpha a candidate (the NumPy path's six)
        for i in range(DEGREE):
            alphas[i] = -math.pi + 2 * math.pi * i / DEGREE
        return DEGREE
    bound = 0.0  # Cauchy's bound on the roots of s (and, by Gauss-Lucas, of its derivatives)
    for i in range(DEGREE):
        bound = max(bound, abs(p[0, i] / lead))
    bound = (1.0 + bound) * (1.0 + 1e-12)  # outward, past the rounding of the quotients
    # scratch[0:3]: the splits of the current level (points, p[k + 1], p[k + 2] there);
    # scratch[3:5]: the roots found (points, p[k + 1] there); scratch[5:8] the inflection points
    # of s; scratch[8:11] the splits of s itself; scratch[11] its values there
    splits, level, inflections, merged, values = scratch[0:3], scratch[3:5], scratch[5:8], scratch[8:11], scratch[11]
    count = 0
    for k in range(DEGREE - 2, 0, -1):
        count = _real_roots(p, k, bound, splits, count, level, values)
        for j in range(count):  # the next level's splits: p[k] = 0 there, p[k + 1] from Newton
            splits[0, j], splits[1, j], splits[2, j] = level[0, j], 0.0, level[1, j]
        if k == 2:
            n_inflections = count
            for j in range(count):  # s'' = 0 there: the model's slope is s'
                t = level[0, j]
                inflections[0, j], inflections[1, j], inflections[2, j] = t, _horner(p[1], DEGREE - 1, t)[0], 0.0
    m = _merge(splits, count, inflections, n_inflections, merged)  # critical and inflection points
    found = _real_roots(p, 0, bound, merged, m, level, values)
    for j in range(found):
        alphas[j] = wrap(phi + 2 * math.atan(level[0, j]))
    scale = 0.0
    for k in range(7):
        scale = max(scale, abs(c[k]))
    for j in range(m):  # a touching split point between two intervals without a root
        v, t = values[j + 1], merged[0, j]
        if values[j] * v > 0.0 and v * values[j + 2] > 0.0 and abs(v) <= touch * scale * (1 + t * t) ** 3:
            alphas[found] = wrap(phi + 2 * math.atan(t))
            found += 1
    return found
