"""The "robust free box" kind of the independent checker: a box free for every built robot.

The claim names a drawing and a tolerance (every length within its half-width of the drawing's); the
evidence is a binary tree of boxes of robots whose leaves cover that tolerance box, each leaf with a
free-box cover verified over the leaf's robots at once (the geometry as balls) -- see
docs/proof-format.md.  Part of rprsym.proofs: it imports nothing of the search.
"""

from fractions import Fraction

from flint import arb

from ..core.errors import InvalidProofError
from . import pieces, schema

LENGTHS = schema.GEOMETRY_FIELDS


def robust_free_box(g, claim, evidence):
    """Verify that no robot of the claim's tolerance box has a singular configuration in the box."""
    del g  # the drawing's balls: the leaves carry their own robots
    c, h = pieces.box(claim)
    drawing = [claim["geometry"][f].value for f in LENGTHS]
    widths = [claim["tolerance"][f].value for f in LENGTHS]  # the schema: each >= 0
    tree, nodes, covers = evidence["tree"], [_node(n) for n in evidence["nodes"]], evidence["covers"]
    if len(nodes) != len(tree) or tree.count("C") != len(covers):
        raise InvalidProofError("evidence: the tree, its nodes and its covers do not match in number")
    root = nodes[0]
    if not all(lo <= d - w and hi >= d + w for (lo, hi), d, w in zip(root["box"], drawing, widths)):
        raise pieces.Rejected("the root box of robots does not hold the claimed tolerance box")
    leaves = _walk(tree, nodes)
    count = 0
    for k, cover in zip(leaves, covers):
        count += pieces.free_box_pieces(_balls(nodes[k]), c, h, cover, (_exact(nodes[k]), nodes[k]["w"]))
    t = ", ".join(f"{f} +- {claim['tolerance'][f].text}" for f, w in zip(LENGTHS, widths) if w)
    return (f"the box {pieces.vec(c)} +- {pieces.vec(h)} holds no singular configuration of any robot built within "
            f"{t or 'no tolerance'} ({len(leaves)} boxes of robots, {count} leaves)"), count


def _node(node):
    """A box of robots: six centers and six half-widths >= 0 (floats: the schema), with its exact intervals."""
    m, w = node["lengths"], node["widths"]
    return {"m": m, "w": w, "box": [(Fraction(a) - Fraction(b), Fraction(a) + Fraction(b)) for a, b in zip(m, w)]}


def _walk(tree, nodes):
    """Check the tree of boxes of robots, depth-first (`S` a split, whose two subtrees follow; `C` a
    leaf), and that every split's two halves cover it; returns the leaves' positions.  Read from its
    end as prefix notation, with a stack of the subtrees read so far (no recursion: the depth is
    bounded by the string's length only): a `C` is a subtree, an `S` joins the two on top."""
    subtrees = []  # the start positions of complete subtrees, the first child on top
    for at in range(len(tree) - 1, -1, -1):
        if tree[at] == "S":
            if len(subtrees) < 2:
                raise pieces.Rejected("the tree of robots ends early (a split lacks a child)")
            first, second = subtrees.pop(), subtrees.pop()
            if not _covers(nodes[at]["box"], nodes[first]["box"], nodes[second]["box"]):
                raise pieces.Rejected(f"the two halves of box of robots {at} do not cover it")
        subtrees.append(at)
    if subtrees != [0]:
        raise pieces.Rejected("nodes left after the tree of robots")
    return [at for at, token in enumerate(tree) if token == "C"]


def _covers(parent, a, b):
    """True when the boxes a and b cover `parent`: both hold it along every length but one, along which
    their intervals overlap and reach both its ends (exactly)."""
    apart = [i for i, (p, x, y) in enumerate(zip(parent, a, b)) if not (x[0] <= p[0] and x[1] >= p[1] and y[0] <= p[0] and y[1] >= p[1])]
    if len(apart) > 1:
        return False
    if not apart:
        return True
    i = apart[0]
    (p_lo, p_hi), low, high = parent[i], *sorted((a[i], b[i]))
    return low[0] <= p_lo and high[1] >= p_hi and high[0] <= low[1]


def _balls(node):
    """The geometry over every robot of the node's box: each length the ball [m - w, m + w]."""
    return pieces.kernel_geometry(*(arb(m, w) for m, w in zip(node["m"], node["w"])))


def _exact(node):
    """The geometry of the node's center robot (its floats, exactly)."""
    return pieces.kernel_geometry(*(arb(m) for m in node["m"]))
