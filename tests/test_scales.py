"""Unit-free: a robot given in another unit (every length times k) gives the same slices, modes,
distances, certificates and cubes, up to the factor k.

The tracer, the certifier and the optimizers make the same decisions at every scale (their
tolerances and steps are fractions of the robot's length scale L, or angles), so results agree
to rounding: 1e-9 relative is a wide margin over the ~1e-15 of rounding k x (not a power of two).
"""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from rprsym import InvalidGeometryError, Manipulator, Robot, direct_kinematics, leg_lengths
from rprsym.cubes import boxes
from rprsym.distance.certificates import certify_box
from rprsym.distance.exact import distance
from rprsym.model.paper import PAPER
from rprsym.singular import surface
from rprsym.singular.tracer import trace_slice

from conftest import PAPER_ROBOT, manipulators, scaled

SCALES = (1e-3, 1e3)
RTOL = 1e-9


def close(a, b, k):
    np.testing.assert_allclose(np.asarray(a) / k, b, rtol=RTOL, atol=RTOL * 50)


@pytest.mark.slow
@settings(max_examples=8)
@given(manipulators(), st.sampled_from(SCALES), st.floats(0.1, 1.5))
def test_slices_scale(m, k, fraction):
    rho1 = fraction * m.scale
    ref, other = trace_slice(m, rho1), trace_slice(scaled(m, k), k * rho1)
    assert [len(b.points) for b in other.branches] == [len(b.points) for b in ref.branches]
    assert len(other.cusps) == len(ref.cusps)
    for a, b in zip(other.branches, ref.branches):
        close(a.points, b.points, k)
        np.testing.assert_allclose(a.configs, b.configs, rtol=0, atol=1e-9)
    for a, b in zip(other.cusps, ref.cusps):
        close(a.rho, b.rho, k)


@settings(max_examples=20)
@given(manipulators(), st.sampled_from(SCALES), st.integers(0, 2**32 - 1))
def test_assembly_modes_scale(m, k, seed):
    rng = np.random.default_rng(seed)
    pose = np.array([*rng.uniform(-1.5, 2, 2) * m.scale, rng.uniform(-np.pi, np.pi)])
    rho = leg_lengths(m, pose)
    ref, other = direct_kinematics(m, rho), direct_kinematics(scaled(m, k), k * rho)
    assert len(other) == len(ref) and [s.det_sign for s in other] == [s.det_sign for s in ref]
    for a, b in zip(other, ref):
        np.testing.assert_allclose([a.x / k, a.y / k, a.alpha], b.pose, rtol=1e-7, atol=1e-7 * m.scale)


@pytest.mark.slow
@pytest.mark.parametrize("k", [1e-3])  # tiny (metres for a robot in mm); the cubes below test huge
def test_distances_and_certificates_scale(k):
    robot = Robot(scaled(PAPER_ROBOT.manipulator, k))
    q0 = np.array(PAPER["ex1.Q0"])
    for method in ("sampled", "exact"):
        ref, other = distance(PAPER_ROBOT, q0, method), distance(robot, k * q0, method)
        assert other.distance / k == pytest.approx(ref.distance, rel=RTOL)
        close(other.witness, ref.witness, k)
        assert (other.status, other.contact) == (ref.status, ref.contact)
    center, half = np.array(PAPER["ex1.center_optimized"]), PAPER["ex1.dmin_after_margin"]
    ref, other = certify_box(PAPER_ROBOT, center, [half] * 3), certify_box(robot, k * center, [k * half] * 3)
    assert (other.status, other.subboxes) == (ref.status, ref.subboxes) == ("refuted", ref.subboxes)
    close(other.witness, ref.witness, k)


@pytest.mark.slow
@pytest.mark.parametrize("k", [1e3])  # huge; the distances above test tiny
def test_optimized_cubes_and_surfaces_scale(k):
    """The ascent (a trust-region method: its radius, LP steps and stopping tests must all be fractions
    of L) takes the same steps at every scale.  (Hooke-Jeeves' steps are the given step halved, scale-free
    by construction; it is left out here for the suite's time.)"""
    robot = Robot(scaled(PAPER_ROBOT.manipulator, k))
    q0 = np.array([41.2, 25.1, 43.8])  # near Example 1's optimum: a few steps, at every scale the same
    ref = boxes.optimize_cube(PAPER_ROBOT, q0, "ascent")
    other = boxes.optimize_cube(robot, k * q0, "ascent")
    close(other.center, ref.center, k)
    close(other.half_widths, ref.half_widths, k)
    assert other.margin / k == pytest.approx(ref.margin, rel=RTOL)
    assert (other.certificate.status, other.certificate.subboxes) == (ref.certificate.status, ref.certificate.subboxes)
    a, b = surface.mesh_surface(robot, levels=20, grid=48), surface.mesh_surface(PAPER_ROBOT, levels=20, grid=48)
    assert a[1].shape == b[1].shape
    close(a[0], b[0], k)


def test_the_default_settings_are_fractions_of_the_length_scale():
    for k in (1e-3, 1.0, 1e3):
        robot = Robot(scaled(Manipulator.paper(), k))
        assert robot.length_scale == pytest.approx(20.84 * k, rel=1e-15)
        assert boxes.check_margin(robot, None) == pytest.approx(k * boxes.check_margin(PAPER_ROBOT, None), rel=1e-15)
        lo, hi = surface.check_range(robot, None, 1)
        assert (lo, hi / k) == pytest.approx((0.0, 2.4 * 20.84))


@pytest.mark.parametrize("k", [1e-15, 1e13])  # L = 2.1e-14 and 2.1e14
def test_the_extreme_supported_units_give_the_papers_modes(k):
    """At the ends of the supported range the direct kinematics' coefficients (sixteen lengths
    multiplied) stay normal doubles; at 2e-29 they underflowed and the robot had 0 modes, silently."""
    m0 = Manipulator.paper()
    m = Manipulator(*(k * v for v in (m0.a2x, m0.a3x, m0.a3y, m0.d1, m0.d2, m0.d3)))
    assert len(direct_kinematics(m, [17 * k, 16.2 * k, 16.6 * k])) == len(direct_kinematics(m0, [17, 16.2, 16.6])) == 6
    with pytest.raises(InvalidGeometryError):
        Manipulator(*(k * 1e-2 * v if k < 1 else k * 1e2 * v for v in (m0.a2x, m0.a3x, m0.a3y, m0.d1, m0.d2, m0.d3)))
