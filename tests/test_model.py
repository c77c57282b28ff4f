"""The per-robot model: identity by geometry, read-only caches, pickling, conversions, projection,
length settings, threads; and the house rules it serves (no pyplot backend at import, derive
leaves nothing behind)."""

import pickle
import subprocess
import sys

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from rprsym import InvalidGeometryError, InvalidLengthError, Manipulator, Robot
from rprsym.core import threads
from rprsym.core.angles import wrap
from rprsym.core.errors import InvalidThreadsError
from rprsym.distance import sampled
from rprsym.distance.sampled import sampled_distance
from rprsym.singular.tracer import trace_slice

from conftest import manipulators

PAPER = Manipulator.paper()


def test_robots_are_equal_by_geometry_not_name():
    a, b = Robot(PAPER), Robot(Manipulator(15.91, 0.0, 10.0, 17.04, 16.54, 20.84, name="another name"))
    assert a == b and hash(a) == hash(b)
    assert a != Robot(Manipulator(15.91, 0.0, 10.0, 17.04, 16.54, 21.0))
    assert Robot.of(a) is a and Robot.of(PAPER) == a


@pytest.mark.parametrize("value", [None, "paper", 3.0, (1, 2, 3)])
def test_a_robot_needs_a_manipulator(value):
    with pytest.raises(InvalidGeometryError):
        Robot.of(value)


def test_cached_arrays_are_read_only_so_no_caller_changes_a_later_result():
    robot = Robot(PAPER)
    s = trace_slice(robot, 17.0)
    before = s.branches[0].points.copy()
    with pytest.raises(ValueError, match="read-only"):
        s.branches[0].points[0, 0] = 1e6
    with pytest.raises(ValueError, match="read-only"):
        robot.fourier_matrix[0, 0] = 0.0
    pts, cfg = sampled.sampled_surface(robot, (16.0, 18.0), 1.0)
    with pytest.raises(ValueError, match="read-only"):
        pts[0] = 0.0
    with pytest.raises(AttributeError):
        s.branches.append(None)  # a tuple
    again = trace_slice(robot, 17.0)
    assert again is s and np.array_equal(again.branches[0].points, before)
    assert np.array_equal(trace_slice(Robot(PAPER), 17.0).branches[0].points, before)


@pytest.mark.slow
def test_clear_forgets_and_results_do_not_depend_on_the_cache():
    robot = Robot(PAPER)
    warm = sampled_distance(robot, (35, 25, 45), resolution=1.0)
    assert sampled_distance(robot, (35, 25, 45), resolution=1.0) == warm
    first = trace_slice(robot, 17.0)
    robot.clear()
    assert trace_slice(robot, 17.0) is not first
    assert sampled_distance(robot, (35, 25, 45), resolution=1.0) == warm


def test_the_cache_keeps_at_most_its_limit():
    robot = Robot(PAPER)
    for k in range(10):
        robot.cached("test", k, lambda k=k: np.full(3, k), limit=4)
    assert robot.cached("test", 9, lambda: None)[0] == 9
    assert robot.cached("test", 0, lambda: np.full(3, -1))[0] == -1  # evicted, computed again


def test_a_pickled_robot_carries_its_geometry_only():
    robot = Robot(PAPER)
    trace_slice(robot, 17.0)
    copy = pickle.loads(pickle.dumps(robot))
    assert copy == robot and copy.manipulator.name == "paper"
    assert len(pickle.dumps(robot)) < 1000
    np.testing.assert_array_equal(copy.fourier_matrix, robot.fourier_matrix)


@given(manipulators(), st.integers(0, 2**32 - 1))
def test_config_pose_and_joint_conversions_agree(m, seed):
    robot = Robot(m)
    rng = np.random.default_rng(seed)
    config = np.column_stack([rng.uniform(0.1, 2, 20) * robot.length_scale, rng.uniform(-np.pi, np.pi, 20), rng.uniform(-np.pi, np.pi, 20)])
    pose = robot.pose_of(config)
    np.testing.assert_allclose(robot.config_of(pose), config, rtol=1e-12, atol=1e-12 * robot.length_scale)
    np.testing.assert_allclose(robot.joints_of(config), robot.kernels.leg_lengths(*pose.T), rtol=1e-12)
    assert np.all((pose[:, 2] >= -np.pi) & (pose[:, 2] < np.pi))


def test_projection_lands_on_the_singular_set():
    robot = Robot(PAPER)
    rng = np.random.default_rng(1)
    s = trace_slice(robot, 25.0)
    c = s.branches[0].configs
    t, a = robot.project(25.0, c[:, 0] + rng.uniform(-1e-3, 1e-3, len(c)), c[:, 1] + rng.uniform(-1e-3, 1e-3, len(c)))
    assert np.max(np.abs(robot.kernels.slice_function(25.0, t, a))) / robot.slice_scale(25.0) <= 1e-12
    # a projection moves a point little: it started 1e-3 from the curve
    assert np.max(np.hypot(wrap(t - c[:, 0]), wrap(a - c[:, 1]))) <= 1e-2


def test_slice_scale_is_vectorized():
    robot = Robot(PAPER)
    r = np.array([5.0, 17.0, 40.0])
    np.testing.assert_allclose(robot.slice_scale(r), [robot.slice_scale(v) for v in r], rtol=1e-15)


def test_length_settings_default_to_fractions_of_the_length_scale():
    robot = Robot(PAPER)
    assert robot.length_scale == 20.84
    assert robot.length(None, 0.05, "step") == pytest.approx(1.042)
    assert robot.length(2.0, 0.05, "step") == 2.0
    for bad in (0.0, -1.0, float("nan"), float("inf"), "1", True):
        with pytest.raises(InvalidLengthError, match="step"):
            robot.length(bad, 0.05, "step")


def test_thread_count(monkeypatch):
    monkeypatch.setenv(threads.ENVIRONMENT, "3")
    assert threads.count() == 3 and threads.count(2) == 2
    with threads.single():
        assert threads.count() == 1
    assert threads.count() == 3
    monkeypatch.setenv(threads.ENVIRONMENT, "many")
    with pytest.raises(InvalidThreadsError, match="RPRSYM_THREADS"):
        threads.count()
    with pytest.raises(InvalidThreadsError):
        threads.count(0)


def test_ordered_is_map_and_a_stop_leaves_the_pending_tasks_alone():
    # Executor.map's iterator cancels the pending futures when it is left early; on CPython 3.11 that
    # races with the pool's manager thread once a signal has killed the workers (threads.pool)
    import concurrent.futures
    import threading

    items, gate = list(range(23)), threading.Event()

    def slow(i):  # the chunks after the first wait, so they are still pending when the caller stops
        if i >= 5:
            gate.wait(10)
        return i

    with concurrent.futures.ThreadPoolExecutor(1) as executor:
        for chunksize in (1, 4, 50):
            assert list(threads.ordered(executor, abs, [-i for i in items], chunksize)) == items
        submitted, submit = [], executor.submit
        executor.submit = lambda *args: submitted.append(submit(*args)) or submitted[-1]
        stream = threads.ordered(executor, slow, items, 5)
        assert next(stream) == 0
        stream.close()
        assert len(submitted) == 5 and not any(f.cancelled() for f in submitted)
        gate.set()


def test_importing_rprsym_selects_no_matplotlib_backend():
    code = ("import matplotlib, rprsym, rprsym.plotting.joint_space, rprsym.plotting.motion, rprsym.cli.main, rprsym.design.sweep, rprsym.report.figures\n"
            "import sys\n"
            "assert 'matplotlib.pyplot' not in sys.modules, 'pyplot imported'\n")
    subprocess.run([sys.executable, "-c", code], check=True)
