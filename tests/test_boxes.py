"""Cubes and boxes (Section V.A, Eqs. (8)-(9)) and the pattern search behind them."""

import numpy as np
import pytest

from rprsym import direct_kinematics
from rprsym.cli.main import main
from rprsym.core.errors import InvalidSearchError
from rprsym.cubes import boxes, pattern_search
from rprsym.distance import sampled
from rprsym.distance.exact import exact_distance
from rprsym.model.paper import PAPER

from conftest import PAPER_ROBOT



def test_hooke_jeeves_stops_where_no_pattern_step_improves():
    f = lambda x: -((x[0] - 1.3) ** 2) - 2 * (x[1] + 0.4) ** 2 - abs(x[2] - 0.25)
    r = pattern_search.hooke_jeeves(f, [0.0, 0.0, 0.0], step=1.0, reduction=0.5, final_step=1e-4)
    assert r.step < 2e-4
    for i in range(3):
        for s in (1, -1):
            x = r.x.copy()
            x[i] += s * r.step
            assert f(x) <= r.value
    np.testing.assert_allclose(r.x, [1.3, -0.4, 0.25], atol=1e-3)


@pytest.mark.parametrize("kwargs", [{"step": 0.0, "final_step": 1e-3}, {"step": 1.0, "final_step": -1.0},
                                    {"step": 1.0, "final_step": 1e-3, "reduction": 1.0}])
def test_hooke_jeeves_rejects_settings_that_cannot_work(kwargs):
    with pytest.raises(InvalidSearchError):
        pattern_search.hooke_jeeves(lambda x: 0.0, [0.0], **kwargs)


@pytest.mark.slow
def test_optimized_cube_is_certified_and_locally_maximal():
    b = boxes.optimize_cube(PAPER_ROBOT, PAPER["ex1.Q0"], "hooke-jeeves", "exact", margin=0.1, step=1.0, final_step=1e-2)
    last = 1.0 / 64  # the last step tried: 1, 1/2, ... down to the last one >= 1e-2
    assert b.certificate.status == "certified" and b.certificate.modes == len(direct_kinematics(PAPER_ROBOT, b.center))
    assert np.allclose(b.half_widths, b.distance.distance - 0.1)
    assert b.joint_limits[0] == pytest.approx((b.center[0] - b.half_widths[0], b.center[0] + b.half_widths[0]))
    # no exploratory step of the last size improves the exact distance
    f = boxes.objective(PAPER_ROBOT, "exact", sampled.RESOLUTION * PAPER_ROBOT.length_scale)
    for i in range(3):
        for s in (1, -1):
            c = np.array(b.center)
            c[i] += s * last
            assert f(c) <= b.distance.distance + 1e-9
    # and it beats the start
    assert b.distance.distance > exact_distance(PAPER_ROBOT, PAPER["ex1.Q0"], certify=False).distance


@pytest.mark.slow
def test_box_with_unequal_half_widths_is_at_least_the_cube_it_starts_from():
    """From Example 2's best cube (on the face rho1 = 40 of its range) the box ascent trades
    half-widths for volume: a local optimum, no smaller than the cube, certified free."""
    bounds = [(20, 40), (40, 60), (25, 45)]
    cube = boxes.optimize_cube(PAPER_ROBOT, PAPER["ex2.Q0"], "ascent", margin=0.1, bounds=bounds)
    b = boxes.optimize_box(PAPER_ROBOT, cube.center, margin=0.1, bounds=bounds)
    assert np.prod(b.half_widths) >= cube.half_widths[0] ** 3 * (1 - 1e-9)
    assert np.prod(b.distance.weights) == pytest.approx(1.0, rel=1e-12)
    assert b.certificate.status == "certified" and b.optimality.status == "local" and b.shape == "box"


@pytest.mark.slow
def test_the_ascent_beats_hooke_jeeves_where_it_stalls_on_a_ridge():
    """Example 1: Hooke-Jeeves on the exact distance stops where no axis move improves; the ascent
    goes on along the ridge to a KKT point with four vertex contacts."""
    # a final step of 1e-3 L: Hooke-Jeeves has stalled long before (its last improving step is coarser)
    hj = boxes.optimize_cube(PAPER_ROBOT, PAPER["ex1.Q0"], "hooke-jeeves", margin=0.1, step=1.0, final_step=1e-3 * PAPER_ROBOT.length_scale)
    asc = boxes.optimize_cube(PAPER_ROBOT, PAPER["ex1.Q0"], "ascent", margin=0.1)
    assert asc.distance.distance > hj.distance.distance + 1e-3
    assert asc.optimality.stop == "kkt" and [k.kind for k in asc.contacts] == ["vertex"] * 4
    assert asc.certificate.status == "certified"


def test_default_margin_is_a_fraction_of_the_length_scale():
    assert boxes.check_margin(PAPER_ROBOT, None) == pytest.approx(boxes.MARGIN * 20.84)
    assert boxes.check_margin(PAPER_ROBOT, 0.0) == 0.0


@pytest.mark.parametrize(
    "call, message",
    [
        (lambda: boxes.optimize_cube(PAPER_ROBOT, [35, 25, 45], optimizer="annealing"), "unknown optimizer"),
        (lambda: boxes.optimize_cube(PAPER_ROBOT, [35, 25, 45], margin=float("inf")), "margin"),
        (lambda: boxes.optimize_cube(PAPER_ROBOT, [35, 25, 45], method="guess"), "unknown distance method"),
        (lambda: boxes.optimize_cube(PAPER_ROBOT, [35, 25, 45], step=0.0), "step = 0.0"),
    ],
)
def test_bad_input_is_rejected(call, message):
    with pytest.raises(ValueError) as info:
        call()
    assert message in str(info.value)


@pytest.mark.parametrize(
    "argv, message",
    [
        (["box", "30", "50", "35", "--margin", "50"], "must be smaller than the distance"),
        (["box", "30", "50", "35", "--optimizer", "random"], "invalid choice"),
    ],
)
@pytest.mark.slow
def test_cli_errors(capsys, argv, message):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and message in err


@pytest.mark.slow
def test_a_margin_of_zero_gives_the_distances_proved_free_box_certified():
    """With s = 0 the cube of half-width d touches the surface, which no certificate can prove: the
    result is the distance's own free box (half-width its proved lower bound), certified at once."""
    b = boxes.optimize_cube(PAPER_ROBOT, (30, 50, 35), margin=0.0)
    assert b.status == "certified" and b.certificate.status == "certified"
    assert b.half_widths == (b.distance.lower,) * 3 and b.distance.lower < b.distance.distance
    assert b.certificate.subboxes < 50_000  # the touching cube ran to 229266-274172 sub-boxes, undecided


@pytest.mark.parametrize("start, says", [((10, 45, 10), "has no assembly mode"), ((60, 30, 30), "rho1 = 60 not in [4.168, 52.1]")])
def test_a_start_the_ascent_cannot_use_says_why(start, says, capsys):
    """Which of the two: outside the joint range (naming the leg), or no assembly mode (with a joint
    vector near it that has one, which itself has modes)."""
    assert main(["box", *map(str, start)]) == 2
    err = capsys.readouterr().err
    assert says in err and err.count("\n") == 1
    if "no assembly mode" in says:
        near = [float(v) for v in err.split("around it: [")[1].split("]")[0].split(", ")]
        assert direct_kinematics(PAPER_ROBOT, near) and max(abs(a - b) for a, b in zip(near, start)) <= PAPER_ROBOT.length_scale
