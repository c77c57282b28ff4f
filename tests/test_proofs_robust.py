"""Proofs of kind "robust free box": a box free for every robot built within a tolerance.

Made by rprsym.distance.robust.certify_robust(proof=True), verified by the independent checker. The
tampering breaks the argument: the tolerance or the box claimed a hair past the proof, a half of the
tree of robots shrunk so the halves no longer cover their parent, a leaf or a cover cut, the drawing
moved, a split collapsed into a leaf the search could not prove.
"""

import copy
from decimal import Decimal

import pytest
from conftest import PAPER_ROBOT, outcome
from hypothesis import given, settings
from hypothesis import strategies as st

from rprsym.cli.main import main
from rprsym.distance.robust import certify_robust
from rprsym.model.tolerance import Tolerance
from rprsym.proofs import checker

L = PAPER_ROBOT.length_scale
CENTER = (41.6655, 24.8045, 44.1449)  # Example 1's optimum (to 4 decimals): d = 7.0569
LENGTHS = ("a2x", "a3x", "a3y", "d1", "d2", "d3")


@pytest.fixture(scope="module")
def split():
    # +-1e-2 L at half-width 5: the whole box of robots needs 4440 sub-boxes, each half 4306-4308, so a
    # budget of 4375 makes the search halve it once
    c = certify_robust(PAPER_ROBOT, CENTER, [5.0] * 3, Tolerance.uniform(1e-2 * L), max_splits=2, max_subboxes=4375, proof=True)
    assert c.status == "certified"
    return c.proof


def verdict(proof):
    return checker.check_proof(proof)


def test_a_fresh_robust_proof_verifies_with_its_split(split):
    v = verdict(split)
    assert (v.status, v.kind, v.reason) == ("verified", "robust free box", None)
    assert split["evidence"]["tree"] == "SCC" and v.pieces > 1000 and "2 boxes of robots" in v.claim


def _decimal_raised(text, factor):
    return str(Decimal(text) * Decimal(factor))


@settings(max_examples=6)
@given(st.sampled_from(LENGTHS))
def test_a_tolerance_claimed_a_hair_wider_is_rejected(split, field):
    tampered = copy.deepcopy(split)
    tampered["claim"]["tolerance"][field] = _decimal_raised(split["claim"]["tolerance"][field], "1.000000001")
    v = verdict(tampered)
    assert v.status == "rejected" and "root box" in v.reason


def test_a_box_claimed_a_hair_larger_is_rejected(split):
    tampered = copy.deepcopy(split)
    tampered["claim"]["half_widths"] = [(float.fromhex(h) * (1 + 1e-9)).hex() for h in split["claim"]["half_widths"]]
    assert verdict(tampered).status == "rejected"


@pytest.mark.parametrize("child", [1, 2])
def test_halves_that_no_longer_cover_their_parent_are_rejected(split, child):
    tampered = copy.deepcopy(split)
    node = tampered["evidence"]["nodes"][child]
    parent = split["evidence"]["nodes"][0]
    i = next(k for k in range(6) if node["widths"][k] != parent["widths"][k])  # the halved length
    node["widths"][i] = (float.fromhex(node["widths"][i]) * (1 - 1e-9)).hex()
    v = verdict(tampered)
    assert v.status == "rejected" and "do not cover" in v.reason


@pytest.mark.parametrize("how", ["leaf dropped", "cover cell dropped", "split collapsed", "token"])
def test_a_cut_tree_or_cover_is_rejected(split, how):
    tampered = copy.deepcopy(split)
    e = tampered["evidence"]
    if how == "leaf dropped":
        e["tree"], e["nodes"], e["covers"] = "SC", e["nodes"][:2], e["covers"][:1]
    elif how == "cover cell dropped":
        e["covers"][1]["cells"] = e["covers"][1]["cells"][:-1]
    elif how == "split collapsed":  # the root proved with a half's cover: the search could not
        e["tree"], e["nodes"], e["covers"] = "C", e["nodes"][:1], e["covers"][:1]
    else:
        e["tree"] = "SCX"
    assert outcome(tampered) == ("refused" if how == "token" else "rejected"), how


@settings(max_examples=6)
@given(st.sampled_from(LENGTHS), st.sampled_from([-1, 1]))
def test_a_moved_drawing_is_rejected(split, field, sign):
    tampered = copy.deepcopy(split)
    tampered["claim"]["geometry"][field] = _decimal_raised(split["claim"]["geometry"][field], f"{1 + sign * 1e-6!r}")
    assert verdict(tampered).status == "rejected"


@pytest.fixture(scope="module")
def tight():
    # Example 1's cube near the robust limit at +-1e-3 L: d = 7.0569, first-order margin 0.0345, the
    # robust lower bound 7.018 (the cube 1.1 margins inside d; the form in the kernels' geometry, which
    # counted B3's share of the tolerance twice, reached 6.979, 2.25 margins)
    c = certify_robust(PAPER_ROBOT, CENTER, [7.0155] * 3, Tolerance.uniform(1e-3 * L), refute=False, max_subboxes=30000, proof=True)
    assert c.status == "certified"
    return c.proof


def test_a_cube_within_1_2_first_order_margins_of_d_is_certified_robustly_and_verifies(tight):
    assert verdict(tight).status == "verified"


@pytest.mark.parametrize("factor", ["1.5", "3"])
def test_a_tight_proof_claimed_for_a_wider_tolerance_is_rejected_by_its_leaves(tight, factor):
    # the claim and its box of robots widened together: the structure holds, so only the leaves' forms in
    # the lengths (which take each length's width) can reject it
    tampered = copy.deepcopy(tight)
    tampered["claim"]["tolerance"] = {f: _decimal_raised(w, factor) for f, w in tight["claim"]["tolerance"].items()}
    node = tampered["evidence"]["nodes"][0]
    node["widths"] = [(float.fromhex(w) * float(factor) * (1 + 1e-12)).hex() for w in node["widths"]]
    v = verdict(tampered)
    assert v.status == "rejected" and "root box" not in v.reason


def test_the_cli_writes_and_checks_a_robust_proof(tmp_path, capsys):
    path = tmp_path / "robust.json.gz"
    assert main(["certify", *map(str, CENTER), "--half-widths", "3", "3", "3", "--geometry-tolerance", str(1e-3 * L),
                 "--proof", str(path)]) == 0
    assert main(["check", str(path)]) == 0
    assert "robust free box" in capsys.readouterr().out


def test_a_proof_about_the_drawing_alone_is_rejected_when_a_tolerance_is_expected():
    """A free box's proof is about the drawing: given the built robots a reviewer expects (a geometry
    file's [tolerance] table), it is not their claim; with a tolerance of 0 it is."""
    from rprsym.distance.certificates import certify_box

    proof = certify_box(PAPER_ROBOT, (20, 20, 20), (1, 1, 1), proof=True).proof
    m = PAPER_ROBOT.manipulator
    assert checker.check_proof(proof, geometry=m, tolerance=Tolerance.uniform(0.0)).status == "verified"
    v = checker.check_proof(proof, geometry=m, tolerance=Tolerance.uniform(1e-3))
    assert v.status == "rejected" and "drawing alone" in v.reason
