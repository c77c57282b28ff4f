"""The README's headline numbers (tests/headline.py): the README prints each record, and the cheap
ones are recomputed here (the optimizers' ones are checked against a full run in test_report.py)."""

import re

import numpy as np
import pytest

from rprsym import det_a, leg_lengths
from rprsym.distance.certificates import certify_box
from rprsym.distance.exact import exact_distance
from rprsym.distance.sampled import sampled_distance
from rprsym.model.paper import PAPER

from conftest import PAPER_ROBOT, ROOT
from headline import PRINTED, RECORDS

README = (ROOT / "README.md").read_text()


@pytest.mark.parametrize("name", sorted(RECORDS))
def test_the_readme_prints_every_record_with_its_digits(name):
    """Documentation only (the numbers are compared with computed ones below and, for the optimizers'
    records, with a full run's results.json in test_report.py): README.md prints each record as a whole
    token, with the digits the record holds (4.000000, not a 4.0 that any number would match)."""
    text = PRINTED[name]
    assert re.search(r"(?<![\d.])" + re.escape(text) + r"(?![\d])", README), f"{name}: {text} is not in README.md"


@pytest.mark.slow
@pytest.mark.parametrize("example", ["ex1", "ex2"])
def test_exact_distances_at_q0_and_at_the_papers_center(example):
    for center, name in ((PAPER[f"{example}.Q0"], "exact_at_q0"), (PAPER[f"{example}.center_optimized"], "exact_at_paper_center")):
        value, tolerance, _ = RECORDS[f"{example}.{name}"]
        d = exact_distance(PAPER_ROBOT, center)
        assert d.status == "certified"
        assert abs(d.distance - value) <= tolerance


@pytest.mark.parametrize("example", ["ex1", "ex2"])
def test_sampled_distance_at_q0(example):
    value, tolerance, _ = RECORDS[f"{example}.sampled_at_q0"]
    assert abs(sampled_distance(PAPER_ROBOT, PAPER[f"{example}.Q0"], resolution=1.0).distance - value) <= tolerance


@pytest.mark.parametrize("example", ["ex1", "ex2"])
def test_the_papers_cubes_are_refuted_by_the_printed_witnesses(example):
    """The certifier's witness, and independently of it: the printed point is inside the paper's
    cube, and the pose found for it reproduces it by IK with det(A) = 0 there."""
    center, half = np.array(PAPER[f"{example}.center_optimized"]), PAPER[f"{example}.dmin_after_margin"]
    value, tolerance, _ = RECORDS[f"{example}.paper_cube_witness"]
    cert = certify_box(PAPER_ROBOT, center, [half] * 3)
    assert cert.status == "refuted"
    np.testing.assert_allclose(cert.witness, value, rtol=0, atol=tolerance)
    assert np.all(np.abs(np.array(value) - center) < half)
    pose = np.array(cert.witness_pose)
    np.testing.assert_allclose(leg_lengths(PAPER_ROBOT, pose), cert.witness, rtol=1e-9)
    assert abs(det_a(PAPER_ROBOT, pose)) <= 1e-8 * abs(det_a(PAPER_ROBOT, pose + [0.5, 0.0, 0.0]))


@pytest.mark.slow
@pytest.mark.parametrize("example", ["ex1", "ex2"])
def test_hooke_jeeves_on_the_exact_distance(example):
    from rprsym.cubes import boxes

    b = boxes.optimize_cube(PAPER_ROBOT, PAPER[f"{example}.Q0"], "hooke-jeeves", "exact", margin=0.1, step=1.0)
    value, tolerance, _ = RECORDS[f"{example}.hooke_jeeves_exact.center"]
    np.testing.assert_allclose(b.center, value, rtol=0, atol=tolerance)
    value, tolerance, _ = RECORDS[f"{example}.hooke_jeeves_exact.distance"]
    assert abs(b.distance.distance - value) <= tolerance and b.certificate.status == "certified"


@pytest.mark.slow
@pytest.mark.parametrize("example", ["ex1", "ex2"])
def test_the_ascent_from_q0(example):
    from rprsym.cubes import ascent

    q0 = PAPER[f"{example}.Q0"]
    a = ascent.ascend(PAPER_ROBOT, q0, bounds=[(v - 10, v + 10) for v in q0])
    value, tolerance, _ = RECORDS[f"{example}.ascent.center"]
    np.testing.assert_allclose(a.center, value, rtol=0, atol=tolerance)
    value, tolerance, _ = RECORDS[f"{example}.ascent.distance"]
    assert abs(a.distance.distance - value) <= tolerance and a.distance.status == "certified" and a.stop == "kkt"
