"""KKT aggregates: a pruning test of the free-box certificate around the surface's contacts with a box.

The certificate (rprsym.distance.certificates) prunes a sub-box X of slice coordinates z = (rho1,
theta1, alpha) where S excludes 0 (test S) or where a leg's enclosure misses the box (test L).  At
an edge contact both fail along the curve of the surface where the two legs trade places: there
every singular pose is outside the box through one leg or the other, never the same one over a
whole sub-box, so the sub-boxes shrink to the certified gap, and their number grows as gap^-1/2
(1.8e5 at CERTIFY_GAP for an edge contact of the paper's robot, against 4.5e3 at a vertex contact).

An aggregate combines the tests: for weights a_i >= 0, sides s_i = +-1 and any mu,

    F(z) = sum_i a_i s_i (rho_i(z) - b_i) + mu S(z),

b_i the box's upper bound of rho_i where s_i = +1, its lower one where s_i = -1.  If F > 0 on X,
then at every singular pose of X (S = 0) some s_i (rho_i - b_i) > 0: a leg length is outside the
box, so X is pruned (test F).  That holds for any a_i >= 0 and mu: a contact is a hint, never an
assumption.  At a contact z*, its KKT multipliers (rprsym.distance.contacts: the
active bounds' lambda_i and the surface's mu_c, sum_i lambda_i s_i grad rho_i = mu_c grad S) as a_i
and -mu_c make grad F vanish there, so the mean-value form F(m) + grad F(X) . (X - m) is tight to
second order, and F(z*) is the gap times sum a_i: sub-boxes of ~ sqrt(gap) suffice around z*.

Only edge contacts give aggregates.  At a face contact the one leg's test holds over thin sub-boxes
along the surface, and at a vertex contact the three legs' tests meet at a point: their sub-box
counts hardly grow as the gap shrinks (4.0e3 at 1e-3 L, 4.5e3 at 5e-8 L, Example 1's vertex
contact), and an aggregate there only costs its evaluations (the largest cube's search 10-11 s ->
12-14 s with them).
"""

import numpy as np
from flint import arb

from ..core import proof_files
from ..core.errors import InvalidBoxError
from ..core.intervals import Interval
from .contacts import Contact
from .forms import total


class Aggregates:
    """The KKT aggregates of one certificate's box: `add` one per edge contact, `positive` tests sub-boxes.

    ball_kernels : the robot's generated kernels on balls; lo, hi : the box's float bounds (3,),
    already rounded outwards; interval_kernels : the same on Intervals (rprsym.model.balls), for
    `positive` on Intervals."""

    def __init__(self, ball_kernels, lo, hi, interval_kernels=None):
        self.balls, self.lo, self.hi, self.intervals = ball_kernels, lo, hi, interval_kernels
        self.items = []  # (a (3,), s (3,), mu)

    def add(self, contact):
        """The aggregate of a contact (rprsym.distance.contacts.Contact, at the box's center): a_i its KKT
        multipliers lambda_i on the active bounds (clipped at 0), s_i its signs there, mu minus its
        surface multiplier, so that grad F = sum lambda_i s_i grad rho_i - mu_c grad S vanishes at it.
        Returns (a, s, mu), also kept in self.items; None (nothing kept) unless it is an edge contact
        whose multipliers solve its stationarity.  InvalidBoxError if it is not a Contact."""
        if not isinstance(contact, Contact):
            raise InvalidBoxError(f"a contact hint must be an rprsym.distance.contacts.Contact, got {contact!r}")
        if contact.kind != "edge" or contact.surface_multiplier is None:  # see the module docstring
            return None
        a, s = np.zeros(3), np.ones(3)
        a[list(contact.active)] = np.maximum(contact.multipliers, 0.0)
        s[list(contact.active)] = contact.signs
        self.items.append((a, s, -contact.surface_multiplier))
        return self.items[-1]

    def positive(self, X, m):
        """(n,) True where some aggregate is certainly > 0 on the sub-box (balls X, three object arrays;
        m their exact midpoints, three arrays of arb), by its mean-value form around the midpoint.  X
        and m may be Intervals instead (rprsym.core.intervals): the same forms, the batch at once."""
        out = np.zeros(len(X[0]), dtype=bool)
        if not self.items or not len(out):
            return out
        if isinstance(X[0], Interval):
            kernels, certain = self.intervals, Interval.positive
        else:
            kernels, certain = self.balls, lambda f: np.array([v > 0 for v in f], dtype=bool)
        offsets = [X[j] - m[j] for j in range(3)]
        legs, at = kernels.slice_leg_lengths(*m), kernels.slice_function(*m)
        dz, ds = kernels.slice_leg_lengths_jacobian(*X), kernels.slice_function_gradient(*X)
        rho = [m[0], legs[:, 0], legs[:, 1]]
        d_rho = [[1.0, 0.0, 0.0]] + [[dz[:, k, j] for j in range(3)] for k in (0, 1)]
        for a, s, mu in self.items:
            # a_i s_i (s_i = +-1), mu and the box's bounds are floats, exact in either arithmetic
            terms = [(i, float(a[i] * s[i]), float(self.hi[i] if s[i] > 0 else self.lo[i])) for i in range(3) if a[i] > 0]
            f = float(mu) * at + total([w * (rho[i] - b) for i, w, b in terms])
            for j in range(3):
                f = f + (float(mu) * ds[:, j] + total([w * d_rho[i][j] for i, w, _ in terms])) * offsets[j]
            out |= certain(f)
        return out

    def evidence(self):
        """{"aggregates": [...]} for a proof (docs/proof-format.md; weights and mu as hexadecimal floats,
        sides as ints), or {} when there are none."""
        items = [{"weights": proof_files.hexes(a), "sides": [int(v) for v in s], "mu": float(mu).hex()} for a, s, mu in self.items]
        return {"aggregates": items} if items else {}
