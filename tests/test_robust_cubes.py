"""Cubes free for every built robot (rprsym.cubes.robust) and the sweep's robust columns.

Each robust cube is checked by the nominal certifier on built robots (corners of the tolerance box and
the witness robot), robot by robot: an independent path.
"""

import json

import numpy as np
import pytest
from conftest import PAPER_ROBOT

from rprsym import Robot
from rprsym.cli.main import main
from rprsym.core.errors import InvalidSweepError
from rprsym.cubes.robust import robust_cube
from rprsym.design.rows import Settings, evaluate
from rprsym.distance.certificates import certify_box
from rprsym.model.geometry import LENGTH_FIELDS
from rprsym.model.tolerance import Tolerance

L = PAPER_ROBOT.length_scale
M = PAPER_ROBOT.manipulator
DELTA = 1e-3 * L
RANGE = [(40.0, 43.0), (23.0, 26.0), (42.5, 45.5)]  # around Example 1's best center (d = 7.06): the faces bind, at 1.5


def _free_for_built_robots(center, h, t):
    corners = [t.shifted(M, dict.fromkeys(LENGTH_FIELDS, s)) for s in (-1.0, 1.0)]
    for built in corners + [t.shifted(M, dict(zip(LENGTH_FIELDS, (1, -1, 1, -1, 1, -1))))]:
        assert t.contains(M, built)
        assert certify_box(Robot(built), center, [h] * 3).status == "certified"


@pytest.mark.slow
def test_the_robust_largest_cube_inside_a_range_is_proved_and_free_for_built_robots():
    t = Tolerance.uniform(DELTA)
    b = robust_cube(PAPER_ROBOT, None, t, "global", bounds=RANGE, inside=True, gap=0.01 * L)
    # the range's faces bind (1.5 < d_delta): both robots' upper bounds and the robust lower bound meet there
    assert b.status == "certified" and b.lower_bound <= b.upper_bound and b.gap <= 0.01 * L
    assert abs(b.lower_bound - 1.5) < 1e-9 and b.upper_bound <= b.optima["drawing"]["upper_bound"]
    assert set(b.optima) == {"drawing", "witness robot"} and t.contains(M, b.distance.witness_robot)
    assert np.all(np.array(b.center) - b.lower_bound >= np.array(RANGE)[:, 0])
    assert b.half_width == pytest.approx(b.lower_bound - b.margin) and b.half_width < b.lower_bound - b.margin + 1e-12
    _free_for_built_robots(b.center, b.lower_bound, t)


@pytest.mark.slow
def test_the_robust_ascent_cube_is_free_for_built_robots_and_below_the_drawings(capsys):
    assert main(["box", "41", "25", "44", "--geometry-tolerance", str(DELTA), "--json"]) == 0
    b = json.loads(capsys.readouterr().out)
    d = b["distance"]
    assert b["status"] == "certified" and b["optimizer"] == "ascent" and b["upper_bound"] is None
    assert 0 < d["lower"] <= d["upper"] < d["nominal"]["distance"]  # a built robot is nearer to a singularity than the drawing
    assert abs((d["nominal"]["distance"] - d["upper"]) / d["first_order"] - 1) < 0.01
    assert b["half_width"] == pytest.approx(d["lower"] - b["margin"])
    assert np.allclose(b["joint_limits"], [(c - b["half_width"], c + b["half_width"]) for c in b["center"]])
    _free_for_built_robots(b["center"], d["lower"], Tolerance.uniform(DELTA))


@pytest.mark.slow
def test_a_sweep_row_under_a_tolerance_has_the_robust_half_width():
    coarse = dict(max_center_boxes=2_000, tolerance=0.05, spacing=1 / 12)  # the robust columns, not the optimum, are tested
    settings = Settings(geometry_tolerance=Tolerance.uniform(DELTA), **coarse)
    row = evaluate({"d2": 16.54}, settings)
    assert row["status"] in ("certified", "undecided") and row["reason"] == ""
    assert 0 < row["robust_distance"] < row["distance"]
    assert row["robust_half_width"] == pytest.approx(row["robust_distance"] - settings.margin * L)
    nominal = evaluate({"d2": 16.54}, Settings(**coarse))
    assert nominal["robust_distance"] is None and nominal["half_width"] == row["half_width"]  # the nominal columns unchanged


def test_bad_robust_cube_requests_are_one_line_errors(capsys):
    assert main(["box", "41", "25", "44", "--shape", "box", "--geometry-tolerance", "0.02"]) == 2
    assert main(["box", "41", "25", "44", "--optimizer", "hooke-jeeves", "--geometry-tolerance", "0.02"]) == 2
    assert main(["box", "41", "25", "44", "--optimizer", "global", "--proof", "p.json", "--geometry-tolerance", "0.02"]) == 2
    assert main(["box", "41", "25", "44", "--geometry-tolerance", "-1"]) == 2
    assert main(["sweep", "--param", "d2=15:17:2", "--geometry-tolerance", "20"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 5 and "a2x <= 0" in err and "--shape cube" in err
    with pytest.raises(InvalidSweepError, match="geometry_tolerance"):
        Settings(geometry_tolerance=0.5)
