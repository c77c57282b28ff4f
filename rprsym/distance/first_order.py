"""A first-order upper bound of the distance over a box of centers, proved (parametric Krawczyk).

The branch and bound on the largest cube (rprsym.cubes.optimum) bounds the distance d over a box of
centers B = c +- r by U(c) + r (d is 1-Lipschitz in the Chebyshev norm).  Near the optimum several
contacts are nearly active and the contacts' distances vary with slopes that cancel: this bound
follows each contact over the whole box.

A contact with witness q at the center c, active axes A and d = sign(q - c) on A (0 elsewhere), and
the offsets o = q - c on the other axes (0 on A), defines the follow system in u = (z, t), z =
(rho1, theta1, alpha) a configuration and t a length, for a center x:

    G(u; x) = (q(z) - x - o - t d,  S(z)) = 0        (4 equations; q(z) = (rho1, rho2(z), rho3(z)), Eq. (6)).

A zero is a singular configuration whose joint vector is x + o + t d, so d(x) <= max(|t|, |o|_inf).
G is linear in x: G(u; x) = G(u; c) - E (x - c), E = [I3; 0].  For a float point u~ (the contact's
configuration and distance), any float matrix Y (an approximate inverse of dG/du at u~) and a box U
around u~, the Krawczyk operator

    K(U, x) = u~ - Y G(u~; c) + Y E (x - c) + (I - Y J(U)) (U - u~),     J(U) encloses dG/du over U

(by the mean-value form of the kernels' derivatives with their Hessians over U: the kernels' direct
enclosure of the derivatives over U is tens of times wider) holds every zero of G(.; x) in U; and when K(U, B) (x - c in [-r, r]^3) lies in the interior of U, for
every x of B exactly one zero lies in U (Neumaier, Interval Methods for Systems of Equations, Thm.
5.1.8).  Its t-component is then t(x) in A + g . (x - c), with the ball A = t~ - (Y G(u~; c))_t +
((I - Y J(U)) (U - u~))_t, independent of x, and g the float t-row of Y E.  With t > 0 on K(U, B)
and weights lambda_k >= 0 over several contacts k, for every x of B:

    d(x) <= min_k max(t_k(x), |o_k|) <= max((sum lambda_k A_k + r |sum lambda_k g_k|_1) / sum lambda_k,  max |o_k|)

(the max of |o_k| over the contacts of weight > 0; vertex contacts have none).  Where a convex
combination of the contacts' gradients nearly cancels, this bound stays near d(c) on boxes much
larger than d* - d(c), where U(c) + r cannot.  The weights minimize the bound on the floats (`weights`); the bound itself is evaluated in ball arithmetic for those weights, so the
program's accuracy never enters the proof.  Every box U, matrix Y, offset and weight is written to the
"largest cube" proof (leaf `K`, docs/proof-format.md), whose checker redoes the test.
"""

import dataclasses
import itertools

import numpy as np
from flint import arb, arb_mat

from ..core import proof_files
from ..core.bounds import upper
from .contacts import follow_jacobian

ATTEMPTS = 4  # Krawczyk tests per contact, each on a box grown to the last operator's reach
GROWTH = 1.25  # a box's radii over the reach it must hold


@dataclasses.dataclass(frozen=True)
class Followed:
    """One contact followed over a box of centers: its follow system and the proved enclosure.

    signs : d (3 ints in -1, 0, 1); offsets : o (3 floats, 0 on the active axes); mid, rad : the
    box U = arb(mid_i, rad_i) (4 each); inverse : Y (4 x 4 floats); value : the ball A; slope : g
    (3 floats); offset : max |o_i| (a float, exact).
    """

    signs: tuple
    offsets: tuple
    mid: tuple
    rad: tuple
    inverse: np.ndarray
    value: object
    slope: np.ndarray
    offset: float


def _residual(balls, u, c, o, d):
    """G(u~; c) in balls: u~, c, o exact floats."""
    z = [arb(float(v)) for v in u[:3]]
    legs = balls.slice_leg_lengths(*z)
    q = [z[0], legs[0], legs[1]]
    S = np.asarray(balls.slice_function(*z), dtype=object).ravel()[0]
    return [q[i] - arb(float(c[i])) - arb(float(o[i])) - arb(float(u[3])) * int(d[i]) for i in range(3)] + [S]


def jacobian(balls, U, u, d):
    """J(U): the 4 x 4 enclosure of dG/du over the box U (4 balls around the float point u~): the
    mean-value form of the z-rows, dG/du(u~) + d^2G/du dz_j (U) (U_j - u~_j), whose width shrinks with
    U's (the kernels' direct enclosure over U counts the cancellations of S's terms as width)."""
    z = [arb(float(v)) for v in u[:3]]
    step = [x - float(m) for x, m in zip(U[:3], u[:3])]
    legs, legs_h = balls.slice_leg_lengths_jacobian(*z), balls.slice_leg_lengths_hessian(*U[:3])
    grad, grad_h = balls.slice_function_gradient(*z), balls.slice_function_hessian(*U[:3])
    legs = [[legs[k, i] + sum((legs_h[k, i, j] * step[j] for j in range(3)), arb(0)) for i in range(3)] for k in range(2)]
    grad = [grad[i] + sum((grad_h[i, j] * step[j] for j in range(3)), arb(0)) for i in range(3)]
    return arb_mat([[1, 0, 0, -int(d[0])], [*legs[0], -int(d[1])], [*legs[1], -int(d[2])], [*grad, 0]])


def _krawczyk(balls, u, rad, d, Y, YG, YEB):
    """(K(U, B) as 4 balls, the t-row's x-independent ball A) for U = arb(u~_i, rad_i); YG = Y G(u~; c)
    and YEB = Y E [-r, r]^3 (balls)."""
    U = _box(u, rad)
    rest = (arb_mat([[int(i == j) for j in range(4)] for i in range(4)]) - Y * jacobian(balls, U, u, d)) * arb_mat([[x - float(m)] for x, m in zip(U, u)])
    K = [float(u[i]) - YG[i, 0] + YEB[i] + rest[i, 0] for i in range(4)]
    return K, float(u[3]) - YG[3, 0] + rest[3, 0]


def follow_system(robot, c, contact):
    """The follow system of a contact at the center c in floats: (d, o, u~, Y), or None where its
    Jacobian is singular or the witness lies on a face of c's cube it is not active on."""
    q = np.asarray(contact.witness, dtype=float)
    active = list(contact.active)
    d = np.zeros(3)
    d[active] = np.sign(q - c)[active]
    if not np.all(d[active]):
        return None
    o = np.where(d == 0, q - c, 0.0)
    u = np.array([*contact.config, abs(q[active[0]] - c[active[0]])])
    try:
        Y = np.linalg.inv(follow_jacobian(robot, u[None], d[None])[0])
    except np.linalg.LinAlgError:
        return None
    return (d, o, u, Y) if np.all(np.isfinite(Y)) else None


def follow_over(balls, c, r, system):
    """A follow system (`follow_system`) proved over the box of centers c +- r: a Followed, or None
    (the Krawczyk test failed ATTEMPTS times, or t may reach 0 on the box).  balls : the robot's
    BallKernels; c : (3,) floats; r : float > 0."""
    d, o, u, Yf = system
    Y = arb_mat(Yf.tolist())
    YG = Y * arb_mat([[v] for v in _residual(balls, u, c, o, d)])
    box = arb(0, r)
    YEB = [sum((Y[i, j] * box for j in range(3)), arb(0)) for i in range(4)]
    rad = GROWTH * (np.abs(Yf[:, :3]).sum(axis=1) * r + np.array([upper(abs(YG[i, 0])) for i in range(4)])) + 1e-15 * (np.abs(u) + 1)
    for _ in range(ATTEMPTS):
        K, A = _krawczyk(balls, u, rad, d, Y, YG, YEB)
        if _inside(u, rad, K):
            return Followed(tuple(int(s) for s in d), tuple(map(float, o)), tuple(map(float, u)), tuple(map(float, rad)), Yf, A, Yf[3, :3].copy(),
                            float(np.max(np.abs(o))))
        rad = np.maximum(2 * rad, GROWTH * _reach(K, u))
        if not np.all(np.isfinite(rad)):
            return None
    return None


def _box(u, rad):
    return [arb(float(m), float(w)) for m, w in zip(u, rad)]


def _inside(u, rad, K):
    """K in the interior of U = arb(u~_i, rad_i), and t > 0 on it."""
    return all(x.contains_interior(k) for x, k in zip(_box(u, rad), K)) and K[3] > 0


def _reach(K, u):
    """The radii (4,) of the smallest box around u~ that holds K (floats, rounded up)."""
    return np.array([upper(abs(k - float(m))) for k, m in zip(K, u)])


def weights(values, slopes, r, target):
    """Weights lambda >= 0 (k,) for the floats a (k,) and g (k, 3): the one contact of least a_k +
    r |g_k|_1 when that reaches `target`, else the minimizer over the simplex of the convex,
    piecewise linear f(lambda) = sum lambda_k a_k + r |sum lambda_k g_k|_1.

    f is linear on the cells cut from the simplex by the planes sum lambda_k g_kj = 0, so it is
    least at a vertex of them: a support of m <= 4 contacts and m - 1 axes j on which sum lambda g_j
    = 0 (with sum lambda = 1, m equations).  Every such vertex is solved, in one batch per m."""
    single = values + r * np.abs(slopes).sum(axis=1)
    lam = (np.arange(len(values)) == np.argmin(single)).astype(float)
    if single.min() <= target:
        return lam
    best = single.min()
    for m in range(2, min(len(values), 4) + 1):
        support = np.array(list(itertools.combinations(range(len(values)), m)))
        axes = np.array(list(itertools.combinations(range(3), m - 1)))
        S, J = np.repeat(support, len(axes), axis=0), np.tile(axes, (len(support), 1))
        M = np.ones((len(S), m, m))
        M[:, 1:, :] = np.swapaxes(slopes[S[:, :, None], J[:, None, :]], 1, 2)
        ok = np.abs(np.linalg.det(M)) > 1e-12
        if not ok.any():
            continue
        rhs = np.zeros((int(ok.sum()), m, 1))
        rhs[:, 0] = 1.0
        x = np.linalg.solve(M[ok], rhs)[..., 0]
        S = S[ok]
        f = np.einsum("pm,pm->p", x, values[S]) + r * np.abs(np.einsum("pm,pmj->pj", x, slopes[S])).sum(axis=1)
        f[np.any(x < 0, axis=1)] = np.inf
        k = int(np.argmin(f))
        if f[k] < best:
            best, lam = f[k], np.zeros(len(values))
            lam[S[k]] = x[k]
    return lam


def combined(kept, r):
    """The proved bound of the weighted contacts kept [(Followed, lambda > 0), ...] over c +- r:
    max((sum lambda A + r |sum lambda g|_1) / sum lambda, max |o|), in balls, rounded up to a float."""
    lam = [arb(float(w)) for _, w in kept]
    slope = sum((abs(sum((w * float(row.slope[j]) for w, (row, _) in zip(lam, kept)), arb(0))) for j in range(3)), arb(0))
    value = (sum((w * row.value for w, (row, _) in zip(lam, kept)), arb(0)) + float(r) * slope) / sum(lam, arb(0))
    return max(upper(value), max(row.offset for row, _ in kept))


def box_bound(robot, balls, c, r, contacts, target):
    """The first-order upper bound of d over the box of centers c +- r from `contacts` (followed to
    c), and its evidence [(Followed, weight), ...]; (inf, None) where it cannot reach `target`.

    The weights are chosen on the floats first, t~ and g without the Krawczyk remainder (which only
    adds to the bound): where even that misses `target`, nothing is proved.  Otherwise the contacts of
    weight > 0 are proved over the box and weighed again on their proved values (see `weights`)."""
    systems = [s for s in (follow_system(robot, c, k) for k in contacts) if s is not None]
    if not systems:
        return np.inf, None
    t = np.array([s[2][3] for s in systems])
    g = np.array([s[3][3, :3] for s in systems])
    lam = weights(t, g, r, target)
    support = np.flatnonzero(lam > 0)
    estimate = lam @ t + r * np.abs(lam @ g).sum()
    if max(estimate, max(np.max(np.abs(systems[k][1])) for k in support)) > target:
        return np.inf, None
    rows = [f for f in (follow_over(balls, c, r, systems[k]) for k in support) if f is not None]
    if not rows:
        return np.inf, None
    lam = weights(np.array([upper(row.value) for row in rows]), np.array([row.slope for row in rows]), r, target)
    kept = [(row, w) for row, w in zip(rows, lam) if w > 0]
    return combined(kept, r), kept


def evidence(kept):
    """A `K` leaf's entry of the proof: per contact signs, offsets, mid, rad, inverse (row by row) and weight."""
    return [{"signs": list(row.signs), "offsets": proof_files.hexes(row.offsets), "mid": proof_files.hexes(row.mid),
             "rad": proof_files.hexes(row.rad), "inverse": proof_files.hexes(row.inverse.ravel()), "weight": float(w).hex()}
            for row, w in kept]
