"""Derivation (b): the velocity model A t + B qdot = 0, Eq. (2), and det(A) vs Eq. (4).

Constraint equations, Eq. (1): F_i(x, q) = |B_i - A_i|^2 - rho_i^2 = 0, i = 1, 2, 3,
with the pose x = (x, y, alpha) of B1.  Differentiating in time with
t = [x_dot, y_dot, w] (B1 the operational point; the paper writes t = [w, c_dot], the same
vector reordered cyclically to the pose order, which leaves det(A) unchanged) gives

    A = dF/d(x, y, alpha),   B = dF/dq = diag(-2 rho_i).

Proved here by exact algebra (canonical polynomials in x, y, cos alpha, sin alpha):

    det(A) = -8 rho1 rho2 rho3 * Eq4(theta1, theta2, theta3),

where theta_i is the direction of leg i, u_i = B_i - A_i = rho_i (cos theta_i,
sin theta_i).  The factor -8 rho1 rho2 rho3 vanishes only when a leg length is zero
(B_i = A_i); there theta_i is undefined and row i of A, which is 2 [u_i, (B_i - B1) x
u_i], is zero, so A is singular although Eq. (4) says nothing.  Everywhere else
det(A) = 0 <=> Eq. (4).

Run alone: ``python derivations/velocity_model.py``; writes rprsym/_generated/pose.py
and rprsym/_generated/tex/velocity_model.tex and exits 1 if a check fails.
"""

import sympy as sp

import _codegen
import _model as m

SCRIPT = "velocity_model.py"
POSE = (m.x, m.y, m.alpha)
DET_A = sp.Symbol("\\det \\mathbf{A}")


def constraints():
    """F(x, q), Eq. (1): squared leg length minus rho_i^2, one per leg."""
    u = m.leg_vectors(*POSE)
    return sp.Matrix([ui.dot(ui) - r**2 for ui, r in zip(u, m.RHO)])


def cross(a, b):
    return a[0] * b[1] - a[1] * b[0]


def derive():
    F = constraints()
    A = F.jacobian(list(POSE))  # columns in the pose order (x, y, alpha)
    B = F.jacobian(list(m.RHO))
    det_a = A.det(method="berkowitz")
    u = m.leg_vectors(*POSE)
    b = m.platform_points(*POSE)
    eq4_of_u = m.eq4([ui[0] for ui in u], [ui[1] for ui in u])  # = rho1 rho2 rho3 Eq4(theta)
    lam = sp.symbols("lambda1:4", positive=True)
    c, s = sp.symbols("c1:4"), sp.symbols("s1:4")
    scaled = m.eq4([l * ci for l, ci in zip(lam, c)], [l * si for l, si in zip(lam, s)])
    rows_ok = all(
        m.identical(A.row(i).T, 2 * sp.Matrix([u[i][0], u[i][1], cross(b[i] - b[0], u[i])]), [m.alpha])
        for i in range(3)
    )
    checks = {
        "$\\mathbf{B} = \\partial F / \\partial q = \\operatorname{diag}(-2 \\rho_i)$": B == sp.diag(*[-2 * r for r in m.RHO]),
        "row $i$ of $\\mathbf{A}$ is $2 [u_i, (B_i - B_1) \\times u_i]$ (zero when $\\rho_i = 0$)": rows_ok,
        "Eq. (4) is trilinear: $\\mathrm{Eq4}(u_1, u_2, u_3) = \\rho_1 \\rho_2 \\rho_3 \\, \\mathrm{Eq4}(\\theta)$": sp.expand(
            scaled - lam[0] * lam[1] * lam[2] * m.eq4(c, s)
        )
        == 0,
        "$\\det \\mathbf{A} = -8 \\rho_1 \\rho_2 \\rho_3 \\, \\mathrm{Eq4}(\\theta)$ (exact, in pose coordinates)": m.identical(
            det_a, -8 * eq4_of_u, [m.alpha]
        ),
    }
    kernels = [
        _codegen.Kernel(
            "leg_lengths",
            POSE + m.GEOMETRY,
            [sp.sqrt(ui.dot(ui)) for ui in u],
            "Inverse kinematics: the leg lengths of the pose (x, y, alpha).",
            "(rho1, rho2, rho3) = (|B1 - A1|, |B2 - A2|, |B3 - A3|), length unit.",
            (3,),
        ),
        _codegen.Kernel(
            "constraint_residuals",
            POSE + m.RHO + m.GEOMETRY,
            list(F),
            "The constraint equations F(x, q) of Eq. (1) at a pose and joint vector.",
            "F_i = |B_i - A_i|^2 - rho_i^2, i = 1, 2, 3 (length unit squared); zero where the pose\n"
            "assembles with leg lengths rho.",
            (3,),
        ),
        _codegen.Kernel(
            "jacobian_a",
            POSE + m.GEOMETRY,
            list(A),
            "Matrix A of the velocity model A t + B qdot = 0, Eq. (2), with B = diag(-2 rho_i).",
            "A = dF/d(x, y, alpha): row i is 2 [u_i, (B_i - B1) x u_i] with u_i = B_i - A_i; columns in\n"
            "the pose order (x, y, alpha), so t = (x_dot, y_dot, w), a cyclic permutation of the paper's\n"
            "t = [w, c_dot] that leaves det(A) unchanged.",
            (3, 3),
        ),
        _codegen.Kernel(
            "det_a",
            POSE + m.GEOMETRY,
            [-8 * eq4_of_u],
            "det(A) of Eq. (2) in pose coordinates: -8 rho1 rho2 rho3 Eq. (4).",
            "det(A) (length unit^4): its sign is the aspect of the pose, zero on the singularity surface.",
            (),
            "Proved in derivations/velocity_model.py: det(A) = -8 rho1 rho2 rho3 Eq4(theta1, theta2, theta3).",
        ),
        _codegen.Kernel(
            "det_a_gradient",
            POSE + m.GEOMETRY,
            [sp.diff(-8 * eq4_of_u, v) for v in POSE],
            "Gradient of det(A) with respect to the pose.",
            "(d/dx, d/dy, d/dalpha) of det_a: length unit^3, length unit^3, length unit^4 per rad.",
            (3,),
        ),
    ]
    tex = (
        "Constraint equations $F(\\mathbf{x}, \\mathbf{q}) = 0$, Eq.~(1), with $(b_{3x}, b_{3y}) ="
        " d_3(\\cos\\beta, \\sin\\beta)$:\n"
        + "".join(_codegen.latex_equation(f"F{i + 1}", f) for i, f in enumerate(F))
        + "Differentiating gives $\\mathbf{A}\\mathbf{t} + \\mathbf{B}\\dot{\\mathbf{q}} = 0$ with"
        " $\\mathbf{t} = [\\dot{x}, \\dot{y}, \\omega]^T$ (the paper's $[\\omega, \\dot{\\mathbf{c}}]$ reordered"
        " cyclically to the pose order $(x, y, \\alpha)$, which leaves $\\det\\mathbf{A}$ unchanged) and $\\mathbf{B} = "
        + _codegen.latex(B)
        + "$; row $i$ of $\\mathbf{A}$ is $2\\,[u_i^T,\\; (B_i - B_1)\\times u_i]$, $u_i = B_i - A_i$.\n"
        "Exact algebra proves\n"
        + _codegen.latex_equation("detA", DET_A, -8 * m.rho1 * m.rho2 * m.rho3 * m.paper_eq4())
        +         "the factor vanishing only where a leg length is zero ($B_i = A_i$, $\\theta_i$ undefined,"
        " row $i$ of $\\mathbf{A}$ zero). In pose coordinates, with the leg vectors $u_i = B_i - A_i = (u_{ix}, u_{iy})$,"
        " the same trilinear form of Eq.~(4):\n"
        + _codegen.latex_display("detA-pose", f"{_codegen.latex(DET_A)} = -8 \\left[{_codegen.latex(m.eq4(list(_codegen.U_X), list(_codegen.U_Y)))}\\right]")
        + "".join(_codegen.latex_display(f"u{i + 1}", _codegen.latex_vector(f"u_{i + 1}", ui)) for i, ui in enumerate(u))
    )
    # the direct kinematics' compiled loop (rprsym.kinematics.compiled) polishes and classifies with these
    kernels += [_codegen.scalar_form(k) for k in kernels if k.name in ("leg_lengths", "constraint_residuals", "jacobian_a", "det_a")]
    modules = {"pose.py": ("Pose-space kernels: inverse kinematics, Eq. (1), A of Eq. (2), det(A).", kernels)}
    return _codegen.Derivation(SCRIPT, checks, modules, tex)


if __name__ == "__main__":
    _codegen.main(derive)
