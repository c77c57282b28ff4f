"""The independent proof checker behind `rprsym check`.

Its trusted base is python-flint (arb balls), the generated kernels (rprsym.kernels, checked against
a fresh SymPy derivation by the tests) and this module; it imports nothing of the search, the
optimizers, the tracker or the certifier (tests/test_layout.py enforces it) and re-derives
everything it needs from the claim: the geometry as balls around the claim's decimal strings (B3
by the law of cosines in arb), the claimed box from its center and half-widths, each piece of the
evidence verified on its own and the claim concluded from the pieces.  docs/proof-format.md is the
specification; see there for what each kind claims and what proves it.

Kinds: "free box" (no singular configuration has its leg lengths in the box), "singular point in
box" (one has), "distance" (lower <= d(center) <= upper, d the weighted Chebyshev distance to the
singularity surface).
"""

import dataclasses
import decimal
import time
from fractions import Fraction

import numpy as np
from flint import arb

from .. import kernels
from ..core.errors import InvalidProofError
from . import format as proof_format

INITIAL = 48  # the free-box cover's cells per angle (its edges are read from the file, checked here)
PI_ABOVE = Fraction("3.14159265358979323846264338328")  # > pi: the angle cover must reach past +- this


@dataclasses.dataclass(frozen=True)
class Verdict:
    """status "verified" or "rejected"; claim : the claim in words; reason : the first failing
    piece (None when verified); pieces : pieces verified; seconds : the check's time."""

    status: str
    kind: str
    claim: str
    reason: str
    pieces: int
    seconds: float


class Rejected(Exception):
    """A piece of the evidence that does not verify (the message says which and why)."""


def check(path):
    """Check the proof file at `path`: a Verdict; InvalidProofError if it is not a proof."""
    return check_proof(proof_format.read(path))


def check_proof(proof):
    """Check a proof object (the parsed file): a Verdict."""
    start = time.perf_counter()
    claim = proof["claim"]
    kind = claim.get("kind")
    if kind not in CHECKS:
        raise InvalidProofError(f"unknown proof kind {kind!r} (known: {', '.join(sorted(CHECKS))})")
    try:
        g = _geometry(claim.get("geometry"))
        words, pieces = CHECKS[kind](g, claim, proof["evidence"])
    except Rejected as e:
        return Verdict("rejected", kind, kind, str(e), 0, time.perf_counter() - start)
    except InvalidProofError:
        raise
    except (KeyError, TypeError, ValueError, IndexError, AttributeError) as e:
        return Verdict("rejected", kind, kind, f"malformed evidence ({type(e).__name__}: {e})", 0, time.perf_counter() - start)
    return Verdict("verified", kind, words, None, pieces, time.perf_counter() - start)


# --- numbers (claims about floats are compared exactly, as fractions) ---------------------------------------------------------------------------------

def _float(text):
    """A float from its hexadecimal string (exactly)."""
    if not isinstance(text, str):
        raise ValueError(f"a number must be a hexadecimal string, got {text!r}")
    return float.fromhex(text)


def _floats(texts, n):
    values = [_float(t) for t in texts]
    if len(values) != n:
        raise ValueError(f"expected {n} numbers, got {len(values)}")
    return values


def _hull(a, b):
    return arb(a).union(arb(b))


def _length(text):
    """A decimal string as a ball: the exact point when it is a float's exact value, else arb's
    enclosure of the decimal."""
    if not isinstance(text, str):
        raise TypeError(f"a length must be a decimal string, got {text!r}")
    exact = decimal.Decimal(text)
    value = float(text)
    return arb(value) if decimal.Decimal(value) == exact else arb(text)


def _geometry(fields):
    """The kernels' geometry in balls from the claim's decimal strings: each ball holds the decimal;
    b3x = (d1^2 + d3^2 - d2^2) / (2 d1), b3y = sqrt(d3^2 - b3x^2) (B3 left of B1->B2)."""
    if not isinstance(fields, dict) or set(fields) != set(proof_format.GEOMETRY_FIELDS):
        raise InvalidProofError(f"the claim's geometry must have exactly {', '.join(proof_format.GEOMETRY_FIELDS)}")
    try:
        v = {k: _length(fields[k]) for k in proof_format.GEOMETRY_FIELDS}
    except (ValueError, TypeError, decimal.InvalidOperation) as e:
        raise InvalidProofError(f"the claim's geometry is not decimal numbers: {e}") from None
    b3x = (v["d1"] * v["d1"] + v["d3"] * v["d3"] - v["d2"] * v["d2"]) / (2 * v["d1"])
    b3y_sq = v["d3"] * v["d3"] - b3x * b3x
    if not (v["a2x"] > 0 and v["d1"] > 0 and b3y_sq > 0):
        raise Rejected("the geometry is not a valid manipulator (a2x > 0, d1 > 0 and a platform triangle needed)")
    return {"a2x": v["a2x"], "a3x": v["a3x"], "a3y": v["a3y"], "d1": v["d1"], "b3x": b3x, "b3y": b3y_sq.sqrt()}


def _box(claim):
    """The claimed box: (center, half-widths) floats with every h_i > 0 and c_i - h_i > 0 (exactly)."""
    c, h = _floats(claim["center"], 3), _floats(claim["half_widths"], 3)
    if not all(x > 0 for x in h) or not all(Fraction(a) > Fraction(b) for a, b in zip(c, h)):
        raise Rejected("the box must have half-widths > 0 and leg lengths > 0")
    return c, h


def _sign(ball):
    return 1 if ball > 0 else -1 if ball < 0 else 0


# --- free box --------------------------------------------------------------------------------

class _FreeBox:
    """The leaves of a free box's cover, verified against the box c +- h in batches (object arrays
    of balls through the kernels)."""

    def __init__(self, g, c, h):
        self.g = g
        # the box's rho2, rho3 bounds squared, exactly enclosed
        self.lo_sq = [(arb(c[i]) - arb(h[i])) ** 2 for i in (1, 2)]
        self.hi_sq = [(arb(c[i]) + arb(h[i])) ** 2 for i in (1, 2)]

    def legs_outside(self, lo, hi):
        """(n,) True where the leaf's rho2 or rho3 enclosure certainly misses the box."""
        r = np.asarray(kernels.slice_leg_lengths_squared(*_balls(lo, hi), **self.g), dtype=object).reshape(len(lo), 2)
        return np.array([any(v[k] < self.lo_sq[k] or v[k] > self.hi_sq[k] for k in (0, 1)) for v in r], dtype=bool)

    def excludes_zero(self, lo, hi):
        """(n,) True where S certainly has no zero on the leaf: directly, or by the mean-value form
        S(m) + grad S(X) . (X - m) around the float midpoint m (an exact point)."""
        X = _balls(lo, hi)
        s = np.asarray(kernels.slice_function(*X, **self.g), dtype=object).ravel()
        ok = np.array([v > 0 or v < 0 for v in s], dtype=bool)
        rest = np.flatnonzero(~ok)
        if len(rest):
            Xr = [x[rest] for x in X]
            m = [0.5 * (lo[rest, j] + hi[rest, j]) for j in range(3)]
            mb = [np.array([arb(float(v)) for v in col], dtype=object) for col in m]
            grad = np.asarray(kernels.slice_function_gradient(*Xr, **self.g), dtype=object).reshape(len(rest), 3)
            mv = np.asarray(kernels.slice_function(*mb, **self.g), dtype=object).ravel()
            mv = mv + sum(grad[:, j] * (Xr[j] - mb[j]) for j in range(3))
            ok[rest] = [v > 0 or v < 0 for v in mv]
        return ok


def _balls(lo, hi):
    """Three object arrays of balls holding the boxes [lo, hi] (n, 3) exactly."""
    return [np.array([_hull(a, b) for a, b in zip(lo[:, j], hi[:, j])], dtype=object) for j in range(3)]


def _item(value):
    return value.ravel()[0] if hasattr(value, "ravel") else value


def _parse(tokens, at, lo, hi, leaves):
    """Parse one node of a cell's depth-first token string from position `at`: split tokens R/T/A
    halve the box at the float midpoint (both halves share it: they tile the parent exactly),
    leaves L/S are collected with their box; returns the position after the node."""
    if at >= len(tokens):
        raise Rejected("a cell's tree ends early (a leaf is missing)")
    t = tokens[at]
    if t in "LS":
        leaves.append((t, lo, hi))
        return at + 1
    axis = "RTA".find(t)
    if axis < 0:
        raise Rejected(f"unknown token {t!r} in a cell's tree")
    m = 0.5 * (lo[axis] + hi[axis])
    if not lo[axis] < m < hi[axis]:
        raise Rejected("a split of a cell too narrow to halve")
    upper_lo, lower_hi = list(lo), list(hi)
    upper_lo[axis] = lower_hi[axis] = m
    at = _parse(tokens, at + 1, lo, lower_hi, leaves)
    return _parse(tokens, at, upper_lo, hi, leaves)


def free_box_pieces(g, c, h, evidence):
    """Verify a free-box cover of the box c +- h; returns the number of leaves verified."""
    r_lo, r_hi = _floats(evidence["rho1"], 2)
    if not (Fraction(r_lo) <= Fraction(c[0]) - Fraction(h[0]) and Fraction(r_hi) >= Fraction(c[0]) + Fraction(h[0])):
        raise Rejected("the cover's rho1 range does not hold the box's")
    edges = [_float(e) for e in evidence["edges"]]
    if len(edges) != INITIAL + 1 or any(not a < b for a, b in zip(edges, edges[1:])):
        raise Rejected(f"the cover's angle edges must be {INITIAL + 1} increasing numbers")
    if not (Fraction(edges[0]) <= -PI_ABOVE and Fraction(edges[-1]) >= PI_ABOVE):
        raise Rejected("the cover's angle edges do not reach -pi and pi")
    cells = evidence["cells"]
    if len(cells) != INITIAL * INITIAL:
        raise Rejected(f"the cover has {len(cells)} cells, not {INITIAL * INITIAL}")
    leaves = []
    for k, tokens in enumerate(cells):
        i, j = divmod(k, INITIAL)
        first = len(leaves)
        end = _parse(tokens, 0, [r_lo, edges[i], edges[j]], [r_hi, edges[i + 1], edges[j + 1]], leaves)
        if end != len(tokens):
            raise Rejected(f"cell {k}: tokens left after its tree")
        leaves[first:] = [(k, n + 1, *leaf) for n, leaf in enumerate(leaves[first:])]
    test = _FreeBox(g, c, h)
    for reason, verify, why in (("L", test.legs_outside, "its leg lengths may lie in the box"),
                                ("S", test.excludes_zero, "S may vanish on it")):
        rows = [x for x in leaves if x[2] == reason]
        if not rows:
            continue
        ok = verify(np.array([x[3] for x in rows], dtype=float), np.array([x[4] for x in rows], dtype=float))
        if not ok.all():
            k, n = rows[int(np.argmin(ok))][:2]
            raise Rejected(f"cell {k}, leaf {n} ({reason}): {why}")
    return len(leaves)


def _free_box(g, claim, evidence):
    c, h = _box(claim)
    n = free_box_pieces(g, c, h, evidence)
    return f"the box {_vec(c)} +- {_vec(h)} holds no singular configuration ({n} leaves)", n


# --- a singular point ----------------------------------------------------------------------

def singular_segment(g, segment):
    """Verify that S has certain opposite signs at the ends of the segment (two configurations
    (rho1, theta1, alpha)); returns the ball enclosures (rho1, rho2, rho3) of its joint vectors."""
    a, b = (_floats(e, 3) for e in segment)
    signs = [_sign(_item(kernels.slice_function(*[arb(x) for x in e], **g))) for e in (a, b)]
    if signs[0] * signs[1] != -1:
        raise Rejected("S does not take certain opposite signs at the witness segment's ends")
    X = [_hull(u, v) for u, v in zip(a, b)]
    legs = kernels.slice_leg_lengths_squared(*X, **g)
    legs = list(legs.ravel()) if hasattr(legs, "ravel") else list(legs)
    if not all(v > 0 for v in legs):
        raise Rejected("a leg length of the witness segment may be 0")
    return [X[0], legs[0].sqrt(), legs[1].sqrt()]


def _singular_point(g, claim, evidence):
    c, h = _box(claim)
    rho = singular_segment(g, evidence["segment"])
    if not all(r >= arb(ci) - arb(hi) and r <= arb(ci) + arb(hi) for r, ci, hi in zip(rho, c, h)):
        raise Rejected("the witness's joint vectors are not certainly inside the box")
    return f"the box {_vec(c)} +- {_vec(h)} holds a singular configuration", 1


# --- a distance ------------------------------------------------------------------------------

def _distance(g, claim, evidence):
    c = _floats(claim["center"], 3)
    w = _floats(claim["weights"], 3)
    lower, upper = _float(claim["lower"]), _float(claim["upper"])
    if not all(x > 0 for x in w) or not 0 <= lower <= upper:
        raise Rejected("weights must be > 0 and 0 <= lower <= upper")
    pieces = 0
    if lower > 0:
        h = _floats(evidence["half_widths"], 3)
        if not all(Fraction(lower) * Fraction(wi) <= Fraction(hi) for wi, hi in zip(w, h)):
            raise Rejected("the free box is smaller than lower x weights")
        _box({"center": claim["center"], "half_widths": evidence["half_widths"]})
        pieces += free_box_pieces(g, c, h, evidence["free_box"])
    rho = singular_segment(g, evidence["segment"])
    gap = [abs(r - arb(ci)) / arb(wi) for r, ci, wi in zip(rho, c, w)]
    if not all(x <= arb(upper) for x in gap):
        raise Rejected("the witness's singular point is not certainly within upper of the center")
    return f"the distance from {_vec(c)} to the singularity surface lies in [{lower!r}, {upper!r}]", pieces + 1


def _vec(values):
    return "(" + ", ".join(f"{v:.12g}" for v in values) + ")"


CHECKS = {"free box": _free_box, "singular point in box": _singular_point, "distance": _distance}
