"""Manipulator: the paper's robot, the law of cosines, TOML files and every class of bad input."""

import math

import pytest
from hypothesis import given

from rprsym.model.paper import PAPER
from rprsym import GeometryFileError, InvalidGeometryError, Manipulator

from conftest import manipulators


def test_paper_robot_matches_the_printed_values():
    m = Manipulator.paper()
    assert (m.a2x, m.a3x, m.a3y) == (PAPER["robot.A2x"], PAPER["robot.A3x"], PAPER["robot.A3y"])
    assert (m.d1, m.d2, m.d3) == (PAPER["robot.d1"], PAPER["robot.d2"], PAPER["robot.d3"])


@given(manipulators())
def test_b3_closes_the_platform_triangle(m):
    # B3 = d3 (cos beta, sin beta) must be at distance d2 from B2 = (d1, 0), and left of B1->B2.
    b3x, b3y = m.b3
    assert math.hypot(b3x - m.d1, b3y) == pytest.approx(m.d2, rel=1e-12)
    assert math.hypot(b3x, b3y) == pytest.approx(m.d3, rel=1e-12)
    assert b3y > 0 and 0 < m.beta < math.pi


@given(manipulators())
def test_toml_round_trip(m):
    import tempfile, pathlib

    with tempfile.TemporaryDirectory() as tmp:
        path = pathlib.Path(tmp) / "robot.toml"
        path.write_text(m.to_toml())
        assert Manipulator.from_toml(path) == m


def test_hand_written_file_from_the_issue(tmp_path):
    path = tmp_path / "paper.toml"
    path.write_text(
        '[manipulator]\nname = "paper"      # optional\na2x = 15.91\na3x = 0.0\na3y = 10.0\n'
        "d1 = 17.04          # |B1B2|\nd2 = 16.54          # |B2B3|\nd3 = 20.84          # |B1B3|\n"
    )
    assert Manipulator.from_toml(path) == Manipulator.paper()


def test_name_with_quotes_survives(tmp_path):
    m = Manipulator(15.91, 0, 10, 17.04, 16.54, 20.84, name='my "robot" \\ v2 é {50%} $x_1$ #&~^ 名')
    (tmp_path / "r.toml").write_text(m.to_toml())
    assert Manipulator.from_toml(tmp_path / "r.toml").name == m.name


@pytest.mark.parametrize("name", ["bad\x07name", "two\nlines", "tab\there", "x" * 201, "zero\u200bwidth"])
def test_names_that_no_report_can_show_are_refused(name):
    with pytest.raises(InvalidGeometryError, match="printable characters"):
        Manipulator(15.91, 0, 10, 17.04, 16.54, 20.84, name=name)


PAPER_ARGS = dict(a2x=15.91, a3x=0.0, a3y=10.0, d1=17.04, d2=16.54, d3=20.84)


@pytest.mark.parametrize(
    "change, message",
    [
        ({"d1": float("nan")}, "d1 = nan is not finite"),
        ({"a3y": float("inf")}, "a3y = inf is not finite"),
        ({"d2": -1.0}, "d2 = -1.0 must be positive"),
        ({"d3": 0.0}, "d3 = 0.0 must be positive"),
        ({"a2x": 0.0}, "a2x = 0.0 must be > 0"),
        ({"a2x": -3.0}, "a2x = -3.0 must be > 0"),
        ({"d3": 40.0}, "violate the triangle inequality (d3 = 40.0 > sum of the other two = 33.58)"),
        ({"d1": 10.0, "d2": 5.0, "d3": 15.0}, "make a flat triangle"),
        ({"a3x": 0.0, "a3y": 0.0}, "A3 = (0.0, 0.0) coincides with A1"),
        ({"a3x": 15.91, "a3y": 0.0}, "A3 = (15.91, 0.0) coincides with A2"),
        ({"d1": "17"}, "d1 must be a number, got '17'"),
        ({"a3x": True}, "a3x must be a number, got True"),
    ],
)
def test_bad_geometry_is_rejected_naming_the_value(change, message):
    with pytest.raises(InvalidGeometryError) as info:
        Manipulator(**{**PAPER_ARGS, **change})
    assert message in str(info.value)


@pytest.mark.parametrize(
    "text, message",
    [
        ("[manipulator]\na2x = 15.91\na3x = 0.0\na3y = 10.0\nd1 = 17.04\nd2 = 16.54\n", "is missing d3"),
        ("[manipulator]\na2x = 15.91\na3x = 0.0\na3y = 10.0\nd1 = 17.04\nd2 = 16.54\nd3 = 20.84\nd4 = 1\n", "unknown key(s) d4"),
        ("[manipulator]\na2x = = 15.91\n", "malformed TOML"),
        ("[robot]\na2x = 15.91\n", "no [manipulator] table"),
        ("a2x = 1\n[manipulator]\na2x = 15.91\na3x = 0.0\na3y = 10.0\nd1 = 17.04\nd2 = 16.54\nd3 = 20.84\n", "unknown table or key(s) a2x"),
    ],
)
def test_bad_geometry_files_are_rejected(tmp_path, text, message):
    path = tmp_path / "bad.toml"
    path.write_text(text)
    with pytest.raises(GeometryFileError) as info:
        Manipulator.from_toml(path)
    assert message in str(info.value)


def test_bad_value_in_file_names_the_value(tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text('[manipulator]\na2x = "wide"\na3x = 0.0\na3y = 10.0\nd1 = 17.04\nd2 = 16.54\nd3 = 20.84\n')
    with pytest.raises(InvalidGeometryError, match="a2x must be a number, got 'wide'"):
        Manipulator.from_toml(path)


def test_missing_file_is_a_clear_error(tmp_path):
    with pytest.raises(GeometryFileError, match="cannot read geometry file"):
        Manipulator.from_toml(tmp_path / "nope.toml")


def test_manipulator_is_frozen():
    with pytest.raises(AttributeError):
        Manipulator.paper().d1 = 3.0
