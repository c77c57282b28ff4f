"""The checker of a "slice complete" proof: a cover of the torus of (theta1, alpha) at rho1 by cells
where S has no zero or where its zeros form one arc through a given witness (docs/proof-format.md).

Part of the independent checker (rprsym.proofs.checker); it shares no code with the tracer or with
rprsym.singular.completeness, which wrote the cover.  S(theta1, alpha) = T(theta1) M U(alpha)^T at the
slice's rho1, M = kernels.slice_fourier (5 x 5), T and U the harmonics (1, cos, sin, cos 2x, sin 2x);
the cover's coordinates are (u, v) = (theta1, alpha) - offset.
"""

from fractions import Fraction

import numpy as np
from flint import arb

from .. import kernels
from . import pieces


def _harmonics(x, order):
    """The order-th derivative of (1, cos x, sin x, cos 2x, sin 2x) at the ball x (order 0 to 3)."""
    c, s, c2, s2 = x.cos(), x.sin(), (2 * x).cos(), (2 * x).sin()
    return ([arb(1), c, s, c2, s2], [arb(0), -s, c, -2 * s2, 2 * c2], [arb(0), -c, -s, -4 * c2, -4 * s2],
            [arb(0), s, -c, 8 * s2, -8 * c2])[order]


def _ball(lo, hi):
    return arb(lo) if lo == hi else pieces.hull(lo, hi)


class _S:
    """S and its derivatives over boxes (u0, u1, v0, v1) of the cover's coordinates, in balls."""

    def __init__(self, g, rho1, offset):
        self.M = np.asarray(kernels.slice_fourier(arb(rho1), **g), dtype=object).reshape(5, 5)
        self.offset = arb(offset)

    def direct(self, u0, u1, v0, v1, du=0, dv=0):
        t = _harmonics(_ball(u0, u1) + self.offset, du)
        a = _harmonics(_ball(v0, v1) + self.offset, dv)
        return sum(t[i] * sum(self.M[i][j] * a[j] for j in range(5)) for i in range(5))

    def value(self, u0, u1, v0, v1, du=0, dv=0):
        """The mean-value enclosure around the box's float center."""
        um, vm = 0.5 * (u0 + u1), 0.5 * (v0 + v1)
        out = self.direct(um, um, vm, vm, du, dv)
        if u1 > u0:
            out += self.direct(u0, u1, v0, v1, du + 1, dv) * (pieces.hull(u0, u1) - arb(um))
        if v1 > v0:
            out += self.direct(u0, u1, v0, v1, du, dv + 1) * (pieces.hull(v0, v1) - arb(vm))
        return out

    def certain(self, box, du=0, dv=0):
        return pieces.sign(self.direct(*box, du, dv)) or pieces.sign(self.value(*box, du, dv))


def _taylor_excludes(f, box):
    u0, u1, v0, v1 = box
    um, vm = 0.5 * (u0 + u1), 0.5 * (v0 + v1)
    du, dv = pieces.hull(u0, u1) - arb(um), pieces.hull(v0, v1) - arb(vm)
    c = (um, um, vm, vm)
    t = (f.direct(*c) + f.direct(*c, 1, 0) * du + f.direct(*c, 0, 1) * dv
         + (f.direct(*box, 2, 0) * du * du + 2 * f.direct(*box, 1, 1) * du * dv + f.direct(*box, 0, 2) * dv * dv) / 2)
    return bool(pieces.sign(t))


def _edges(box, axis):
    """The cell's two edges across `axis` (its low and high ends in that coordinate) and the coordinate along them."""
    u0, u1, v0, v1 = box
    if axis == "alpha":
        return (u0, u1, v0, v0), (u0, u1, v1, v1), (1, 0)
    return (u0, u0, v0, v1), (u1, u1, v0, v1), (0, 1)


def _excluded(f, box):
    """S has no zero on the cell: a certain sign (direct or Taylor), or S monotone across it (sigma
    the slope's sign along an axis) from a positive edge or up to a negative one."""
    if pieces.sign(f.direct(*box)) or _taylor_excludes(f, box):
        return True
    for axis, d in (("alpha", (0, 1)), ("theta1", (1, 0))):
        sigma = pieces.sign(f.direct(*box, *d))
        low, high, _ = _edges(box, axis)
        if sigma and (sigma * f.certain(low) == 1 or sigma * f.certain(high) == -1):
            return True
    return False


def _edge_interval(f, edge, along, side):
    """{side * S >= 0} on the edge is an interval: S of certain sign, monotone along it, or side * S concave."""
    if f.certain(edge) or f.certain(edge, *along):
        return True
    return side * pieces.sign(f.direct(*edge, 2 * along[0], 2 * along[1])) == -1


def _strand(f, box, axis, witness, reach):
    """The zeros in the cell form one arc (S monotone along `axis`, the edge sets intervals) and the
    arc passes within `reach` of the witness (S of opposite certain signs at witness -+ reach along axis)."""
    d = (0, 1) if axis == "alpha" else (1, 0)
    sigma = pieces.sign(f.direct(*box, *d))
    low, high, along = _edges(box, axis)
    if not (sigma and _edge_interval(f, low, along, -sigma) and _edge_interval(f, high, along, sigma)):
        return False
    u0, u1, v0, v1 = box
    u, v = witness
    if not (u0 <= u <= u1 and v0 <= v <= v1):
        return False
    if axis == "alpha":
        ends = [f.direct(u, u, x, x) for x in (max(v - reach, v0), min(v + reach, v1))]
    else:
        ends = [f.direct(x, x, v, v) for x in (max(u - reach, u0), min(u + reach, u1))]
    return pieces.sign(ends[0]) * pieces.sign(ends[1]) == -1


def slice_complete(g, claim, evidence):
    """Check a "slice complete" claim: its words and the cells verified."""
    rho1, offset, reach, half = claim["rho1"], evidence["offset"], claim["witness_distance"], evidence["half_side"]
    if not Fraction(half) >= pieces.PI_ABOVE:
        raise pieces.Rejected("the cover's side must be at least 2 pi (half_side >= pi)")
    f, tree, strands = _S(g, rho1, offset), evidence["tree"], iter(evidence["strands"])
    stack, at, cells, arcs = [(-half, half, -half, half)], 0, 0, 0
    while stack:
        box = stack.pop()
        if at >= len(tree):
            raise pieces.Rejected("the tree ends early (a cell is missing)")
        token = tree[at]
        if token in ("T", "A"):
            j = 0 if token == "T" else 2
            m = 0.5 * (box[j] + box[j + 1])
            if not box[j] < m < box[j + 1]:
                raise pieces.Rejected(f"node {at}: a split too narrow to halve")
            lower, upper = list(box), list(box)
            lower[j + 1] = upper[j] = m
            stack += [tuple(upper), tuple(lower)]
        elif token == "E":
            if not _excluded(f, box):
                raise pieces.Rejected(f"node {at} (E): S may vanish on the cell")
        elif token == "S":
            entry = next(strands, None)
            if entry is None:
                raise pieces.Rejected(f"node {at} (S): no strand entry left")
            axis, witness = entry[0], entry[1:]
            if not _strand(f, box, axis, witness, reach):
                raise pieces.Rejected(f"node {at} (S): not one arc through its witness")
            arcs += 1
        cells += token in ("E", "S")
        at += 1
    if at != len(tree) or next(strands, None) is not None:
        raise pieces.Rejected("tokens or strand entries left after the tree")
    return (f"at rho1 = {rho1!r} every singular configuration lies on one of {arcs} arcs, each within {reach!r} rad of its "
            f"witness ({cells} cells)"), cells
