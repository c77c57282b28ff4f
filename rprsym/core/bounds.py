"""Rigorous bounds: floats rounded outwards, from ball arithmetic or from IEEE operations.

A proof in rprsym ends in floats (a distance's lower and upper bounds, a branch and bound's box
bounds).  Each such float is made a bound by how it is computed, never by a safety factor:

- from a ball (python-flint's arb): `upper(b)` is a float >= every point of b, `lower(b)` one <=
  every point (the ball's end point, rounded to a float and moved outwards until the comparison is
  certain);
- from float operations: IEEE 754 rounds +, -, *, / and sqrt correctly (to nearest), so the exact
  result of one operation lies within half an ulp of the float result, and moving that result one
  ulp outwards (`up`, `down`) bounds it.  Every operation of a bound is followed by one such move.
"""

import numpy as np
from flint import arb


def up(x):
    """The next float above x (elementwise): an upper bound of the exact result of the one IEEE
    operation that gave x."""
    return np.nextafter(x, np.inf)


def down(x):
    """The next float below x (elementwise): a lower bound of the exact result of the one IEEE
    operation that gave x."""
    return np.nextafter(x, -np.inf)


def upper(ball):
    """A float >= every point of the arb ball (inf for a ball that is not finite)."""
    if not ball.is_finite():
        return np.inf
    end = ball.upper()  # a ball holding the upper end point
    f = float(end)
    while not arb(f) >= end:  # certain: f is >= every point of `end`
        f = float(np.nextafter(f, np.inf))
    return f


def lower(ball):
    """A float <= every point of the arb ball (-inf for a ball that is not finite)."""
    if not ball.is_finite():
        return -np.inf
    end = ball.lower()
    f = float(end)
    while not arb(f) <= end:
        f = float(np.nextafter(f, -np.inf))
    return f


def interval(lo, hi):
    """The arb ball holding the exact real interval [lo, hi] of two floats (the union of the exact
    end points)."""
    return arb(float(lo)).union(arb(float(hi)))


def chebyshev_upper(points, center, weights=None):
    """Upper bounds (n,) of the exact weighted Chebyshev distances max_i |p_i - c_i| / w_i of float
    points (n, 3) from a float center (3,): each subtraction and division moved up one ulp."""
    gaps = up(np.abs(np.asarray(points, dtype=float) - np.asarray(center, dtype=float)))
    if weights is not None:
        gaps = up(gaps / np.asarray(weights, dtype=float))
    return np.max(gaps, axis=-1)
