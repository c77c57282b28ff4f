"""The checker of a "largest cube" proof: the tree of boxes of centers covers the range, every leaf's
bound is at most the claimed upper bound, and the lower bound's cube is free (docs/proof-format.md).

Part of the independent checker (rprsym.proofs.checker); it shares no code with the search
(rprsym.cubes.optimum) that wrote the tree.
"""

from fractions import Fraction

from flint import arb

from ..core.errors import InvalidProofError
from . import first_order, motion, pieces

# --- the largest cube over a range ------------------------------------------------------------

OFFSETS = [(i, j, k) for i in (-1, 1) for j in (-1, 1) for k in (-1, 1)]  # the order of a split's eight children


class _Leaves:
    """A largest-cube tree's leaves verified against the claimed upper bound."""

    def __init__(self, g, claim, evidence, bounds):
        self.g, self.bounds, self.inside = g, bounds, claim["inside"]
        self.upper = claim["upper"]
        self.segments, self.witnesses, self.covers = evidence["segments"], iter(evidence["witnesses"]), iter(evidence["unreachable"])
        if any(k >= len(self.segments) for k in evidence["witnesses"]):
            raise InvalidProofError("evidence.witnesses: an index past the end of evidence.segments")
        self.followed = iter(evidence.get("first_order", []))
        self.enclosures, self.pieces, self.tightest = {}, 0, 0.0

    def leaf(self, token, c, r, at):
        """Verify leaf `token` of the box c +- r (the tree's node number `at`)."""
        if token == "O":
            if not any(Fraction(ci) - Fraction(r) > Fraction(hi) or Fraction(ci) + Fraction(r) < Fraction(lo)
                       for ci, (lo, hi) in zip(c, self.bounds)):
                raise pieces.Rejected(f"node {at} (O): the box meets the range")
            return
        self.pieces += 1
        if token == "W":
            k = _next(self.witnesses, f"node {at} (W): no witness left")
            if k not in self.enclosures:
                self.enclosures[k] = pieces.singular_segment(self.g, self.segments[k])
            bounds = [abs(rho - arb(ci)) + arb(r) for rho, ci in zip(self.enclosures[k], c)]
            if not all(b <= arb(self.upper) for b in bounds):
                raise pieces.Rejected(f"node {at} (W): witness {k} is not certainly within upper - r of the box's center")
            self.tightest = max(self.tightest, *(float(b.upper()) for b in bounds))
        elif token == "U":
            pieces.unreachable_pieces(self.g, c, _next(self.covers, f"node {at} (U): no cover left"))
            if not Fraction(r) <= Fraction(self.upper):
                raise pieces.Rejected(f"node {at} (U): the box's half-width exceeds upper")
            self.tightest = max(self.tightest, r)
        elif token == "K":
            value, offset = first_order.leaf_bound(self.g, c, r, _next(self.followed, f"node {at} (K): no contact rows left"), at)
            if not (value <= arb(self.upper) and offset <= Fraction(self.upper)):
                raise pieces.Rejected(f"node {at} (K): the first-order bound of the box is not certainly <= upper")
            self.tightest = max(self.tightest, float(value.upper()), float(offset))
        elif token == "F":
            faces = min(min(Fraction(ci) - Fraction(lo), Fraction(hi) - Fraction(ci)) for ci, (lo, hi) in zip(c, self.bounds))
            if not (self.inside is True and faces + Fraction(r) <= Fraction(self.upper)):
                raise pieces.Rejected(f"node {at} (F): the distance to the range's faces does not bound the box")
            self.tightest = max(self.tightest, float(faces + Fraction(r)))
        else:
            raise pieces.Rejected(f"node {at}: unknown token {token!r}")


def _next(items, why):
    item = next(items, None)
    if item is None:
        raise pieces.Rejected(why)
    return item


def _children(c, r, r_kid, at):
    """The eight children's centers of the box c +- r, after checking exactly that boxes of
    half-width r_kid around c_i -+ r/2 (rounded to floats) cover it."""
    low, high = [x - r / 2 for x in c], [x + r / 2 for x in c]
    F = Fraction
    for x, a, b in zip(c, low, high):
        if not (F(a) - F(r_kid) <= F(x) - F(r) and F(a) + F(r_kid) >= F(x) and F(b) - F(r_kid) <= F(x) and F(b) + F(r_kid) >= F(x) + F(r)):
            raise pieces.Rejected(f"node {at}: its children do not cover it")
    return [[(low, high)[(s + 1) // 2][axis] for axis, s in enumerate(signs)] for signs in OFFSETS]


def _tree_pieces(g, claim, evidence, bounds):
    """Verify the tree of boxes of centers: it covers the range and every leaf's bound is <= upper."""
    F = Fraction
    root, radii, tree = evidence["root"], evidence["radii"], evidence["tree"]
    if not all(F(x) - F(radii[0]) <= F(lo) and F(x) + F(radii[0]) >= F(hi) for x, (lo, hi) in zip(root, bounds)):
        raise pieces.Rejected("the root box does not hold the range")
    leaves = _Leaves(g, claim, evidence, bounds)
    stack, at = [(root, 0)], 0
    while stack:
        c, depth = stack.pop()
        if at >= len(tree):
            raise pieces.Rejected("the tree ends early (a node is missing)")
        if tree[at] == "8":
            if depth + 1 >= len(radii):
                raise pieces.Rejected(f"node {at}: no half-width for depth {depth + 1}")
            stack.extend((kid, depth + 1) for kid in reversed(_children(c, radii[depth], radii[depth + 1], at)))
        else:
            leaves.leaf(tree[at], c, radii[depth], at)
        at += 1
    if at != len(tree) or any(next(rest, None) is not None for rest in (leaves.witnesses, leaves.covers, leaves.followed)):
        raise pieces.Rejected("tokens, witnesses, covers or contact rows left after the tree")
    return leaves


def _lower_pieces(g, claim, evidence, bounds):
    """Verify the lower bound: the center has an assembly mode (a Krawczyk box of the evidence's
    `mode` holds exactly one configuration with its leg lengths) and the free box around it holds the
    cube center +- lower (inside the range with `inside`); returns the pieces verified."""
    F = Fraction
    center, lower = claim["center"], claim["lower"]
    if not all(k in evidence for k in ("half_widths", "free_box", "mode")):
        raise pieces.Rejected("a lower bound > 0 needs the evidence's half_widths, free_box and mode")
    if not all(F(lo) <= F(x) <= F(hi) for x, (lo, hi) in zip(center, bounds)):
        raise pieces.Rejected("the lower bound's center is outside the range")
    if claim["inside"] and not all(F(lo) <= F(x) - F(lower) and F(x) + F(lower) <= F(hi) for x, (lo, hi) in zip(center, bounds)):
        raise pieces.Rejected("the lower bound's cube is not inside the range")
    h = evidence["half_widths"]
    if not all(F(lower) <= F(x) for x in h):
        raise pieces.Rejected("the free box is smaller than the lower bound's cube")
    if not motion.holds_one(g, evidence["mode"], center):
        raise pieces.Rejected("the lower bound's center is not proved to have an assembly mode (its mode box fails the Krawczyk test)")
    pieces.box({"center": center, "half_widths": h})
    return 1 + pieces.free_box_pieces(g, center, h, evidence["free_box"])


def largest_cube(g, claim, evidence):
    """Check a "largest cube" claim: (its words, pieces verified, the tightest upper bound proved)."""
    bounds, center, lower, upper = claim["bounds"], claim["center"], claim["lower"], claim["upper"]
    if not all(lo < hi for lo, hi in bounds) or not lower <= upper:
        raise pieces.Rejected("the range must be 3 intervals lo < hi, and lower <= upper")
    leaves = _tree_pieces(g, claim, evidence, bounds)
    n = leaves.pieces + (_lower_pieces(g, claim, evidence, bounds) if lower > 0 else 0)
    words = "inside" if claim["inside"] else "centered in"
    region = " x ".join(f"[{lo!r}, {hi!r}]" for lo, hi in bounds)
    free = f"; {pieces.vec(center)} +- {lower!r} is free and its center has an assembly mode" if lower > 0 else ""
    return (f"the largest singularity-free cube {words} the range {region} (centers with an assembly mode) has half-width in "
            f"[{lower!r}, {upper!r}]{free} ({n} pieces)"), n, leaves.tightest
