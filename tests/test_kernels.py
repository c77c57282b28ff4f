"""The public kernels (rprsym.kernels): every Jacobian against central differences, identities between
them, and their documentation (against SymPy at 30 digits: tests/test_derivations.py, which shares
the session's derivations in one worker)."""

import inspect

import numpy as np
import pytest

from rprsym import Manipulator, Robot, kernels
from rprsym.kinematics import trigpoly

G = Manipulator.paper().kernel_geometry


KERNELS = [n for n in kernels.__all__ if inspect.isfunction(getattr(kernels, n)) and getattr(kernels, n).__module__.startswith("rprsym._generated")]


@pytest.mark.parametrize("name", KERNELS)
def test_kernels_have_numpydoc_docstrings_naming_every_argument(name):
    doc = inspect.getdoc(getattr(kernels, name))
    assert "Parameters\n----------" in doc and "Returns\n-------" in doc
    if name.endswith("_scalar"):
        assert "float" in doc and "numba" in doc
    else:
        assert "arb" in doc and "broadcast" in doc
    for parameter in inspect.signature(getattr(kernels, name)).parameters:
        assert parameter in doc.split("Returns")[0], f"{name}: {parameter} undocumented"


def central_difference(f, x, steps):
    """Derivatives of f at points x (n, k) by central differences along the variables with a step
    (None: skipped): shape (n, ...) + (number of stepped variables,)."""
    cols = []
    for j, h in enumerate(steps):
        if h is None:
            continue
        e = np.zeros(x.shape[1])
        e[j] = h
        cols.append((f(x + e) - f(x - e)) / (2 * h))
    return np.stack(cols, axis=-1)


def random_poses(rng, n=50):
    return np.column_stack([rng.uniform(-20, 30, n), rng.uniform(-20, 30, n), rng.uniform(-3, 3, n)])


def random_configs(rng, n=50):
    return np.column_stack([rng.uniform(2, 45, n), rng.uniform(-3, 3, n), rng.uniform(-3, 3, n)])


RHO = (20.0, 25.0, 30.0)
# Every generated derivative: (name, the function of points (n, k), its derivative kernel giving
# (n, ..., stepped variables), the points, the steps).  The steps keep truncation O(h^2 f''') and
# rounding O(eps f / h) below 1e-7 of the derivative's scale.
JACOBIANS = [
    ("jacobian_a", lambda p: kernels.constraint_residuals(*p.T, *RHO, **G), lambda p: kernels.jacobian_a(*p.T, **G),
     random_poses, (1e-5, 1e-5, 1e-6)),
    ("det_a_gradient", lambda p: kernels.det_a(*p.T, **G), lambda p: kernels.det_a_gradient(*p.T, **G),
     random_poses, (1e-5, 1e-5, 1e-6)),
    ("slice_function_gradient", lambda c: kernels.slice_function(*c.T, **G), lambda c: kernels.slice_function_gradient(*c.T, **G),
     random_configs, (1e-5, 1e-6, 1e-6)),
    ("slice_leg_lengths_jacobian", lambda c: kernels.slice_leg_lengths(*c.T, **G),
     lambda c: kernels.slice_leg_lengths_jacobian(*c.T, **G), random_configs, (1e-5, 1e-6, 1e-6)),
    ("slice_alpha_fourier_dtheta1", lambda c: kernels.slice_alpha_fourier(c[:, 0], c[:, 1], **G),
     lambda c: kernels.slice_alpha_fourier_dtheta1(c[:, 0], c[:, 1], **G)[..., None], random_configs, (None, 1e-6, None)),
]


@pytest.mark.parametrize("name, f, derivative, points, steps", JACOBIANS, ids=[j[0] for j in JACOBIANS])
def test_every_generated_jacobian_matches_central_differences(name, f, derivative, points, steps):
    x = points(np.random.default_rng(2))
    exact = derivative(x)
    fd = central_difference(f, x, steps)
    assert exact.shape == fd.shape
    assert np.max(np.abs(exact - fd)) <= 1e-7 * np.max(np.abs(exact))


def test_jacobian_a_columns_follow_the_pose_order():
    """A = dF/d(x, y, alpha): row 1 is 2 [u_1, (B_1 - B1) x u_1] = 2 [x, y, 0], and det A is det_a."""
    p = random_poses(np.random.default_rng(8), 20)
    A = kernels.jacobian_a(*p.T, **G)
    np.testing.assert_allclose(A[:, 0, :2], 2 * p[:, :2], rtol=1e-14)
    np.testing.assert_array_equal(A[:, 0, 2], 0.0)
    det = kernels.det_a(*p.T, **G)
    np.testing.assert_allclose(np.linalg.det(A), det, rtol=1e-9, atol=1e-9 * np.abs(det).max())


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
    p = np.column_stack([np.random.default_rng(3).uniform(-15, 25, (200, 2)), np.random.default_rng(4).uniform(-3, 3, 200)])
    g = m.kernel_geometry
    theta = leg_angles(m, p)
    rho = kernels.leg_lengths(*p.T, **g)
    eq4 = kernels.concurrence(*theta.T, **g)
    det = kernels.det_a(*p.T, **g)
    np.testing.assert_allclose(det, -8 * rho.prod(axis=1) * eq4, rtol=1e-10, atol=1e-10 * np.abs(det).max())


def test_slice_kernels_agree_with_the_pose_kernels():
    rng = np.random.default_rng(4)
    r1, t1, a = rng.uniform(1, 45, 100), rng.uniform(-3, 3, 100), rng.uniform(-3, 3, 100)
    x, y = r1 * np.cos(t1), r1 * np.sin(t1)
    rho = kernels.leg_lengths(x, y, a, **G)
    np.testing.assert_allclose(kernels.slice_leg_lengths(r1, t1, a, **G), rho[:, 1:], rtol=1e-13)
    np.testing.assert_allclose(kernels.slice_leg_lengths_squared(r1, t1, a, **G), rho[:, 1:] ** 2, rtol=1e-12)
    det = kernels.det_a(x, y, a, **G)
    np.testing.assert_allclose(kernels.slice_function(r1, t1, a, **G), -det / (8 * r1), rtol=1e-9, atol=1e-9 * np.abs(det / r1).max())
    coeffs = kernels.slice_alpha_fourier(r1, t1, **G)
    np.testing.assert_allclose(trigpoly.evaluate(coeffs, a), kernels.slice_function(r1, t1, a, **G), rtol=1e-9,
                               atol=1e-9 * np.abs(coeffs).max())


def test_dk_polynomial_vanishes_at_the_pose_it_came_from():
    m = Manipulator.paper()
    p = random_poses(np.random.default_rng(6), 100)
    rho = kernels.leg_lengths(*p.T, **m.kernel_geometry)
    coeffs = Robot(m).dk_coefficients(rho)
    value = trigpoly.evaluate(coeffs, p[:, 2])
    assert np.max(np.abs(value) / np.abs(coeffs).max(axis=1)) <= 1e-12
    X, Y, D = np.moveaxis(kernels.platform_position(p[:, 2], *rho.T, **m.kernel_geometry), -1, 0)
    np.testing.assert_allclose(np.column_stack([X / D, Y / D]), p[:, :2], rtol=1e-9, atol=1e-9)


def test_kernels_broadcast():
    out = kernels.leg_lengths(np.zeros((4, 1)), np.ones((1, 5)), 0.3, **G)
    assert out.shape == (4, 5, 3)
    assert kernels.jacobian_a(1.0, 2.0, 0.1, **G).shape == (3, 3)
    assert kernels.det_a(np.ones(7), 2.0, 0.1, **G).shape == (7,)
    assert kernels.dk_fourier_matrix(**G).shape == (7, 10)


def test_kernels_accept_python_flint_balls():
    """An object array of arb balls gives a ball that contains the float result."""
    flint = pytest.importorskip("flint")
    x, y, a = 10.0, 12.0, 0.7
    ball = kernels.det_a(np.array([flint.arb(x)], dtype=object), np.array([flint.arb(y)], dtype=object),
                         np.array([flint.arb(a)], dtype=object), **G)[0]
    value = float(kernels.det_a(x, y, a, **G))
    assert ball.contains(flint.arb(value, 1e-9 * abs(value)).mid()) and ball.rad() < 1e-9 * abs(value)


def test_robot_kernels_are_the_kernels_with_the_geometry_bound():
    robot = Robot(Manipulator(12.0, 3.0, 9.0, 10.0, 7.0, 8.0))
    p = random_poses(np.random.default_rng(9), 10)
    g = robot.manipulator.kernel_geometry
    np.testing.assert_array_equal(robot.kernels.det_a(*p.T), kernels.det_a(*p.T, **g))
    np.testing.assert_array_equal(robot.kernels.dk_fourier_matrix(), kernels.dk_fourier_matrix(**g))


@pytest.mark.parametrize("name", [n for n in KERNELS if n.endswith("_scalar")])
def test_a_scalar_twin_equals_its_array_kernel(name):
    """Point by point on floats, with (cos alpha, sin alpha) for alpha, the twin gives the array kernel's values."""
    twin, array = getattr(kernels, name), getattr(kernels, name.removesuffix("_scalar"))
    rng = np.random.default_rng(8)
    names = [p for p in inspect.signature(array).parameters if p not in G]
    for _ in range(20):
        point = {p: float(rng.uniform(1.0, 20.0) if p.startswith("rho") else rng.uniform(-3, 3)) for p in names}
        expected = np.ravel(array(**point, **G))
        floats = dict(point)
        if "alpha" in floats:
            alpha = floats.pop("alpha")
            floats.update(cos_alpha=np.cos(alpha), sin_alpha=np.sin(alpha))
        np.testing.assert_allclose(np.ravel(twin(**floats, **G)), expected, rtol=1e-13, atol=1e-13 * np.abs(expected).max())
