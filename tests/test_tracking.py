"""Certified tracking and non-singular assembly-mode changes (rprsym.tracking, rprsym.planning).

Every result is checked against something the tracker does not use: the direct kinematics at the
end joint vector (mode changes), the inverse kinematics and det(A) of a crossing, and an independent
nearest-root continuation of the direct kinematics on a fine sample (rprsym.continuation).
"""

import json

import numpy as np
import pytest
from hypothesis import assume, example, given, settings
from hypothesis import strategies as st

from rprsym import Manipulator, Robot, direct_kinematics
from rprsym.cli.main import main
from rprsym.core.angles import wrap
from rprsym.motion import continuation, mode_change, tracking
from rprsym.motion.point_to_point import point_to_point
from rprsym.singular.tracer import trace_slice

from conftest import PAPER_ROBOT, manipulators, scaled

PAPER = PAPER_ROBOT
L = PAPER.length_scale
Q = np.array([17.0, 16.2, 16.6])  # a 6-mode joint vector of the slice rho1 = 17 (its central region)
CUSP = np.array([15.96297361832481, 26.596306885952036])  # a cusp of that slice (rprsym slice 17)
FAR_CUSP = np.array([32.40429206316945, 28.614494467268575])


def pose_gap(a, b, scale=L):
    """Largest difference of two poses, positions relative to the robot's size, alpha in rad."""
    return max(abs(a[0] - b[0]) / scale, abs(a[1] - b[1]) / scale, abs(wrap(a[2] - b[2])))


def test_a_loop_around_a_cusp_changes_the_assembly_mode():
    loop = mode_change.circle(17.0, CUSP, Q, 1.0, -1)
    motion = tracking.track(PAPER, loop, start_mode=2)
    assert (motion.status, motion.certified) == ("regular", True)
    modes = direct_kinematics(PAPER, Q)
    assert motion.end_mode != motion.start_mode and modes[motion.end_mode - 1].det_sign == modes[1].det_sign
    # the end pose is another solution of the direct kinematics at q, to 1e-9
    assert pose_gap(motion.end_pose, modes[motion.end_mode - 1].pose) < 1e-9
    assert motion.det_a_bound > 0 and motion.min_closeness > 0.01


@pytest.mark.slow
def test_a_loop_around_no_cusp_returns_the_start_mode():
    # a small circle about q inside the 6-mode region: it encloses no cusp and crosses no fold
    loop = mode_change.circle(17.0, Q[1:] + [0.5, 0.0], Q, 1.0, 1)
    ends = [tracking.track(PAPER, loop, start_mode=k) for k in range(1, 7)]
    assert all(m.status == "regular" and m.end_mode == m.start_mode for m in ends)
    assert all(pose_gap(m.end_pose, m.samples[0].pose) < 1e-9 for m in ends)


@pytest.mark.slow
def test_a_path_through_a_fold_of_the_tracked_mode_is_singular_with_a_verified_crossing():
    loop = mode_change.circle(17.0, FAR_CUSP, Q, 1.0, 1)
    motion = tracking.track(PAPER, loop, start_mode=2)
    assert (motion.status, motion.certified, motion.end_mode) == ("singular", True, None)
    c = motion.crossing
    assert c.aspects == (-1, 1)  # two modes of opposite aspects merge there: a double root
    # independently: the crossing pose closes the loop at the crossing's joint vector, det A ~ 0 there,
    # and the direct kinematics at that joint vector has a solution at the crossing pose
    assert np.max(np.abs(PAPER.kernels.leg_lengths(*c.pose) - c.rho)) < 1e-9 * L
    assert tracking.closeness(PAPER, c.rho, c.pose) < 1e-5
    assert min(pose_gap(m.pose, c.pose) for m in direct_kinematics(PAPER, c.rho)) < 1e-4
    # and the fine-step continuation loses the same mode at the same place
    lost = continuation.follow(PAPER, loop, motion.samples[0].pose)
    assert lost.status == "lost" and abs(lost.s[-1] - c.s) < 2e-3
    assert motion.samples[-1].s <= c.s


@pytest.mark.slow
def test_the_tracker_agrees_with_the_nearest_root_continuation():
    loop = mode_change.circle(17.0, CUSP, Q, 0.6, 1)
    for k in (1, 2, 3):
        motion = tracking.track(PAPER, loop, start_mode=k)
        follow = continuation.follow(PAPER, loop, motion.samples[0].pose)
        assert (motion.status == "regular") == (follow.status == "followed")
        if motion.status == "regular":
            assert follow.end_mode == motion.end_mode and pose_gap(follow.poses[-1], motion.end_pose) < 1e-9
        else:
            assert abs(follow.s[-1] - motion.crossing.s) < 2e-3


@pytest.mark.slow
@settings(max_examples=1)
@given(manipulators(), st.floats(0.8, 1.6), st.integers(0, 2**31 - 1), st.sampled_from([1e-3, 1.0, 1e3]))
# a path whose tracked mode moves fast before its fold: a 5e-4 L continuation lost it at s = 0.11, not 0.357
@example(Manipulator(a2x=7.075, a3x=20.0, a3y=12.0, d1=12.0, d2=26.406313774350473, d3=15.0, name="random"), 1.25, 116693, 1e-3)
def test_random_paths_of_random_robots_agree_with_the_continuation(m, reach, seed, unit):
    robot = Robot(scaled(m, unit))
    rng = np.random.default_rng(seed)
    Ls = robot.length_scale
    pose = np.array([reach * Ls * np.cos(seed % 7), reach * Ls * np.sin(seed % 7), rng.uniform(-np.pi, np.pi)])
    q0 = robot.kernels.leg_lengths(*pose)
    assume(np.min(q0) >= 0.1 * Ls and tracking.closeness(robot, q0, pose) >= 0.05)  # a regular start, legs not tiny
    w = np.vstack([q0, q0 + rng.uniform(-0.3, 0.3, (3, 3)) * Ls]).clip(0.05 * Ls)
    motion = tracking.track(robot, w, start_pose=pose)
    follow = continuation.follow(robot, w, pose, spacing=2e-5 * Ls)  # fine: at 5e-4 L it can lose a fast-moving branch early
    assert motion.status in ("regular", "singular"), motion.reason  # an undecided motion is a failure of the tracker here
    if motion.status == "regular":
        assert follow.status == "followed" and follow.end_mode == motion.end_mode
        assert pose_gap(motion.end_pose, follow.poses[-1], Ls) < 1e-8
    else:
        assert follow.status == "lost" and abs(follow.s[-1] - motion.crossing.s) < 5e-3


def test_modes_of_different_aspects_are_impossible_with_the_det_signs_as_proof():
    modes = direct_kinematics(PAPER, Q)
    k, l = next((i, j) for i in range(1, 7) for j in range(1, 7) if modes[i - 1].det_sign != modes[j - 1].det_sign)
    plan = mode_change.mode_change(PAPER, Q, k, l)
    assert plan.status == "impossible" and plan.waypoints is None and plan.aspects[0] == -plan.aspects[1]


@pytest.mark.slow
def test_the_pairs_that_connect_at_a_six_mode_joint_vector():
    table = mode_change.connections(PAPER, Q)
    assert len(table) == 15
    for plan in table:
        same = plan.aspects[0] == plan.aspects[1]
        assert plan.status == ("found" if same else "impossible") or (same and plan.status == "undecided")
        if plan.status == "found":
            m = plan.motion
            assert m.status == "regular" and m.certified and (m.start_mode, m.end_mode) == (plan.from_mode, plan.to_mode)
            assert np.allclose(plan.waypoints[0], Q) and np.allclose(plan.waypoints[-1], Q)
    assert sum(p.status == "found" for p in table) == 6  # every pair of one aspect (3 + 3 modes) connects


@pytest.mark.slow
def test_a_mode_change_in_metres_is_the_same_loop_scaled():
    metres = Robot(scaled(PAPER.manipulator, 1e-3))
    a, b = (mode_change.mode_change(r, Q * k, 2, 3) for r, k in ((PAPER, 1.0), (metres, 1e-3)))
    assert a.status == b.status == "found" and a.loop.split(",")[0].startswith("around")
    assert np.allclose(a.waypoints * 1e-3, b.waypoints, rtol=1e-12, atol=1e-15)
    assert pose_gap(a.motion.end_pose, np.array(b.motion.end_pose) * [1e3, 1e3, 1]) < 1e-9


@pytest.mark.slow
def test_point_to_point_between_two_poses_of_one_aspect():
    modes = direct_kinematics(PAPER, Q)
    goal = next(m for m in direct_kinematics(PAPER, [20.0, 25.0, 20.0]) if m.det_sign == modes[1].det_sign)
    plan = point_to_point(PAPER, modes[1].pose, goal.pose)
    assert plan.status == "found" and plan.motion.status == "regular"
    assert pose_gap(plan.motion.end_pose, goal.pose) < 1e-9
    lo, hi = np.array(PAPER.joint_range()).T
    assert np.all((plan.waypoints >= lo) & (plan.waypoints <= hi))
    other = next(m for m in direct_kinematics(PAPER, [20.0, 25.0, 20.0]) if m.det_sign != modes[1].det_sign)
    assert point_to_point(PAPER, modes[1].pose, other.pose).status == "impossible"


def test_point_to_point_grids_stop_at_the_finest_it_refines_to():
    """A first grid of 64 (accepted, issue 35) took 38-60 s: the grids go up to pose_paths.GRIDS' finest."""
    from rprsym.core.errors import InvalidPlanError
    from rprsym.motion import pose_paths

    modes = direct_kinematics(PAPER, Q)
    with pytest.raises(InvalidPlanError, match=f"grid = 64.* {max(pose_paths.GRIDS)}"):
        point_to_point(PAPER, modes[1].pose, modes[2].pose, grid=64)


@pytest.mark.slow
def test_path_cli_json(tmp_path, capsys):
    f = tmp_path / "w.csv"
    f.write_text("rho1,rho2,rho3\n" + "\n".join(",".join(map(str, w)) for w in mode_change.circle(17.0, CUSP, Q, 1.0, -1)) + "\n")
    assert main(["path", str(f), "--start-mode", "2", "--json", "--plot", str(tmp_path / "p.png")]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["status"] == "regular" and data["certified"] and data["start_mode"] == 2 and data["end_mode"] == 3
    assert data["crossing"] is None and data["min_closeness"] > 0
    assert {"s", "rho", "pose", "det_a", "aspect", "closeness"} == set(data["samples"][0])
    assert (tmp_path / "p.png").stat().st_size > 20_000


@pytest.mark.slow
def test_mode_change_cli_json_and_animation(tmp_path, capsys):
    gif = tmp_path / "m.gif"
    assert main(["mode-change", "17", "16.2", "16.6", "--from", "2", "--to", "3", "--json", "--animate", str(gif)]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["status"] == "found" and data["motion"]["end_mode"] == 3 and len(data["waypoints"]) > 10
    from PIL import Image

    with Image.open(gif) as im:
        assert im.n_frames > 20
    assert main(["mode-change", "17", "16.2", "16.6", "--from", "1", "--to", "2", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["status"] == "impossible"


def test_a_start_at_a_cusp_is_undecided_not_an_error():
    # at a cusp the start pose is a triple root: Newton cannot polish it and A is singular there
    cusp = trace_slice(PAPER, 17.0).cusps[0]
    w = np.array([cusp.rho, np.array(cusp.rho) + [0.0, 0.5, 0.5]])
    motion = tracking.track(PAPER, w, start_pose=cusp.pose)
    # no float test decides "singular": the start's Krawczyk test fails and a cusp is no fold the
    # crossing's Krawczyk test proves, so the motion is undecided, and says why
    assert (motion.status, motion.certified) == ("undecided", False)
    assert motion.reason.startswith("the start configuration could not be certified")


def test_an_impossible_mode_change_draws_why(tmp_path, capsys):
    """--plot of a change with no motion draws the two poses and their aspects (it wrote nothing)."""
    figure = tmp_path / "why.png"
    assert main(["mode-change", "17", "16.2", "16.6", "--from", "1", "--to", "3", "--plot", str(figure), "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["status"] == "impossible"
    assert figure.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and figure.stat().st_size > 10_000


def test_a_path_one_ulp_long_proves_its_end_mode():
    """The last step's box (+-2e-11) is smaller than the end mode's Krawczyk box: the two nest the other
    way round, which proves the end mode as well (it was "regular" with end_mode None)."""
    w = [(17.0, 16.2, 16.6), (17.0, 16.2, float(np.nextafter(16.6, 20)))]
    motion = tracking.track(PAPER_ROBOT, w, start_mode=2)
    assert motion.status == "regular" and motion.end_mode == 2 and motion.reason == ""
