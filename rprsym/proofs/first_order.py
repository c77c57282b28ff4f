"""The checker of a largest-cube proof's first-order leaf (`K`): contacts followed over a box of centers.

Part of the independent checker (rprsym.proofs.checker); it shares no code with the search
(rprsym.distance.first_order) and redoes every Krawczyk test from the numbers in the file
(docs/proof-format.md).  For a contact row (signs d, offsets o, box U = arb(mid_i, rad_i), matrix Y,
weight lambda) and the box of centers c +- r, the follow system in u = (rho1, theta1, alpha, t) is
G(u; x) = (q(z) - x - o - t d, S(z)), q(z) = (rho1, rho2, rho3) (kernels.slice_leg_lengths), and

    K = mid - Y G(mid; c) + Y E [-r, r]^3 + (I - Y J(U)) (U - mid),   E = [I3; 0],

J(U) the kernels' enclosure of dG/du over U.  K in the interior of U proves that for every center x of
the box one zero of G(.; x) lies in U: a singular configuration whose joint vector is x + o + t(x) d,
with t(x) in A + g . (x - c), A = mid_t - (Y G(mid; c))_t + ((I - Y J(U)) (U - mid))_t and g the t-row of
Y's first three columns.  J(U) is the mean-value form of the kernels' derivatives around mid
(their Hessians over U), not their direct enclosure over U, which is many times wider.  With t > 0 on K, d(x) <= max(t(x), max |o|); over the rows,
min_k t_k(x) <= (sum lambda A + r |sum lambda g|_1) / sum lambda.
"""

from fractions import Fraction

from flint import arb, arb_mat

from .. import kernels
from . import pieces


def _jacobian(g, U, z, d):
    """J(U), the enclosure of dG/du over U: rows 1-3 by the mean-value form around the exact point z
    (U's midpoint), dq/dz(z) + d^2q/dz dz_j (U) (U_j - z_j) and grad S(z) + d grad S/dz_j (U) (U_j - z_j)."""
    step = [x - m for x, m in zip(U[:3], z)]
    jl = pieces.entries(kernels.slice_leg_lengths_jacobian(*z, **g))
    hl = pieces.entries(kernels.slice_leg_lengths_hessian(*U[:3], **g))
    grad = pieces.entries(kernels.slice_function_gradient(*z, **g))
    hs = pieces.entries(kernels.slice_function_hessian(*U[:3], **g))
    legs = [[jl[3 * k + i] + sum((hl[9 * k + 3 * i + j] * step[j] for j in range(3)), arb(0)) for i in range(3)] for k in range(2)]
    grad = [grad[i] + sum((hs[3 * i + j] * step[j] for j in range(3)), arb(0)) for i in range(3)]
    return arb_mat([[1, 0, 0, -d[0]], [*legs[0], -d[1]], [*legs[1], -d[2]], [*grad, 0]])


def _row(g, c, r, row, at):
    """Verify one contact row over the box c +- r: (A, g as 3 balls, lambda, max |o| as a Fraction)."""
    d, o, mid, rad, lam = row["signs"], row["offsets"], row["mid"], row["rad"], row["weight"]
    Y = arb_mat(4, 4, row["inverse"])
    if not any(d) or any(o[i] != 0 for i in range(3) if d[i]):
        raise pieces.Rejected(f"node {at} (K): signs must not all be 0, and offsets must be 0 on the signed axes")
    U = [arb(m, w) for m, w in zip(mid, rad)]
    if not U[0] > 0:
        raise pieces.Rejected(f"node {at} (K): rho1 may be <= 0 on the box U (a leg length)")
    if not all(v > 0 for v in pieces.entries(kernels.slice_leg_lengths_squared(*U[:3], **g))):
        raise pieces.Rejected(f"node {at} (K): a leg length may be 0 on the box U")
    z = [arb(v) for v in mid[:3]]
    legs = pieces.entries(kernels.slice_leg_lengths(*z, **g))
    q = [z[0], legs[0], legs[1]]
    G = arb_mat([[q[i] - arb(c[i]) - arb(o[i]) - arb(mid[3]) * d[i]] for i in range(3)] + [[pieces.entries(kernels.slice_function(*z, **g))[0]]])
    J = _jacobian(g, U, z, d)
    YG = Y * G
    box = arb(0, r)
    YEB = [sum((Y[i, j] * box for j in range(3)), arb(0)) for i in range(4)]
    rest = (arb_mat([[int(i == j) for j in range(4)] for i in range(4)]) - Y * J) * arb_mat([[x - m] for x, m in zip(U, mid)])
    K = [mid[i] - YG[i, 0] + YEB[i] + rest[i, 0] for i in range(4)]
    if not all(x.contains_interior(k) for x, k in zip(U, K)):
        raise pieces.Rejected(f"node {at} (K): the Krawczyk operator does not lie inside the box U")
    if not K[3] > 0:
        raise pieces.Rejected(f"node {at} (K): t may be <= 0 on the box")
    return mid[3] - YG[3, 0] + rest[3, 0], [Y[3, j] for j in range(3)], lam, max((abs(Fraction(o[i])) for i in range(3) if not d[i]), default=Fraction(0))


def leaf_bound(g, c, r, rows, at):
    """Verify a K leaf's rows (a non-empty list) over the box c +- r: the bound of every center's
    objective, as (a ball, the largest offset |o| of a row, a Fraction): both must be <= upper."""
    if not isinstance(rows, list) or not rows:
        raise pieces.Rejected(f"node {at} (K): no contact rows")
    checked = [_row(g, c, r, row, at) for row in rows]
    lam = [arb(x[2]) for x in checked]
    slope = sum((abs(sum((w * x[1][j] for w, x in zip(lam, checked)), arb(0))) for j in range(3)), arb(0))
    value = (sum((w * x[0] for w, x in zip(lam, checked)), arb(0)) + r * slope) / sum(lam, arb(0))
    return value, max(x[3] for x in checked)
