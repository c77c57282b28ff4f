"""The generated numeric kernels, the public face of rprsym/_generated.

Every kernel is a plain NumPy function generated from the SymPy derivations in
derivations/ (never edited by hand; tests/test_derivations.py regenerates them and
compares bytes).  Each takes its coordinates and then the geometry as keyword arguments,
``**manipulator.kernel_geometry`` (a2x, a3x, a3y, d1, b3x, b3y); all arguments broadcast;
lengths share the robot's unit, angles are radians; object arrays of python-flint ``arb``
balls are accepted and give rigorous enclosures.  Poses are (x, y, alpha) in that order
everywhere (B1 and the angle of B1->B2); configurations of a slice are (rho1, theta1, alpha)
with B1 = rho1 (cos theta1, sin theta1).

====================================  ===========================================================
kernel                                what it computes (paper equation)
====================================  ===========================================================
concurrence                           Eq. (4) of the leg directions theta1, theta2, theta3
leg_lengths                           inverse kinematics (rho1, rho2, rho3) of a pose
constraint_residuals                  Eq. (1), F_i = |B_i - A_i|^2 - rho_i^2
jacobian_a                            A = dF/d(x, y, alpha) of Eq. (2)
det_a, det_a_gradient                 det(A) = -8 rho1 rho2 rho3 Eq. (4) and its pose gradient
slice_function                        S(rho1, theta1, alpha) = rho2 rho3 Eq. (4) (Section IV)
slice_function_gradient               dS/d(rho1, theta1, alpha)
slice_function_hessian                its second derivatives (3 x 3)
slice_leg_lengths                     Eq. (6): (rho2, rho3) of a configuration
slice_leg_lengths_squared             Eq. (6) squared (no square roots: safe on balls near 0)
slice_leg_lengths_jacobian            d(rho2, rho3)/d(rho1, theta1, alpha)
slice_leg_lengths_hessian             their second derivatives (2 x 3 x 3)
slice_alpha_fourier                   S as a trigonometric polynomial of degree 2 in alpha
slice_alpha_fourier_dtheta1           its theta1-derivative
slice_fourier                         S as a trigonometric polynomial of degree 2 in theta1 and alpha (5 x 5)
dk_fourier_matrix                     direct kinematics: P(alpha) as a 7 x 10 matrix (RHO_MONOMIALS)
platform_position                     B1 = (X/D, Y/D) at a root of P
singularity_conic                     det(A) as a conic in (x, y) at fixed alpha
slice_function_geometry_gradient      dS/d(a2x, a3x, a3y, d1, b3x, b3y)
slice_leg_lengths_geometry_jacobian   d(rho2, rho3)/d(a2x, a3x, a3y, d1, b3x, b3y)
geometry_jacobian                     d(a2x, a3x, a3y, d1, b3x, b3y)/d(a2x, a3x, a3y, d1, d2, d3)
====================================  ===========================================================

Thirteen kernels have a scalar twin, ``<name>_scalar``: the same expressions on floats, with
(cos_alpha, sin_alpha) in place of alpha, returning a tuple of floats, which numba compiles (one sine
and cosine serve every kernel of a pose): leg_lengths, constraint_residuals, jacobian_a, det_a and
platform_position for the compiled direct kinematics (rprsym.kinematics.compiled); slice_function,
slice_leg_lengths, their gradients or Jacobians, Hessians and geometry sensitivities for the contacts'
Newton (rprsym.model.compiled_scalars, rprsym.distance.kkt_newton).

Seven kernels, those of the certificates (slice_function and its gradient, the three of Eq. (6) and
the two geometry sensitivities), have interval twins: ``<name>_box``, the array kernel's statements
with each operation a call of rprsym.core.interval_ops on one box's (lo, hi) bounds, and
``<name>_intervals``, a loop of it over a batch of boxes, which numba compiles
(rprsym.model.compiled_kernels).  Their bounds are the array kernel's on
rprsym.core.intervals.Interval arguments, equal floats.  `interval_twins()` maps each such kernel to
(its batch twin, its box twin, their input columns, the output shape); the twins' modules
(``<module>_intervals``) are imported then, not with the kernels, so the proof checker never loads
the interval arithmetic.

`DERIVATIONS` names the derivation scripts; `derivation_checks()` and `latex_fragments()`
return what they recorded when they generated these kernels (the exact checks, and the
equations as LaTeX for the report).
"""

import json
import pathlib

from ._generated.concurrence import concurrence
from ._generated.direct_kinematics import RHO_MONOMIALS, dk_fourier_matrix, platform_position, platform_position_scalar
from ._generated.sensitivity import (
    geometry_jacobian,
    slice_function_geometry_gradient,
    slice_function_geometry_gradient_scalar,
    slice_leg_lengths_geometry_jacobian,
    slice_leg_lengths_geometry_jacobian_scalar,
)
from ._generated.pose import (
    constraint_residuals,
    constraint_residuals_scalar,
    det_a,
    det_a_gradient,
    det_a_scalar,
    jacobian_a,
    jacobian_a_scalar,
    leg_lengths,
    leg_lengths_scalar,
)
from ._generated.slice import (
    slice_alpha_fourier,
    slice_alpha_fourier_dtheta1,
    slice_fourier,
    slice_function,
    slice_function_gradient,
    slice_function_gradient_scalar,
    slice_function_hessian,
    slice_function_hessian_scalar,
    slice_function_scalar,
    slice_leg_lengths,
    slice_leg_lengths_hessian,
    slice_leg_lengths_hessian_scalar,
    slice_leg_lengths_jacobian,
    slice_leg_lengths_jacobian_scalar,
    slice_leg_lengths_scalar,
    slice_leg_lengths_squared,
)
from ._generated.workspace import singularity_conic

# The derivation scripts (derivations/<name>.py), in the order they build on each other.
DERIVATIONS = ("concurrence", "velocity_model", "elimination", "workspace_conic", "geometry_sensitivity")
GENERATED = pathlib.Path(__file__).resolve().parent / "_generated"
_TEX = GENERATED / "tex"

RHO_MONOMIALS.setflags(write=False)


def derivation_checks():
    """The exact checks each derivation recorded when it ran.

    Returns
    -------
    dict
        {script: {check in words: passed}}, the scripts of derivations/ in DERIVATIONS' order.

    Examples
    --------
    >>> from rprsym import kernels
    >>> all(all(checks.values()) for checks in kernels.derivation_checks().values())
    True
    """
    return {name: json.loads((_TEX / f"{name}.json").read_text())["checks"] for name in DERIVATIONS}


def latex_fragments():
    """Each derivation's equations, as sympy.latex printed them.

    Returns
    -------
    dict
        {script: LaTeX text (amsmath equation environments and prose)}.

    Examples
    --------
    >>> from rprsym import kernels
    >>> list(kernels.latex_fragments())[:2]
    ['concurrence', 'velocity_model']
    """
    return {name: (_TEX / f"{name}.tex").read_text() for name in DERIVATIONS}


def interval_twins():
    """The generated interval twins of the certificates' kernels.

    Returns
    -------
    dict
        {kernel name: (twin on a batch, twin on one box, the twins' input columns, the kernel's output
        shape)}.

    Examples
    --------
    >>> from rprsym import kernels
    >>> loop, box, columns, shape = kernels.interval_twins()["slice_function_gradient"]
    >>> columns[:3], shape
    (('rho1', 'theta1', 'alpha'), (3,))
    """
    from ._generated import sensitivity_intervals, slice_intervals

    return {**slice_intervals.INTERVAL_TWINS, **sensitivity_intervals.INTERVAL_TWINS}


def sympy_version():
    """The SymPy version that generated the kernels (from their headers), a string, or None.

    Examples
    --------
    >>> from rprsym import kernels
    >>> kernels.sympy_version()
    '1.14.0'
    """
    header = (GENERATED / "pose.py").read_text().splitlines()[:6]
    return next((line.split("SymPy ")[1].split(";")[0] for line in header if "SymPy " in line), None)


__all__ = [
    "DERIVATIONS",
    "RHO_MONOMIALS",
    "concurrence",
    "constraint_residuals",
    "constraint_residuals_scalar",
    "derivation_checks",
    "det_a",
    "det_a_gradient",
    "det_a_scalar",
    "dk_fourier_matrix",
    "jacobian_a",
    "jacobian_a_scalar",
    "latex_fragments",
    "leg_lengths",
    "leg_lengths_scalar",
    "platform_position",
    "platform_position_scalar",
    "singularity_conic",
    "slice_alpha_fourier",
    "slice_alpha_fourier_dtheta1",
    "slice_fourier",
    "slice_function",
    "slice_function_gradient",
    "slice_function_gradient_scalar",
    "slice_function_hessian",
    "slice_function_hessian_scalar",
    "slice_function_scalar",
    "slice_leg_lengths",
    "slice_leg_lengths_hessian",
    "slice_leg_lengths_hessian_scalar",
    "slice_leg_lengths_jacobian",
    "slice_leg_lengths_jacobian_scalar",
    "slice_leg_lengths_scalar",
    "slice_leg_lengths_squared",
    "geometry_jacobian",
    "interval_twins",
    "slice_function_geometry_gradient",
    "slice_function_geometry_gradient_scalar",
    "slice_leg_lengths_geometry_jacobian",
    "slice_leg_lengths_geometry_jacobian_scalar",
    "sympy_version",
]
