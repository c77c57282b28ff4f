"""The checker of motion proofs: "motion" (a tracked configuration stays non-singular along a joint
path) and "aspects" (two configurations of opposite det A signs: no non-singular motion joins them).

Part of the independent checker (rprsym.proofs.checker): it shares no code with the tracker
(rprsym.motion.tracking) and re-does every Krawczyk test from the boxes in the file
(docs/proof-format.md).  The loop-closure equations are F_i(p, q) = |B_i(p) - A_i|^2 - rho_i^2 (Eq. (1),
kernels.constraint_residuals), A = dF/dp (kernels.jacobian_a).  For a pose box X with float center m,
any matrix Y and joint vectors Q, K(X, Q) = m - Y F(m, Q) + (I - Y A(X)) (X - m) holds every pose of X
that closes the loop at some q of Q, and K inside the interior of X proves that for every q of Q
exactly one pose of X closes it, and A is regular on X (Neumaier, Thm. 5.1.8).  Along a segment
q(t) = w_k + t (w_{k+1} - w_k), t = t_mid + tau half with tau in [-1, 1]:
F(m, q) = F(m, q_m) - 2 tau (q_m o e) - tau^2 (e o e), q_m = q(t_mid), e = half (w_{k+1} - w_k).
"""

import numpy as np
from flint import arb, arb_mat

from .. import kernels
from . import pieces

TIGHTEN = 3  # Krawczyk iterations that narrow a step end's enclosure (each intersected with the last)


def _identity():
    return arb_mat([[int(i == j) for j in range(3)] for i in range(3)])


def _floats_of(g):
    return {k: float(v.mid()) for k, v in g.items()}


def krawczyk(g, X, w0, d, t_mid, half, tau):
    """K(X, q) for q = w0 + (t_mid + tau half) d (balls; d None: q = w0 exactly): the list of 3
    balls, and whether it lies in the interior of the box X (3 balls)."""
    m = [float(x.mid()) for x in X]
    M = [arb(v) for v in m]
    if d is None:
        qm, e = list(w0), [arb(0)] * 3
    else:
        qm = [a + t_mid * b for a, b in zip(w0, d)]
        e = [half * b for b in d]
    try:
        Y = arb_mat(np.linalg.inv(np.asarray(kernels.jacobian_a(*m, **_floats_of(g)), dtype=float)).tolist())
    except np.linalg.LinAlgError:
        return None, False
    F0 = arb_mat([[v] for v in np.asarray(kernels.constraint_residuals(*M, *qm, **g)).ravel()])
    J = arb_mat(np.asarray(kernels.jacobian_a(*X, **g)).reshape(3, 3).tolist())
    linear = Y * arb_mat([[2 * a * b] for a, b in zip(qm, e)])
    square = Y * arb_mat([[b * b] for b in e])
    D = arb_mat([[x - v] for x, v in zip(X, M)])
    K = arb_mat([[v] for v in M]) - Y * F0 + linear * tau + square * (abs(tau) * abs(tau)) + (_identity() - Y * J) * D
    k = [K[i, 0] for i in range(3)]
    return k, all(x.contains_interior(v) for x, v in zip(X, k))


def _box(entry):
    """A pose box [mid, rad] (the schema has rad > 0) as three balls."""
    mid, rad = entry
    return [arb(m, r) for m, r in zip(mid, rad)]


def holds_one(g, entry, rho):
    """True when the pose box `entry` ([mid, rad]) holds exactly one configuration with the leg lengths
    rho (floats, exactly): K(X, {rho}) lies in the interior of X (Krawczyk)."""
    _, inside = krawczyk(g, _box(entry), [arb(v) for v in rho], None, None, None, arb(0))
    return inside


def _narrowed(g, enclosure, w0, d, t):
    """The enclosure of the one solution at q(t) narrowed: E <- E n K(E) (every solution in E lies in K(E))."""
    for _ in range(TIGHTEN):
        k, _ = krawczyk(g, enclosure, w0, d, t, arb(0), arb(0))
        if k is None or not all(a.overlaps(b) for a, b in zip(enclosure, k)):
            break
        enclosure = [a.intersection(b) for a, b in zip(enclosure, k)]
    return enclosure


def _det_sign(g, X):
    return pieces.sign(np.asarray(kernels.det_a(*X, **g)).ravel()[0])


def _chain(g, w, start, steps):
    """Verify the steps chained from the start box along the waypoints w: (the start's and the
    end's enclosures, det A's sign, steps verified)."""
    q0 = [arb(v) for v in w[0]]
    k, inside = krawczyk(g, start, q0, None, None, None, arb(0))
    if not inside:
        raise pieces.Rejected("the start box does not hold exactly one solution at the first waypoint")
    first = link = _narrowed(g, [a.intersection(b) for a, b in zip(start, k)], q0, None, None)
    segment, t_end, sign = 0, 0.0, None
    for n, step in enumerate(steps):
        seg, t0, t1 = step[0], step[1], step[2]
        if seg == segment + 1 and t_end == 1.0 and t0 == 0.0:
            segment, t_end = seg, 0.0
        if seg != segment or t0 != t_end or not 0.0 <= t0 < t1 <= 1.0:
            raise pieces.Rejected(f"step {n}: does not start where the last one ended (segment {segment}, t = {t_end!r})")
        if seg > len(w) - 2:
            raise pieces.Rejected(f"step {n}: segment {seg} is past the last waypoint")
        w0, w1 = [arb(v) for v in w[seg]], [arb(v) for v in w[seg + 1]]
        d = [b - a for a, b in zip(w0, w1)]
        X = _box(step[3:5])
        t_mid, half = (arb(t0) + arb(t1)) / 2, (arb(t1) - arb(t0)) / 2
        _, inside = krawczyk(g, X, w0, d, t_mid, half, arb(0, 1))
        if not inside:
            raise pieces.Rejected(f"step {n}: the Krawczyk test fails on its box")
        if not all(x.contains(v) for x, v in zip(X, link)):
            raise pieces.Rejected(f"step {n}: its box does not hold the last step's end")
        s = _det_sign(g, X)
        if s == 0 or (sign is not None and s != sign):
            raise pieces.Rejected(f"step {n}: det A may vanish on its box")
        sign = s
        k, _ = krawczyk(g, X, w0, d, arb(t1), arb(0), arb(0))
        link = _narrowed(g, [a.intersection(b) for a, b in zip(X, k)], w0, d, arb(t1))
        t_end = t1
    if segment != len(w) - 2 or t_end != 1.0:
        raise pieces.Rejected("the steps do not reach the last waypoint")
    return first, link, sign, len(steps)


def _apart(a, b):
    """True when two pose enclosures certainly hold different poses (alpha modulo 2 pi)."""
    if any(abs(u - v) > 0 for u, v in zip(a[:2], b[:2])):
        return True
    gap = a[2] - b[2]
    gap -= round(float(gap.mid()) / (2 * np.pi)) * 2 * arb.pi()
    return bool(abs(gap) > 0)


def motion(g, claim, evidence):
    """Check a "motion" claim: its words and the steps verified."""
    w = claim["waypoints"]  # the schema: 2 or more, leg lengths > 0
    start, steps = _box(claim["start_box"]), evidence["steps"]
    if claim["end_box"] != [steps[-1][3], steps[-1][4]]:
        raise pieces.Rejected("the end box is not the last step's box")
    first, last, sign, n = _chain(g, w, start, steps)
    words = (f"the configuration in the start box at {pieces.vec(w[0])}, followed along the {len(w)}-waypoint path, stays "
             f"non-singular (det A {'>' if sign > 0 else '<'} 0) and ends at the one in the end box at {pieces.vec(w[-1])}")
    if claim["changes_mode"]:
        if w[0] != w[-1] or not _apart(first, last):
            raise pieces.Rejected("the path is not closed or its end configuration is not certainly another one")
        words += ": a non-singular change of assembly mode"
    return f"{words} ({n} steps)", n


def aspects(g, claim, evidence):
    """Check an "aspects" claim: two configurations, each the one solution of its box at its joint
    vector, with det A of certain, opposite signs."""
    signs = []
    for n, c in enumerate(claim["configurations"]):  # the schema: two, leg lengths > 0
        if not holds_one(g, (c["mid"], c["rad"]), c["rho"]):
            raise pieces.Rejected(f"configuration {n}: its box does not hold exactly one solution")
        signs.append(_det_sign(g, _box((c["mid"], c["rad"]))))
    if sorted(signs) != [-1, 1]:
        raise pieces.Rejected("the two configurations' det A signs are not certainly opposite")
    rho = [c["rho"] for c in claim["configurations"]]
    return (f"the configurations at {pieces.vec(rho[0])} and {pieces.vec(rho[1])} have opposite aspects (det A {signs[0]:+d}, "
            f"{signs[1]:+d}): no non-singular motion joins them"), 2
