"""Derivation (c): the slice singularity function and the direct-kinematics polynomial.

Slice function (Section IV, Steps 1-3).  With B1 = rho1 (cos theta1, sin theta1),
the constraint equations (5) give rho2 (c2, s2) and rho3 (c3, s3) as functions of
(rho1, theta1, alpha); rho2, rho3 are Eq. (6).  Substituting into Eq. (4) and
multiplying by rho2 rho3 (Eq. (4) is trilinear in the leg directions) removes every
square root:

    S(rho1, theta1, alpha) = rho2 rho3 Eq4 = -det(A) / (8 rho1),

a trigonometric polynomial whose zero set, for rho2 rho3 > 0, is exactly the
singularity set of the slice rho1 = const.

Direct kinematics.  Subtracting F1 from F2 and F3 leaves two equations linear in
(x, y); Cramer's rule gives x = X/D, y = Y/D with X, Y, D polynomials in cos alpha,
sin alpha, and F1 = 0 becomes

    P(alpha) = X^2 + Y^2 - rho1^2 D^2 = 0.

P is proved here to have no harmonics above 3: it is a trigonometric polynomial of
degree 3, a0 + sum_k (a_k cos k alpha + b_k sin k alpha), with at most 6 real roots.
In t = tan(alpha/2) its numerator is (1 + t^2)^3 times a sextic S(t) (the factor
(1 + t^2)^3 is spurious: it has no real root); the numeric code uses the Fourier
form on the circle, with a rotated half-angle chart, so alpha = pi (where the
sextic's leading coefficient P(pi) may vanish) is an ordinary point.

Run alone: ``python derivations/elimination.py``; writes rprsym/_generated/slice.py,
rprsym/_generated/direct_kinematics.py and rprsym/_generated/tex/elimination.tex, and
exits 1 if a check fails.
"""

import sympy as sp

import _codegen
import _model as m

SCRIPT = "elimination.py"
d3, beta, t, z = sp.symbols("d3 beta t z", real=True)
FOURIER_NAMES = ("a0", "a1", "b1", "a2", "b2", "a3", "b3")


def slice_legs():
    """u2, u3 of Eq. (5) with B1 = rho1 (cos theta1, sin theta1)."""
    px, py = m.rho1 * sp.cos(m.theta1), m.rho1 * sp.sin(m.theta1)
    return m.leg_vectors(px, py, m.alpha)[1:], (px, py)


def paper_eq6():
    """Eq. (6) as printed, squared, with d3, beta explicit."""
    r1, t1, a = m.rho1, m.theta1, m.alpha
    rho2_sq = (-m.a2x + r1 * sp.cos(t1) + m.d1 * sp.cos(a)) ** 2 + (r1 * sp.sin(t1) + m.d1 * sp.sin(a)) ** 2
    rho3_sq = (m.a3x - r1 * sp.cos(t1) - d3 * sp.cos(a + beta)) ** 2 + (
        m.a3y - r1 * sp.sin(t1) - d3 * sp.sin(a + beta)
    ) ** 2
    return rho2_sq, rho3_sq


NEWTON_KERNELS = ("slice_function", "slice_function_gradient", "slice_function_hessian", "slice_leg_lengths",
                  "slice_leg_lengths_jacobian", "slice_leg_lengths_hessian")


def slice_part():
    """Checks, kernels and LaTeX of the slice function."""
    (u2, u3), (px, py) = slice_legs()
    polar = {m.b3x: d3 * sp.cos(beta), m.b3y: d3 * sp.sin(beta)}
    rho2_sq, rho3_sq = paper_eq6()
    c1, s1 = sp.cos(m.theta1), sp.sin(m.theta1)
    S = m.eq4([c1, u2[0], u3[0]], [s1, u2[1], u3[1]])
    det_a = -8 * m.eq4([px, u2[0], u3[0]], [py, u2[1], u3[1]])  # velocity_model.py's det(A)
    angles = [m.theta1, m.alpha, beta]
    s_alpha = fourier(S, 2)
    # each alpha-coefficient is a trigonometric polynomial of degree 2 in theta1 too: S = T(theta1)^T M U(alpha)
    s_2d = [fourier(c, 2, m.theta1) for c in s_alpha]  # s_2d[k][j]: alpha-harmonic k, theta1-harmonic j
    checks = {
        "Eq. (6) for $\\rho_2$ equals $|B_2 - A_2|$ from Eq. (5)": m.identical(u2.dot(u2), rho2_sq, angles),
        "Eq. (6) for $\\rho_3$ equals $|B_3 - A_3|$ from Eq. (5)": m.identical(u3.dot(u3).subs(polar), rho3_sq, angles),
        "the slice function $S = \\rho_2 \\rho_3 \\, \\mathrm{Eq4} = -\\det \\mathbf{A} / (8 \\rho_1)$": m.identical(-8 * m.rho1 * S, det_a, angles),
        "$S$ is a trigonometric polynomial of degree 2 in $\\alpha$ (at most 4 singular $\\alpha$ per $\\theta_1$)": m.identical(
            S, fourier_sum(s_alpha, m.alpha), angles
        ),
        "$S$ is a trigonometric polynomial of degree 2 in $\\theta_1$ and in $\\alpha$": m.identical(
            S, sum(fourier_sum(s_2d[k], m.theta1) * h for k, h in enumerate(harmonics(m.alpha, 2))), angles
        ),
    }
    args = (m.rho1, m.theta1, m.alpha) + m.GEOMETRY
    config = "configuration (rho1, theta1, alpha): B1 = rho1 (cos theta1, sin theta1), platform angle alpha"
    kernels = [
        _codegen.Kernel(
            "slice_function",
            args,
            [S],
            "The slice singularity function S(rho1, theta1, alpha) = rho2 rho3 Eq. (4) = -det(A)/(8 rho1).",
            f"S at the {config} (length unit^3); zero exactly on the singular set where rho2 rho3 > 0.",
            (),
            "Eq. (4) with the leg directions of Eq. (5) substituted and multiplied by rho2 rho3, which\n"
            "removes every square root (Section IV, Step 1).",
            intervals=True,
        ),
        _codegen.Kernel(
            "slice_function_gradient",
            args,
            [sp.diff(S, v) for v in (m.rho1, m.theta1, m.alpha)],
            "Gradient of slice_function with respect to the configuration (rho1, theta1, alpha).",
            "(dS/drho1, dS/dtheta1, dS/dalpha): length unit^2, then length unit^3 per rad twice.",
            (3,),
            intervals=True,
        ),
        _codegen.Kernel(
            "slice_function_hessian",
            args,
            [sp.diff(S, v, w) for v in (m.rho1, m.theta1, m.alpha) for w in (m.rho1, m.theta1, m.alpha)],
            "Hessian of slice_function with respect to the configuration (rho1, theta1, alpha).",
            "d^2 S/dz_i dz_j (3 x 3, symmetric), z = (rho1, theta1, alpha): for the mean-value form of the\n"
            "gradient over a box (the first-order bound of rprsym.distance.first_order).",
            (3, 3),
        ),
        _codegen.Kernel(
            "slice_leg_lengths",
            args,
            [sp.sqrt(u2.dot(u2)), sp.sqrt(u3.dot(u3))],
            "Eq. (6): the leg lengths rho2, rho3 of a configuration (rho1, theta1, alpha).",
            f"(rho2, rho3) at the {config} (length unit).",
            (2,),
            intervals=True,
        ),
        _codegen.Kernel(
            "slice_leg_lengths_squared",
            args,
            [u2.dot(u2), u3.dot(u3)],
            "Eq. (6) squared: (rho2^2, rho3^2), without square roots (valid on balls around rho = 0).",
            "(rho2^2, rho3^2) (length unit squared).",
            (2,),
            intervals=True,
        ),
        _codegen.Kernel(
            "slice_leg_lengths_jacobian",
            args,
            [sp.diff(sp.sqrt(u.dot(u)), v) for u in (u2, u3) for v in (m.rho1, m.theta1, m.alpha)],
            "Jacobian of slice_leg_lengths: d(rho2, rho3)/d(rho1, theta1, alpha).",
            "Rows rho2, rho3; columns rho1 (dimensionless), theta1, alpha (length unit per rad).",
            (2, 3),
            intervals=True,
        ),
        _codegen.Kernel(
            "slice_leg_lengths_hessian",
            args,
            [sp.diff(sp.sqrt(u.dot(u)), v, w) for u in (u2, u3) for v in (m.rho1, m.theta1, m.alpha) for w in (m.rho1, m.theta1, m.alpha)],
            "Hessians of slice_leg_lengths: d^2(rho2, rho3)/dz_i dz_j, z = (rho1, theta1, alpha).",
            "(2, 3, 3): leg, then the two configuration coordinates (symmetric in them).",
            (2, 3, 3),
        ),
        _codegen.Kernel(
            "slice_alpha_fourier",
            (m.rho1, m.theta1) + m.GEOMETRY,
            s_alpha,
            "S(rho1, theta1, .) as a trigonometric polynomial of degree 2 in alpha.",
            "(A0, A1, B1, A2, B2) with S = A0 + A1 cos(alpha) + B1 sin(alpha) + A2 cos(2 alpha)\n"
            "+ B2 sin(2 alpha) (length unit^3): at most 4 singular alphas per (rho1, theta1).",
            (5,),
        ),
        _codegen.Kernel(
            "slice_fourier",
            (m.rho1,) + m.GEOMETRY,
            [s_2d[k][j] for j in range(5) for k in range(5)],
            "S(rho1, ., .) as a trigonometric polynomial of degree 2 in theta1 and in alpha.",
            "M (5 x 5) with S = T(theta1) M U(alpha)^T, T = (1, cos theta1, sin theta1, cos 2 theta1,\n"
            "sin 2 theta1) and U the same of alpha (length unit^3): row j is theta1's harmonic, column k\n"
            "alpha's, so M[:, k] holds the theta1-coefficients of slice_alpha_fourier's k-th entry.",
            (5, 5),
        ),
        _codegen.Kernel(
            "slice_alpha_fourier_dtheta1",
            (m.rho1, m.theta1) + m.GEOMETRY,
            [sp.diff(c, m.theta1) for c in s_alpha],
            "Derivative of slice_alpha_fourier with respect to theta1.",
            "d(A0, A1, B1, A2, B2)/dtheta1 (length unit^3 per rad).",
            (5,),
        ),
    ]
    tex = (
        "With $B_1 = \\rho_1(\\cos\\theta_1, \\sin\\theta_1)$, Eq.~(5) gives $\\rho_2, \\rho_3$ of Eq.~(6) and"
        " multiplying Eq.~(4) by $\\rho_2\\rho_3$ gives the slice function: Eq.~(4)'s trilinear form at"
        " $u_1 = (\\cos\\theta_1, \\sin\\theta_1)$ and the leg vectors $u_2, u_3$ of Eq.~(5),\n"
        + _codegen.latex_equation("slice", sp.Function("S")(m.rho1, m.theta1, m.alpha), _codegen.short_trig(m.eq4(
            [sp.cos(m.theta1), *_codegen.U_X[1:]], [sp.sin(m.theta1), *_codegen.U_Y[1:]]), [m.theta1]))
        + "".join(_codegen.latex_display(f"slice-u{i + 2}", _codegen.latex_vector(f"u_{i + 2}", ui)) for i, ui in enumerate(slice_legs()[0]))
        + "proved equal to $-\\det\\mathbf{A}/(8\\rho_1)$; in $\\alpha$ it is a trigonometric polynomial of degree 2,\n"
        + _codegen.latex_display("slice-harmonics", "S = A_0 + A_1 \\cos\\alpha + B_1 \\sin\\alpha + A_2 \\cos 2\\alpha + B_2 \\sin 2\\alpha")
        + "whose coefficients, functions of $(\\rho_1, \\theta_1)$, are the kernel \\texttt{slice\\_alpha\\_fourier}.\n"
    )
    # the contacts' compiled Newton on the KKT system (rprsym.distance.kkt) calls these one point at a time
    kernels += [_codegen.scalar_form(k) for k in kernels if k.name in NEWTON_KERNELS]
    return checks, kernels, tex


def linear_position():
    """X, Y, D with x = X/D, y = Y/D solving F2 - F1 = F3 - F1 = 0 (Cramer)."""
    ca, sa = sp.cos(m.alpha), sp.sin(m.alpha)
    p2, q2 = m.d1 * ca - m.a2x, m.d1 * sa
    p3, q3 = m.b3x * ca - m.b3y * sa - m.a3x, m.b3x * sa + m.b3y * ca - m.a3y
    e2 = -(p2**2 + q2**2 + m.rho1**2 - m.rho2**2)
    e3 = -(p3**2 + q3**2 + m.rho1**2 - m.rho3**2)
    X, Y, D = e2 * q3 - e3 * q2, p2 * e3 - p3 * e2, 2 * (p2 * q3 - p3 * q2)
    linear = [2 * X * p + 2 * Y * q - e * D for p, q, e in ((p2, q2, e2), (p3, q3, e3))]
    return X, Y, D, linear


def fourier(expr, degree, angle=m.alpha):
    """Fourier coefficients (a0, a1, b1, ..., a_n, b_n), n = degree, of a trig polynomial in `angle`.

    Other angles stay in the coefficients.  Harmonics above `degree` are not returned:
    callers check them with `identical`.
    """
    poly, ((ca, sa),) = m.trig_to_poly(expr, [angle])
    laurent = sp.expand(poly.subs({ca: (z + 1 / z) / 2, sa: (z - 1 / z) / (2 * sp.I)}) * z**degree)
    c = sp.Poly(laurent, z).all_coeffs()[::-1]  # c[j] multiplies z**(j - degree)
    c = c + [0] * (2 * degree + 1 - len(c))
    out = [sp.expand(c[degree])]
    for k in range(1, degree + 1):
        out += [sp.expand(c[degree + k] + c[degree - k]), sp.expand(sp.I * (c[degree + k] - c[degree - k]))]
    return out


def harmonics(angle, degree):
    """(1, cos angle, sin angle, ..., cos(degree angle), sin(degree angle))."""
    return [sp.Integer(1)] + [f(k * angle) for k in range(1, degree + 1) for f in (sp.cos, sp.sin)]


def fourier_sum(coeffs, angle):
    """a0 + sum_k a_k cos(k angle) + b_k sin(k angle) from (a0, a1, b1, ...)."""
    n = (len(coeffs) - 1) // 2
    return coeffs[0] + sum(coeffs[2 * k - 1] * sp.cos(k * angle) + coeffs[2 * k] * sp.sin(k * angle) for k in range(1, n + 1))


# Monomials in (rho1^2, rho2^2, rho3^2) of degree <= 2: P is quadratic in the squared leg lengths.
RHO_MONOMIALS = ((0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1), (2, 0, 0), (1, 1, 0), (1, 0, 1), (0, 2, 0), (0, 1, 1), (0, 0, 2))


def rho_matrix(coeffs):
    """Matrix M (len(coeffs) x 10) with coeffs = M @ monomials(rho^2), and whether it is exact."""
    rows = []
    exact = True
    for c in coeffs:
        poly = sp.Poly(c, *m.RHO)
        terms = {tuple(e // 2 for e in mono): coeff for mono, coeff in poly.terms()}
        exact &= all(all(e % 2 == 0 for e in mono) for mono in poly.monoms()) and set(terms) <= set(RHO_MONOMIALS)
        rows.append([sp.factor(terms.get(mono, 0)) for mono in RHO_MONOMIALS])
    return sp.Matrix(rows), exact


def half_angle_matrix():
    """7x7 matrix T with sextic coefficients (ascending in t) = T @ (a0, a1, b1, ..., b3).

    (1 + t^2)^3 cos(k alpha) and (1 + t^2)^3 sin(k alpha) are polynomials of degree
    6 in t = tan(alpha/2).
    """
    ca, sa = (1 - t**2) / (1 + t**2), 2 * t / (1 + t**2)
    basis = [sp.Integer(1)]
    for k in range(1, 4):
        ck = sp.expand_trig(sp.cos(k * m.alpha)).subs({sp.cos(m.alpha): ca, sp.sin(m.alpha): sa})
        sk = sp.expand_trig(sp.sin(k * m.alpha)).subs({sp.cos(m.alpha): ca, sp.sin(m.alpha): sa})
        basis += [ck, sk]
    cols = [sp.Poly(sp.cancel(b * (1 + t**2) ** 3), t).all_coeffs()[::-1] for b in basis]
    cols = [c + [0] * (7 - len(c)) for c in cols]
    return sp.Matrix(7, 7, lambda i, j: cols[j][i])


def dk_part():
    """Checks, kernels and LaTeX of the direct-kinematics polynomial."""
    X, Y, D, linear = linear_position()
    P = X**2 + Y**2 - m.rho1**2 * D**2
    coeffs = fourier(P, 4)
    tmat = half_angle_matrix()
    half = {sp.cos(m.alpha): (1 - t**2) / (1 + t**2), sp.sin(m.alpha): 2 * t / (1 + t**2)}
    numerator, denominator = sp.fraction(sp.together(P.subs(half)))
    sextic, remainder = sp.div(sp.Poly(sp.expand(numerator), t), sp.Poly((1 + t**2) ** 3, t))
    sextic_coeffs = sextic.all_coeffs()[::-1]
    from_fourier = tmat * sp.Matrix(coeffs[:7])
    rmat, quadratic = rho_matrix(coeffs[:7])
    checks = {
        "$x = X/D$, $y = Y/D$ solve $F_2 - F_1 = 0$ and $F_3 - F_1 = 0$": all(m.identical(e, 0, [m.alpha]) for e in linear),
        "$P = X^2 + Y^2 - \\rho_1^2 D^2$ has no 4th harmonic: trigonometric degree 3, at most 6 real roots": coeffs[7] == 0
        and coeffs[8] == 0,
        "$P = a_0 + \\sum_k (a_k \\cos k\\alpha + b_k \\sin k\\alpha)$ (Fourier form exact)": m.identical(
            P, fourier_sum(coeffs[:7], m.alpha), [m.alpha]
        ),
        "$P(\\alpha) = S(t) / (1 + t^2)^3$, $t = \\tan(\\alpha/2)$, $S$ of degree 6 (spurious factor removed)": remainder.is_zero
        and sextic.degree() <= 6
        and sp.expand(denominator - (1 + t**2) ** 6) == 0,
        "the Fourier coefficients are quadratic in $(\\rho_1^2, \\rho_2^2, \\rho_3^2)$": quadratic,
        "the sextic's coefficients are $T$ times the Fourier coefficients": all(
            sp.expand(a - b) == 0 for a, b in zip(from_fourier, sextic_coeffs + [0] * (7 - len(sextic_coeffs)))
        ),
    }
    rho_args = m.RHO + m.GEOMETRY
    items = [
        _codegen.Constant(
            "RHO_MONOMIALS",
            sp.Matrix(RHO_MONOMIALS),
            "Exponents of (rho1^2, rho2^2, rho3^2) in the monomials that dk_fourier_matrix multiplies.",
        ),
        _codegen.Kernel(
            "dk_fourier_matrix",
            m.GEOMETRY,
            list(rmat),
            "The direct-kinematics polynomial P(alpha) = X^2 + Y^2 - rho1^2 D^2 as a matrix of the geometry.",
            "M with (a0, a1, b1, a2, b2, a3, b3) = M @ prod((rho1^2, rho2^2, rho3^2) ** RHO_MONOMIALS, axis=-1),\n"
            "P(alpha) = a0 + sum_k a_k cos(k alpha) + b_k sin(k alpha).  Depends on the geometry only:\n"
            "evaluate it once per manipulator.",
            (7, 10),
        ),
        _codegen.Kernel(
            "platform_position",
            (m.alpha,) + rho_args,
            [X, Y, D],
            "Position of B1 for a root alpha of the direct-kinematics polynomial: B1 = (X/D, Y/D).",
            "(X, Y, D) (length unit^3, ^3, ^2); D = 0 where the linear system of F2 - F1 = F3 - F1 = 0\n"
            "degenerates.",
            (3,),
        ),
    ]
    items.append(_codegen.scalar_form(items[-1]))  # platform_position, for rprsym.kinematics.compiled
    names = [sp.Symbol(n) for n in FOURIER_NAMES]
    big_x, big_y, big_d = sp.symbols("X Y D")
    tex = (
        "Eliminating $(x, y)$ with the two linear equations $F_2 - F_1 = F_3 - F_1 = 0$ gives"
        " $x = X/D$, $y = Y/D$ and\n"
        + _codegen.latex_equation("dk", sp.Function("P")(m.alpha), big_x**2 + big_y**2 - m.rho1**2 * big_d**2)
        + "a trigonometric polynomial of degree 3 (its fourth harmonic vanishes identically):"
        " $P = a_0 + \\sum_{k=1}^3 a_k\\cos k\\alpha + b_k \\sin k\\alpha$. In $t = \\tan(\\alpha/2)$,"
        " $(1+t^2)^3 P = \\sum_{j=0}^{6} s_j t^j$, with coefficients\n"
        + _codegen.latex_equation("halfangle", sp.Matrix(sp.symbols("s0:7")), tmat * sp.Matrix(names))
        + "The coefficients are quadratic in $(\\rho_1^2, \\rho_2^2, \\rho_3^2)$; the leading one depends on the geometry"
        " only, collected by the coordinates of $A_3$:\n"
        + _codegen.latex_display("a3", "a_3 = " + _codegen.latex(sp.collect(sp.expand(coeffs[5]), [m.a3x**2, m.a3x * m.a3y, m.a3y**2, m.a3x, m.a3y], func=sp.factor)))
    )
    return checks, items, tex


def derive():
    slice_checks, slice_kernels, slice_tex = slice_part()
    dk_checks, dk_items, dk_tex = dk_part()
    modules = {
        "slice.py": ("Slice kernels: the singularity function of (rho1, theta1, alpha), Eq. (6).", slice_kernels),
        "direct_kinematics.py": ("Direct-kinematics kernels: the degree-3 trigonometric polynomial P(alpha).", dk_items),
    }
    return _codegen.Derivation(SCRIPT, {**slice_checks, **dk_checks}, modules, slice_tex + dk_tex)


if __name__ == "__main__":
    _codegen.main(derive)
