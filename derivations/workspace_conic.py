"""Derivation (d): for a fixed platform angle alpha, the workspace singularity locus is a conic in (x, y).

det(A) in pose coordinates (derivations/velocity_model.py) is a polynomial in x, y
whose degree is shown here to be at most 2 for every fixed alpha (the known result
for planar 3-RPR robots):

    det(A) = c_xx x^2 + c_xy x y + c_yy y^2 + c_x x + c_y y + c_1,

with coefficients trigonometric in alpha.  The identity is proved exactly and the
coefficients become a generated kernel (rprsym/_generated/workspace.py).

Run alone: ``python derivations/workspace_conic.py``; writes
rprsym/_generated/workspace.py and rprsym/_generated/tex/workspace_conic.tex and exits
1 if a check fails.
"""

import sympy as sp

import _codegen
import _model as m

SCRIPT = "workspace_conic.py"
MONOMIALS = ((2, 0), (1, 1), (0, 2), (1, 0), (0, 1), (0, 0))


def det_a():
    u = m.leg_vectors(m.x, m.y, m.alpha)
    return -8 * m.eq4([v[0] for v in u], [v[1] for v in u])


def derive():
    D = sp.expand(det_a())
    poly = sp.Poly(D, m.x, m.y)
    coeffs = [poly.coeff_monomial(m.x**i * m.y**j) for i, j in MONOMIALS]
    conic = sum(c * m.x**i * m.y**j for c, (i, j) in zip(coeffs, MONOMIALS))
    checks = {
        "$\\det \\mathbf{A}$ has total degree $\\le 2$ in $(x, y)$ for fixed $\\alpha$": poly.total_degree() <= 2,
        "$\\det \\mathbf{A} = c_{xx} x^2 + c_{xy} x y + c_{yy} y^2 + c_x x + c_y y + c_1$ (exact)": m.identical(D, conic, [m.alpha]),
    }
    kernel = _codegen.Kernel(
        "singularity_conic",
        (m.alpha,) + m.GEOMETRY,
        [sp.factor(c) for c in coeffs],
        "det(A) as a conic in the position (x, y) of B1 at a fixed platform angle alpha.",
        "(c_xx, c_xy, c_yy, c_x, c_y, c_1) with det(A) = c_xx x^2 + c_xy x y + c_yy y^2 + c_x x + c_y y + c_1\n"
        "(length unit^2, ^2, ^2, ^3, ^3, ^4).",
        (6,),
    )
    names = sp.symbols("c_xx c_xy c_yy c_x c_y c_1")
    tex = (
        "For a fixed platform angle, $\\det\\mathbf{A}$ is a conic in the position of $B_1$:\n"
        + _codegen.latex_equation("conic", sp.Symbol("\\det A"), sum(n * m.x**i * m.y**j for n, (i, j) in zip(names, MONOMIALS)))
        + "with, for instance, $c_{xx} = "
        + _codegen.latex(sp.factor(coeffs[0]))
        + "$.\n"
    )
    modules = {"workspace.py": ("Workspace kernels: the singularity conic at fixed alpha.", [kernel])}
    return _codegen.Derivation(SCRIPT, checks, modules, tex)


if __name__ == "__main__":
    _codegen.main(derive)
