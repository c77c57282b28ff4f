"""Real roots of the direct-kinematics polynomial P(alpha), one joint vector at a time, compiled.

The compiled direct kinematics (rprsym.kinematics.compiled) takes its roots from here, without an
eigenvalue problem.  In the half-angle chart t = tan((alpha - phi) / 2), rotated so that t =
infinity is where |P| is largest over 12 samples, (1 + t^2)^3 P = s(t) is a sextic whose leading
coefficient is that largest value (alpha = pi is an ordinary point).  Its real roots are isolated
by the derivative sequence: the roots of s^(k+1) split [-B, B] (B Fujiwara's bound of s, which
bounds the roots of every derivative too, Gauss-Lucas) into intervals where s^(k) is monotone, so
a sign change of s^(k) on one brackets exactly one root, found by safeguarded Newton (the
quadratic level in closed form).  For s itself the roots of s'' split too, as the real parts of
complex eigenvalues do in the NumPy path: two close critical points that the signs of s' miss
(near a triple root, a cusp) still have a point between them.  A split point where |P| is at
the `touch` level, between two intervals without a root, is a double-root candidate: the caller's
leg-length test decides.

Without numba the functions stay plain Python (never called: compiled.require stops first).
"""

import hashlib
import math
import os
import pathlib

import numpy as np

try:
    import numba
except ImportError:  # the extra is optional: the NumPy back-end needs none of this
    numba = None

SAMPLES = 12  # 4 n sample angles for psi, as trigpoly's critical points
DEGREE = 6  # the sextic s(t) of P, P of degree 3
EPS = float(np.finfo(float).eps)

# Every source compiled into the direct kinematics' loop.  numba's cache checks only the file of
# each function, so a cached caller would keep a changed callee's old code: the cache directory is
# keyed by all of them instead.
HERE = pathlib.Path(__file__).resolve().parent
SOURCES = (HERE / "compiled_roots.py", HERE / "compiled.py", HERE.parent / "_generated" / "pose.py",
           HERE.parent / "_generated" / "direct_kinematics.py")


def cache_dir():
    """numba's cache of the compiled loop: ~/.cache/rprsym/numba-<hash of SOURCES> (XDG_CACHE_HOME)."""
    digest = hashlib.sha256(b"".join(path.read_bytes() for path in SOURCES)).hexdigest()[:16]
    home = pathlib.Path(os.environ.get("XDG_CACHE_HOME") or pathlib.Path.home() / ".cache")
    return home / "rprsym" / f"numba-{digest}"


def _jit(**options):
    """numba.njit(cache=True), cached in cache_dir() (numba reads its CACHE_DIR as it decorates)."""
    if numba is None:  # plain Python functions, never called: compiled.require stops first
        return lambda function: function
    directory = str(cache_dir())

    def decorate(function):
        saved, numba.config.CACHE_DIR = numba.config.CACHE_DIR, directory
        try:
            return numba.njit(cache=True, error_model="numpy", **options)(function)
        finally:
            numba.config.CACHE_DIR = saved

    return decorate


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


@compiled
def _polynomial_root(p, n, lo, hi, v_lo, x, rtol):
    """The root of p (degree n) in [lo, hi], where p changes sign (p(lo) = v_lo), from x inside.

    Newton, with a bisection wherever a step would leave the bracket; stops where |p| is at
    rounding level (8 ulps of sum |p_i| |t|^i), as trigpoly's bracketed Newton does, or where the
    step is below rtol (1 + |t|).
    """
    for _ in range(100):
        v, dv, size = _horner(p, n, x)
        if abs(v) <= 8 * EPS * size:
            return x
        if (v < 0.0) == (v_lo < 0.0):
            lo, v_lo = x, v
        else:
            hi = x
        new = x - v / dv if dv != 0.0 else lo
        if not lo < new < hi:
            new = 0.5 * (lo + hi)
        if abs(new - x) <= rtol * (1.0 + abs(x)):
            return new
        x = new
    return x


@compiled
def _start(p, k, end, v, lo, hi):
    """A first guess in (lo, hi) for the root of p[k] in that bracket, from its end `end`.

    The root of the quadratic model v + p[k + 1](end) h + p[k + 2](end) h^2 / 2 on the bracket's
    side (at a critical point, p[k + 1](end) = 0), or the midpoint where the model has none there.
    """
    slope = _horner(p[k + 1], p.shape[0] - 2 - k, end)[0]
    curvature = _horner(p[k + 2], p.shape[0] - 3 - k, end)[0]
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
    """Roots of p[k] (degree 6 - k) in (-bound, bound), split by the sorted splits (count,).

    splits holds the roots of p[k + 1] (and maybe more), so p[k] is monotone between consecutive
    points and a sign change brackets exactly one root.  p[k] at -bound, the splits and bound goes
    into values (count + 2,).  The roots of the derivatives (k > 0) only
    split: p[k - 1] is flat at them, so an error e moves its values by O(e^2), and 1e-10 suffices.
    """
    n = p.shape[0] - 1 - k
    q = p[k]
    if n == 2:  # closed form, the stable one (no cancellation)
        disc = q[1] * q[1] - 4.0 * q[2] * q[0]
        if disc < 0.0:
            return 0
        h = -0.5 * (q[1] + math.copysign(math.sqrt(disc), q[1]))
        if h == 0.0:
            out[0] = 0.0
            return 1
        a, b = h / q[2], q[0] / h
        out[0], out[1] = min(a, b), max(a, b)
        return 2
    found = 0
    lo = -bound
    v_lo = _horner(q, n, lo)[0]
    values[0] = v_lo
    for j in range(count + 1):
        hi = splits[j] if j < count else bound
        v_hi = _horner(q, n, hi)[0]
        values[j + 1] = v_hi
        if v_lo == 0.0:
            out[found] = lo
            found += 1
        elif v_lo * v_hi < 0.0:
            # start from the end nearer the root (by |p|), never from +-bound
            if j == count or (j > 0 and abs(v_lo) < abs(v_hi)):
                x = _start(p, k, lo, v_lo, lo, hi) if j > 0 else 0.5 * (lo + hi)
            else:
                x = _start(p, k, hi, v_hi, lo, hi)
            out[found] = _polynomial_root(q, n, lo, hi, v_lo, x, 1e-15 if k == 0 else 1e-10)
            found += 1
        lo, v_lo = hi, v_hi
    return found


@compiled
def _merge(a, na, b, nb, out):
    """The sorted lists a (na,) and b (nb,) merged into out; its length."""
    i, j = 0, 0
    while i < na or j < nb:
        if j >= nb or (i < na and a[i] <= b[j]):
            out[i + j] = a[i]
            i += 1
        else:
            out[i + j] = b[j]
            j += 1
    return na + nb


@compiled
def _chart(c, p, T):
    """s(t) = (1 + t^2)^3 P(phi + 2 arctan t) into p[0] and its derivatives into p[1:]; phi.

    t = infinity is alpha = psi, the sample where |P| is largest: s's leading coefficient.
    """
    best, psi = -1.0, 0.0
    for i in range(SAMPLES):
        x = -math.pi + 2 * math.pi * i / SAMPLES
        c1, s1 = math.cos(x), math.sin(x)
        c2, s2 = c1 * c1 - s1 * s1, 2 * s1 * c1
        c3, s3 = c2 * c1 - s2 * s1, s2 * c1 + c2 * s1
        f = c[0] + c[1] * c1 + c[2] * s1 + c[3] * c2 + c[4] * s2 + c[5] * c3 + c[6] * s3
        if abs(f) > best:
            best, psi = abs(f), x
    phi = psi - math.pi
    for i in range(DEGREE + 1):
        p[0, i] = T[i, 0] * c[0]
    for k in range(1, 4):  # P rotated by phi, in the chart
        ck, sk = math.cos(k * phi), math.sin(k * phi)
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
    p (7, 7) and scratch (5, 14) are work space: no allocation per joint vector.
    """
    phi = _chart(c, p, T)
    lead = p[0, DEGREE]
    if lead == 0.0:  # P = 0 at 12 samples: P = 0, every alpha a candidate (the NumPy path's six)
        for i in range(DEGREE):
            alphas[i] = -math.pi + 2 * math.pi * i / DEGREE
        return DEGREE
    bound = 0.0  # Fujiwara's bound on the roots of s (and, by Gauss-Lucas, of its derivatives)
    for k in range(1, DEGREE + 1):
        bound = max(bound, (abs(p[0, DEGREE - k] / lead) * (0.5 if k == DEGREE else 1.0)) ** (1.0 / k))
    bound = 2.0 * bound * (1.0 + 1e-12) + 1e-300  # outward, past the rounding of the power
    below, level, inflections, splits, values = scratch[0], scratch[1], scratch[2], scratch[3], scratch[4]
    count = 0
    for k in range(DEGREE - 2, 0, -1):
        count = _real_roots(p, k, bound, below, count, level, values)
        below[:count] = level[:count]
        if k == 2:
            n_inflections = count
            inflections[:count] = level[:count]
    m = _merge(below, count, inflections, n_inflections, splits)  # critical and inflection points
    found = _real_roots(p, 0, bound, splits, m, level, values)
    for j in range(found):
        alphas[j] = wrap(phi + 2 * math.atan(level[j]))
    scale = 0.0
    for k in range(7):
        scale = max(scale, abs(c[k]))
    for j in range(m):  # a touching split point between two intervals without a root
        v, t = values[j + 1], splits[j]
        if values[j] * v > 0.0 and v * values[j + 2] > 0.0 and abs(v) <= touch * scale * (1 + t * t) ** 3:
            alphas[found] = wrap(phi + 2 * math.atan(t))
            found += 1
    return found
