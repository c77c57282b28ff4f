"""Assembly modes proved in ball arithmetic: how many there are, where each lies, and its aspect.

The direct kinematics (rprsym.kinematics.direct) finds the modes in floats.  Here they become
proofs, on the robot as given (its geometry in balls, rprsym.model.balls):

- `count_modes`: the number of real roots of the direct-kinematics polynomial P(alpha), proved by
  a cover of the circle by arcs on each of which P has a certain sign (no root) or P' has a
  certain sign and P changes sign between the arc's ends (exactly one root).  None when some arc
  stays unresolved (near a double root: a singular joint vector);
- `mode_box`: a Krawczyk test on the loop-closure equations F(p, q) = 0 of Eq. (1) at the joint
  vector q, over a small pose box X around a float mode: if K(X) = m - Y F(m) + (I - Y A(X))(X - m)
  lies in the interior of X, X holds exactly one pose closing the loop (Neumaier, Thm. 5.1.8), and
  det A encloses away from 0 on X gives its aspect;
- `verified_modes`: every mode of q in its box, the boxes pairwise disjoint and as many as the
  proved count: then the list (in rprsym dk's order) is the list of the true modes, each one's
  aspect proved.

`cusp_box` proves a cusp of a slice, a triple root of the direct-kinematics polynomial.
"""

import dataclasses

import numpy as np
from flint import arb, arb_mat, ctx

from .. import kernels
from ..model.balls import geometry_balls
from ..model.robot import Robot, check_joint_vectors
from .direct import direct_kinematics

ARCS = 64  # initial arcs of the circle of alpha
DEPTH = 20  # halvings of an unresolved arc
BOX_RTOL = 1e-9  # a mode's box: its float pose +- this fraction of L (rad for alpha)


@dataclasses.dataclass(frozen=True)
class ModeBox:
    """One assembly mode proved: exactly one pose closing the loop lies in the box center +- radius
    (x, y, alpha), and det A has the sign `aspect` on the whole box (0: not proved)."""

    center: tuple
    radius: tuple
    aspect: int


def dk_matrix_balls(robot):
    """The direct-kinematics matrix (kernels.dk_fourier_matrix) in balls holding the exact one, at the
    working precision (kept by the robot per precision)."""
    return robot.cached("dk matrix balls", ctx.prec, lambda: kernels.dk_fourier_matrix(**geometry_balls(robot.manipulator)))


def dk_coefficient_balls(robot, rho):
    """The Fourier coefficients (a0, a1, b1, a2, b2, a3, b3) of P(alpha) at the float joint vector rho, as
    balls holding the exact ones of the robot as given."""
    M = dk_matrix_balls(robot)
    r2 = [arb(float(v)) * arb(float(v)) for v in rho]
    monomials = [r2[0] ** int(e[0]) * r2[1] ** int(e[1]) * r2[2] ** int(e[2]) for e in kernels.RHO_MONOMIALS]
    return [sum((M[k, j] * monomials[j] for j in range(len(monomials))), arb(0)) for k in range(7)]


def trig_value(c, x, order=0):
    """The order-th derivative of the trigonometric polynomial of degree 3 with coefficients c at the ball x."""
    out = c[0] if order == 0 else arb(0)
    for k in (1, 2, 3):
        ck, sk = (x * k).cos(), (x * k).sin()
        cos_n, sin_n = ((ck, sk), (-sk, ck), (-ck, -sk), (sk, -ck))[order % 4]  # cos, sin of kx + order pi/2
        out += k**order * (c[2 * k - 1] * cos_n + c[2 * k] * sin_n)
    return out


def _mean_value(c, a, b, order):
    """The mean-value enclosure of the order-th derivative over the arc [a, b] (balls)."""
    mid = (a + b) / 2
    return trig_value(c, mid, order) + trig_value(c, a.union(b), order + 1) * (a.union(b) - mid)


def count_modes(robot, rho):
    """The proved number of real assembly modes of the joint vector rho, or None (see the module)."""
    robot = Robot.of(robot)
    rho = check_joint_vectors(rho, robot)
    c = dk_coefficient_balls(robot, rho)
    pi = arb.pi()
    roots = 0
    stack = [(-pi + 2 * pi * i / ARCS, -pi + 2 * pi * (i + 1) / ARCS, 0) for i in range(ARCS)]
    while stack:
        a, b, level = stack.pop()
        value = _mean_value(c, a, b, 0)
        if value > 0 or value < 0:
            continue
        slope = _mean_value(c, a, b, 1)
        fa, fb = trig_value(c, a), trig_value(c, b)
        if (slope > 0 or slope < 0) and ((fa > 0 and fb < 0) or (fa < 0 and fb > 0)):
            roots += 1  # monotone across the arc and of opposite signs at its ends: exactly one root
            continue
        if level >= DEPTH:
            return None
        mid = (a + b) / 2
        stack += [(a, mid, level + 1), (mid, b, level + 1)]
    return roots


def mode_box(robot, rho, pose, radius=None):
    """The ModeBox of the float pose of a mode at the float joint vector rho, or None when the
    Krawczyk test fails (the pose is not close to a regular mode)."""
    robot = Robot.of(robot)
    g = geometry_balls(robot.manipulator)
    units = np.array([robot.length_scale, robot.length_scale, 1.0])
    rad = BOX_RTOL * units if radius is None else np.asarray(radius, dtype=float)
    p = np.asarray(pose, dtype=float)
    try:
        Y = arb_mat(np.linalg.inv(robot.kernels.jacobian_a(*p)).tolist())
    except np.linalg.LinAlgError:
        return None
    X = [arb(float(m), float(r)) for m, r in zip(p, rad)]
    M = [arb(float(m)) for m in p]
    q = [arb(float(v)) for v in rho]
    F = arb_mat([[v] for v in kernels.constraint_residuals(*M, *q, **g)])
    J = arb_mat(kernels.jacobian_a(*X, **g).tolist())
    D = arb_mat([[x - m] for x, m in zip(X, M)])
    eye = arb_mat([[int(i == j) for j in range(3)] for i in range(3)])
    K = arb_mat([[m] for m in M]) - Y * F + (eye - Y * J) * D
    if not all(x.contains_interior(K[i, 0]) for i, x in enumerate(X)):
        return None
    det = np.asarray(kernels.det_a(*X, **g)).item()
    aspect = 1 if det > 0 else -1 if det < 0 else 0
    return ModeBox(tuple(map(float, p)), tuple(map(float, rad)), aspect)


def disjoint(a, b):
    """True when two ModeBoxes certainly do not meet: some axis separates them (alpha modulo 2 pi)."""
    for i in range(2):
        if abs(arb(a.center[i]) - arb(b.center[i])) > arb(a.radius[i]) + arb(b.radius[i]):
            return True
    gap = arb(a.center[2]) - arb(b.center[2])
    gap -= round(float(gap) / (2 * np.pi)) * 2 * arb.pi()  # the nearest representative: other turns are >= pi away
    return bool(abs(gap) > arb(a.radius[2]) + arb(b.radius[2]))


def verified_modes(robot, rho):
    """(modes, boxes): the float modes of rprsym dk and their ModeBoxes when every mode is proved
    (each in its box, the boxes pairwise disjoint, as many as the proved count); boxes None else."""
    robot = Robot.of(robot)
    modes = direct_kinematics(robot, rho)
    boxes = [mode_box(robot, rho, m.pose) for m in modes]
    if any(b is None for b in boxes) or count_modes(robot, rho) != len(boxes):
        return modes, None
    if not all(disjoint(a, b) for i, a in enumerate(boxes) for b in boxes[i + 1:]):
        return modes, None
    return modes, boxes


@dataclasses.dataclass(frozen=True)
class CuspBox:
    """A cusp proved: in the box (alpha, rho2, rho3) = center +- radius at the slice's rho1 lies exactly
    one triple root of the direct-kinematics polynomial: P = P' = P'' = 0 (three modes coalesce)."""

    rho1: float
    center: tuple
    radius: tuple


def _monomial_rows(rho1, rho2, rho3):
    """The monomials of kernels.RHO_MONOMIALS at (rho1^2, rho2^2, rho3^2) and their derivatives in rho2
    and rho3 (balls)."""
    r2 = [rho1 * rho1, rho2 * rho2, rho3 * rho3]
    values, d2, d3 = [], [], []
    for a, b, c in kernels.RHO_MONOMIALS:
        base = r2[0] ** int(a)
        values.append(base * r2[1] ** int(b) * r2[2] ** int(c))
        d2.append(base * (2 * int(b) * rho2 * r2[1] ** (int(b) - 1) if b else arb(0)) * r2[2] ** int(c))
        d3.append(base * r2[1] ** int(b) * (2 * int(c) * rho3 * r2[2] ** (int(c) - 1) if c else arb(0)))
    return values, d2, d3


def _triple_root_system(M, rho1, alpha, rho2, rho3):
    """G = (P, P', P'') at (alpha, rho2, rho3) and its Jacobian d G / d(alpha, rho2, rho3), in balls."""
    values, d2, d3 = _monomial_rows(rho1, rho2, rho3)
    coefficient = [[sum((M[k, j] * row[j] for j in range(len(row))), arb(0)) for k in range(7)] for row in (values, d2, d3)]

    def derivative(c, x, order):
        out = c[0] if order == 0 else arb(0)
        for k in (1, 2, 3):
            ck, sk = (x * k).cos(), (x * k).sin()
            a, b = c[2 * k - 1], c[2 * k]
            # d^n/dx^n [a cos kx + b sin kx] = k^n [a cos(kx + n pi/2) + b sin(kx + n pi/2)]
            cos_n, sin_n = ((ck, sk), (-sk, ck), (-ck, -sk), (sk, -ck))[order % 4]
            out += k**order * (a * cos_n + b * sin_n)
        return out

    G = [derivative(coefficient[0], alpha, n) for n in range(3)]
    J = [[derivative(coefficient[0], alpha, n + 1), derivative(coefficient[1], alpha, n), derivative(coefficient[2], alpha, n)] for n in range(3)]
    return G, J


# (working precision in bits, box radius as a fraction of L for the leg lengths and in rad for alpha):
# a cusp near a small leg length makes the triple-root system ill-conditioned, and 53 bits of the
# direct-kinematics coefficients (about 1e8 for the paper's robot) then leave no box that contracts.
CUSP_TRIALS = ((53, 1e-7), (53, 1e-6), (128, 1e-9), (128, 1e-8))


def cusp_box(robot, rho1, alpha, rho2, rho3):
    """The CuspBox of a float cusp (alpha, rho2, rho3) of the slice rho1, or None when the Krawczyk test
    on (P, P', P'') = 0 fails in every trial of CUSP_TRIALS (not close to a regular triple root)."""
    robot = Robot.of(robot)
    L = robot.length_scale
    mid = [float(alpha), float(rho2), float(rho3)]
    for prec, size in CUSP_TRIALS:
        with ctx.workprec(prec):
            rad = [size, size * L, size * L]
            if _cusp_krawczyk(dk_matrix_balls(robot), arb(float(rho1)), mid, rad):
                return CuspBox(float(rho1), tuple(mid), tuple(rad))
    return None


def _cusp_krawczyk(M, r1, mid, rad):
    """The Krawczyk test for (P, P', P'') = 0 over the box mid +- rad at the working precision."""
    G, Jm = _triple_root_system(M, r1, *(arb(v) for v in mid))
    try:
        Y = np.linalg.inv(np.array([[float(x) for x in row] for row in Jm]))
    except np.linalg.LinAlgError:
        return False
    if not np.all(np.isfinite(Y)):
        return False
    X = [arb(m, r) for m, r in zip(mid, rad)]
    _, JX = _triple_root_system(M, r1, *X)
    Ym = arb_mat(Y.tolist())
    D = arb_mat([[x - arb(m)] for x, m in zip(X, mid)])
    eye = arb_mat([[int(i == j) for j in range(3)] for i in range(3)])
    K = arb_mat([[arb(m)] for m in mid]) - Ym * arb_mat([[g] for g in G]) + (eye - Ym * arb_mat(JX)) * D
    return all(x.contains_interior(K[i, 0]) for i, x in enumerate(X))

