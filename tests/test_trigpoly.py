"""Trigonometric polynomials: evaluation, the half-angle map, and both root finders against known roots."""

import sys

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from rprsym.kinematics import trigpoly

from conftest import ROOT


def with_roots(roots):
    """Coefficients of prod sin((x - r)/2) over an even number of roots: degree len(roots)/2.

    Sampled at 64 points and read off the FFT, exact for degree < 32.
    """
    m = 64
    x = -np.pi + 2 * np.pi * np.arange(m) / m
    values = np.prod(np.sin((x[:, None] - np.asarray(roots)[None, :]) / 2), axis=1)
    spectrum = np.fft.rfft(values) / m * np.exp(-1j * np.pi * np.arange(m // 2 + 1))  # samples start at -pi
    n = len(roots) // 2
    assert np.max(np.abs(spectrum[n + 1 :])) <= 1e-15  # nothing above degree n
    c = [spectrum[0].real]
    for k in range(1, n + 1):
        c += [2 * spectrum[k].real, -2 * spectrum[k].imag]
    return np.array(c)


def test_derivatives_match_central_differences():
    rng = np.random.default_rng(1)
    c = rng.normal(size=7)
    x = np.linspace(-3, 3, 13)
    h = 1e-5
    for order in (1, 2, 3):
        fd = (trigpoly.evaluate(c, x + h, order - 1) - trigpoly.evaluate(c, x - h, order - 1)) / (2 * h)
        np.testing.assert_allclose(trigpoly.evaluate(c, x, order), fd, atol=1e-8)
    np.testing.assert_allclose(trigpoly.evaluate(trigpoly.derivative(c), x), trigpoly.evaluate(c, x, 1), atol=1e-13)


def test_half_angle_matrix_equals_the_derived_one():
    sys.path.insert(0, str(ROOT / "derivations"))
    import elimination

    symbolic = np.array(elimination.half_angle_matrix().tolist(), dtype=float)
    np.testing.assert_array_equal(trigpoly.half_angle_matrix(3), symbolic)


@pytest.mark.parametrize("n", [1, 2, 3, 5])
def test_half_angle_polynomial_is_the_rotated_function(n):
    rng = np.random.default_rng(n)
    c = rng.normal(size=2 * n + 1)
    for phi in (0.0, 1.3, -2.9):
        poly = trigpoly.half_angle_polynomial(c, phi)
        t = rng.uniform(-4, 4, 20)
        np.testing.assert_allclose(np.polyval(poly[::-1], t), (1 + t**2) ** n * trigpoly.evaluate(c, phi + 2 * np.arctan(t)), rtol=1e-10, atol=1e-10)


def circular_gap(a, b):
    return np.abs(np.mod(np.asarray(a) - b + np.pi, 2 * np.pi) - np.pi)


@settings(max_examples=300)
@given(st.integers(1, 3), st.integers(0, 2**32 - 1), st.sampled_from([0.0, 1e-3, 1e-6]))
def test_batch_roots_find_every_prescribed_root(n, seed, pair_gap):
    """Random roots, one pair of them pair_gap apart (a near-double root)."""
    rng = np.random.default_rng(seed)
    roots = rng.uniform(-np.pi, np.pi, 2 * n)
    if pair_gap:
        roots[1] = roots[0] + pair_gap
    c = with_roots(roots)
    row, found = trigpoly.real_roots_batch(c[None, :])
    for r in roots:
        assert circular_gap(found, r).min() <= max(1e-9, pair_gap)
    for f in found:
        assert circular_gap(roots, f).min() <= max(1e-7, pair_gap)


def test_batch_roots_at_pi_and_none():
    c = with_roots([np.pi, 0.5])
    _, found = trigpoly.real_roots_batch(c[None, :])
    assert circular_gap(found, np.pi).min() <= 1e-12
    _, none = trigpoly.real_roots_batch(np.array([[3.0, 1.0, 0.5, 0.2, 0.1]]))
    assert none.size == 0


