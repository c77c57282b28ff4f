"""Derivation (e): how the slice function and the leg lengths move with the geometry.

A built robot differs from its drawing (rprsym.model.tolerance).  To first order the distance t from a
center to the singularity surface moves with the six lengths g = (a2x, a3x, a3y, d1, d2, d3) as the
envelope theorem says for the contact problem of rprsym.distance.contacts,

    min t  s.t.  S(z; g) = 0,  s_i (q_i(z; g) - c_i) <= t w_i,

    dt/dg = sum_i lambda_i s_i dq_i/dg - mu dS/dg,

with lambda_i the KKT multipliers of the active bounds and mu that of S = 0 (sum_i lambda_i s_i
grad_z q_i = mu grad_z S).  This script derives dS/dG and d(rho2, rho3)/dG in the kernels' geometry
G = (a2x, a3x, a3y, d1, b3x, b3y), and dG/dg: B3 = (b3x, b3y) is fixed by d3^2 = b3x^2 + b3y^2 and
d2^2 = (b3x - d1)^2 + b3y^2 (implicit differentiation, proved equal to the derivative of the explicit
law of cosines b3x = (d1^2 + d3^2 - d2^2) / (2 d1), b3y = sqrt(d3^2 - b3x^2) for b3y > 0).

Run alone: ``python derivations/geometry_sensitivity.py``; writes rprsym/_generated/sensitivity.py and
rprsym/_generated/tex/geometry_sensitivity.tex, and exits 1 if a check fails.
"""

import sympy as sp

import _codegen
import _model as m
import elimination

SCRIPT = "geometry_sensitivity.py"
d2, d3 = sp.symbols("d2 d3", positive=True)
LENGTHS = (m.a2x, m.a3x, m.a3y, m.d1, d2, d3)


def b3_jacobian():
    """d(b3x, b3y)/d(d1, d2, d3) by implicit differentiation, in terms of (d1, b3x, b3y): 2 x 3."""
    F = sp.Matrix([m.b3x**2 + m.b3y**2 - d3**2, (m.b3x - m.d1) ** 2 + m.b3y**2 - d2**2])
    Jb = F.jacobian([m.b3x, m.b3y])
    Jd = F.jacobian([m.d1, d2, d3])
    J = (-Jb.inv() * Jd).applyfunc(sp.simplify)
    return J.subs({d3: sp.sqrt(m.b3x**2 + m.b3y**2), d2: sp.sqrt((m.b3x - m.d1) ** 2 + m.b3y**2)})


def geometry_jacobian():
    """dG/dg (6 x 6): rows a2x, a3x, a3y, d1, b3x, b3y; columns a2x, a3x, a3y, d1, d2, d3."""
    J = sp.zeros(6, 6)
    for i in range(4):
        J[i, i] = 1
    J[4:, 3:] = b3_jacobian()
    return J


def explicit_check(J):
    """The implicit derivative equals the explicit law of cosines' derivative (b3y > 0)."""
    b3x = (m.d1**2 + d3**2 - d2**2) / (2 * m.d1)
    b3y = sp.sqrt(d3**2 - b3x**2)
    explicit = sp.Matrix([b3x, b3y]).jacobian([m.d1, d2, d3])
    at = J[4:, 3:].subs({m.b3x: b3x, m.b3y: b3y}, simultaneous=True)
    return all(sp.simplify(sp.radsimp(e)) == 0 for e in (at - explicit))


def derive():
    (u2, u3), _ = elimination.slice_legs()
    c1, s1 = sp.cos(m.theta1), sp.sin(m.theta1)
    S = m.eq4([c1, u2[0], u3[0]], [s1, u2[1], u3[1]])
    J = geometry_jacobian()
    args = (m.rho1, m.theta1, m.alpha) + m.GEOMETRY
    dS = [sp.diff(S, g) for g in m.GEOMETRY]
    dlegs = [sp.diff(sp.sqrt(u.dot(u)), g) for u in (u2, u3) for g in m.GEOMETRY]
    checks = {
        "$\\partial(b_{3x}, b_{3y})/\\partial(d_1, d_2, d_3)$ from $d_3^2 = b_{3x}^2 + b_{3y}^2$, "
        "$d_2^2 = (b_{3x} - d_1)^2 + b_{3y}^2$ equals the law of cosines' derivative ($b_{3y} > 0$)": explicit_check(J),
    }
    kernels = [
        _codegen.Kernel(
            "slice_function_geometry_gradient",
            args,
            dS,
            "Gradient of slice_function with respect to the kernels' geometry (a2x, a3x, a3y, d1, b3x, b3y).",
            "dS/d(a2x, a3x, a3y, d1, b3x, b3y) at a configuration (rho1, theta1, alpha) (length unit^2).",
            (6,),
            "Times geometry_jacobian: the gradient in the six lengths (a2x, a3x, a3y, d1, d2, d3).",
            intervals=True,
        ),
        _codegen.Kernel(
            "slice_leg_lengths_geometry_jacobian",
            args,
            dlegs,
            "Jacobian of slice_leg_lengths with respect to the kernels' geometry (a2x, a3x, a3y, d1, b3x, b3y).",
            "Rows rho2, rho3; columns a2x, a3x, a3y, d1, b3x, b3y (dimensionless).",
            (2, 6),
            intervals=True,
        ),
        _codegen.Kernel(
            "geometry_jacobian",
            m.GEOMETRY,
            list(J),
            "d(a2x, a3x, a3y, d1, b3x, b3y)/d(a2x, a3x, a3y, d1, d2, d3): the kernels' geometry in the six lengths.",
            "6 x 6, rows the kernels' geometry, columns the lengths a2x, a3x, a3y, d1, d2, d3 (dimensionless);\n"
            "B3 moves with d1, d2, d3 by the law of cosines.",
            (6, 6),
        ),
    ]
    tex = (
        "To first order, the distance $t$ from a center to the singularity surface moves with the six lengths"
        " $g = (A_{2x}, A_{3x}, A_{3y}, d_1, d_2, d_3)$ as the envelope theorem gives it for the contact problem"
        " (active bounds $i$ with KKT multipliers $\\lambda_i$ and signs $s_i$, $\\mu$ the multiplier of $S = 0$):\n"
        + _codegen.latex_display("sensitivity", "\\frac{\\partial t}{\\partial g} = \\sum_i \\lambda_i s_i"
                                 " \\frac{\\partial q_i}{\\partial g} - \\mu \\frac{\\partial S}{\\partial g}")
        + "where $B_3$ moves with $d_1, d_2, d_3$ by implicit differentiation of $d_3^2 = b_{3x}^2 + b_{3y}^2$ and"
        " $d_2^2 = (b_{3x} - d_1)^2 + b_{3y}^2$:\n"
        + _codegen.latex_equation("b3-jacobian", sp.Symbol("\\frac{\\partial (b_{3x}, b_{3y})}{\\partial (d_1, d_2, d_3)}"),
                                  b3_jacobian().subs({sp.sqrt(m.b3x**2 + m.b3y**2): sp.Symbol("d_3"),
                                                      sp.sqrt((m.b3x - m.d1) ** 2 + m.b3y**2): sp.Symbol("d_2")}))
    )
    # a contact's gradients from rprsym.distance.kkt, one point at a time (compiled)
    kernels += [_codegen.scalar_form(k) for k in kernels if k.name != "geometry_jacobian"]
    modules = {"sensitivity.py": ("Geometry-sensitivity kernels: the slice function and Eq. (6) in the six lengths.", kernels)}
    return _codegen.Derivation(SCRIPT, checks, modules, tex)


if __name__ == "__main__":
    _codegen.main(derive)
