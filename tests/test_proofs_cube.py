"""The largest cube's proof ("largest cube"): the branch and bound's tree, checked independently.

The fixture's range is small and partly unreachable, and with `inside`, so its tree holds every
kind of node: splits (8), children outside the range (O), leaves bounded by a verified singular
point (W), by an unreachable center (U) and by the range's faces (F).  Tampering draws its target
with hypothesis: a claim a hair (1e-9 relative) past what is proved, a leaf removed, a leaf given
another reason, a witness swapped or moved, a depth's half-width shrunk, the range grown, an
unreachable leaf's cover cut, the geometry changed.
"""

import copy
import re

import pytest
from conftest import PAPER_ROBOT
from hypothesis import given, settings
from hypothesis import strategies as st

from rprsym.cli.main import main
from rprsym.cubes.optimum import largest_cube
from rprsym.proofs import checker
from rprsym.proofs import format as proof_format

RANGE = [(3.0, 13.0), (8.0, 12.0), (3.0, 13.0)]  # not a cube (O nodes), partly unreachable (U)


@pytest.fixture(scope="module")
def optimum():
    return largest_cube(PAPER_ROBOT, bounds=RANGE, inside=True, tolerance=0.2, proof=True)


@pytest.fixture(scope="module")
def cube(optimum):
    return optimum.proof


def verdict(proof):
    return checker.check_proof(proof)


def raised(text, factor):
    return (float.fromhex(text) * factor).hex()


def test_the_fresh_proof_verifies_and_states_the_result(optimum, cube):
    assert optimum.status == "certified"
    v = verdict(cube)
    assert (v.status, v.kind, v.reason) == ("verified", "largest cube", None), v
    claim = cube["claim"]
    assert float.fromhex(claim["lower"]) == optimum.lower_bound and float.fromhex(claim["upper"]) == optimum.upper_bound
    assert [float.fromhex(x) for x in claim["center"]] == list(optimum.center) and claim["inside"] is True
    tree = cube["evidence"]["tree"]
    assert all(tree.count(t) for t in "8OWUF"), tree  # the fixture exercises every kind of node
    assert len(tree) == optimum.center_boxes + tree.count("O")  # every box examined is a node of the tree


def test_the_proof_does_not_change_the_search(optimum):
    plain = largest_cube(PAPER_ROBOT, bounds=RANGE, inside=True, tolerance=0.2)
    assert plain == optimum and plain.proof is None


def test_a_claim_a_hair_past_the_proof_is_rejected(cube):
    """The lower bound raised by 1e-9 (relative); the upper bound lowered to 1e-9 below the
    tightest the evidence proves (the search's claim is weaker by the witnesses' slack, ~1e-7 L)."""
    tampered = copy.deepcopy(cube)
    tampered["claim"]["lower"] = raised(cube["claim"]["lower"], 1 + 1e-9)
    assert verdict(tampered).status == "rejected"
    tightest = verdict(cube).tightest
    assert tightest <= float.fromhex(cube["claim"]["upper"])
    for factor, status in ((1 - 1e-9, "rejected"), (1 + 1e-9, "verified")):
        tampered["claim"] = dict(cube["claim"], upper=(tightest * factor).hex())
        assert verdict(tampered).status == status, factor


@pytest.mark.parametrize("axis, end", [(0, 0), (0, 1), (2, 0), (2, 1)])
def test_a_range_grown_past_the_root_is_rejected(cube, axis, end):
    """rho1 and rho3 span the root cube's side (rho2's range is shorter: grown a hair, it may still
    be covered, and the proof then rightly stands)."""
    tampered = copy.deepcopy(cube)
    tampered["claim"]["bounds"][axis][end] = raised(cube["claim"]["bounds"][axis][end], 1 + (1e-9 if end else -1e-9))
    assert verdict(tampered).status == "rejected"


def leaves(tree, kinds="OWUF"):
    return [m.start() for m in re.finditer(f"[{kinds}]", tree)]


@settings(max_examples=6)
@given(st.integers(0, 10**6))
def test_a_leaf_removed_is_rejected(cube, pick):
    tree = cube["evidence"]["tree"]
    at = leaves(tree)[pick % len(leaves(tree))]
    tampered = copy.deepcopy(cube)
    tampered["evidence"]["tree"] = tree[:at] + tree[at + 1:]
    assert verdict(tampered).status == "rejected"


@settings(max_examples=6)
@given(st.integers(0, 10**6), st.sampled_from("OWUF"))
def test_a_leaf_given_another_reason_is_rejected(cube, pick, reason):
    """A W, U or F leaf relabelled: its new reason does not hold (an O leaf's box meets the range,
    F's faces are farther than upper, U's center has a mode or the covers run out of step)."""
    tree = cube["evidence"]["tree"]
    spots = [at for at in leaves(tree, "WUF") if tree[at] != reason]
    at = spots[pick % len(spots)]
    tampered = copy.deepcopy(cube)
    tampered["evidence"]["tree"] = tree[:at] + reason + tree[at + 1:]
    assert verdict(tampered).status == "rejected"


@settings(max_examples=6)
@given(st.integers(0, 10**6))
def test_a_witness_swapped_for_a_far_one_is_rejected(cube, pick):
    """Leaf k's witness replaced by the segment farthest from its own (in rho1): too far to bound it."""
    e = cube["evidence"]
    k = pick % len(e["witnesses"])
    own = float.fromhex(e["segments"][e["witnesses"][k]][0][0])
    j = max(range(len(e["segments"])), key=lambda i: abs(float.fromhex(e["segments"][i][0][0]) - own))
    tampered = copy.deepcopy(cube)
    tampered["evidence"]["witnesses"][k] = j
    assert verdict(tampered).status == "rejected"


@settings(max_examples=6)
@given(st.integers(0, 10**6), st.integers(1, 2), st.floats(1e-5, 1e-3), st.sampled_from([-1, 1]))
def test_a_moved_witness_is_rejected(cube, pick, axis, step, sign):
    """A segment (2e-7 rad across S = 0) moved by 1e-5 to 1e-3 rad in one angle: S takes one
    sign at both ends."""
    tampered = copy.deepcopy(cube)
    seg = tampered["evidence"]["segments"][pick % len(cube["evidence"]["segments"])]
    for end in seg:
        end[axis] = (float.fromhex(end[axis]) + sign * step).hex()
    assert verdict(tampered).status == "rejected"


@settings(max_examples=6)
@given(st.integers(0, 10**6))
def test_a_depth_half_width_shrunk_is_rejected(cube, pick):
    tampered = copy.deepcopy(cube)
    radii = tampered["evidence"]["radii"]
    k = pick % len(radii)
    radii[k] = raised(radii[k], 1 - 1e-9)
    assert verdict(tampered).status == "rejected"


@settings(max_examples=6)
@given(st.integers(0, 10**6), st.integers(0, 10**6))
def test_an_unreachable_cover_cut_is_rejected(cube, pick, cell):
    tampered = copy.deepcopy(cube)
    cover = tampered["evidence"]["unreachable"][pick % len(cube["evidence"]["unreachable"])]
    k = cell % len(cover["cells"])
    cover["cells"][k] = cover["cells"][k][:-1]
    assert verdict(tampered).status == "rejected"


def test_an_unreachable_cover_with_a_singular_free_leaf_is_rejected(cube):
    """An S leaf proves no singular configuration, not no configuration: not a reason for U."""
    tampered = copy.deepcopy(cube)
    cover = tampered["evidence"]["unreachable"][0]
    cover["cells"][0] = "S"
    assert "not one of L" in verdict(tampered).reason


@pytest.mark.parametrize("field", ["a2x", "d1", "d3"])
def test_another_geometry_is_rejected(cube, field):
    tampered = copy.deepcopy(cube)
    tampered["claim"]["geometry"][field] = repr(float(cube["claim"]["geometry"][field]) * (1 + 1e-6))
    assert verdict(tampered).status == "rejected"


def test_the_cli_writes_the_proof_and_refuses_it_for_a_local_optimizer(tmp_path, capsys):
    path = tmp_path / "cube.json.gz"
    args = ["box", "8", "10", "8", "--optimizer", "global", "--range", "3", "13", "8", "12", "3", "13", "--inside",
            "--tolerance", "0.2"]
    assert main(args + ["--proof", str(path)]) == 0
    assert "proof" in capsys.readouterr().out
    assert proof_format.read(path)["claim"]["kind"] == "largest cube"
    assert main(["check", str(path)]) == 0
    assert "verified: the largest singularity-free cube inside the range" in capsys.readouterr().out
    assert main(["box", "8", "10", "8", "--proof", str(path)]) == 2
