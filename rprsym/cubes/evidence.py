"""The evidence of the largest cube's proof: the branch and bound's tree of boxes of centers, kept.

The search (rprsym.cubes.optimum) covers the joint range by a root box of centers and splits boxes
in eight; every box ends as a leaf with the reason of its bound, or is split.  `Tree` records that,
and `Tree.evidence` writes it in the proof format rprsym-proof/1, kind "largest cube"
(docs/proof-format.md): the tree in depth-first order, one token per box -- "8" split (its eight
children follow, in the order of OFFSETS), "O" a child outside the range, "W" a leaf bounded by a
verified singular point (the next entry of `witnesses`, an index into `segments`), "U" a leaf whose
center has no assembly mode (the next entry of `unreachable`, a cover proving it), "F" a leaf
bounded by its distance to the range's faces, "K" a leaf bounded by contacts followed over the box
(the next entry of `first_order`, rprsym.distance.first_order.evidence) -- and each depth's
half-width in `radii`.
"""

import numpy as np

from ..core import proof_files
from ..distance import first_order, index

# the eight children of a box, as signs of their offsets from its center (the proof's order)
OFFSETS = np.array([[i, j, k] for i in (-1, 1) for j in (-1, 1) for k in (-1, 1)], dtype=float)


class Tree:
    """The boxes of a branch and bound: each box a node (an int), split or settled as a leaf.

    `settle(node, why)` records a leaf's reason: ("W", configuration) its bound is a verified
    singular point's distance, ("U", cover) its center has no assembly mode, ("F",) its distance to
    the range's faces, ("K", followed) the first-order bound of its contacts.  `split(node, kids)`
    makes it internal (kids: 8 nodes, None where the child is outside the range)."""

    def __init__(self):
        self.count, self.why, self.kids, self.depth, self.radii = 0, {}, {}, {}, []

    def new(self, n, depth, radius):
        """n new nodes at a depth whose half-width is `radius`."""
        if depth == len(self.radii):
            self.radii.append(radius)
        nodes = list(range(self.count, self.count + n))
        self.count += n
        self.depth.update((k, depth) for k in nodes)
        return nodes

    def settle(self, node, why):
        self.why[node] = why

    def split(self, node, kids):
        self.kids[node] = kids

    def evidence(self, robot, root):
        """The "largest cube" evidence but for the lower bound's free box: root, radii, tree,
        segments, witnesses, unreachable, first_order."""
        tokens, witnesses, configs, covers, followed = [], [], {}, [], []
        stack = [0]
        while stack:
            node = stack.pop()
            if node is None:
                tokens.append("O")
            elif node in self.kids:
                tokens.append("8")
                stack.extend(reversed(self.kids[node]))
            else:
                why = self.why[node]
                tokens.append(why[0])
                if why[0] == "W":
                    witnesses.append(configs.setdefault(tuple(map(float, why[1])), len(configs)))
                elif why[0] == "U":
                    covers.append(why[1])
                elif why[0] == "K":
                    followed.append(first_order.evidence(why[1]))
        lo, hi = index.segments(robot, np.array(list(configs), dtype=float).reshape(-1, 3))
        return {"root": proof_files.hexes(root), "radii": proof_files.hexes(self.radii), "tree": "".join(tokens),
                "segments": [[proof_files.hexes(a), proof_files.hexes(b)] for a, b in zip(lo, hi)],
                "witnesses": witnesses, "unreachable": covers, "first_order": followed}
