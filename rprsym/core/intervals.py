"""Intervals on float arrays: a batch of boxes at a time, every operation rounded outward.

An `Interval` holds two float64 arrays of one shape, lo <= hi, and encloses every real number
between them, elementwise.  The generated kernels (rprsym._generated) run on Intervals unchanged:
their arithmetic operators and the NumPy functions they call (sin, cos, sqrt) dispatch here.  The
operations themselves are rprsym.core.interval_ops' on (lo, hi) pairs, and the one-box sine and
cosine is `sin_cos`: the same code, compiled, is rprsym.core.compiled_intervals, used where numba is.

Why each result encloses the exact one:

- ``+ - * /`` and sqrt: IEEE 754 rounds each to the nearest float, so the exact result lies within
  half an ulp of it; the result moved one ulp outward (`numpy.nextafter`) encloses it.  A product of
  intervals is the hull of the four end-point products, each widened so; a quotient by an interval
  holding 0 is the whole line.
- sin and cos do not trust the platform's libm, whose error no standard bounds: at each end point the
  argument is reduced, x = k pi/2 + r, with r enclosed by interval arithmetic on an enclosure of pi/2,
  and sin r, cos r come from their Taylor polynomials to degree 19 and 18, evaluated in floats with
  Higham's a priori bound on Horner's rounding errors, plus the Lagrange remainders |r|^21 / 21! and
  |r|^20 / 20! and the width of r's enclosure (sin and cos are 1-Lipschitz).  Between two consecutive extrema
  (pi/2 + k pi for sin) the function is monotone, so over [a, b] its range is the hull of the end
  points' enclosures, and +-1 where [a, b] may hold an extremum (tested with outward bounds).
- A NaN bound (0 x inf, an overflow) means unknown: `positive` and `negative` are never true there.
- Horner's rounding bound is Higham's relative one; where |r| < 1e-154 its products underflow, and the
  absolute errors (a few 2^-1074) are far inside the bound, whose scale is sinh(1).
- Python numbers in an expression are taken as exact: the generated kernels' literals are dyadic
  (1/2, -1.0; tests/test_intervals.py checks every kernel's source); anything else enters as an
  Interval (`Interval.enclosing`, e.g. the geometry from its arb balls).

The rounding mode must be round-to-nearest and subnormals kept (no flush-to-zero, which some
libraries built with fast-math switch on for the whole process): `check_arithmetic` tests both, and
the certificates call it before they use Intervals.

Examples
--------
>>> import numpy as np
>>> from rprsym.core.intervals import Interval
>>> x = Interval(np.array([0.1, 1.0]), np.array([0.2, 3.0]))
>>> y = np.sin(x) * x + 1
>>> t = np.array([0.15, 2.0])  # a point of each interval
>>> bool(np.all((y.lo <= np.sin(t) * t + 1) & (np.sin(t) * t + 1 <= y.hi)))
True
"""

import math
from fractions import Fraction

import numpy as np
from flint import arb

from . import interval_ops as ops
from .bounds import down, lower, up, upper
from .errors import RprsymError

TAYLOR_TERMS = 10  # sin: r^1 .. r^19 (remainder r^21 / 21!), cos: r^0 .. r^18 (remainder r^20 / 20!)
MAX_REDUCTION = 2.0**40  # beyond this |x|, sin and cos are enclosed by [-1, 1]


class ArithmeticModeError(RprsymError, ArithmeticError):
    """The process's floating point is not IEEE round-to-nearest with subnormals: intervals would not enclose."""


def _fraction_bounds(q):
    """The floats just below and above the rational q (equal when q is a float)."""
    f = float(q)
    lo = f if Fraction(f) <= q else math.nextafter(f, -math.inf)
    hi = f if Fraction(f) >= q else math.nextafter(f, math.inf)
    return lo, hi


# pi/2 and 1/(2 pi) enclosed from a 49-digit rational approximation of pi, widened by its error (< 1e-48)
_PI = Fraction(31415926535897932384626433832795028841971693993751, 10**49)
_PI_ERR = Fraction(1, 10**48)
_PIO2 = (_fraction_bounds((_PI - _PI_ERR) / 2)[0], _fraction_bounds((_PI + _PI_ERR) / 2)[1])
_INV_TWOPI = (_fraction_bounds(1 / (2 * (_PI + _PI_ERR)))[0], _fraction_bounds(1 / (2 * (_PI - _PI_ERR)))[1])
# Taylor coefficients 1/n! enclosed, with their signs: sin's (-1)^k / (2k+1)!, cos's (-1)^k / (2k)!
_SIN = [_fraction_bounds(Fraction((-1) ** k, math.factorial(2 * k + 1))) for k in range(TAYLOR_TERMS)]
_COS = [_fraction_bounds(Fraction((-1) ** k, math.factorial(2 * k))) for k in range(TAYLOR_TERMS)]
_SIN_REST = _fraction_bounds(Fraction(1, math.factorial(2 * TAYLOR_TERMS + 1)))[1]
_COS_REST = _fraction_bounds(Fraction(1, math.factorial(2 * TAYLOR_TERMS)))[1]


def check_arithmetic():
    """Raise ArithmeticModeError unless floats round to nearest and keep subnormals (see the module)."""
    tiny = np.float64(2.0**-1074)
    third = np.float64(1.0) / np.float64(3.0)
    if not (tiny / 2 == 0 and tiny * 1 > 0 and np.float64(2.0**-1022) / 4 > 0 and np.float64(1e-160) * np.float64(1e-160) > 0
            and third * 3 == 1.0
            and np.float64(1.0) + np.float64(2.0**-53) == 1.0 and np.float64(1.0) + np.float64(2.0**-52) > 1.0):
        raise ArithmeticModeError("floating point is not IEEE round-to-nearest with subnormals in this process "
                                  "(a library built with fast-math may have set flush-to-zero): intervals would not enclose")


class Interval:
    """Elementwise intervals [lo, hi] of float64 arrays of one shape (see the module).

    Parameters
    ----------
    lo, hi : array_like
        The bounds; ``Interval(x)`` is the point interval of x (exact floats).
    """

    __slots__ = ("lo", "hi", "_sincos")
    __array_priority__ = 1000  # ndarray op Interval goes to Interval's reflected operators

    def __init__(self, lo, hi=None):
        # copies: a caller's buffer changed later must not change the interval (or its kept sin and cos)
        self.lo = np.array(lo, dtype=float)
        self.hi = self.lo if hi is None else np.array(hi, dtype=float)
        self._sincos = None

    @classmethod
    def of_arrays(cls, lo, hi):
        """The Interval [lo, hi] of float arrays just computed, taken as they are (no copy: the caller
        must not change them later)."""
        out = cls.__new__(cls)
        out.lo, out.hi, out._sincos = lo, hi, None
        return out

    @classmethod
    def enclosing(cls, balls):
        """The Interval holding each arb ball of `balls` (an arb or an object array of them)."""
        b = np.asarray(balls, dtype=object)
        lo = np.array([lower(arb(x)) for x in b.ravel()]).reshape(b.shape)
        hi = np.array([upper(arb(x)) for x in b.ravel()]).reshape(b.shape)
        return cls(lo, hi)

    @staticmethod
    def of(value):
        return value if isinstance(value, Interval) else Interval(value)

    @classmethod
    def stack(cls, outputs):
        """The outputs (Intervals or numbers) broadcast and stacked on a last axis (the kernels' _stack)."""
        parts = [cls.of(o) for o in outputs]
        shape = np.broadcast_shapes(*(p.lo.shape for p in parts))
        return cls(np.stack([np.broadcast_to(p.lo, shape) for p in parts], axis=-1),
                   np.stack([np.broadcast_to(p.hi, shape) for p in parts], axis=-1))

    @property
    def shape(self):
        return self.lo.shape if self.lo.shape == self.hi.shape else np.broadcast_shapes(self.lo.shape, self.hi.shape)

    def __len__(self):
        return self.shape[0]

    def reshape(self, shape):
        return Interval.of_arrays(np.broadcast_to(self.lo, self.shape).reshape(shape), np.broadcast_to(self.hi, self.shape).reshape(shape))

    def __getitem__(self, index):
        lo, hi = (self.lo, self.hi) if self.lo.shape == self.hi.shape else np.broadcast_arrays(self.lo, self.hi)
        out = Interval.of_arrays(lo[index], hi[index])
        if self._sincos is not None:  # each element's sin and cos depend on it alone (_trig): they slice too
            out._sincos = tuple(t[index] for t in self._sincos)
        return out

    def __repr__(self):
        return f"Interval({self.lo!r}, {self.hi!r})"

    def positive(self):
        """Elementwise: certainly > 0 (a NaN bound, an unknown, is never certain)."""
        return (self.lo > 0) & ~np.isnan(self.hi)

    def negative(self):
        """Elementwise: certainly < 0 (a NaN bound, an unknown, is never certain)."""
        return (self.hi < 0) & ~np.isnan(self.lo)

    def __neg__(self):
        return Interval.of_arrays(*ops.neg((self.lo, self.hi)))

    def __add__(self, other):
        o = Interval.of(other)
        return Interval.of_arrays(*ops.add((self.lo, self.hi), (o.lo, o.hi)))

    __radd__ = __add__

    def __sub__(self, other):
        o = Interval.of(other)
        return Interval.of_arrays(*ops.sub((self.lo, self.hi), (o.lo, o.hi)))

    def __rsub__(self, other):
        return Interval.of(other) - self

    def __mul__(self, other):
        # no shortcut for x * x: two arguments given the same Interval object are two variables over one
        # range, and their product must hold every product (square() is for one variable)
        o = Interval.of(other)
        return Interval.of_arrays(*ops.mul((self.lo, self.hi), (o.lo, o.hi)))

    __rmul__ = __mul__

    def square(self):
        """x^2 over the interval: 0 at the least where it holds 0."""
        a, b = self.lo * self.lo, self.hi * self.hi
        low = np.where((self.lo <= 0) & (self.hi >= 0), 0.0, np.maximum(down(np.minimum(a, b)), 0.0))
        return Interval.of_arrays(low, up(np.maximum(a, b)))

    def reciprocal(self):
        """1 / x; the whole line where the interval may hold 0 (a NaN bound may)."""
        holds0 = ~((self.lo > 0) | (self.hi < 0))
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            lo, hi = down(1.0 / self.hi), up(1.0 / self.lo)
        return Interval.of_arrays(np.where(holds0, -np.inf, lo), np.where(holds0, np.inf, hi))

    def __truediv__(self, other):
        o = Interval.of(other)
        holds0 = ~((o.lo > 0) | (o.hi < 0))  # a NaN bound may hold 0
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            q = (self.lo / o.lo, self.lo / o.hi, self.hi / o.lo, self.hi / o.hi)
            lo = down(np.minimum(np.minimum(q[0], q[1]), np.minimum(q[2], q[3])))
            hi = up(np.maximum(np.maximum(q[0], q[1]), np.maximum(q[2], q[3])))
        return Interval.of_arrays(np.where(holds0, -np.inf, lo), np.where(holds0, np.inf, hi))

    def __rtruediv__(self, other):
        return Interval.of(other) / self

    def __pow__(self, n):
        if n == -1:
            return self.reciprocal()
        if n == int(n) and 0 <= n <= 4:
            n = int(n)
            if n == 0:
                return Interval(np.ones(self.shape))
            out = self.square() if n % 2 == 0 else self
            for _ in range((n - 1) // 2 if n % 2 else n // 2 - 1):
                out = out * self.square()
            return out
        raise NotImplementedError(f"Interval ** {n!r}: only -1 and 0 to 4")

    def sqrt(self):
        """sqrt over the part >= 0 (NaN where the whole interval is < 0)."""
        with np.errstate(invalid="ignore"):
            return Interval.of_arrays(*ops.sqrt((self.lo, self.hi)))

    def sin(self):
        return self._trig()[0]

    def cos(self):
        return self._trig()[1]

    def _trig(self):
        # sin and cos share their reductions; a kernel takes both of each angle, and a batch's angles
        # go through several kernels: kept on the (immutable) interval
        if self._sincos is None:
            from . import compiled_intervals  # numba's, where enabled: the same bounds, faster

            self._sincos = compiled_intervals.sin_cos(self) if compiled_intervals.enabled() else _trig(self)
        return self._sincos

    def __array_ufunc__(self, ufunc, method, *inputs, **kwargs):
        if method != "__call__" or kwargs:
            return NotImplemented
        unary = {np.sin: Interval.sin, np.cos: Interval.cos, np.sqrt: Interval.sqrt, np.negative: Interval.__neg__,
                 np.square: Interval.square}
        binary = {np.add: Interval.__add__, np.subtract: Interval.__sub__, np.multiply: Interval.__mul__,
                  np.true_divide: Interval.__truediv__}
        if ufunc in unary and len(inputs) == 1:
            return unary[ufunc](inputs[0])
        if ufunc in binary and len(inputs) == 2:
            a, b = inputs
            return binary[ufunc](Interval.of(a), b)
        return NotImplemented


def _constant(bounds):
    return Interval.of_arrays(np.float64(bounds[0]), np.float64(bounds[1]))


def _gamma(n):
    """Higham's gamma_n = n u / (1 - n u), rounded up, u = 2^-53: n roundings' relative error."""
    u = Fraction(1, 2**53)
    return _fraction_bounds(n * u / (1 - n * u))[1]


def _error_bound(coefficients, bound, rest):
    """The error of `_series` at |r| <= 1 (see the module), rounded up: the Taylor remainder `rest`, and
    the roundings, within gamma_{3N+2} of sum |c_i| |r|^i <= `bound` (N terms): each term c_i r^(2i+1)
    carries the float coefficient's (1 ulp: 2 roundings), r^2's to the power i (i), Horner's (2i + 1)
    and the last product by r (1), i <= N - 1 (Higham, Accuracy and Stability, Sec. 5.1)."""
    n = len(coefficients)
    return _fraction_bounds(Fraction(_gamma(3 * n + 2)) * Fraction(bound) + Fraction(rest))[1]


_SIN_FLOAT = np.array([(lo + hi) / 2 for lo, hi in _SIN])
_COS_FLOAT = np.array([(lo + hi) / 2 for lo, hi in _COS])
# sum |c_i| |r|^i <= sinh(1) < 1.1753 and cosh(1) < 1.5431 for |r| <= 1; remainders 1/21! and 1/20!
_SIN_ERROR = _error_bound(_SIN, Fraction(11753, 10000), _SIN_REST)
_COS_ERROR = _error_bound(_COS, Fraction(15431, 10000), _COS_REST)


def _series(r, r2, coefficients):
    """Float Horner of sum_k c_k r2^k (times r when r is given)."""
    out = np.full_like(r2, coefficients[-1])
    for c in coefficients[-2::-1]:
        out = out * r2 + c
    return out if r is None else out * r


def _at_points(x):
    """Enclosures (lo, hi) of sin(x) and of cos(x) at float points x (an array).

    x = k pi/2 + r with r in an Interval [a, b] (interval arithmetic on pi/2's enclosure); at the float
    m = (a + b)/2, the Taylor polynomials evaluated in floats are within E (`_error_bound`) of sin m and
    cos m, and sin and cos move by at most |r - m| <= b - a: each enclosure is the float value +- (E + b - a),
    rounded outward.  Where |r| could exceed 1 (|x| beyond MAX_REDUCTION, NaN), [-1, 1]."""
    x = np.asarray(x, dtype=float)
    usable = np.isfinite(x) & (np.abs(x) <= MAX_REDUCTION)
    xs = np.where(usable, x, 0.0)
    k = np.rint(xs * (2 / np.pi))  # any integer k is sound; the nearest keeps |r| <= pi/4 + a little
    r = Interval(xs) - Interval(k) * _constant(_PIO2)
    usable &= (r.lo >= -1.0) & (r.hi <= 1.0)
    m = 0.5 * (r.lo + r.hi)
    m2 = m * m
    w = up(r.hi - r.lo)
    s, c = _series(m, m2, _SIN_FLOAT), _series(None, m2, _COS_FLOAT)
    es, ec = up(w + _SIN_ERROR), up(w + _COS_ERROR)
    s_lo, s_hi, c_lo, c_hi = down(s - es), up(s + es), down(c - ec), up(c + ec)
    q = k.astype(np.int64) % 4  # sin(k pi/2 + r): sin r, cos r, -sin r, -cos r; cos: cos r, -sin r, -cos r, sin r
    sines = (np.choose(q, (s_lo, c_lo, -s_hi, -c_hi)), np.choose(q, (s_hi, c_hi, -s_lo, -c_lo)))
    cosines = (np.choose(q, (c_lo, -s_hi, -c_hi, s_lo)), np.choose(q, (c_hi, -s_lo, -c_lo, s_hi)))
    out = []
    for lo, hi in (sines, cosines):
        out.append((np.where(usable, np.maximum(lo, -1.0), -1.0), np.where(usable, np.minimum(hi, 1.0), 1.0)))
    return out


def _may_hold(a, b, offset):
    """Whether [a, b] may hold a point offset pi/2 + 2 k pi for an integer k (outward bounds: True when unsure)."""
    lo = ((Interval(a) - _constant(_PIO2) * offset) * _constant(_INV_TWOPI)).lo
    hi = ((Interval(b) - _constant(_PIO2) * offset) * _constant(_INV_TWOPI)).hi
    with np.errstate(invalid="ignore"):
        return ~(np.floor(hi) < np.ceil(lo))  # NaN (unbounded) counts as may


def _trig(x):
    """(sin, cos) over each interval of x: at a point, its enclosures; elsewhere the hull of the end
    points' enclosures, and +-1 where an extremum may lie inside (sin's maxima at pi/2 + 2 k pi,
    minima at 3 pi/2; cos's at 0 and pi).  Each element's bounds depend on it alone."""
    lo, hi = np.broadcast_arrays(x.lo, x.hi)
    start = _at_points(lo)
    if np.array_equal(lo, hi):  # points only: their enclosures
        return tuple(Interval(*e) for e in start)
    point, end = lo == hi, _at_points(hi)
    out = []
    for f, (top, bottom) in enumerate(((1, 3), (0, 2))):
        (a_lo, a_hi), (b_lo, b_hi) = start[f], end[f]
        # an interval of 2 pi or more holds both (and _may_hold says so)
        out_hi = np.where(_may_hold(lo, hi, top), 1.0, np.maximum(a_hi, b_hi))
        out_lo = np.where(_may_hold(lo, hi, bottom), -1.0, np.minimum(a_lo, b_lo))
        out.append(Interval.of_arrays(np.where(point, a_lo, out_lo), np.where(point, a_hi, out_hi)))
    return tuple(out)


# One box at a time: the same enclosures as _at_points and _trig, step for step on floats, for the
# compiled batches (rprsym.core.compiled_intervals runs them in numba; tests/test_compiled_intervals.py
# checks they give the bounds of the array functions).
SIN_COEFFICIENTS, COS_COEFFICIENTS = tuple(_SIN_FLOAT), tuple(_COS_FLOAT)
PIO2, INV_TWOPI = _PIO2, _INV_TWOPI


def sin_cos_at(x):
    """Enclosures (sin lo, sin hi, cos lo, cos hi) of sin x and cos x at a float x (_at_points' steps)."""
    if not (np.isfinite(x) and abs(x) <= MAX_REDUCTION):
        return -1.0, 1.0, -1.0, 1.0
    k = np.rint(x * (2 / np.pi))
    r = ops.sub((x, x), ops.mul((k, k), PIO2))
    if not (r[0] >= -1.0 and r[1] <= 1.0):
        return -1.0, 1.0, -1.0, 1.0
    m = 0.5 * (r[0] + r[1])
    m2 = m * m
    w = up(r[1] - r[0])
    s = SIN_COEFFICIENTS[TAYLOR_TERMS - 1]
    c = COS_COEFFICIENTS[TAYLOR_TERMS - 1]
    for i in range(TAYLOR_TERMS - 2, -1, -1):
        s = s * m2 + SIN_COEFFICIENTS[i]
        c = c * m2 + COS_COEFFICIENTS[i]
    s = s * m
    es, ec = up(w + _SIN_ERROR), up(w + _COS_ERROR)
    s_lo, s_hi, c_lo, c_hi = down(s - es), up(s + es), down(c - ec), up(c + ec)
    q = int(k) % 4  # sin(k pi/2 + r): sin r, cos r, -sin r, -cos r; cos: cos r, -sin r, -cos r, sin r
    if q == 0:
        out = (s_lo, s_hi, c_lo, c_hi)
    elif q == 1:
        out = (c_lo, c_hi, -s_hi, -s_lo)
    elif q == 2:
        out = (-s_hi, -s_lo, -c_hi, -c_lo)
    else:
        out = (-c_hi, -c_lo, s_lo, s_hi)
    return np.maximum(out[0], -1.0), np.minimum(out[1], 1.0), np.maximum(out[2], -1.0), np.minimum(out[3], 1.0)


def may_hold(a, b, offset):
    """Whether [a, b] (floats) may hold offset pi/2 + 2 k pi for an integer k (_may_hold's steps)."""
    lo = ops.mul(ops.sub((a, a), ops.mul(PIO2, (offset, offset))), INV_TWOPI)[0]
    hi = ops.mul(ops.sub((b, b), ops.mul(PIO2, (offset, offset))), INV_TWOPI)[1]
    return not (np.floor(hi) < np.ceil(lo))  # NaN (unbounded) counts as may


def sin_cos(lo, hi):
    """(sin lo, sin hi, cos lo, cos hi) over [lo, hi] (_trig's steps)."""
    a = sin_cos_at(lo)
    if lo == hi:
        return a
    b = sin_cos_at(hi)
    s_hi = 1.0 if may_hold(lo, hi, 1.0) else np.maximum(a[1], b[1])
    s_lo = -1.0 if may_hold(lo, hi, 3.0) else np.minimum(a[0], b[0])
    c_hi = 1.0 if may_hold(lo, hi, 0.0) else np.maximum(a[3], b[3])
    c_lo = -1.0 if may_hold(lo, hi, 2.0) else np.minimum(a[2], b[2])
    return s_lo, s_hi, c_lo, c_hi
