"""Proof files and the independent checker: fresh proofs verify, tampered ones are rejected.

Each proof kind is made by the search code (certify_box, exact_distance) and verified by
rprsym.proofs.checker, which shares no code with it.  Tampering draws its target with hypothesis:
a claim a hair (1e-9 relative) past what is proved, a split of the cover collapsed into one leaf
(what the search could not prove), the cover's ranges shrunk, the witness moved, the geometry
changed in its last digits.  A tampered proof that is still a valid proof (for example a free-box
cover whose leaves all still verify for a robot 1 ulp away) is rightly accepted; the tampering
here is of the kinds that break the argument.
"""

import copy
import json
import re

import numpy as np
import pytest
from conftest import PAPER_ROBOT, outcome
from hypothesis import given, settings
from hypothesis import strategies as st

import rprsym
from rprsym.cli.main import main
from rprsym.core import proof_files
from rprsym.core.errors import InvalidProofError
from rprsym.distance.certificates import certify_box
from rprsym.distance.exact import exact_distance
from rprsym.proofs import checker

CENTER = (41.6655, 24.8045, 44.1449)  # Example 1's optimum (to 4 decimals): d = 7.0569


@pytest.fixture(scope="module")
def free():
    return certify_box(PAPER_ROBOT, CENTER, [6.0] * 3, proof=True).proof


@pytest.fixture(scope="module")
def singular():
    return certify_box(PAPER_ROBOT, CENTER, [7.2] * 3, proof=True).proof


@pytest.fixture(scope="module")
def dist():
    return exact_distance(PAPER_ROBOT, (17.0, 16.2, 16.6), weights=(1.0, 2.0, 0.5), proof=True).proof


def verdict(proof):
    return checker.check_proof(proof)


def test_fresh_proofs_verify(free, singular, dist):
    for proof, kind in ((free, "free box"), (singular, "singular point in box"), (dist, "distance")):
        v = verdict(proof)
        assert (v.status, v.kind, v.reason) == ("verified", kind, None), v
        assert v.pieces >= 1
    assert verdict(free).pieces > 1000  # the cover's leaves, each verified


def test_a_distance_on_the_surface_is_proved_by_its_witness_alone():
    d = exact_distance(PAPER_ROBOT, (17.0, 15.922556349500393, 6.285144863297130), proof=True)  # a cusp of the slice 17
    assert d.status == "certified" and d.lower == 0.0
    assert verdict(d.proof).status == "verified" and "free_box" not in d.proof["evidence"]


def raised(text, factor):
    return (float.fromhex(text) * factor).hex()


def test_a_claim_a_hair_past_the_proof_is_rejected(free, dist):
    bigger = copy.deepcopy(free)
    bigger["claim"]["half_widths"] = [raised(h, 1 + 1e-9) for h in free["claim"]["half_widths"]]
    assert verdict(bigger).status == "rejected"
    for key, factor in (("lower", 1 + 1e-9), ("upper", 1 - 1e-9)):
        tampered = copy.deepcopy(dist)
        tampered["claim"][key] = raised(dist["claim"][key], factor)
        assert verdict(tampered).status == "rejected", key


def split_nodes(tokens):
    """Positions of split tokens whose two children are leaves (collapsible into one leaf)."""
    return [m.start() for m in re.finditer(r"[RTA][LS][LS]", tokens)]


@settings(max_examples=12)
@given(st.integers(0, 10**6), st.sampled_from("LS"))
def test_a_collapsed_split_is_rejected(free, pick, reason):
    """A split the search needed, replaced by one leaf of the parent box (with either reason): the
    search could prove neither reason on the parent, so the checker must not either."""
    cells = [(k, p) for k, t in enumerate(free["evidence"]["cells"]) for p in split_nodes(t)]
    k, at = cells[pick % len(cells)]
    tampered = copy.deepcopy(free)
    t = tampered["evidence"]["cells"][k]
    tampered["evidence"]["cells"][k] = t[:at] + reason + t[at + 3:]
    v = verdict(tampered)
    assert v.status == "rejected" and f"cell {k}" in v.reason


@settings(max_examples=12)
@given(st.integers(0, 10**6), st.sampled_from(["drop", "add"]))
def test_a_cell_with_a_leaf_removed_or_added_is_rejected(free, pick, how):
    cells = free["evidence"]["cells"]
    k = pick % len(cells)
    tampered = copy.deepcopy(free)
    tampered["evidence"]["cells"][k] = cells[k][:-1] if how == "drop" else cells[k] + "S"
    assert outcome(tampered) == ("refused" if tampered["evidence"]["cells"][k] == "" else "rejected")


@pytest.mark.parametrize("where", ["rho1 low", "rho1 high", "first edge", "last edge", "cells"])
def test_a_cover_shrunk_is_rejected(free, where):
    tampered = copy.deepcopy(free)
    e = tampered["evidence"]
    if where == "rho1 low":
        e["rho1"][0] = raised(e["rho1"][0], 1 + 1e-9)
    elif where == "rho1 high":
        e["rho1"][1] = raised(e["rho1"][1], 1 - 1e-9)
    elif where == "first edge":
        e["edges"][0] = raised(e["edges"][0], 1 - 1e-9)
    elif where == "last edge":
        e["edges"][-1] = raised(e["edges"][-1], 1 - 1e-9)
    else:
        e["cells"] = e["cells"][:-1]
    assert verdict(tampered).status == "rejected"


@settings(max_examples=8)
@given(st.sampled_from(["singular", "dist"]), st.integers(0, 1), st.integers(1, 2), st.floats(1e-6, 1e-2))
def test_a_moved_witness_is_rejected(request, which, end, axis, step):
    """The segment's ends both on one side of S = 0 (one end moved onto the other's side)."""
    proof = request.getfixturevalue(which)
    tampered = copy.deepcopy(proof)
    seg = tampered["evidence"]["segment"]
    seg[end] = list(seg[1 - end])
    seg[end][axis] = raised(seg[end][axis], 1 + step)
    assert verdict(tampered).status == "rejected"


@settings(max_examples=8)
@given(st.sampled_from(["singular", "dist"]), st.sampled_from(proof_files.GEOMETRY_FIELDS[:1] + proof_files.GEOMETRY_FIELDS[3:]),
       st.sampled_from([-1, 1]))
def test_a_witness_of_another_geometry_is_rejected(request, which, field, sign):
    """The geometry changed by 1e-6 relative moves the zero of S far off the witness's segment
    (2e-8 rad long): the signs at its ends agree.  A change in the last digits moves it by less than
    the segment and the bound's own slack, and the proof, still valid for that robot, is accepted."""
    tampered = copy.deepcopy(request.getfixturevalue(which))
    value = float(tampered["claim"]["geometry"][field])
    tampered["claim"]["geometry"][field] = repr(value * (1 + sign * 1e-6))
    assert verdict(tampered).status == "rejected"


def test_the_geometry_is_the_floats_computed_with_as_exact_decimals(free):
    g = free["claim"]["geometry"]
    assert float(g["d2"]) == 16.54 and g["d2"].startswith("16.539999999999999")  # the float, not the decimal 16.54


def test_files_round_trip_and_the_cli_verifies_and_rejects(tmp_path, free, singular, capsys):
    good = proof_files.write(tmp_path / "free.json.gz", free)
    proof_files.write(tmp_path / "singular.json", singular)
    assert rprsym.check(good).status == "verified"
    assert main(["check", str(good), str(tmp_path / "singular.json"), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert [r["status"] for r in out] == ["verified", "verified"]
    bad = copy.deepcopy(free)
    bad["claim"]["center"][0] = raised(bad["claim"]["center"][0], 1 + 1e-6)
    proof_files.write(tmp_path / "bad.json", bad)
    assert main(["check", str(tmp_path / "bad.json")]) == 1
    assert "rejected:" in capsys.readouterr().out


@pytest.mark.parametrize("content", [b"", b"{}", b"[1]", b'{"format": "rprsym-proof/1"}', b"\x1f\x8bnot gzip"])
def test_a_file_that_is_not_a_proof_exits_2(tmp_path, capsys, content):
    path = tmp_path / "x.json"
    path.write_bytes(content)
    assert main(["check", str(path)]) == 2
    err = capsys.readouterr().err
    assert err.startswith("rprsym: error:") and len(err.strip().splitlines()) == 1
    with pytest.raises(InvalidProofError):
        rprsym.check(path)


def test_unknown_kind_and_bad_geometry_are_not_proofs(free):
    p = copy.deepcopy(free)
    p["claim"]["kind"] = "teapot"
    with pytest.raises(InvalidProofError, match="unknown proof kind"):
        verdict(p)
    p = copy.deepcopy(free)
    p["claim"]["geometry"]["d1"] = "seventeen"
    with pytest.raises(InvalidProofError, match="claim.geometry.d1: 'seventeen' is not a plain decimal"):
        verdict(p)


def test_cli_writes_proofs_and_says_when_there_is_none(tmp_path, capsys):
    path = tmp_path / "d.json"
    assert main(["distance", "17", "16.2", "16.6", "--proof", str(path), "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["proof"] == str(path)
    assert main(["check", str(path)]) == 0
    capsys.readouterr()
    assert main(["certify", "41.6655", "24.8045", "44.1449", "--half-widths", "7", "7", "7", "--max-subboxes", "10",
                 "--proof", str(tmp_path / "u.json")]) == 0
    assert "none written: the status is undecided" in capsys.readouterr().out and not (tmp_path / "u.json").exists()
    assert main(["distance", "17", "16.2", "16.6", "--method", "sampled", "--proof", str(path)]) == 2
    assert main(["certify", "17", "16", "16", "--half-widths", "1", "1", "1", "--proof", str(tmp_path / "p.txt")]) == 2


def test_checking_is_faster_than_searching(free):
    """Not a timing assertion of the machine: the checker examines only the cover's leaves, the
    search every node (about twice as many) and its refutation attempts."""
    v = verdict(free)
    nodes = sum(len(t) for t in free["evidence"]["cells"])
    assert v.pieces < nodes and np.isfinite(v.seconds)


# --- KKT aggregates: an edge contact's distance ---------------------------------------------------

EDGE_CENTER = (20.26966861807677, 40.8953676704966, 31.24383660747275)  # d = 2.96986, an edge contact (rho2, rho3)


@pytest.fixture(scope="module")
def edge():
    d = exact_distance(PAPER_ROBOT, EDGE_CENTER, proof=True)
    assert d.status == "certified" and d.contact == "edge"
    return d.proof


def test_an_edge_contacts_distance_is_proved_with_aggregate_leaves(edge):
    v = verdict(edge)
    assert (v.status, v.reason) == ("verified", None)
    aggregates = edge["evidence"]["free_box"]["aggregates"]
    assert len(aggregates) >= 1 and sum(t.count("F") for t in edge["evidence"]["free_box"]["cells"]) > 100


def tampered_aggregate(proof, change):
    out = copy.deepcopy(proof)
    change(out["evidence"]["free_box"])
    return verdict(out)


@pytest.mark.parametrize("how", ["no aggregates", "a side flipped", "a weight negative", "weights zero", "mu 1% off", "ints as floats"])
def test_a_tampered_aggregate_is_rejected(edge, how):
    def change(evidence):
        a = evidence["aggregates"][0]
        if how == "no aggregates":
            del evidence["aggregates"]
        elif how == "a side flipped":
            k = next(i for i, w in enumerate(a["weights"]) if float.fromhex(w) > 0)
            a["sides"][k] *= -1
        elif how == "a weight negative":
            k = next(i for i, w in enumerate(a["weights"]) if float.fromhex(w) > 0)
            a["weights"][k] = (-float.fromhex(a["weights"][k])).hex()
        elif how == "weights zero":
            a["weights"] = [(0.0).hex()] * 3
        elif how == "mu 1% off":
            a["mu"] = raised(a["mu"], 1.01)
        else:
            a["sides"] = [float(s) for s in a["sides"]]
    if how in ("a weight negative", "ints as floats"):  # not as the format declares them: not a proof
        with pytest.raises(InvalidProofError, match=r"aggregates\[0\]\.(weights|sides)\[\d\]"):
            tampered_aggregate(edge, change)
        return
    v = tampered_aggregate(edge, change)
    assert v.status == "rejected", how
    assert "(F)" in v.reason or "aggregate" in v.reason


def test_a_kkt_claim_a_hair_past_the_proof_is_rejected(edge):
    """The free box grown by 1e-9 L past the contact on the legs the aggregate holds outside: the
    contact is then inside it, and a K leaf (or another) must fail."""
    tampered = copy.deepcopy(edge)
    past = (float.fromhex(edge["claim"]["upper"]) + 1e-9 * PAPER_ROBOT.length_scale).hex()
    tampered["evidence"]["half_widths"] = edge["evidence"]["half_widths"][:1] + [past] * 2
    assert verdict(tampered).status == "rejected"


@settings(max_examples=8)
@given(st.integers(0, 10**6))
def test_a_split_collapsed_into_an_aggregate_leaf_is_rejected(edge, pick):
    cells = [(k, p) for k, t in enumerate(edge["evidence"]["free_box"]["cells"]) for p in split_nodes(t) if "F" in t]
    k, at = cells[pick % len(cells)]
    tampered = copy.deepcopy(edge)
    t = tampered["evidence"]["free_box"]["cells"][k]
    tampered["evidence"]["free_box"]["cells"][k] = t[:at] + "F" + t[at + 3:]
    v = verdict(tampered)
    assert v.status == "rejected" and f"cell {k}" in v.reason
