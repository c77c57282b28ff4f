"""Real roots of the direct-kinematics polynomial P(alpha), one joint vector at a time, compiled.

The compiled direct kinematics (rprsym.kinematics.compiled) takes its roots from here.  The
steps are trigpoly.real_roots_batch's, with one difference: the critical points of P are not
eigenvalues.  In the half-angle chart t = tan((alpha - phi) / 2) rotated so that t = infinity is
where |P'| is largest (over 12 samples), P' is a sextic p(t) with a leading coefficient that is
not small; its real roots are isolated by the derivative sequence: the roots of p^(k+1) split
[-B, B] (B Fujiwara's bound of p, which bounds the roots of every derivative too, Gauss-Lucas)
into intervals where p^(k) is monotone, and a sign change of p^(k) on one brackets exactly one
root, found by safeguarded Newton (the quadratic level in closed form).  The roots of p' join the
partition too (as the real parts of complex eigenvalues do in the NumPy path): two close critical
points that p's signs miss still have a partition point between them.  Then each arc between
consecutive partition points where P changes sign holds one root: Newton on the chart's sextic of
P in t, or in alpha on the arc through t = infinity; a partition point where |P| is at the
`touch` level between two arcs without roots is a double-root candidate.

Without numba the functions stay plain Python (never called: compiled.require stops first).
"""

import math

import numpy as np

try:
    import numba
except ImportError:  # the extra is optional: the NumPy back-end needs none of this
    numba = None

SAMPLES = 12  # 4 n sample angles for psi, as trigpoly's critical points
DEGREE = 6  # the sextic p(t) of P', P of degree 3
EPS = float(np.finfo(float).eps)

if numba is None:
    def compiled(function):
        """Without numba: the function itself."""
        return function

    compiled_nogil = inlined = compiled
else:
    compiled = numba.njit(cache=True, error_model="numpy")
    inlined = numba.njit(cache=True, error_model="numpy", inline="always")
    compiled_nogil = numba.njit(cache=True, nogil=True, error_model="numpy")


@inlined
def _trig(c, x):
    """f(x) and f'(x) of the degree-3 trigonometric polynomial c (7,)."""
    c1, s1 = math.cos(x), math.sin(x)
    c2, s2 = c1 * c1 - s1 * s1, s1 * c1 + c1 * s1
    c3, s3 = c2 * c1 - s2 * s1, s2 * c1 + c2 * s1
    f = c[0] + c[1] * c1 + c[2] * s1 + c[3] * c2 + c[4] * s2 + c[5] * c3 + c[6] * s3
    df = -c[1] * s1 + c[2] * c1 + 2 * (-c[3] * s2 + c[4] * c2) + 3 * (-c[5] * s3 + c[6] * c3)
    return f, df


@compiled
def wrap(x):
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
def _start(p, k, critical, v, lo, hi):
    """A first guess in (lo, hi) for the root of p[k] next to its critical point `critical`.

    p[k](critical + h) ~ v + p[k + 2](critical) h^2 / 2 (p[k]' = 0 there): h from that
    quadratic, clipped into the bracket.
    """
    curvature = _horner(p[k + 2], p.shape[0] - 3 - k, critical)[0]
    if curvature * v < 0.0:
        h = math.sqrt(-2.0 * v / curvature)
        x = critical + h if critical == lo else critical - h
        if lo < x < hi:
            return x
    return 0.5 * (lo + hi)


@compiled
def _real_roots(p, k, bound, splits, count, out):
    """Roots of p[k] (degree 6 - k) in (-bound, bound), split by the sorted splits (count,).

    splits holds the roots of p[k + 1], so p[k] is monotone between consecutive points and a
    sign change brackets exactly one root.  The roots of p's derivatives (k > 0) only partition:
    p[k - 1] is flat at them, so an error e moves its values by O(e^2), and 1e-10 suffices.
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
    for j in range(count + 1):
        hi = splits[j] if j < count else bound
        v_hi = _horner(q, n, hi)[0]
        if v_lo == 0.0:
            out[found] = lo
            found += 1
        elif v_lo * v_hi < 0.0:
            # start next to the nearer critical point (the bracket's ends but +-bound)
            if j == count or (j > 0 and abs(v_lo) < abs(v_hi)):
                x = _start(p, k, lo, v_lo, lo, hi) if j > 0 else 0.5 * (lo + hi)
            else:
                x = _start(p, k, hi, v_hi, lo, hi)
            out[found] = _polynomial_root(q, n, lo, hi, v_lo, x, 1e-15 if k == 0 else 1e-10)
            found += 1
        lo, v_lo = hi, v_hi
    return found


@compiled
def partition(c, p, sf, T, roots, below, out):
    """Every real critical point of f (c (7,)) in the half-angle chart t = tan((alpha - phi) / 2).

    Writes into out (12,) the roots of p (f' in the chart) and of p', merged in increasing t
    (the cyclic order of their angles), into sf (7,) the chart's sextic of f itself,
    (1 + t^2)^3 f = sf(t); p (7, 7), roots (6,) and below (6,) are scratch.  Returns (m, phi).
    """
    best, psi = -1.0, 0.0
    for i in range(SAMPLES):
        s = -math.pi + 2 * math.pi * i / SAMPLES
        slope = _trig(c, s)[1]
        if abs(slope) > best:
            best, psi = abs(slope), s
    phi = psi - math.pi  # t = infinity <=> alpha = psi, where |f'| is largest
    for i in range(DEGREE + 1):
        p[0, i] = 0.0
        sf[i] = T[i, 0] * c[0]
    for k in range(1, 4):
        ck, sk = math.cos(k * phi), math.sin(k * phi)
        a, b = c[2 * k - 1], c[2 * k]  # f rotated by phi ...
        ra, rb = a * ck + b * sk, b * ck - a * sk
        da, db = k * rb, -k * ra  # ... and its derivative
        for i in range(DEGREE + 1):
            sf[i] += T[i, 2 * k - 1] * ra + T[i, 2 * k] * rb
            p[0, i] += T[i, 2 * k - 1] * da + T[i, 2 * k] * db
    if p[0, DEGREE] == 0.0:  # f' = 0: f constant, any points partition it
        for i in range(DEGREE):
            out[i] = math.tan(math.pi * (i + 0.5) / DEGREE - 0.5 * math.pi)
        return DEGREE, phi
    for k in range(1, DEGREE):  # row k: the k-th derivative of p
        for i in range(DEGREE - k + 1):
            p[k, i] = (i + 1) * p[k - 1, i + 1]
    # Fujiwara's bound on the roots of p (and, by Gauss-Lucas, of its derivatives)
    bound = 0.0
    for k in range(1, DEGREE + 1):
        ratio = abs(p[0, DEGREE - k] / p[0, DEGREE]) * (0.5 if k == DEGREE else 1.0)
        bound = max(bound, ratio ** (1.0 / k))
    bound = 2.0 * bound * (1.0 + 1e-12) + 1e-300  # outward, past the rounding of the power
    count = 0
    for k in range(DEGREE - 2, -1, -1):
        if k == 0:
            derivative_roots = count  # the roots of p' join the partition
            out[DEGREE : DEGREE + count] = below[:count]
        count = _real_roots(p, k, bound, below, count, roots)
        below[:count] = roots[:count]
    i, j, m = 0, 0, 0  # merge the two sorted lists
    while i < count or j < derivative_roots:
        if j >= derivative_roots or (i < count and below[i] <= out[DEGREE + j]):
            roots[0] = below[i]
            i += 1
        else:
            roots[0] = out[DEGREE + j]
            j += 1
        out[m] = roots[0]
        m += 1
    return m, phi


@compiled
def _bracketed(c, left, right, noise):
    """The root of f in [left, right], f changing sign: trigpoly._bracketed for one row."""
    f_left, _ = _trig(c, left)
    f_right, _ = _trig(c, right)
    x = left - f_left * (right - left) / (f_right - f_left)
    for _ in range(60):
        f, df = _trig(c, x)
        if (f > 0) - (f < 0) == (f_left > 0) - (f_left < 0):
            left, f_left = x, f
        else:
            right = x
        newton = x - f / df if df != 0.0 else math.nan
        at_noise = abs(f) <= noise
        if at_noise:
            new = x
        elif left < newton < right:
            new = newton
        else:
            new = 0.5 * (left + right)
        done = at_noise or abs(new - x) <= 1e-14 * (1 + abs(x))
        x = new
        if done:
            break
    return x


@compiled
def roots_of_p(c, sf, t, f_t, m, phi, touch, alphas):
    """trigpoly.real_roots_batch for one polynomial, from its partition t (m,); how many roots.

    Arcs between consecutive t hold at most one root, found by bracketed Newton on sf in t; the
    arc through t = infinity by bracketed Newton in alpha (f's own trigpoly step).  The signs of
    f are sf's, (1 + t^2)^3 > 0.
    """
    scale, noise = 0.0, 0.0
    for k in range(7):
        scale = max(scale, abs(c[k]))
        noise += abs(c[k])
    noise *= 8 * EPS
    for j in range(m):
        f_t[j] = _horner(sf, DEGREE, t[j])[0]
    found = 0
    for j in range(m):  # the arc from partition point j to j + 1 (cyclic) holds one root
        nxt = j + 1 if j + 1 < m else 0
        if not f_t[j] * f_t[nxt] < 0:
            continue
        if j + 1 < m:
            lo, hi = t[j], t[nxt]
            start = lo - f_t[j] * (hi - lo) / (f_t[nxt] - f_t[j])
            root = _polynomial_root(sf, DEGREE, lo, hi, f_t[j], start, 1e-15)
            alphas[found] = wrap(phi + 2 * math.atan(root))
        else:
            left, right = phi + 2 * math.atan(t[j]), phi + 2 * math.atan(t[0]) + 2 * math.pi
            alphas[found] = wrap(_bracketed(c, left, right, noise))
        found += 1
    for j in range(m):  # a touching critical point between two arcs without roots
        prev = j - 1 if j > 0 else m - 1
        nxt = j + 1 if j + 1 < m else 0
        isolated = not f_t[j] * f_t[nxt] < 0 and not f_t[prev] * f_t[j] < 0
        if isolated and abs(f_t[j]) <= touch * scale * (1 + t[j] * t[j]) ** 3:
            alphas[found] = wrap(phi + 2 * math.atan(t[j]))
            found += 1
    return found
