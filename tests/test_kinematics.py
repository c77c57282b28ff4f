"""Inverse and direct kinematics: round trips over random robots, mode counts by an independent scan,
and the hard places: alpha = pi, double roots, degenerate elimination, unreachable joint vectors."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.optimize import brentq

from rprsym import (
    InvalidJointVectorError,
    InvalidPoseError,
    Manipulator,
    Robot,
    aspect,
    det_a,
    direct_kinematics,
    direct_kinematics_batch,
    kernels,
    leg_lengths,
)
from rprsym.kinematics import direct, trigpoly

from conftest import manipulators, random_poses

POSES_PER_ROBOT = 64


def pose_distance(m, a, b):
    """Chebyshev distance of poses with the angle scaled by the robot size (alpha wraps)."""
    d = np.abs(np.asarray(a) - np.asarray(b))
    d[..., 2] = m.scale * np.abs(np.mod(d[..., 2] + np.pi, 2 * np.pi) - np.pi)
    return d.max(axis=-1)


@pytest.mark.slow
@settings(max_examples=100)
@given(manipulators(), st.integers(0, 2**32 - 1))
def test_dk_inverts_ik_over_random_robots_and_poses(m, seed):
    """200 robots x 64 poses = 12,800 (geometry, pose) pairs."""
    poses = random_poses(np.random.default_rng(seed), POSES_PER_ROBOT, m)
    rho = leg_lengths(m, poses)
    batch = direct_kinematics_batch(m, rho)
    assert np.all(batch.count <= 6)
    for i in range(len(rho)):
        sols = batch.poses[i, : batch.count[i]]
        # every solution reproduces the leg lengths
        assert np.max(np.abs(leg_lengths(m, sols) - rho[i]), initial=0) <= 1e-9 * max(1.0, rho[i].max())
        # the original pose is one of them (1e-6 of the robot size: near-singular poses are ill-conditioned)
        assert pose_distance(m, sols, poses[i]).min() <= 1e-6 * m.scale
        # the solutions are distinct
        for j in range(len(sols)):
            assert np.all(pose_distance(m, sols[j + 1 :], sols[j]) > direct.DUPLICATE_RTOL * m.scale)
        # aspects as reported
        assert np.array_equal(batch.det_sign[i, : batch.count[i]], aspect(m, sols))


def scan_mode_count(m, rho, n=400_000):
    """Independent count of assembly modes by a dense 1-D scan over alpha.

    For each alpha, B1 lies on the circle |B1| = rho1 and on the circle of radius rho2
    around A2 - d1 e(alpha); each of the (up to) two intersections gives
    h = |B3 - A3|^2 - rho3^2, and each sign change of h along a branch is a mode.
    Branches that appear or vanish (circles tangent) join at a common point, so the
    scan tracks h on both branches and counts sign changes of each separately.
    """
    alpha = np.linspace(-np.pi, np.pi, n, endpoint=False)
    c = np.column_stack([m.a2x - m.d1 * np.cos(alpha), -m.d1 * np.sin(alpha)])
    dist = np.hypot(c[:, 0], c[:, 1])
    along = (rho[0] ** 2 - rho[1] ** 2 + dist**2) / (2 * dist)
    h2 = rho[0] ** 2 - along**2
    ok = h2 >= 0
    u = c / dist[:, None]
    normal = np.column_stack([-u[:, 1], u[:, 0]])
    count = 0
    for sign in (1.0, -1.0):
        b1 = along[:, None] * u + sign * np.sqrt(np.where(ok, h2, 0))[:, None] * normal
        poses = np.column_stack([b1, alpha])
        h = leg_lengths(m, poses)[:, 2] - rho[2]
        h = np.where(ok, h, np.nan)
        s = np.sign(h)
        nxt = np.roll(s, -1)
        count += int(np.sum((s * nxt) < 0))
    return count


@pytest.mark.parametrize(
    "robot, rho",
    [
        (Manipulator.paper(), (35.0, 25.0, 45.0)),
        (Manipulator.paper(), (30.0, 50.0, 35.0)),
        (Manipulator.paper(), (17.0, 20.0, 20.0)),
        (Manipulator.paper(), (14.98, 15.38, 12.0)),
        (Manipulator(10.0, 4.0, 8.0, 6.0, 5.0, 7.0), (9.0, 8.0, 7.5)),
        (Manipulator(20.0, -3.0, 12.0, 9.0, 14.0, 11.0), (13.0, 15.0, 10.0)),
    ],
)
def test_mode_count_matches_an_independent_scan(robot, rho):
    modes = direct_kinematics(robot, rho)
    assert len(modes) == scan_mode_count(robot, np.array(rho))


def test_some_joint_vector_has_six_modes_confirmed_by_scan():
    m = Manipulator.paper()
    rng = np.random.default_rng(11)
    rho = leg_lengths(m, random_poses(rng, 4000, m))
    batch = direct_kinematics_batch(m, rho)
    six = np.flatnonzero(batch.count == 6)
    assert six.size > 0
    for i in six[:3]:
        assert scan_mode_count(m, rho[i]) == 6


def test_pose_with_alpha_pi_where_the_tan_half_sextic_degenerates():
    m = Manipulator.paper()
    pose = np.array([8.0, 21.0, np.pi])
    rho = leg_lengths(m, pose)
    coeffs = Robot(m).dk_coefficients(rho)
    sextic = trigpoly.half_angle_polynomial(coeffs)  # classical t = tan(alpha/2)
    assert abs(sextic[6]) <= 1e-12 * np.abs(sextic).max()  # alpha = pi is t = infinity: leading coefficient vanishes
    modes = direct_kinematics(m, rho)
    assert pose_distance(m, [s.pose for s in modes], pose).min() <= 1e-9 * m.scale


def singular_pose(m, y, alpha):
    """A pose with det A = 0, by bracketing det A along x."""
    xs = np.linspace(-30, 40, 2001)
    det = det_a(m, np.column_stack([xs, np.full_like(xs, y), np.full_like(xs, alpha)]))
    i = np.flatnonzero(np.sign(det[:-1]) != np.sign(det[1:]))[0]
    x = brentq(lambda v: float(det_a(m, [v, y, alpha])), xs[i], xs[i + 1], xtol=1e-15, rtol=1e-15)
    return np.array([x, y, alpha])


@pytest.mark.parametrize("y, alpha", [(20.0, 0.4), (-5.0, 2.0), (10.0, -1.2)])
def test_double_root_on_the_singularity_is_found(y, alpha):
    m = Manipulator.paper()
    pose = singular_pose(m, y, alpha)
    rho = leg_lengths(m, pose)
    modes = direct_kinematics(m, rho)
    # At a double root the pose is determined to ~sqrt(rounding) only.
    assert pose_distance(m, [s.pose for s in modes], pose).min() <= 1e-5 * m.scale
    assert np.max(np.abs(leg_lengths(m, [s.pose for s in modes]) - rho)) <= 1e-9 * rho.max()
    # Crossing the singularity surface in joint space, two modes appear or vanish.  Its normal
    # there is B^T w, w the left null vector of A (A t + B qdot = 0 forces w^T B qdot = 0).
    a = kernels.jacobian_a(*pose, **m.kernel_geometry)
    w = np.linalg.svd(a)[0][:, -1]
    normal = w * rho / np.linalg.norm(w * rho)
    counts = {len(direct_kinematics(m, rho + s * 1e-4 * normal)) for s in (-1, 1)}
    assert len(counts) == 2 and abs(counts.pop() - counts.pop()) == 2


def test_pose_where_the_linear_elimination_degenerates():
    """D(alpha) = 0: the centers of the three leg circles are collinear, x = X/D is 0/0."""
    m = Manipulator.paper()
    rho_any = (20.0, 20.0, 20.0)  # D does not depend on rho
    d = lambda a: float(kernels.platform_position(a, *rho_any, **m.kernel_geometry)[2])
    grid = np.linspace(-np.pi, np.pi, 721)
    vals = np.array([d(a) for a in grid])
    i = np.flatnonzero(np.sign(vals[:-1]) != np.sign(vals[1:]))[0]
    a_star = brentq(d, grid[i], grid[i + 1], xtol=1e-15)
    for b1 in ([3.0, 18.0], [-12.0, 4.0]):
        pose = np.array([*b1, a_star])
        rho = leg_lengths(m, pose)
        modes = direct_kinematics(m, rho)
        assert pose_distance(m, [s.pose for s in modes], pose).min() <= 1e-6 * m.scale
        assert np.max(np.abs(leg_lengths(m, [s.pose for s in modes]) - rho)) <= 1e-9 * rho.max()
        # each mode once: alpha is a double root of P here, and gives both circle intersections
        # twice, interleaved in alpha (a duplicate is not always its twin's neighbour)
        for j, mode in enumerate(modes[:-1]):
            assert np.all(pose_distance(m, [s.pose for s in modes[j + 1 :]], mode.pose) > direct.DUPLICATE_RTOL * m.scale)


def test_unreachable_joint_vector_has_no_mode():
    m = Manipulator.paper()
    assert direct_kinematics(m, (1.0, 1.0, 100.0)) == []
    assert direct_kinematics(m, (1.0, 1.0, 1.0)) == []


def test_batch_and_single_agree():
    m = Manipulator.paper()
    rho = leg_lengths(m, random_poses(np.random.default_rng(3), 50, m))
    batch = direct_kinematics_batch(m, rho, threads=2)
    for i in range(len(rho)):
        single = direct_kinematics(m, rho[i])
        assert len(single) == batch.count[i]
        # equal to rounding: a row's roots do not depend on its neighbours in the batch
        np.testing.assert_allclose([s.pose for s in single], batch.poses[i, : batch.count[i]], rtol=0, atol=1e-10)
        assert [s.det_sign for s in single] == list(batch.det_sign[i, : batch.count[i]])


@pytest.mark.slow
def test_batch_of_many_chunks_on_threads_equals_serial():
    m = Manipulator.paper()
    rho = leg_lengths(m, random_poses(np.random.default_rng(4), 3 * direct.CHUNK + 17, m))
    a = direct_kinematics_batch(m, rho, threads=1)
    b = direct_kinematics_batch(m, rho, threads=2)
    assert np.array_equal(a.count, b.count)
    np.testing.assert_array_equal(a.poses, b.poses)


def test_ik_is_vectorized():
    m = Manipulator.paper()
    poses = random_poses(np.random.default_rng(5), 24, m).reshape(2, 4, 3, 3)
    rho = leg_lengths(m, poses)
    assert rho.shape == poses.shape
    np.testing.assert_allclose(rho[1, 2, 0], leg_lengths(m, poses[1, 2, 0]))
    assert rho[0, 0, 0, 0] == pytest.approx(np.hypot(*poses[0, 0, 0, :2]), rel=1e-15)


@pytest.mark.parametrize(
    "rho, message",
    [
        ((1.0, -2.0, 3.0), "[1.0, -2.0, 3.0] has a leg length <= 0"),
        ((0.0, 2.0, 3.0), "has a leg length <= 0"),
        ((1.0, float("nan"), 3.0), "is not finite"),
        ((1.0, 2.0), "last axis of length 3"),
    ],
)
def test_bad_joint_vectors_are_rejected(rho, message):
    with pytest.raises(InvalidJointVectorError) as info:
        direct_kinematics(Manipulator.paper(), rho)
    assert message in str(info.value)


def test_bad_joint_vector_inside_a_batch_is_named():
    rho = np.full((5, 3), 10.0)
    rho[3, 1] = -1.0
    with pytest.raises(InvalidJointVectorError, match=r"\[10.0, -1.0, 10.0\]"):
        direct_kinematics_batch(Manipulator.paper(), rho)


@pytest.mark.parametrize("pose", [(1.0, float("inf"), 0.0), (1.0, 2.0)])
def test_bad_poses_are_rejected(pose):
    with pytest.raises(InvalidPoseError):
        leg_lengths(Manipulator.paper(), pose)
