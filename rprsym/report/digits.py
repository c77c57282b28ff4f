"""The digits results.json writes: each number to the precision it carries, rounded the way that keeps its claim.

A float's last digits depend on the machine that computed it (its BLAS kernels, NumPy's vector
paths for sin and cos) and on the last bits of its inputs, and a search's stopping point
amplifies them (measured: 1e-16 to 3e-10 relative when the geometry moves one ulp).  results.json
is committed, so it must come out the same on every machine.  `written` rounds every computed float
to SIGNIFICANT significant digits (the exact distance is proved to CERTIFY_GAP L, 5e-8 L: about
seven digits), in the direction that keeps what the number claims:

- a proved lower bound (LOWER keys) down, a proved upper bound or gap (UPPER keys) up;
- a record with a center (a free box, a distance): the center to the nearest, and then its
  half-widths and lower bounds shrunk and its upper bounds grown by the center's move (in the
  record's weighted norm), so the written claim holds at the written center;
- joint limits (pairs low, high) inward: inside the proved box;
- the margins a search happened to keep (MARGIN keys: |det A| along a motion, the closeness of its
  steps) down, to MARGIN_SIGNIFICANT digits;
- residuals (RESIDUAL keys) up, to the power of ten above max(|r|, RESIDUAL_FLOOR): "below 1e-14";
- every other float, an estimate, to the nearest.

The inputs (EXACT sections: the robot, the settings) are written as given.  The proof files keep
every number of their claims exactly (hex floats): results.json's bounds are implied by them.
"""

import decimal
import math

SIGNIFICANT = 8
MARGIN_SIGNIFICANT = 4
RESIDUAL_FLOOR = 1e-14  # a kernel's relative residual at a float root: noise below this
EXACT = ("robot", "paper_robot", "settings", "derivations", "versions")
LOWER = frozenset({"lower", "lower_bound", "half_width", "half_widths"})
UPPER = frozenset({"upper", "upper_bound", "gap"})
MARGIN = frozenset({"det_a_bound", "min_closeness"})
RESIDUAL = frozenset({"max_residual", "triple_root"})
LIMITS = frozenset({"joint_limits"})
HALF_WIDTHS = frozenset({"half_width", "half_widths"})


def rounded(x, digits=SIGNIFICANT, direction=0):
    """x to `digits` significant digits: to the nearest (direction 0), down (-1) or up (+1).

    >>> rounded(7.224553829167708), rounded(7.224553829167708, direction=-1), rounded(7.224553829167708, direction=1)
    (7.2245538, 7.2245538, 7.2245539)
    """
    if not math.isfinite(x) or x == 0:
        return x
    mode = {0: decimal.ROUND_HALF_EVEN, -1: decimal.ROUND_FLOOR, 1: decimal.ROUND_CEILING}[direction]
    d = decimal.Decimal(x)
    quantum = decimal.Decimal(1).scaleb(d.adjusted() - digits + 1)
    # the decimal is on the asked side of x; so is the float nearest to it, x being a float itself
    return float(d.quantize(quantum, rounding=mode))


def residual(r):
    """The power of ten above max(|r|, RESIDUAL_FLOOR).

    >>> residual(1.9e-15), residual(3e-13)
    (1e-14, 1e-12)
    """
    return float(10.0 ** math.ceil(math.log10(max(abs(r), RESIDUAL_FLOOR))))


def written(results):
    """A copy of results.json's dictionary with every computed float written as the module says."""
    return {k: v if k in EXACT else _value(v, None) for k, v in results.items()}


def _value(v, key, moves=(0.0, 0.0)):
    """v written under `key`; moves: how far the record's center moved (weighted, and in length)."""
    if isinstance(v, dict):
        return _record(v)
    if isinstance(v, list):
        if key in LIMITS and all(isinstance(p, list) and len(p) == 2 for p in v):
            return [[rounded(lo, direction=1), rounded(hi, direction=-1)] for lo, hi in v]
        return [_value(x, key, moves) for x in v]
    if isinstance(v, bool) or not isinstance(v, float):
        return v
    if key in LOWER:  # a half-width shrinks by the center's move in length, a distance by its weighted move
        low = rounded(_moved(v, -moves[key in HALF_WIDTHS]), direction=-1)
        return max(low, 0.0) if v >= 0 else low
    if key in UPPER:
        return rounded(_moved(v, moves[0]), direction=1)
    if key in MARGIN:
        return rounded(v, MARGIN_SIGNIFICANT, -1 if v > 0 else 1)
    if key in RESIDUAL:
        return residual(v)
    return rounded(v)


def _record(d):
    """A dictionary; where it has a center (3 numbers), its bounds follow the written center."""
    moves = (0.0, 0.0)
    center, weights = d.get("center"), d.get("weights")
    if isinstance(center, list) and len(center) == 3 and all(isinstance(c, float) for c in center):
        if not (isinstance(weights, list) and len(weights) == 3 and all(isinstance(w, float) and w > 0 for w in weights)):
            weights = [1.0, 1.0, 1.0]
        shifts = [abs(rounded(c) - c) for c in center]  # exact: two floats this close subtract exactly
        weighted = max(s / w for s, w in zip(shifts, weights))
        moves = (math.nextafter(weighted, math.inf), max(shifts))  # the division's rounding, outward
    return {k: _value(v, k, moves) for k, v in d.items()}


def _moved(x, by):
    """x + by, rounded outward (away from x) so the bound only weakens."""
    if by == 0:
        return x
    s = x + by
    return math.nextafter(s, math.inf if by > 0 else -math.inf)
