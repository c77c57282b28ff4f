"""A free-box certificate's cover as a proof writes it: each initial cell's tree of splits and leaves.

The certifier (rprsym.distance.certificates) refines its sub-boxes breadth first, all of a level at
once; a proof (docs/proof-format.md) lists each initial cell's tree depth first.  `Cover` follows
every live sub-box's path of splits and writes the trees.
"""

import numpy as np

AXES = "RTA"  # a proof's split tokens: rho1, theta1, alpha


class Cover:
    """The sub-boxes' places in the cover, for a proof: each live sub-box's initial cell and path
    of splits (axis letter and side, e.g. "T0A1"); leaves are kept with their reason, and
    `trees` writes each initial cell's tree in depth-first order, one token per node: R/T/A a
    split at the midpoint of rho1/theta1/alpha (its lower half first), L a leaf whose rho2 or rho3
    enclosure misses the box, S a leaf where S excludes 0, F a leaf where a KKT aggregate F is > 0."""

    def __init__(self, n):
        self.n, self.cell, self.path, self.done = n, np.arange(n), [""] * n, []

    def leaves(self, mask, reason):
        rows = np.flatnonzero(mask)
        self.done += [(int(self.cell[i]), self.path[i], reason) for i in rows]
        keep = np.flatnonzero(~np.asarray(mask))
        self.cell, self.path = self.cell[keep], [self.path[i] for i in keep]

    def split(self, axis):
        letters = [AXES[a] for a in axis]
        self.path = [p + a + "0" for p, a in zip(self.path, letters)] + [p + a + "1" for p, a in zip(self.path, letters)]
        self.cell = np.concatenate([self.cell, self.cell])

    def trees(self):
        by_cell = [[] for _ in range(self.n)]
        for cell, path, reason in self.done:
            by_cell[cell].append((path, reason))
        return ["".join(_tokens(path, reason) for path, reason in sorted(leaves)) for leaves in by_cell]


def _tokens(path, reason):
    """A leaf's tokens in its cell's depth-first order (leaves sorted by path, "0" before "1"): the
    splits entered just before it -- the nodes below the last upper side ("1") of its path -- and its reason."""
    pairs = [path[i:i + 2] for i in range(0, len(path), 2)]
    last = max((i for i, p in enumerate(pairs) if p[1] == "1"), default=-1)
    return "".join(p[0] for p in pairs[last + 1:]) + reason
