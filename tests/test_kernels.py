"""Generated kernels against SymPy at 30 digits, gradients against central differences, identities."""

import numpy as np
import sympy as sp

from rprsym import Manipulator, kinematics, trigpoly
from rprsym._generated import concurrence, direct_kinematics, pose, slice as slice_kernels, workspace

ANGLES = {"alpha", "theta1", "theta2", "theta3"}
KERNEL_MODULES = {
    "concurrence.py": concurrence,
    "pose.py": pose,
    "slice.py": slice_kernels,
    "direct_kinematics.py": direct_kinematics,
    "workspace.py": workspace,
}


def random_arguments(rng, symbols, n):
    """n random values per argument: geometry from random robots, angles in [-pi, pi], lengths in [2, 40]."""
    robots = []
    for _ in range(n):
        d1, d3, beta = rng.uniform(8, 25), rng.uniform(8, 25), rng.uniform(0.3, 2.8)
        d2 = np.sqrt(d1**2 + d3**2 - 2 * d1 * d3 * np.cos(beta))
        robots.append(Manipulator(rng.uniform(5, 25), rng.uniform(-10, 20), rng.uniform(3, 20), d1, d2, d3))
    values = {}
    for s in symbols:
        name = str(s)
        if name in robots[0].kernel_geometry:
            values[name] = np.array([r.kernel_geometry[name] for r in robots])
        elif name in ANGLES:
            values[name] = rng.uniform(-np.pi, np.pi, n)
        else:
            values[name] = rng.uniform(2, 40, n)
    return values


def kernels(derivations):
    for d in derivations.values():
        for file, (_, items) in d.modules.items():
            for item in items:
                if hasattr(item, "outputs"):
                    yield KERNEL_MODULES[file], item


def test_kernels_agree_with_sympy_at_30_digits(derivations):
    """Relative error <= 1e-12 against evalf(30); the scale is the output's largest sampled magnitude
    where the value itself cancels to near zero (then only absolute accuracy is meaningful)."""
    rng = np.random.default_rng(7)
    n = 12
    checked = 0
    for module, kernel in kernels(derivations):
        args = random_arguments(rng, kernel.args, n)
        numeric = getattr(module, kernel.name)(**args).reshape(n, -1)
        exact = np.array(
            [
                [float(e.evalf(30, subs={s: sp.Float(float(args[str(s)][i]), 30) for s in kernel.args})) for e in kernel.outputs]
                for i in range(n)
            ]
        )
        scale = np.maximum(np.abs(exact), 1e-6 * np.max(np.abs(exact), axis=0))
        worst = np.max(np.abs(numeric - exact) / np.where(scale > 0, scale, 1.0))
        assert worst <= 1e-12, f"{kernel.name}: relative error {worst:.2e}"
        checked += 1
    assert checked >= 10


def central_difference(f, x, h):
    """Gradient of f at x (..., 3) by central differences, one column per variable."""
    cols = []
    for k in range(3):
        e = np.zeros(3)
        e[k] = h[k]
        cols.append((f(x + e) - f(x - e)) / (2 * h[k]))
    return np.stack(cols, axis=-1)


def test_det_a_gradient_matches_central_differences():
    m = Manipulator.paper()
    rng = np.random.default_rng(1)
    p = np.column_stack([rng.uniform(-20, 30, 50), rng.uniform(-20, 30, 50), rng.uniform(-3, 3, 50)])
    g = m.kernel_geometry
    grad = pose.det_a_gradient(p[:, 0], p[:, 1], p[:, 2], **g)
    fd = central_difference(lambda q: pose.det_a(q[:, 0], q[:, 1], q[:, 2], **g), p, [1e-5, 1e-5, 1e-6])
    # Truncation O(h^2 f''') and rounding O(eps f / h) are both below 1e-7 of the gradient's scale here.
    assert np.max(np.abs(grad - fd)) <= 1e-7 * np.max(np.abs(grad))


def test_slice_gradient_matches_central_differences():
    m = Manipulator.paper()
    rng = np.random.default_rng(2)
    q = np.column_stack([rng.uniform(2, 45, 50), rng.uniform(-3, 3, 50), rng.uniform(-3, 3, 50)])
    g = m.kernel_geometry
    grad = slice_kernels.slice_function_gradient(q[:, 0], q[:, 1], q[:, 2], **g)
    fd = central_difference(lambda v: slice_kernels.slice_function(v[:, 0], v[:, 1], v[:, 2], **g), q, [1e-5, 1e-6, 1e-6])
    assert np.max(np.abs(grad - fd)) <= 1e-7 * np.max(np.abs(grad))


def leg_angles(m, p):
    b = np.array(m.b3)
    ca, sa = np.cos(p[:, 2]), np.sin(p[:, 2])
    b1 = p[:, :2]
    b2 = b1 + m.d1 * np.column_stack([ca, sa])
    b3 = b1 + np.column_stack([ca * b[0] - sa * b[1], sa * b[0] + ca * b[1]])
    u = [b1, b2 - [m.a2x, 0], b3 - [m.a3x, m.a3y]]
    return np.column_stack([np.arctan2(v[:, 1], v[:, 0]) for v in u])


def test_det_a_is_minus_8_rho_product_times_eq4_numerically():
    m = Manipulator(12.0, 3.0, 9.0, 10.0, 7.0, 8.0)
    rng = np.random.default_rng(3)
    p = np.column_stack([rng.uniform(-15, 25, 200), rng.uniform(-15, 25, 200), rng.uniform(-3, 3, 200)])
    g = m.kernel_geometry
    theta = leg_angles(m, p)
    rho = pose.leg_lengths(p[:, 0], p[:, 1], p[:, 2], **g)
    eq4 = concurrence.concurrence(theta[:, 0], theta[:, 1], theta[:, 2], **g)
    det = pose.det_a(p[:, 0], p[:, 1], p[:, 2], **g)
    np.testing.assert_allclose(det, -8 * rho.prod(axis=1) * eq4, rtol=1e-10, atol=1e-10 * np.abs(det).max())


def test_slice_kernels_agree_with_the_pose_kernels():
    m = Manipulator.paper()
    rng = np.random.default_rng(4)
    r1, t1, a = rng.uniform(1, 45, 100), rng.uniform(-3, 3, 100), rng.uniform(-3, 3, 100)
    g = m.kernel_geometry
    x, y = r1 * np.cos(t1), r1 * np.sin(t1)
    rho = pose.leg_lengths(x, y, a, **g)
    np.testing.assert_allclose(slice_kernels.slice_leg_lengths(r1, t1, a, **g), rho[:, 1:], rtol=1e-13)
    det = pose.det_a(x, y, a, **g)
    np.testing.assert_allclose(slice_kernels.slice_function(r1, t1, a, **g), -det / (8 * r1), rtol=1e-9, atol=1e-9 * np.abs(det / r1).max())


def test_dk_polynomial_vanishes_at_the_pose_it_came_from():
    m = Manipulator.paper()
    rng = np.random.default_rng(6)
    p = np.column_stack([rng.uniform(-20, 30, 100), rng.uniform(-20, 30, 100), rng.uniform(-3, 3, 100)])
    rho = pose.leg_lengths(p[:, 0], p[:, 1], p[:, 2], **m.kernel_geometry)
    coeffs = kinematics.fourier_coefficients(m, rho)
    value = trigpoly.evaluate(coeffs, p[:, 2])
    assert np.max(np.abs(value) / np.abs(coeffs).max(axis=1)) <= 1e-12
    X, Y, D = np.moveaxis(direct_kinematics.platform_position(p[:, 2], *rho.T, **m.kernel_geometry), -1, 0)
    np.testing.assert_allclose(np.column_stack([X / D, Y / D]), p[:, :2], rtol=1e-9, atol=1e-9)


def test_kernels_broadcast():
    g = Manipulator.paper().kernel_geometry
    out = pose.leg_lengths(np.zeros((4, 1)), np.ones((1, 5)), 0.3, **g)
    assert out.shape == (4, 5, 3)
    assert pose.jacobian_a(1.0, 2.0, 0.1, **g).shape == (3, 3)
    assert pose.det_a(np.ones(7), 2.0, 0.1, **g).shape == (7,)
    assert direct_kinematics.dk_fourier_matrix(**g).shape == (7, 10)
