"""The symbolic 3-RPR manipulator shared by the derivation scripts.

Conventions (docs/concepts.md): frame at A1, x-axis through A2, so A1 = (0, 0),
A2 = (a2x, 0), A3 = (a3x, a3y).  The pose (x, y, alpha) is B1 and the angle of
B1->B2.  The platform point B3 is given in the platform frame (origin B1, x-axis
along B1->B2) as (b3x, b3y) = d3 (cos beta, sin beta); working with (b3x, b3y)
keeps every expression polynomial in the geometry.
"""

import sympy as sp

# Geometry, in the order every generated kernel takes it (keyword arguments).
a2x, a3x, a3y, d1, b3x, b3y = sp.symbols("a2x a3x a3y d1 b3x b3y", real=True)
GEOMETRY = (a2x, a3x, a3y, d1, b3x, b3y)

# Pose of the platform and leg lengths.
x, y, alpha = sp.symbols("x y alpha", real=True)
rho1, rho2, rho3 = sp.symbols("rho1 rho2 rho3", positive=True)
RHO = (rho1, rho2, rho3)
theta1, theta2, theta3 = sp.symbols("theta1 theta2 theta3", real=True)
THETA = (theta1, theta2, theta3)

BASE = (sp.Matrix([0, 0]), sp.Matrix([a2x, 0]), sp.Matrix([a3x, a3y]))


def rotation(angle):
    """2x2 rotation matrix by `angle`."""
    return sp.Matrix([[sp.cos(angle), -sp.sin(angle)], [sp.sin(angle), sp.cos(angle)]])


def platform_points(px, py, angle):
    """B1, B2, B3 of the pose (px, py, angle) as 2x1 matrices."""
    b1 = sp.Matrix([px, py])
    r = rotation(angle)
    return (b1, b1 + r * sp.Matrix([d1, 0]), b1 + r * sp.Matrix([b3x, b3y]))


def leg_vectors(px, py, angle):
    """u_i = B_i - A_i, the leg vectors of a pose (rho_i = |u_i|)."""
    return tuple(b - a for b, a in zip(platform_points(px, py, angle), BASE))


def paper_eq4():
    """Eq. (4) exactly as printed, with s_ij = sin(theta_i - theta_j)."""
    t1, t2, t3 = THETA
    return a2x * sp.sin(t2) * sp.sin(t3 - t1) + (a3x * sp.sin(t3) - a3y * sp.cos(t3)) * sp.sin(t1 - t2)


def eq4(c, s):
    """Eq. (4) of the paper with c_i, s_i given as sequences (cos, sin of theta_i).

    A2x s2 s31 + (A3x s3 - A3y c3) s12, with s_ij = sin(theta_i - theta_j)
    expanded as s_i c_j - c_i s_j.
    """
    s31 = s[2] * c[0] - c[2] * s[0]
    s12 = s[0] * c[1] - c[0] * s[1]
    return a2x * s[1] * s31 + (a3x * s[2] - a3y * c[2]) * s12


def trig_to_poly(expr, angles):
    """Rewrite `expr`, a polynomial in cos/sin of `angles`, as a canonical polynomial.

    cos(a), sin(a) become symbols c_a, s_a and s_a**2 is reduced by
    c_a**2 + s_a**2 = 1, so two expressions are equal as functions of the angles
    if and only if their canonical forms are identical.  Returns (poly_expr,
    symbols) with symbols a list of (c_a, s_a) pairs.
    """
    expr = sp.expand(sp.expand_trig(sp.expand(expr)))
    pairs = []
    for a in angles:
        ca, sa = sp.symbols(f"c_{a} s_{a}", real=True)
        expr = expr.subs({sp.cos(a): ca, sp.sin(a): sa})
        pairs.append((ca, sa))
    for ca, sa in pairs:
        expr = sp.rem(sp.expand(expr), sa**2 + ca**2 - 1, sa)
    return sp.expand(expr), pairs


def identical(lhs, rhs, angles=()):
    """Exact test that lhs == rhs identically (as trigonometric polynomials).

    Matrices are compared entry by entry.
    """
    if isinstance(lhs, sp.MatrixBase):
        return lhs.shape == rhs.shape and all(identical(a, b, angles) for a, b in zip(lhs, rhs))
    diff, _ = trig_to_poly(lhs - rhs, angles)
    return diff == 0
