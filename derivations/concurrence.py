"""Derivation (a): the singularity equation Eq. (4) by eliminating x, y from Eq. (3).

A 3-RPR manipulator is singular when its three leg axes meet in one point, possibly
at infinity (parallel axes).  Each axis i passes through A_i with direction
(cos theta_i, sin theta_i), Eq. (3).  Solving axes 1 and 2 for their intersection
(x, y) and substituting into axis 3 leaves one equation in the leg angles; it is
derived here, not typed in, and shown to equal the paper's form

    A2x s2 s31 + (A3x s3 - A3y c3) s12 = 0.                                (4)

The elimination divides by sin(theta1 - theta2), which vanishes when axes 1 and 2
are parallel; the homogeneous (projective) form, a 3x3 determinant, covers that
case and is shown to be the same polynomial, so Eq. (4) holds for concurrence at
infinity too.

Run alone: ``python derivations/concurrence.py``; writes
rprsym/_generated/concurrence.py and rprsym/_generated/tex/concurrence.tex and exits
1 if a check fails.
"""

import sympy as sp

import _codegen
import _model as m

SCRIPT = "concurrence.py"


def axis_equations(px, py):
    """Eq. (3): the three leg axes, as expressions that vanish on the axis."""
    c = [sp.cos(t) for t in m.THETA]
    s = [sp.sin(t) for t in m.THETA]
    return [
        py * c[0] - px * s[0],
        py * c[1] - (px - m.a2x) * s[1],
        py * c[2] - (px - m.a3x) * s[2] - m.a3y * c[2],
    ]


def constant_ratio(lhs, rhs):
    """lhs / rhs if it is a nonzero number (proved on canonical polynomials), else None."""
    p, _ = m.trig_to_poly(lhs, m.THETA)
    q, _ = m.trig_to_poly(rhs, m.THETA)
    ratio = sp.cancel(p / q)
    return ratio if ratio.is_number and ratio != 0 else None


def derive():
    axes = axis_equations(m.x, m.y)
    meet = sp.solve(axes[:2], [m.x, m.y], dict=True)[0]
    numerator, denominator = sp.fraction(sp.together(axes[2].subs(meet)))
    eq4 = m.paper_eq4()
    k_elim = constant_ratio(numerator, eq4)
    # Projective form: axis_i = n_i . (x, y, 1); concurrence (at infinity too) <=> det = 0.
    w = sp.Symbol("w")
    homogeneous = [sp.expand(a.subs({m.x: m.x / w, m.y: m.y / w}) * w) for a in axes]
    coefficients = sp.Matrix([[sp.diff(a, v) for v in (m.x, m.y, w)] for a in homogeneous])
    k_proj = constant_ratio(coefficients.det(), eq4)
    k_den = constant_ratio(denominator, sp.sin(m.theta1 - m.theta2))
    c = [sp.cos(t) for t in m.THETA]
    s = [sp.sin(t) for t in m.THETA]
    checks = {
        "Eq. (4) derived by eliminating $x, y$ from Eq. (3) equals the paper's form": k_elim is not None,
        "elimination divides only by $\\sin(\\theta_1 - \\theta_2)$ (axes 1, 2 parallel)": k_den is not None,
        "the projective determinant of Eq. (3) equals Eq. (4) (covers parallel axes)": k_proj is not None,
        "expanded Eq. (4) used by the model equals the paper's form": m.identical(m.eq4(c, s), eq4, m.THETA),
    }
    kernel = _codegen.Kernel(
        "concurrence",
        m.THETA + m.GEOMETRY,
        [eq4],
        "Eq. (4): A2x s2 s31 + (A3x s3 - A3y c3) s12, zero iff the three leg axes are concurrent.",
        "Eq. (4) at the leg directions (length unit), with s_i = sin(theta_i), s_ij = sin(theta_i - theta_j);\n"
        "zero iff the leg axes meet in one point, possibly at infinity (parallel axes).",
        (),
    )
    tex = (
        "Leg axes, Eq.~(3):\n"
        + "".join(_codegen.latex_equation(f"axis{i + 1}", a) for i, a in enumerate(axes))
        + "Solving the first two for $(x, y)$ and substituting into the third gives, after clearing the"
        + f" denominator ${_codegen.latex(_codegen.short_trig(denominator, m.THETA))}$ ($s_i = \\sin\\theta_i$,"
        + " $c_i = \\cos\\theta_i$), collected by the base's coordinates,\n"
        + _codegen.latex_equation("eq4-derived", _codegen.short_trig(sp.collect(sp.expand(numerator), m.GEOMETRY[:3], func=sp.factor), m.THETA))
        + f"which is ${_codegen.latex(k_elim)}$ times the paper's Eq.~(4):\n"
        + _codegen.latex_equation("eq4", eq4)
        + f"The projective determinant of Eq.~(3) is ${_codegen.latex(k_proj)}$ times Eq.~(4), so Eq.~(4) also"
        + " covers three parallel axes (concurrence at infinity).\n"
    )
    modules = {"concurrence.py": ("Concurrence condition of the leg axes, Eq. (4).", [kernel])}
    return _codegen.Derivation(SCRIPT, checks, modules, tex)


if __name__ == "__main__":
    _codegen.main(derive)
