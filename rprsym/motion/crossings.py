"""Where the tracked configuration becomes singular: a fold of the tracked mode, proved.

(p*, t*) solving F(p, q(t)) = 0, det A(p) = 0 is found by Newton and proved unique in a small box by
a Krawczyk test on those four equations; the box holds the last certified pose, and two assembly
modes lie in it just before t*, of opposite aspects (a double root: det(A) changes sign there).
"""

import dataclasses

import numpy as np
from flint import arb, arb_mat

from .. import kernels
from ..core.angles import wrap
from ..kinematics.direct import direct_kinematics
from ..kinematics.verified import BOX_RTOL
from .krawczyk import NEWTON_STEPS, direction, identity


@dataclasses.dataclass(frozen=True)
class Crossing:
    """Where the tracked configuration becomes singular: s*, the joint vector and pose there, the
    half-widths of the box (units of the pose) in which it is proved the unique singular
    configuration of the path, and the aspects of the two modes that merge there."""

    s: float
    rho: tuple
    pose: tuple
    radius: tuple
    aspects: tuple


def find_crossing(tr, path, p, k, t, dq):
    """The fold of the tracked mode ahead of (k, t) on segment k of the JointPath, proved (see the
    module), or None; tr : the run's Tracker, p : its last certified pose."""
    z = np.array([*p, t])
    for _ in range(NEWTON_STEPS):  # Newton on G(p, t) = (F(p, q(t)), det A(p))
        q = path.q(k, z[3])
        G = np.append(tr.residual(z[:3], q), tr.robot.kernels.det_a(*z[:3]))
        JG = fold_jacobian(tr, z[:3], q, dq, float_=True)
        try:
            dz = np.linalg.solve(JG, G)
        except np.linalg.LinAlgError:
            return None
        z = z - dz
        if not np.all(np.isfinite(z)):
            return None
        if np.max(np.abs(dz[:3]) / tr.units) < 1e-15 and abs(dz[3]) < 1e-15:
            break
    if not (t - 1e-9 <= z[3] <= 1.0):
        return None
    # The box must hold the last certified pose; near a fold the pose moves like sqrt(t* - t), so
    # the parameter's radius is searched upwards rather than tied to t* - t.
    spread = np.maximum(1.5 * np.abs(p - z[:3]), 1e-9 * tr.units)
    for rt in max(1.5 * abs(t - z[3]), 1e-9) * 10.0 ** np.arange(8):
        rad = np.append(spread, rt)
        if fold_krawczyk(tr, z, rad, path, k, dq):
            break
    else:
        return None
    aspects = merging_aspects(tr, z, rad, path, k, t)
    if aspects is None:
        return None
    return Crossing(path.s(k, z[3]), tuple(map(float, path.q(k, z[3]))), (float(z[0]), float(z[1]), float(wrap(z[2]))),
                    tuple(map(float, rad[:3])), aspects)


def fold_jacobian(tr, p, q, dq, float_=False, X=None, T=None):
    """d(F, det A)/d(p, t): [[A, -2 diag(rho) dq], [grad det A, 0]] (floats, or balls over X x T)."""
    if float_:
        A = tr.jacobian(p)
        g = tr.robot.kernels.det_a_gradient(*p)
        return np.block([[A, (-2 * q * dq)[:, None]], [g[None, :], np.zeros((1, 1))]])
    A = kernels.jacobian_a(*X, **tr.balls)
    g = kernels.det_a_gradient(*X, **tr.balls)
    rows = [[A[i, 0], A[i, 1], A[i, 2], -2 * q[i] * arb(float(dq[i]))] for i in range(3)]
    return arb_mat(rows + [[g[0], g[1], g[2], arb(0)]])


def fold_krawczyk(tr, z, rad, path, k, dq):
    """Krawczyk test for a unique (p, t) with F(p, q(t)) = 0 and det A(p) = 0 in the box z +- rad."""
    M = [arb(float(v)) for v in z]
    X = [arb(float(v), float(r)) for v, r in zip(z, rad)]
    w0 = [arb(float(v)) for v in path.w[k]]
    dqa = [arb(float(v)) for v in dq]
    qm = [w0[i] + M[3] * dqa[i] for i in range(3)]  # q(t) in balls: the segment as the path defines it
    qX = [w0[i] + X[3] * dqa[i] for i in range(3)]
    G = list(kernels.constraint_residuals(*M[:3], *qm, **tr.balls)) + [np.asarray(kernels.det_a(*M[:3], **tr.balls)).item()]
    J = fold_jacobian(tr, None, qX, dq, X=X[:3])
    q = path.q(k, z[3])
    try:
        Y = np.linalg.inv(fold_jacobian(tr, z[:3], q, dq, float_=True))
    except np.linalg.LinAlgError:  # a degenerate fold (a cusp of the path): no box contracts
        return False
    if not np.all(np.isfinite(Y)):
        return False
    Y = arb_mat(Y.tolist())
    D = arb_mat([[x - m] for x, m in zip(X, M)])
    K = arb_mat([[m] for m in M]) - Y * arb_mat([[g] for g in G]) + (identity(4) - Y * J) * D
    return all(x.contains_interior(K[i, 0]) for i, x in enumerate(X))


def merging_aspects(tr, z, rad, path, k, t):
    """The aspects of the two modes at q(t) (the last certified step end, just before the fold) inside
    the crossing's pose box z[:3] +- rad[:3]: (-1, 1) when exactly two float modes lie near it and
    each is proved (a Krawczyk box at q(t) in ball arithmetic, inside the crossing's box) with a
    certain sign of det A -- opposite signs, so two distinct solutions; None otherwise."""
    box = [arb(float(v), float(r)) for v, r in zip(z[:3], rad[:3])]
    small = BOX_RTOL * tr.units
    w0, d = path.w[k], direction(path, k)
    found = []
    for m in direct_kinematics(tr.robot, path.q(k, t)):
        p = np.array([m.x, m.y, z[2] + wrap(m.alpha - z[2])])
        if np.any(np.abs(p - z[:3]) > 2 * rad[:3]):
            continue
        ok, _ = tr.krawczyk(p, small, w0, d, t, 0.0, arb(0))
        det = tr.det_enclosure(p, small)
        inside = all(b.contains(arb(float(v), float(r))) for b, v, r in zip(box, p, small))
        if not (ok and inside and (det > 0 or det < 0)):
            return None
        found.append((1 if det > 0 else -1, p))
    if len(found) != 2 or found[0][0] == found[1][0]:
        return None
    return (-1, 1)
