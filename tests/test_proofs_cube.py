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
from conftest import PAPER_ROBOT, outcome
from hypothesis import given, settings
from hypothesis import strategies as st

from rprsym.cli.main import main
from rprsym.core.errors import InvalidProofError
from rprsym.cubes.optimum import largest_cube
from rprsym.proofs import checker, reader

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
    assert outcome(tampered) == ("refused" if cover["cells"][k] == "" else "rejected")


def test_an_unreachable_cover_with_a_singular_free_leaf_is_rejected(cube):
    """An S leaf proves no singular configuration, not no configuration: not a reason for U."""
    tampered = copy.deepcopy(cube)
    cover = tampered["evidence"]["unreachable"][0]
    cover["cells"][0] = "S"
    with pytest.raises(InvalidProofError, match=r"unreachable\[0\]\.cells\[0\]: unknown token 'S'"):
        verdict(tampered)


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
    assert reader.read_file(path)["claim"]["kind"] == "largest cube"
    assert main(["check", str(path)]) == 0
    assert "verified: the largest singularity-free cube inside the range" in capsys.readouterr().out
    assert main(["box", "8", "10", "8", "--proof", str(path)]) == 2


# --- first-order leaves (K): contacts followed over a box of centers ----------------------------

RIDGE_RANGE = [(41.0, 43.0), (24.0, 26.0), (43.0, 45.0)]  # around Example 1's largest cube: its ridges need K leaves


@pytest.fixture(scope="module")
def ridge():
    return largest_cube(PAPER_ROBOT, bounds=RIDGE_RANGE, tolerance=0.01, proof=True).proof


def k_leaf(proof, pick, rows=None):
    """A K leaf's entry (an index into first_order), among those with `rows` contact rows if given."""
    entries = proof["evidence"]["first_order"]
    spots = [k for k, e in enumerate(entries) if rows is None or len(e) == rows]
    return spots[pick % len(spots)]


def test_the_ridge_proof_verifies_with_first_order_leaves(ridge):
    v = verdict(ridge)
    assert v.status == "verified", v
    tree, entries = ridge["evidence"]["tree"], ridge["evidence"]["first_order"]
    assert tree.count("K") == len(entries) > 0
    assert any(len(e) > 1 for e in entries)  # contacts weighed together


def tamper_row(proof, leaf, row, field, value):
    tampered = copy.deepcopy(proof)
    tampered["evidence"]["first_order"][leaf][row][field] = value
    return tampered


@settings(max_examples=4)
@given(st.integers(0, 10**6), st.sampled_from(["rad", "mid", "inverse", "signs", "offsets", "weight"]))
def test_a_contact_row_tampered_is_rejected(ridge, pick, field):
    """A row's box U shrunk 1000x (K leaves it), moved by 3 radii in t (off the zeros it held), its
    matrix Y doubled (I - Y J is no contraction), its signs flipped (the follow line turns away from
    the contact), an offset set on a signed axis, or its weight 0."""
    leaf = k_leaf(ridge, pick)
    row = ridge["evidence"]["first_order"][leaf][0]
    numbers = {k: [float.fromhex(x) for x in row[k]] for k in ("rad", "mid", "inverse")}
    value = {"rad": [(x * 1e-3).hex() for x in numbers["rad"]],
             "mid": [x.hex() for x in numbers["mid"][:3]] + [(numbers["mid"][3] + 3 * numbers["rad"][3]).hex()],
             "inverse": [(2 * x).hex() for x in numbers["inverse"]],
             "signs": [-s for s in row["signs"]],
             "offsets": [(1.0).hex() if s else x for s, x in zip(row["signs"], row["offsets"])],
             "weight": (0.0).hex()}[field]
    assert outcome(tamper_row(ridge, leaf, 0, field, value)) == ("refused" if field == "weight" else "rejected")


@settings(max_examples=4)
@given(st.integers(0, 10**6))
def test_a_contact_left_out_of_a_combination_is_rejected(ridge, pick):
    """A two-contact leaf's rows are weighed together because neither alone bounds the box by upper."""
    leaf = k_leaf(ridge, pick, rows=2)
    for drop in (0, 1):
        tampered = copy.deepcopy(ridge)
        del tampered["evidence"]["first_order"][leaf][drop]
        assert verdict(tampered).status == "rejected"


@settings(max_examples=4)
@given(st.integers(0, 10**6))
def test_contact_rows_moved_to_another_leaf_are_rejected(ridge, pick):
    """Leaf k's rows given to the K leaf whose box lies farthest from its own: G(m; c) is not small there."""
    entries = ridge["evidence"]["first_order"]
    k = pick % len(entries)
    own = float.fromhex(entries[k][0]["mid"][0])
    j = max(range(len(entries)), key=lambda i: abs(float.fromhex(entries[i][0]["mid"][0]) - own))
    tampered = copy.deepcopy(ridge)
    tampered["evidence"]["first_order"][k] = copy.deepcopy(entries[j])
    assert verdict(tampered).status == "rejected"


def test_a_missing_or_extra_first_order_entry_is_rejected(ridge):
    for entries in (ridge["evidence"]["first_order"][:-1], ridge["evidence"]["first_order"] + ridge["evidence"]["first_order"][:1]):
        tampered = copy.deepcopy(ridge)
        tampered["evidence"]["first_order"] = copy.deepcopy(entries)
        assert verdict(tampered).status == "rejected"


def test_the_ridge_claim_a_hair_past_its_tightest_bound_is_rejected(ridge):
    """The tightest bound the evidence proves, K leaves included: 1e-9 below it is rejected, above verified."""
    tightest = verdict(ridge).tightest
    assert tightest <= float.fromhex(ridge["claim"]["upper"])
    for factor, status in ((1 - 1e-9, "rejected"), (1 + 1e-9, "verified")):
        tampered = copy.deepcopy(ridge)
        tampered["claim"]["upper"] = (tightest * factor).hex()
        assert verdict(tampered).status == status, factor
