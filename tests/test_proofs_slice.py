"""A slice's completeness proof ("slice complete"): the torus cover checked by rprsym.proofs.slices,
which shares no code with the tracer or rprsym.singular.completeness.

Tampering draws its target with hypothesis: a split collapsed into one excluded cell, a strand
relabelled excluded (S vanishes there), a leaf or a strand entry dropped, a witness moved off its
arc, the witness distance claimed tighter than the witnesses are, the geometry changed.
"""

import copy
import re

import pytest
from conftest import PAPER_ROBOT
from hypothesis import given, settings
from hypothesis import strategies as st

from rprsym.cli.main import main
from rprsym.proofs import checker
from rprsym.singular.evidence import slice_proof
from rprsym.singular.tracer import trace_slice


@pytest.fixture(scope="module")
def traced():
    return trace_slice(PAPER_ROBOT, 17.0)


@pytest.fixture(scope="module")
def proof(traced):
    return slice_proof(PAPER_ROBOT, traced)


def verdict(p):
    return checker.check_proof(p)


def test_the_fresh_proof_verifies_with_one_arc_per_strand_cell(traced, proof):
    assert traced.status == "complete"
    v = verdict(proof)
    assert (v.status, v.kind) == ("verified", "slice complete"), v
    strands = sum(c.reason == "strand" for c in traced.completeness.cells)
    assert f"one of {strands} arcs" in v.claim and v.pieces == len(traced.completeness.cells)


def test_an_undecided_slice_has_no_proof(traced):
    import dataclasses
    undecided = dataclasses.replace(traced, completeness=dataclasses.replace(traced.completeness, status="undecided"))
    assert slice_proof(PAPER_ROBOT, undecided) is None


@settings(max_examples=8)
@given(st.integers(0, 10**6))
def test_a_collapsed_split_is_rejected(proof, pick):
    """A split whose halves hold a strand, replaced by one excluded cell: S vanishes on it."""
    tree = proof["evidence"]["tree"]
    spots = [m.start() for m in re.finditer(r"[TA](?=S[ES]|ES)", tree)]
    at = spots[pick % len(spots)]
    strands_before = tree[:at].count("S")
    tampered = copy.deepcopy(proof)
    tampered["evidence"]["tree"] = tree[:at] + "E" + tree[at + 3:]
    removed = tree[at + 1:at + 3].count("S")
    del tampered["evidence"]["strands"][strands_before:strands_before + removed]
    assert "may vanish" in verdict(tampered).reason


@settings(max_examples=8)
@given(st.integers(0, 10**6))
def test_a_strand_called_excluded_is_rejected(proof, pick):
    tree = proof["evidence"]["tree"]
    spots = [m.start() for m in re.finditer("S", tree)]
    k = pick % len(spots)
    tampered = copy.deepcopy(proof)
    tampered["evidence"]["tree"] = tree[:spots[k]] + "E" + tree[spots[k] + 1:]
    del tampered["evidence"]["strands"][k]
    assert "may vanish" in verdict(tampered).reason


@settings(max_examples=6)
@given(st.integers(0, 10**6), st.sampled_from(["leaf", "strand entry"]))
def test_a_dropped_leaf_or_strand_entry_is_rejected(proof, pick, what):
    tampered = copy.deepcopy(proof)
    if what == "leaf":
        tree = proof["evidence"]["tree"]
        spots = [m.start() for m in re.finditer("[ES]", tree)]
        at = spots[pick % len(spots)]
        tampered["evidence"]["tree"] = tree[:at] + tree[at + 1:]
    else:
        del tampered["evidence"]["strands"][pick % len(proof["evidence"]["strands"])]
    assert verdict(tampered).status == "rejected"


@settings(max_examples=8)
@given(st.integers(0, 10**6), st.sampled_from([-1, 1]))
def test_a_witness_moved_off_its_arc_is_rejected(proof, pick, sign):
    """Moved 1e-5 rad along the monotone axis (100 times the witness distance): S has one sign at
    both ends of the witness's segment."""
    tampered = copy.deepcopy(proof)
    entry = tampered["evidence"]["strands"][pick % len(proof["evidence"]["strands"])]
    j = 2 if entry[0] == "alpha" else 1
    entry[j] = (float.fromhex(entry[j]) + sign * 1e-5).hex()
    assert "not one arc through its witness" in verdict(tampered).reason


def test_a_witness_distance_tighter_than_the_witnesses_is_rejected(proof):
    tampered = copy.deepcopy(proof)
    tampered["claim"]["witness_distance"] = (1e-15).hex()
    assert verdict(tampered).status == "rejected"


@pytest.mark.parametrize("field", ["a3y", "d2"])
def test_another_geometry_is_rejected(proof, field):
    tampered = copy.deepcopy(proof)
    g = tampered["claim"]["geometry"]
    g[field] = repr(float(g[field]) * (1 + 1e-6))
    assert verdict(tampered).status == "rejected"


def test_the_cli_writes_the_slice_proof(tmp_path, capsys):
    path = tmp_path / "slice.json"
    assert main(["slice", "17", "--proof", str(path)]) == 0
    assert f"proof: {path}" in capsys.readouterr().out
    assert main(["check", str(path), "--json"]) == 0
