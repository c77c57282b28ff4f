"""The pieces a proof is made of, verified: numbers read exactly, covers of boxes, singular segments.

Part of the independent checker (rprsym.proofs.checker): its trusted base is python-flint and the
generated kernels; docs/proof-format.md specifies each piece.  Every failure raises Rejected with
the first failing piece.
"""

from fractions import Fraction

import numpy as np
from flint import arb

from .. import kernels

PI_ABOVE = Fraction("3.14159265358979323846264338328")  # > pi: the angle cover must reach past +- this


class Rejected(Exception):
    """A piece of the evidence that does not verify (the message says which and why)."""


# --- numbers (the claims' floats are compared exactly, as fractions) -------------------------------

def hull(a, b):
    return arb(a).union(arb(b))


def box(claim):
    """The claimed box: (center, half-widths) with c_i - h_i > 0 (exactly): every joint vector of the
    box has positive leg lengths (the schema has h_i > 0 already)."""
    c, h = claim["center"], claim["half_widths"]
    if not all(Fraction(a) > Fraction(b) for a, b in zip(c, h)):
        raise Rejected("the box must have leg lengths > 0 (center - half-width > 0)")
    return c, h


def sign(ball):
    return 1 if ball > 0 else -1 if ball < 0 else 0


# --- free box --------------------------------------------------------------------------------


def kernel_geometry(a2x, a3x, a3y, d1, d2, d3):
    """The kernels' geometry from six length balls: b3x = (d1^2 + d3^2 - d2^2) / (2 d1), b3y =
    sqrt(d3^2 - b3x^2) (B3 left of B1->B2); Rejected unless a2x > 0, d1 > 0 and b3y^2 > 0 certainly
    (every robot of the balls a valid manipulator)."""
    b3x = (d1 * d1 + d3 * d3 - d2 * d2) / (2 * d1)
    b3y_sq = d3 * d3 - b3x * b3x
    if not (a2x > 0 and d1 > 0 and b3y_sq > 0):
        raise Rejected("the geometry is not a valid manipulator (a2x > 0, d1 > 0 and a platform triangle needed)")
    return {"a2x": a2x, "a3x": a3x, "a3y": a3y, "d1": d1, "b3x": b3x, "b3y": b3y_sq.sqrt()}


class _FreeBox:
    """The leaves of a free box's cover, verified against the box c +- h in batches (object arrays
    of balls through the kernels).  With `drawing` (a robust proof's leaf: the kernels' geometry of its
    center robot, inside the balls of g, and the six half-widths of its lengths) also the mean-value
    forms in the six lengths around that robot.  `aggregates`: the evidence's KKT aggregates, [(a, s,
    mu)] (see `aggregates`)."""

    def __init__(self, g, c, h, drawing=None, aggregates=()):
        self.g, self.aggregates = g, aggregates
        self.drawing, widths = drawing if drawing is not None else (None, ())
        # d(kernel geometry)/d(lengths) over the leaf's robots, one column per length, with l - l0 in [-w, w]
        jacobian = np.asarray(kernels.geometry_jacobian(**g), dtype=object).reshape(6, 6) if widths else None
        self.lengths = [(jacobian[:, i], arb(0, w)) for i, w in enumerate(widths) if w > 0]
        self.bounds = [(arb(c[i]) - arb(h[i]), arb(c[i]) + arb(h[i])) for i in range(3)]  # (lo, hi) of rho1, rho2, rho3
        # the box's rho2, rho3 bounds squared, exactly enclosed
        self.lo_sq = [(arb(c[i]) - arb(h[i])) ** 2 for i in (1, 2)]
        self.hi_sq = [(arb(c[i]) + arb(h[i])) ** 2 for i in (1, 2)]
        self.lo = [arb(c[i]) - arb(h[i]) for i in (1, 2)]
        self.hi = [arb(c[i]) + arb(h[i]) for i in (1, 2)]

    def legs_outside(self, lo, hi):
        """(n,) True where the leaf's rho2 or rho3 enclosure certainly misses the box: the enclosure of
        rho^2, or the mean-value form rho(m) + d rho/dz (X) (X - m) around the float midpoint m; with a
        drawing rho(m; drawing) + d rho/dz (X) (X - m) + d rho/dg (X) dg/dl (l - drawing) instead."""
        X = _balls(lo, hi)
        r = np.asarray(kernels.slice_leg_lengths_squared(*X, **self.g), dtype=object).reshape(len(lo), 2)
        out = np.array([any(v[k] < self.lo_sq[k] or v[k] > self.hi_sq[k] for k in (0, 1)) for v in r], dtype=bool)
        rest = np.flatnonzero(~out)
        if len(rest):
            Xr, mb = _rest(X, lo, hi, rest)
            dz = np.asarray(kernels.slice_leg_lengths_jacobian(*Xr, **self.g), dtype=object).reshape(len(rest), 2, 3)
            at = np.asarray(kernels.slice_leg_lengths(*mb, **(self.drawing or self.g)), dtype=object).reshape(len(rest), 2)
            dg = None if self.drawing is None else \
                np.asarray(kernels.slice_leg_lengths_geometry_jacobian(*Xr, **self.g), dtype=object).reshape(len(rest), 2, 6)
            for k in (0, 1):
                v = at[:, k] + sum(dz[:, k, j] * (Xr[j] - mb[j]) for j in range(3))
                if dg is not None:
                    v = v + self.in_lengths(dg[:, k])
                out[rest] |= [b < self.lo[k] or b > self.hi[k] for b in v]
        return out

    def excludes_zero(self, lo, hi):
        """(n,) True where S certainly has no zero on the leaf: directly, or by the mean-value form
        S(m) + grad S(X) . (X - m) around the float midpoint m (an exact point); with a drawing also
        S(m; drawing) + grad S(X) . (X - m) + dS/dg (X) dg/dl . (l - drawing)."""
        X = _balls(lo, hi)
        s = np.asarray(kernels.slice_function(*X, **self.g), dtype=object).ravel()
        ok = np.array([v > 0 or v < 0 for v in s], dtype=bool)
        rest = np.flatnonzero(~ok)
        if len(rest):
            Xr, mb = _rest(X, lo, hi, rest)
            grad = np.asarray(kernels.slice_function_gradient(*Xr, **self.g), dtype=object).reshape(len(rest), 3)
            along = sum(grad[:, j] * (Xr[j] - mb[j]) for j in range(3))
            mv = np.asarray(kernels.slice_function(*mb, **self.g), dtype=object).ravel() + along
            ok[rest] = [v > 0 or v < 0 for v in mv]
            if self.drawing is not None:
                dg = np.asarray(kernels.slice_function_geometry_gradient(*Xr, **self.g), dtype=object).reshape(len(rest), 6)
                mg = np.asarray(kernels.slice_function(*mb, **self.drawing), dtype=object).ravel() + along
                mg = mg + self.in_lengths(dg)
                ok[rest] |= [v > 0 or v < 0 for v in mg]
        return ok

    def in_lengths(self, dg):
        """sum over the lengths l of (df/dg . dg/dl) (l - l0), from df/dg (n, 6) in the kernels' geometry."""
        return sum(sum(dg[:, j] * column[j] for j in range(6)) * offset for column, offset in self.lengths)

    def aggregate_positive(self, lo, hi):
        """(n,) True where some aggregate F = sum_i a_i s_i (rho_i - b_i) + mu S is certainly > 0 on the
        leaf, by its mean-value form F(m) + grad F (X) . (X - m) around the float midpoint m; b_i is
        the box's upper bound of rho_i where s_i = +1, its lower one where s_i = -1.  Where S = 0 and
        F > 0, some s_i (rho_i - b_i) > 0 (every a_i >= 0): a leg length is outside the box."""
        n = len(lo)
        out = np.zeros(n, dtype=bool)
        if not self.aggregates:
            return out
        X, mb = _rest(_balls(lo, hi), lo, hi, np.arange(n))
        legs = np.asarray(kernels.slice_leg_lengths(*mb, **self.g), dtype=object).reshape(n, 2)
        at = np.asarray(kernels.slice_function(*mb, **self.g), dtype=object).ravel()
        dz = np.asarray(kernels.slice_leg_lengths_jacobian(*X, **self.g), dtype=object).reshape(n, 2, 3)
        ds = np.asarray(kernels.slice_function_gradient(*X, **self.g), dtype=object).reshape(n, 3)
        rho = [mb[0], legs[:, 0], legs[:, 1]]
        d_rho = [[arb(1), arb(0), arb(0)]] + [[dz[:, k, j] for j in range(3)] for k in (0, 1)]
        for a, s, mu in self.aggregates:
            f, grad = arb(mu) * at, [arb(mu) * ds[:, j] for j in range(3)]
            for i in range(3):
                if a[i] > 0:
                    w = arb(a[i]) * s[i]
                    f = f + w * (rho[i] - self.bounds[i][0 if s[i] < 0 else 1])
                    grad = [grad[j] + w * d_rho[i][j] for j in range(3)]
            f = f + sum(grad[j] * (X[j] - mb[j]) for j in range(3))
            out |= np.array([v > 0 for v in f], dtype=bool)
        return out


def aggregates(evidence):
    """The evidence's KKT aggregates as [(a, s, mu)]: weights a (3 numbers, each >= 0, one > 0), sides
    s (3 of -1 or +1), mu (a number); none when the evidence lists none."""
    out = []
    for item in evidence.get("aggregates", []):
        a, s, mu = item["weights"], item["sides"], item["mu"]
        if not any(x > 0 for x in a):
            raise Rejected("an aggregate's weights must be >= 0, one of them > 0")
        out.append((a, s, mu))
    return out


def _rest(X, lo, hi, rest):
    """The balls of the leaves `rest` and their float midpoints as exact balls."""
    m = [0.5 * (lo[rest, j] + hi[rest, j]) for j in range(3)]
    return [x[rest] for x in X], [np.array([arb(float(v)) for v in col], dtype=object) for col in m]


def _balls(lo, hi):
    """Three object arrays of balls holding the boxes [lo, hi] (n, 3) exactly."""
    return [np.array([hull(a, b) for a, b in zip(lo[:, j], hi[:, j])], dtype=object) for j in range(3)]


def entries(value):
    """A kernel's output on balls as a flat list (an object array, or one ball)."""
    return list(value.ravel()) if hasattr(value, "ravel") else [value]


def _parse(tokens, lo, hi, leaves):
    """Parse a cell's depth-first token string (single characters: the schema read it): split tokens
    R/T/A halve the box at the float midpoint (both halves share it: they tile the parent exactly),
    leaves L/S/F are collected with their box.  An explicit stack, not recursion: the depth of a tree
    is bounded by the string's length only."""
    stack, at = [(lo, hi)], 0
    while stack:
        lo, hi = stack.pop()
        if at >= len(tokens):
            raise Rejected("a cell's tree ends early (a leaf is missing)")
        t = tokens[at]
        at += 1
        if t in ("L", "S", "F"):
            leaves.append((t, lo, hi))
            continue
        axis = ("R", "T", "A").index(t)
        m = 0.5 * (lo[axis] + hi[axis])
        if not lo[axis] < m < hi[axis]:
            raise Rejected("a split of a cell too narrow to halve")
        upper_lo, lower_hi = list(lo), list(hi)
        upper_lo[axis] = lower_hi[axis] = m
        stack += [(upper_lo, hi), (lo, lower_hi)]  # the lower half is parsed first
    if at != len(tokens):
        raise Rejected("tokens left after a cell's tree")


def free_box_pieces(g, c, h, evidence, drawing=None):
    """Verify a free-box cover of the box c +- h (with `drawing`, a robust proof's leaf: see _FreeBox);
    returns the number of leaves verified."""
    r_lo, r_hi = evidence["rho1"]
    if not (Fraction(r_lo) <= Fraction(c[0]) - Fraction(h[0]) and Fraction(r_hi) >= Fraction(c[0]) + Fraction(h[0])):
        raise Rejected("the cover's rho1 range does not hold the box's")
    return cover_pieces(g, c, h, r_lo, r_hi, evidence, "LSF", drawing)


def unreachable_pieces(g, q, evidence):
    """Verify a cover proving that the joint vector q (> 0) has no configuration: L leaves only,
    against the box q +- 0; returns the number of leaves verified."""
    if not all(Fraction(x) > 0 for x in q):
        raise Rejected("an unreachable center must have leg lengths > 0")
    return cover_pieces(g, q, [0.0] * 3, q[0], q[0], evidence, "L")


def cover_pieces(g, c, h, r_lo, r_hi, evidence, reasons, drawing=None):
    """Verify the cover [r_lo, r_hi] x (edges)^2 of cells whose leaves have one of `reasons`
    against the box c +- h (h may be 0: a point); returns the number of leaves verified."""
    edges = evidence["edges"]
    n = len(edges) - 1
    if n < 1 or any(not a < b for a, b in zip(edges, edges[1:])):
        raise Rejected("the cover's angle edges must be 2 or more increasing numbers")
    if not (Fraction(edges[0]) <= -PI_ABOVE and Fraction(edges[-1]) >= PI_ABOVE):
        raise Rejected("the cover's angle edges do not reach -pi and pi")
    cells = evidence["cells"]
    if len(cells) != n * n:
        raise Rejected(f"the cover has {len(cells)} cells, not {n * n}")
    leaves = []
    for k, tokens in enumerate(cells):
        i, j = divmod(k, n)
        first = len(leaves)
        try:
            _parse(tokens, [r_lo, edges[i], edges[j]], [r_hi, edges[i + 1], edges[j + 1]], leaves)
        except Rejected as e:
            raise Rejected(f"cell {k}: {e}") from None
        leaves[first:] = [(k, m + 1, *leaf) for m, leaf in enumerate(leaves[first:])]
    if any(x[2] not in reasons for x in leaves):
        raise Rejected(f"a leaf's reason is not one of {', '.join(reasons)}")
    test = _FreeBox(g, c, h, drawing, aggregates(evidence))
    for reason, verify, why in (("L", test.legs_outside, "its leg lengths may lie in the box"),
                                ("S", test.excludes_zero, "S may vanish on it"),
                                ("F", test.aggregate_positive, "no aggregate is certainly > 0 on it")):
        rows = [x for x in leaves if x[2] == reason]
        if not rows:
            continue
        ok = verify(np.array([x[3] for x in rows], dtype=float), np.array([x[4] for x in rows], dtype=float))
        if not ok.all():
            k, n = rows[int(np.argmin(ok))][:2]
            raise Rejected(f"cell {k}, leaf {n} ({reason}): {why}")
    return len(leaves)


def singular_segment(g, segment):
    """Verify that S has certain opposite signs at the ends of the segment (two configurations
    (rho1, theta1, alpha)); returns the ball enclosures (rho1, rho2, rho3) of its joint vectors."""
    a, b = segment  # the schema has rho1 > 0 at both ends, so on the whole segment
    signs = [sign(entries(kernels.slice_function(*[arb(x) for x in e], **g))[0]) for e in (a, b)]
    if signs[0] * signs[1] != -1:
        raise Rejected("S does not take certain opposite signs at the witness segment's ends")
    X = [hull(u, v) for u, v in zip(a, b)]
    legs = entries(kernels.slice_leg_lengths_squared(*X, **g))
    if not all(v > 0 for v in legs):
        raise Rejected("a leg length of the witness segment may be 0")
    return [X[0], legs[0].sqrt(), legs[1].sqrt()]


def vec(values):
    """Floats as a verdict prints them: each the shortest decimal that reads back as the same double."""
    return "(" + ", ".join(repr(float(v)) for v in values) + ")"
