"""Distances, cubes, boxes and certificates (Section V), each checked by an independent computation."""

import json

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from rprsym import Manipulator, boxes, certify, direct_kinematics, kinematics, slices, trigpoly
from rprsym.cli import main
from rprsym.paper import PAPER

from conftest import manipulators

PAPER_ROBOT = Manipulator.paper()


def assert_singular(m, rho, pose):
    """The joint vector is a DK double root at the pose: P and P' vanish at its alpha."""
    np.testing.assert_allclose(kinematics.leg_lengths(m, pose), rho, rtol=1e-9)
    c = kinematics.fourier_coefficients(m, np.array(rho))
    scale = trigpoly.coefficient_scale(c)
    assert abs(trigpoly.evaluate(c, pose[2])) / scale <= 1e-9
    assert abs(trigpoly.evaluate(c, pose[2], 1)) / scale <= 1e-6


def assert_exact(m, center, d):
    c = np.array(center)
    # 1. the cube slightly smaller certifies, slightly larger is refuted with a verified witness
    assert certify.box(m, c, [d.distance * (1 - 1e-4)] * 3).status == "certified"
    over = certify.box(m, c, [d.distance * (1 + 1e-3)] * 3)
    assert over.status == "refuted"
    assert np.max(np.abs(np.array(over.witness) - c)) <= d.distance * (1 + 1e-3)
    assert_singular(m, over.witness, over.witness_pose)
    # 2. dense sampling of the surface around the witness finds nothing closer
    f = slices._SliceFunction(m, d.config[0])
    r1, t1, a1 = d.config
    rng = np.random.default_rng(0)
    for radius in (1e-3, 1e-2, 1e-1):
        r = np.clip(r1 + rng.uniform(-radius, radius, 4000), 1e-3, None)
        t = t1 + rng.uniform(-radius, radius, 4000)
        a = a1 + rng.uniform(-radius, radius, 4000)
        for value in np.unique(np.round(r, 3))[:50]:
            g = slices._SliceFunction(m, float(value))
            tt, aa = g.project(t[:80], a[:80])
            q = np.column_stack([np.full(len(tt), value), g.image(tt, aa)])
            assert np.min(np.max(np.abs(q - c), axis=1)) >= d.distance - 1e-9
    assert f.scale > 0


@pytest.mark.parametrize("example", ["ex1", "ex2"])
def test_exact_distance_of_the_paper_examples(example):
    q0 = PAPER[f"{example}.Q0"]
    d = boxes.exact_distance(PAPER_ROBOT, q0)
    assert d.certified is True and d.contact in {"vertex", "edge", "face"}
    assert_singular(PAPER_ROBOT, d.witness, d.pose)
    assert abs(np.max(np.abs(np.array(d.witness) - q0)) - d.distance) <= 1e-9
    assert_exact(PAPER_ROBOT, q0, d)
    # the paper's sampled value is an upper bound of the exact one
    assert d.distance <= PAPER[f"{example}.dmin_at_Q0"]


@settings(max_examples=3)
@given(manipulators(), st.floats(0.3, 1.0), st.floats(0.3, 1.0), st.floats(0.3, 1.0))
def test_exact_distance_on_random_robots(m, f1, f2, f3):
    center = np.array([f1, f2, f3]) * m.scale * 1.2 + 2.0
    d = boxes.exact_distance(m, center)
    assert d.certified is True
    assert_exact(m, center, d)
    assert_singular(m, d.witness, d.pose)


def test_sampled_distance_is_an_upper_bound_that_converges():
    q0 = PAPER["ex1.Q0"]
    exact = boxes.exact_distance(PAPER_ROBOT, q0, certify=False).distance
    coarse = boxes.sampled_distance(PAPER_ROBOT, q0, resolution=1.0).distance
    fine = boxes.sampled_distance(PAPER_ROBOT, q0, resolution=0.1).distance
    assert exact <= fine <= coarse
    assert fine - exact < coarse - exact


def test_hooke_jeeves_stops_where_no_pattern_step_improves():
    f = lambda x: -((x[0] - 1.3) ** 2) - 2 * (x[1] + 0.4) ** 2 - abs(x[2] - 0.25)
    r = boxes.hooke_jeeves(f, [0.0, 0.0, 0.0], step=1.0, reduction=0.5, final_step=1e-4)
    assert r.step < 2e-4
    for i in range(3):
        for s in (1, -1):
            x = r.x.copy()
            x[i] += s * r.step
            assert f(x) <= r.value
    np.testing.assert_allclose(r.x, [1.3, -0.4, 0.25], atol=1e-3)


def test_optimized_cube_is_certified_and_locally_maximal():
    b = boxes.optimize_cube(PAPER_ROBOT, PAPER["ex1.Q0"], "hooke-jeeves", "exact", margin=0.1, final_step=1e-2)
    assert b.certified and b.certificate.modes == len(direct_kinematics(PAPER_ROBOT, b.center))
    assert np.allclose(b.half_widths, b.distance.distance - 0.1)
    assert b.joint_limits[0] == pytest.approx((b.center[0] - b.half_widths[0], b.center[0] + b.half_widths[0]))
    # no pattern step of the final size improves the exact distance
    f = boxes._objective(PAPER_ROBOT, "exact", 0.5, np.ones(3))
    for i in range(3):
        for s in (1, -1):
            c = np.array(b.center)
            c[i] += s * 1e-2
            assert f(c) <= b.distance.distance + 1e-9
    # and it beats the start
    assert b.distance.distance > boxes.exact_distance(PAPER_ROBOT, PAPER["ex1.Q0"], certify=False).distance


def test_box_with_unequal_half_widths_is_larger_than_the_cube():
    cube = boxes.exact_distance(PAPER_ROBOT, PAPER["ex1.Q0"], certify=False).distance
    b = boxes.optimize_box(PAPER_ROBOT, PAPER["ex1.Q0"], margin=0.0, final_step=0.02)
    assert np.prod(b.half_widths) >= cube**3 * (1 - 1e-6)
    assert b.certificate.status in {"certified", "undecided"}


@pytest.mark.parametrize("example", ["ex1", "ex2"])
def test_the_papers_published_cubes_contain_singular_points(example):
    centre, d_min, s = PAPER[f"{example}.center_optimized"], PAPER[f"{example}.dmin_optimized"], PAPER[f"{example}.margin"]
    cert = certify.box(PAPER_ROBOT, centre, [d_min - s] * 3)
    assert cert.status == "refuted"
    assert np.max(np.abs(np.array(cert.witness) - centre)) < d_min - s
    assert_singular(PAPER_ROBOT, cert.witness, cert.witness_pose)


def test_certifier_refutes_boxes_around_known_singular_points():
    s = slices.trace(PAPER_ROBOT, 30.0)
    rng = np.random.default_rng(3)
    points = s.points[rng.choice(len(s.points), 8, replace=False)]
    for p in points:
        if p.min() < 2.0:
            continue
        c = certify.box(PAPER_ROBOT, [30.0, *p], [0.05, 0.05, 0.05])
        assert c.status == "refuted"


def test_certifier_certifies_clearly_regular_boxes_with_constant_modes():
    c = np.array(PAPER["ex2.Q0"])
    d = boxes.exact_distance(PAPER_ROBOT, c, certify=False).distance
    cert = certify.box(PAPER_ROBOT, c, [d / 2] * 3)
    assert cert.status == "certified"
    rng = np.random.default_rng(4)
    inside = c + rng.uniform(-d / 2, d / 2, (30, 3))
    assert {len(direct_kinematics(PAPER_ROBOT, q)) for q in inside} == {cert.modes}


def test_certifier_budget_gives_undecided():
    c = certify.box(PAPER_ROBOT, PAPER["ex1.Q0"], [5.2, 5.2, 5.2], max_boxes=3000)
    assert c.status == "undecided" and c.witness is None


def test_seven_unit_cube_with_a_tiny_margin_certifies():
    b = boxes.exact_distance(PAPER_ROBOT, (41.8457, 25.0, 44.3438))
    assert b.distance > 7.0
    cert = certify.box(PAPER_ROBOT, b.center, [b.distance * (1 - 1e-3)] * 3)
    assert cert.status == "certified"


@pytest.mark.parametrize(
    "call, message",
    [
        (lambda: certify.box(PAPER_ROBOT, [35, 25, float("nan")], [1, 1, 1]), "not finite"),
        (lambda: certify.box(PAPER_ROBOT, [35, -25, 45], [1, 1, 1]), "leg length <= 0"),
        (lambda: certify.box(PAPER_ROBOT, [35, 25, 45], [1, 0, 1]), "must be > 0"),
        (lambda: certify.box(PAPER_ROBOT, [3, 25, 45], [4, 1, 1]), "reaches a leg length <= 0"),
        (lambda: boxes.distance(PAPER_ROBOT, [35, 25, 45], method="guess"), "unknown distance method"),
        (lambda: boxes.optimize_cube(PAPER_ROBOT, [35, 25, 45], optimizer="annealing"), "unknown optimizer"),
        (lambda: boxes.optimize_cube(PAPER_ROBOT, [35, 25, 45], margin=float("inf")), "margin"),
        (lambda: boxes.exact_distance(PAPER_ROBOT, [0, 25, 45]), "leg length <= 0"),
    ],
)
def test_bad_input_is_rejected(call, message):
    with pytest.raises((certify.InvalidBoxError, boxes.InvalidCubeError)) as info:
        call()
    assert message in str(info.value)


def test_distance_and_certify_cli(capsys):
    assert main(["distance", "30", "50", "35", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert set(data) >= {"center", "distance", "witness", "contact", "method"} and data["method"] == "exact"
    assert main(["certify", "--center", "30", "50", "35", "--half-widths", "1", "1", "1", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["status"] == "certified" and data["witness"] is None and data["modes"] >= 2 and data["boxes"] > 0


@pytest.mark.parametrize(
    "argv, message",
    [
        (["certify", "--center", "35", "25", "45", "--half-widths", "1", "-1", "1"], "must be > 0"),
        (["distance", "35", "inf", "45"], "not a finite number"),
        (["box", "30", "50", "35", "--margin", "50"], "must be smaller than the distance"),
        (["box", "30", "50", "35", "--optimizer", "random"], "invalid choice"),
    ],
)
def test_cli_errors(capsys, argv, message):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and message in err
