"""The README's headline numbers (tests/headline.py): the README prints each record, and the cheap
ones are recomputed here (the optimizers' ones are checked against a full run in test_report.py)."""

import re

import numpy as np
import pytest

from rprsym import Robot, certify, det_a, distance, leg_lengths
from rprsym.paper import PAPER

from conftest import ROOT
from headline import RECORDS

PAPER_ROBOT = Robot.paper()
README = (ROOT / "README.md").read_text()


def numbers_in(text):
    return [float(x) for x in re.findall(r"-?\d+\.\d+", text)]


@pytest.mark.parametrize("name", sorted(RECORDS))
def test_the_readme_prints_every_record(name):
    value, _, _ = RECORDS[name]
    found = numbers_in(README)
    for v in np.atleast_1d(value):
        assert any(abs(v - x) <= 1e-12 for x in found), f"{name}: {v} is not in README.md"


@pytest.mark.parametrize("example", ["ex1", "ex2"])
def test_exact_distances_at_q0_and_at_the_papers_centre(example):
    for centre, name in ((PAPER[f"{example}.Q0"], "exact_at_q0"), (PAPER[f"{example}.center_optimized"], "exact_at_paper_centre")):
        value, tolerance, _ = RECORDS[f"{example}.{name}"]
        d = distance.exact_distance(PAPER_ROBOT, centre)
        assert d.status == "certified"
        assert abs(d.distance - value) <= tolerance


@pytest.mark.parametrize("example", ["ex1", "ex2"])
def test_sampled_distance_at_q0(example):
    value, tolerance, _ = RECORDS[f"{example}.sampled_at_q0"]
    assert abs(distance.sampled_distance(PAPER_ROBOT, PAPER[f"{example}.Q0"], resolution=1.0).distance - value) <= tolerance


@pytest.mark.parametrize("example", ["ex1", "ex2"])
def test_the_papers_cubes_are_refuted_by_the_printed_witnesses(example):
    """The certifier's witness, and independently of it: the printed point is inside the paper's
    cube, and the pose found for it reproduces it by IK with det(A) = 0 there."""
    centre, half = np.array(PAPER[f"{example}.center_optimized"]), PAPER[f"{example}.dmin_after_margin"]
    value, tolerance, _ = RECORDS[f"{example}.paper_cube_witness"]
    cert = certify.box(PAPER_ROBOT, centre, [half] * 3)
    assert cert.status == "refuted"
    np.testing.assert_allclose(cert.witness, value, rtol=0, atol=tolerance)
    assert np.all(np.abs(np.array(value) - centre) < half)
    pose = np.array(cert.witness_pose)
    np.testing.assert_allclose(leg_lengths(PAPER_ROBOT, pose), cert.witness, rtol=1e-9)
    assert abs(det_a(PAPER_ROBOT, pose)) <= 1e-8 * abs(det_a(PAPER_ROBOT, pose + [0.5, 0.0, 0.0]))


@pytest.mark.slow
@pytest.mark.parametrize("example", ["ex1", "ex2"])
def test_hooke_jeeves_on_the_exact_distance(example):
    from rprsym import boxes

    b = boxes.optimize_cube(PAPER_ROBOT, PAPER[f"{example}.Q0"], "hooke-jeeves", "exact", margin=0.1, step=1.0)
    value, tolerance, _ = RECORDS[f"{example}.hooke_jeeves_exact.centre"]
    np.testing.assert_allclose(b.center, value, rtol=0, atol=tolerance)
    value, tolerance, _ = RECORDS[f"{example}.hooke_jeeves_exact.distance"]
    assert abs(b.distance.distance - value) <= tolerance and b.certificate.status == "certified"


@pytest.mark.slow
@pytest.mark.parametrize("example", ["ex1", "ex2"])
def test_the_ascent_from_q0(example):
    from rprsym import ascent

    q0 = PAPER[f"{example}.Q0"]
    a = ascent.ascend(PAPER_ROBOT, q0, bounds=[(v - 10, v + 10) for v in q0])
    value, tolerance, _ = RECORDS[f"{example}.ascent.centre"]
    np.testing.assert_allclose(a.center, value, rtol=0, atol=tolerance)
    value, tolerance, _ = RECORDS[f"{example}.ascent.distance"]
    assert abs(a.distance.distance - value) <= tolerance and a.distance.status == "certified" and a.status == "kkt"
