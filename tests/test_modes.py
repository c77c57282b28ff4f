"""Assembly modes on robots nobody tuned for: mode changes, the mode graph, the mode map, the designer's
own frame and unit.

The corpus draws robots of any proportions (platform 0.1 to 10 times the base) in any unit (every
length x 1e-3 to 1e3); at a joint vector with 4 or 6 modes (a region of a slice, its count proved),
every pair of modes of one aspect must be found, certified, and its proof verified by the independent
checker.  A few robots in the README's test command, more with `pytest -m full`.
"""

import json
import math

import numpy as np
import pytest
from conftest import PAPER_ROBOT, any_proportions, scaled
from hypothesis import Phase, given, settings
from hypothesis import strategies as st

from rprsym import Manipulator, Robot, direct_kinematics, leg_lengths, trace_slice
from rprsym.cli.main import main
from rprsym.core.errors import GeometryFileError, InvalidGeometryError, InvalidPlanError
from rprsym.model.frames import Frame
from rprsym.motion import mode_change
from rprsym.motion.evidence import mode_change_proof
from rprsym.motion.graph import mode_graph
from rprsym.motion.mode_map import mode_map
from rprsym.proofs import checker
from rprsym.singular.regions import mode_regions

MM = Manipulator(a2x=400, a3x=150, a3y=300, d1=100, d2=120, d3=90, name="issue 33", unit="mm")
MM_RHO = (250, 406.312345, 131.873129)  # 4 modes, aspects -1, +1, -1, +1


def rich_joint_vector(robot, fractions=(0.9, 0.6, 1.2, 0.4)):
    """The point of the region with the most modes (>= 4) of the first slice rho1 = f L that has one, or None."""
    for f in fractions:
        r = mode_regions(trace_slice(robot, f * robot.length_scale))
        best = max(r.regions, key=lambda x: (x.modes, x.area))
        if best.modes >= 4 and best.proved:
            return (f * robot.length_scale, *best.point)
    return None


def check_every_same_aspect_pair(robot, rho, limits=None):
    pairs = [c for c in mode_change.connections(robot, rho, limits=limits) if c.aspects[0] == c.aspects[1]]
    assert pairs
    for c in pairs:
        assert c.status == "found", (c.from_mode, c.to_mode, c.reason)
        assert c.motion.status == "regular" and (c.motion.start_mode, c.motion.end_mode) == (c.from_mode, c.to_mode)
        assert np.array_equal(c.waypoints[0], np.asarray(rho, dtype=float)) and np.array_equal(c.waypoints[-1], c.waypoints[0])
        v = checker.check_proof(mode_change_proof(robot, c))
        assert v.status == "verified" and "a non-singular change of assembly mode" in v.claim, v.reason
    return pairs


# --- the issue's robot ---------------------------------------------------------------------------

def test_the_robot_in_millimetres_changes_mode_where_the_cusp_loops_do_not_reach():
    """Before, 1 -> 3 and 2 -> 4 were undecided after 66 cusp loops; a pose path inside the aspect finds both."""
    pairs = check_every_same_aspect_pair(Robot(MM), MM_RHO)
    assert {(c.from_mode, c.to_mode) for c in pairs} == {(1, 3), (2, 4)}
    assert {c.strategy for c in pairs} <= set(mode_change.STRATEGIES)


def test_a_mode_change_keeps_within_the_joint_limits_or_says_what_was_tried():
    robot = Robot(MM)
    limits = [(150.0, 600.0), (300.0, 600.0), (80.0, 500.0)]
    c = mode_change.mode_change(robot, MM_RHO, 1, 3, limits=limits)
    assert c.status == "found"
    lo, hi = np.array(limits).T
    assert np.all((c.waypoints >= lo) & (c.waypoints <= hi))
    tight = [(v - 1.0, v + 1.0) for v in MM_RHO]  # 1 mm around rho: no path can turn inside
    c = mode_change.mode_change(robot, MM_RHO, 1, 3, limits=tight)
    assert c.status == "undecided" and "tried" in c.reason and "pose space" in c.reason and "--range" in c.reason
    with pytest.raises(InvalidPlanError, match="outside the joint limits"):
        mode_change.mode_change(robot, MM_RHO, 1, 3, limits=[(300.0, 600.0)] * 3)


def test_the_mode_graph_of_a_six_mode_joint_vector_and_its_figure(tmp_path, capsys):
    g = mode_graph(PAPER_ROBOT, (17.0, 16.2, 16.6))
    assert g.count_proved and len(g.modes) == 6 and g.summary == {"found": 6, "impossible": 9, "undecided": 0}
    assert g.change(3, 2) is g.change(2, 3)
    path = tmp_path / "graph.png"
    assert main(["modes", "250", "406.312345", "131.873129", "--geometry", str(write_mm(tmp_path)), "--plot", str(path),
                 "--proofs", str(tmp_path / "proofs"), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["summary"] == {"found": 2, "impossible": 4, "undecided": 0} and path.stat().st_size > 20_000
    files = sorted(p.name for p in (tmp_path / "proofs").iterdir())
    assert len(files) == 6 and all(checker.check(tmp_path / "proofs" / f).status == "verified" for f in files)
    assert main(["check", *map(str, (tmp_path / "proofs").iterdir()), "--geometry", str(write_mm(tmp_path))]) == 0


def test_the_mode_map_finds_the_rich_joint_vectors_and_a_mode_change(tmp_path, capsys):
    m = mode_map(Robot(MM), slices=6)
    assert m.most == 4 and all(s.proved for s in m.spots if s.modes == m.most)
    assert m.change is not None and m.change.status == "found" and m.answer.startswith("yes")
    assert checker.check_proof(mode_change_proof(Robot(MM), m.change)).status == "verified"
    lo, hi = np.array(m.limits).T
    assert np.all((m.change.waypoints >= lo) & (m.change.waypoints <= hi))
    assert main(["modes", "--geometry", str(write_mm(tmp_path)), "--slices", "4", "--plot", str(tmp_path / "map.png")]) == 0
    out = capsys.readouterr().out
    assert "can it change assembly mode without a singularity? yes" in out and "rho1 [mm]" in out


def test_a_robot_without_any_same_aspect_pair_says_so_and_not_as_a_proof():
    m = mode_map(Robot(MM), slices=2, tries=0)
    assert m.change is None and "not proved" in m.answer


# --- the corpus: robots nobody tuned for -------------------------------------------------------

@st.composite
def any_robot_any_unit(draw):
    m = draw(any_proportions())
    return scaled(m, 10.0 ** draw(st.sampled_from([-3.0, -1.0, 0.0, 1.0, 3.0])))


def corpus(m):
    robot = Robot(m)
    rho = rich_joint_vector(robot)
    if rho is None:
        return None
    return check_every_same_aspect_pair(robot, rho)


NO_SHRINK = [Phase.explicit, Phase.reuse, Phase.generate]  # a failing robot is reported as drawn: shrinking would re-plan for minutes


@pytest.mark.slow
@settings(max_examples=3, phases=NO_SHRINK)
@given(any_robot_any_unit())
def test_every_same_aspect_pair_is_found_on_random_robots(m):
    corpus(m)


@pytest.mark.full
@settings(max_examples=25, phases=NO_SHRINK)
@given(any_robot_any_unit())
def test_every_same_aspect_pair_is_found_on_more_random_robots(m):
    corpus(m)


@pytest.mark.slow
def test_a_mode_change_in_kilometres_is_the_same_as_in_millimetres():
    a = mode_change.mode_change(Robot(MM), MM_RHO, 1, 3)
    km = scaled(MM, 1e-6)
    b = mode_change.mode_change(Robot(km), tuple(v * 1e-6 for v in MM_RHO), 1, 3)
    assert a.status == b.status == "found" and a.strategy == b.strategy
    assert np.allclose(a.waypoints * 1e-6, b.waypoints, rtol=1e-9)


# --- the designer's frame and unit ---------------------------------------------------------------

@settings(max_examples=30)
@given(st.floats(-100, 100), st.floats(-100, 100), st.floats(-math.pi, math.pi), st.floats(-3.0, 3.0), st.booleans(),
       st.floats(-1, 1), st.floats(-1, 1), st.floats(-math.pi, math.pi))
def test_a_robot_in_its_own_frame_has_the_same_leg_lengths_in_rprsyms(ox, oy, turn, scale_exp, clockwise, px, py, theta):
    """The base moved and turned anywhere, the platform given in a frame of its own (and clockwise): leg lengths
    computed in the designer's frame equal rprsym's at the transformed pose, and the poses round-trip."""
    k = 10.0**scale_exp
    c, s = math.cos(turn), math.sin(turn)
    base = np.array([(0, 0), (15.91, 0), (0, 10)]) * k @ np.array([[c, s], [-s, c]]) + np.array([ox, oy]) * k
    plat = np.array([(0, 0), (17.04, 0), (17.04 - 16.54 * 0.5, 13.0)]) * k + np.array([3.0, -2.0]) * k
    if clockwise:
        plat = plat * [1, -1]
    frame = Frame.of(*base, *plat)
    m = Manipulator(**frame.lengths)
    pose_user = np.array([px * 20 * k, py * 20 * k, theta])
    cw, sw = math.cos(theta), math.sin(theta)
    world = pose_user[:2] + plat @ np.array([[cw, sw], [-sw, cw]])
    legs = np.linalg.norm(world - base, axis=1)
    robot_pose = frame.to_robot(pose_user)
    assert np.allclose(leg_lengths(m, robot_pose), legs, rtol=1e-9, atol=1e-9 * k)
    assert np.allclose(frame.from_robot(robot_pose), pose_user, rtol=1e-9, atol=1e-9 * k)
    assert frame.mirrored == clockwise


def test_from_points_builds_the_robot_and_refuses_degenerate_points():
    m = Manipulator.from_points((100, 50), (500, 50), (250, 350), (0, 0), (100, 0), (-20, 88), unit="mm")
    assert (m.a2x, m.a3x, m.a3y, m.d1, m.unit) == (400.0, 150.0, 300.0, 100.0, "mm")
    with pytest.raises(InvalidGeometryError, match="A1 = A2"):
        Manipulator.from_points((1, 1), (1, 1), (0, 5), (0, 0), (1, 0), (0, 1))
    with pytest.raises(InvalidGeometryError, match="B2"):
        Manipulator.from_points((0, 0), (1, 0), (0, 5), (0, 0), (1, float("nan")), (0, 1))


def write_mm(tmp_path):
    path = tmp_path / "mm.toml"
    path.write_text(MM.to_toml())
    return path


def test_the_unit_is_read_written_and_printed(tmp_path, capsys):
    path = write_mm(tmp_path)
    assert 'unit = "mm"' in path.read_text() and Manipulator.from_toml(path) == MM
    assert main(["dk", *map(str, MM_RHO), "--geometry", str(path)]) == 0
    assert "x [mm]" in capsys.readouterr().out
    bad = tmp_path / "bad.toml"
    bad.write_text(path.read_text().replace("unit =", "units ="))
    with pytest.raises(GeometryFileError, match="the length unit's key is unit"):
        Manipulator.from_toml(bad)
    with pytest.raises(InvalidGeometryError, match="unit"):
        Manipulator(1, 0, 1, 1, 1, 1, unit="m m")


def test_the_example_geometry_file_is_the_issues_robot():
    from conftest import ROOT

    m = Manipulator.from_toml(ROOT / "docs" / "examples" / "robot_mm.toml")
    assert (m.a2x, m.a3x, m.a3y, m.d1, m.d2, m.d3, m.unit) == (MM.a2x, MM.a3x, MM.a3y, MM.d1, MM.d2, MM.d3, "mm")
    assert len(direct_kinematics(m, MM_RHO)) == 4


@pytest.mark.slow
def test_a_designers_session_on_a_robot_in_millimetres_runs(tmp_path, capsys):
    """The commands a designer runs on their own robot: each exits 0 and says something about it."""
    g = str(write_mm(tmp_path))
    w = tmp_path / "path.csv"
    w.write_text("rho1,rho2,rho3\n250,406.312345,131.873129\n260,400,140\n")
    runs = [["dk", *map(str, MM_RHO)], ["slice", "250"], ["distance", "250", "300", "200"],
            ["certify", "250", "300", "200", "--half-widths", "5", "5", "5"], ["box", "250", "300", "200"],
            ["mode-change", *map(str, MM_RHO), "--from", "2", "--to", "4"], ["path", str(w), "--start-mode", "1"]]
    for argv in runs:
        assert main(argv + ["--geometry", g, "--json"]) == 0, argv
        assert json.loads(capsys.readouterr().out)
