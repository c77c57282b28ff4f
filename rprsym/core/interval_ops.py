"""Interval operations on (lo, hi) pairs: of float arrays (a batch at once) or of floats (one box).

These are the arithmetic of rprsym.core.intervals: `Interval`'s operators call them on its arrays,
and the generated kernels' interval twins (``<kernel>_box`` in rprsym._generated) call them on
one box's floats, in loops that numba compiles (the optional extra ``rprsym[fast]``,
rprsym.core.compiled_intervals).  So both give the same bounds.  Each result is the
round-to-nearest one moved one ulp outward (`numpy.nextafter`), an enclosure of the exact one
(IEEE 754 rounds +, -, *, / and sqrt correctly); a product is the hull of the four end-point
products; NaN (an unknown) propagates through ``numpy.minimum`` and ``numpy.maximum``.  Every
function but `div` takes floats or arrays alike (NumPy's ufuncs; numba compiles them on floats);
`div`, for floats only, is ``Interval.__truediv__``'s rule.

Examples
--------
>>> from rprsym.core.interval_ops import mul
>>> lo, hi = mul((-1.0, 2.0), (3.0, 4.0))
>>> bool(lo <= -4.0 and hi >= 8.0)
True
"""

import numpy as np

from .bounds import down, up

INF = np.inf


def neg(a):
    """-a."""
    return (-a[1], -a[0])


def add(a, b):
    """a + b."""
    return (down(a[0] + b[0]), up(a[1] + b[1]))


def sub(a, b):
    """a - b."""
    return (down(a[0] - b[1]), up(a[1] - b[0]))


def mul(a, b):
    """a * b: the hull of the four end-point products (two variables, even when a and b are one)."""
    p0, p1, p2, p3 = a[0] * b[0], a[0] * b[1], a[1] * b[0], a[1] * b[1]
    return (down(np.minimum(np.minimum(p0, p1), np.minimum(p2, p3))), up(np.maximum(np.maximum(p0, p1), np.maximum(p2, p3))))


def sqrt(a):
    """sqrt over the part >= 0 (NaN where the whole interval is < 0)."""
    return (np.maximum(down(np.sqrt(np.maximum(a[0], 0.0))), 0.0), up(np.sqrt(a[1])))


def div(a, b):
    """a / b of floats; the whole line where b may hold 0 (a NaN bound may)."""
    if not (b[0] > 0 or b[1] < 0):
        return (-INF, INF)
    q0, q1, q2, q3 = a[0] / b[0], a[0] / b[1], a[1] / b[0], a[1] / b[1]
    return (down(np.minimum(np.minimum(q0, q1), np.minimum(q2, q3))), up(np.maximum(np.maximum(q0, q1), np.maximum(q2, q3))))


# what the twins call, in the order rprsym.core.compiled_intervals compiles them (callees first)
OPERATIONS = ("down", "up", "neg", "add", "sub", "mul", "sqrt", "div")
