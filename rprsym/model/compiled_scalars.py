"""The slice kernels' scalar twins, compiled with numba (the optional extra ``rprsym[fast]``).

The generated ``<kernel>_scalar`` functions (rprsym.kernels: floats in, a tuple of floats out, with
cos and sin of alpha as arguments) of the slice function, the leg lengths and their first and second
derivatives and geometry sensitivities, compiled one point at a time for the contacts' Newton and KKT
numbers (rprsym.distance.kkt, rprsym.distance.kkt_newton), and `project`, Robot.project of one
configuration on them.  Each takes the kernels' geometry g = (a2x, a3x, a3y, d1, b3x, b3y) as the
array `geometry(robot)` gives.  Without numba they stay plain Python: the same arithmetic, slower.
"""

import math
import pathlib

import numpy as np

from .. import kernels
from ..core import jit
from .robot import PROJECTION_STEP, PROJECTION_STEPS

GENERATED = pathlib.Path(kernels.__file__).resolve().parent / "_generated"
# compiled in: the twins, this file, and robot.py, whose PROJECTION_STEP(S) `project` freezes as constants
SOURCES = (GENERATED / "slice.py", GENERATED / "sensitivity.py", pathlib.Path(__file__).resolve(),
           pathlib.Path(__file__).resolve().parent / "robot.py")
compiled = jit.njit(SOURCES)
slice_function = compiled(kernels.slice_function_scalar)
slice_function_gradient = compiled(kernels.slice_function_gradient_scalar)
slice_function_hessian = compiled(kernels.slice_function_hessian_scalar)
slice_leg_lengths = compiled(kernels.slice_leg_lengths_scalar)
slice_leg_lengths_jacobian = compiled(kernels.slice_leg_lengths_jacobian_scalar)
slice_leg_lengths_hessian = compiled(kernels.slice_leg_lengths_hessian_scalar)
slice_function_geometry_gradient = compiled(kernels.slice_function_geometry_gradient_scalar)
slice_leg_lengths_geometry_jacobian = compiled(kernels.slice_leg_lengths_geometry_jacobian_scalar)


def geometry(robot):
    """The kernels' geometry of a Robot as the float array (6,) these functions take."""
    return np.array(list(robot.manipulator.kernel_geometry.values()), dtype=float)


@compiled
def project(rho1, theta1, alpha, g):
    """Robot.project of one configuration, g the kernels' geometry (`geometry`): Newton steps along
    grad_(theta1, alpha) S at fixed rho1 onto S = 0, until a step is at most PROJECTION_STEP rad or
    after PROJECTION_STEPS.  Returns (theta1, alpha), rad."""
    for _ in range(PROJECTION_STEPS):
        ca, sa = math.cos(alpha), math.sin(alpha)
        s = slice_function(rho1, theta1, ca, sa, g[0], g[1], g[2], g[3], g[4], g[5])
        _, g1, g2 = slice_function_gradient(rho1, theta1, ca, sa, g[0], g[1], g[2], g[3], g[4], g[5])
        norm = g1**2 + g2**2
        step = s / norm if norm > 0 else 0.0
        dt, da = step * g1, step * g2
        theta1, alpha = theta1 - dt, alpha - da
        if not math.hypot(dt, da) > PROJECTION_STEP:
            break
    return theta1, alpha
