"""The certified steps of the tracker: a joint path's segments, Newton on Eq. (1) in floats, and the
Krawczyk tests in ball arithmetic (see rprsym.motion.tracking)."""

import numpy as np
from flint import arb, arb_mat

from .. import kernels
from ..model.balls import geometry_balls

NEWTON_STEPS = 30


def direction(path, k):
    """Segment k's direction w_{k+1} - w_k in balls (exact up to one rounding)."""
    return [arb(float(b)) - arb(float(a)) for a, b in zip(path.w[k], path.w[k + 1])]


def identity(n):
    return arb_mat([[int(i == j) for j in range(n)] for i in range(n)])


class JointPath:
    """The joint path as segments; s (global, [0, 1]) <-> (segment k, t in [0, 1])."""

    def __init__(self, waypoints):
        keep = np.concatenate([[True], np.any(np.diff(waypoints, axis=0) != 0, axis=1)])
        self.w = waypoints[keep]
        lengths = np.linalg.norm(np.diff(self.w, axis=0), axis=1)
        self.lengths = lengths
        self.starts = np.concatenate([[0.0], np.cumsum(lengths)])[:-1] / lengths.sum()
        self.total = float(lengths.sum())

    def q(self, k, t):
        return self.w[k] + t * (self.w[k + 1] - self.w[k])

    def s(self, k, t):
        return float(self.starts[k] + t * self.lengths[k] / self.total)


class Tracker:
    def __init__(self, robot):
        self.robot, self.L = robot, robot.length_scale
        self.units = np.array([self.L, self.L, 1.0])
        self.balls = geometry_balls(robot.manipulator)

    # --- floats: Newton and the tangent ---------------------------------------------------------

    def residual(self, p, q):
        return self.robot.kernels.constraint_residuals(p[0], p[1], p[2], q[0], q[1], q[2])

    def jacobian(self, p):
        return self.robot.kernels.jacobian_a(p[0], p[1], p[2])

    def newton(self, p, q):
        """The pose closing the loop at q nearest p by Newton on Eq. (1), or None."""
        p = np.array(p, dtype=float)
        for _ in range(NEWTON_STEPS):
            try:
                dp = np.linalg.solve(self.jacobian(p), self.residual(p, q))
            except np.linalg.LinAlgError:
                return None
            p = p - dp
            if not np.all(np.isfinite(p)):
                return None
            if np.max(np.abs(dp) / self.units) < 1e-15:
                break
        ok = np.max(np.abs(self.residual(p, q))) <= 1e-12 * max(self.L, float(np.max(q))) ** 2
        return p if ok else None

    def tangent(self, p, q, dq):
        """dp/dt along q(t) = q + t dq: A dp = 2 diag(rho) dq."""
        return np.linalg.solve(self.jacobian(p), 2 * q * dq)

    # --- balls: the Krawczyk tests ------------------------------------------------------------

    def krawczyk(self, mid, rad, w0, d, t_mid, half, tau):
        """(contained, K) for the pose box mid +- rad over the joint vectors q = w0 + (t_mid + tau half) d.

        The joint vectors enter through the segment's parameter, not as a box: F(m, q) is exactly
        F(m, q_m) - 2 tau (q_m o e) - tau^2 (e o e) with q_m = w0 + t_mid d, e = half d, so Y F(m, Q)
        is Y F(m, q_m) minus the point vectors Y (2 q_m o e) and Y (e o e) times tau and tau^2:
        no interval matrix-vector overestimation along the step.  tau : an arb ball ([-1, 1] for a
        step, a point for its end); t_mid, half : floats or balls.
        """
        X = [arb(float(m), float(r)) for m, r in zip(mid, rad)]
        M = [arb(float(m)) for m in mid]
        t_mid, half = (v if isinstance(v, arb) else arb(float(v)) for v in (t_mid, half))
        qm = [arb(float(a)) + t_mid * b for a, b in zip(w0, d)]
        e = [half * b for b in d]
        F0 = arb_mat([[v] for v in kernels.constraint_residuals(*M, *qm, **self.balls)])
        J = arb_mat(kernels.jacobian_a(*X, **self.balls).tolist())
        try:
            Y = arb_mat(np.linalg.inv(self.jacobian(mid)).tolist())
        except np.linalg.LinAlgError:  # A singular at the center: nothing to prove here
            return False, None
        linear = Y * arb_mat([[2 * a * b] for a, b in zip(qm, e)])
        square = Y * arb_mat([[b * b] for b in e])
        D = arb_mat([[x - m] for x, m in zip(X, M)])
        K = arb_mat([[m] for m in M]) - (Y * F0) + linear * tau + square * (abs(tau) * abs(tau)) + (identity(3) - Y * J) * D
        k = [K[i, 0] for i in range(3)]
        return all(x.contains_interior(v) for x, v in zip(X, k)), k

    def tighten(self, p, enclosure, w0, d, t):
        """A narrower enclosure of the one solution at q = w0 + t d that `enclosure` holds: Krawczyk
        iterated on boxes around the float solution p (each box holds the solution, so each K does)."""
        for _ in range(4):
            rad = np.array([float(abs(v - arb(float(m))).upper()) for v, m in zip(enclosure, p)]) * 2 + 1e-300
            ok, k = self.krawczyk(p, rad, w0, d, t, 0.0, arb(0))
            if not ok:
                break
            enclosure = k
        return enclosure

    def det_enclosure(self, mid, rad):
        X = [arb(float(m), float(r)) for m, r in zip(mid, rad)]
        return np.asarray(kernels.det_a(*X, **self.balls)).item()
