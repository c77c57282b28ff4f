"""The checker attacked as a skeptical reviewer would: forged files rebuilt from real proofs.

Each attack is one that an earlier checker verified or crashed on (issue 32): leaves that were never
tested (a cell written as a list, or as a string of several leaves), a distance at a center with a
negative leg length, a largest cube whose lower bound sits at a center with no assembly mode, and the
reliability cases (inf, 2000-bit numbers, wrong types, deep nesting, a gzip bomb, a decimal with a
huge exponent).  Every one must now be rejected (exit 1) or refused as not a proof (exit 2), with one
line naming the field, never verified, never a traceback or a hang; and the verdict must name the
robot and the claim's numbers exactly.
"""

import copy
import gzip
import itertools
import json

import pytest
from conftest import PAPER_ROBOT, outcome
from proof_samples import sample

import rprsym
from rprsym import Manipulator
from rprsym.cli.main import main
from rprsym.core import proof_files
from rprsym.core.errors import InvalidProofError
from rprsym.distance.certificates import certify_box, unreachable_cover
from rprsym.distance.exact import exact_distance
from rprsym.proofs import checker, reader


def refused(proof, match):
    with pytest.raises(InvalidProofError, match=match):
        checker.check_proof(proof)


def raw(proof):
    return json.dumps(proof, separators=(",", ":")).encode()


# --- 1. leaves that were never tested ----------------------------------------------------------

@pytest.mark.parametrize("cell", [["LS"], [""], ["SF"], "", "LS", "LSF", ["L"], 0, None, "l", "X"])
def test_a_cell_that_is_not_one_tree_of_single_tokens_is_never_a_leaf(cell):
    """The box (35, 25, 45) +- 20 (its exact distance is 5.234) claimed free through one forged cell
    and every other cell an L leaf: a list, an empty string, a string of several leaves or an unknown
    token is refused as not a proof; "LS" (one leaf and a token left over) is rejected."""
    p = sample("free box")
    p["claim"]["center"], p["claim"]["half_widths"] = proof_files.hexes([35, 25, 45]), proof_files.hexes([20] * 3)
    p["evidence"]["rho1"] = proof_files.hexes([15, 55])
    p["evidence"]["cells"] = [cell] + ["L"] * (len(p["evidence"]["cells"]) - 1)
    assert outcome(p) == ("rejected" if cell in ("LS", "LSF") else "refused")


def test_every_cell_emptied_is_refused_in_every_kind_that_has_cells():
    for name, where in (("free box", lambda e: [e]), ("distance", lambda e: [e["free_box"]]),
                        ("robust free box", lambda e: e["covers"]), ("largest cube", lambda e: e["unreachable"])):
        p = sample(name)
        for cover in where(p["evidence"]):
            cover["cells"] = [""] * len(cover["cells"])
        refused(p, r"cells\[0\]: must be a non-empty string")
    p = sample("slice complete")
    p["evidence"]["tree"] = ""
    refused(p, r"evidence.tree: must be a non-empty string")


def test_a_largest_cube_with_a_forged_unreachable_cover_is_refused():
    p = sample("largest cube")
    p["evidence"]["unreachable"][0]["cells"] = [[""]]
    refused(p, r"unreachable\[0\].cells\[0\]: must be a non-empty string")


# --- 2. a distance at a center with a negative leg length ----------------------------------------

def _flipped(configuration):
    """The same configuration written with rho1 < 0: (-r, theta1 + pi, alpha)."""
    r, t, a = (float.fromhex(x) for x in configuration)
    return proof_files.hexes([-r, t + 3.141592653589793, a])


def test_a_distance_with_a_negative_leg_length_is_refused():
    """A real witness segment flipped to (-r, theta1 + pi, alpha) and a center at its joint vector with
    rho1 negated: an earlier checker verified "the distance from (-29.77, ...) lies in [0, 1e-5]"."""
    p = sample("distance")
    segment = sample("singular point in box")["evidence"]["segment"]
    p["evidence"] = {"segment": [_flipped(e) for e in segment]}
    r1 = float.fromhex(segment[0][0])
    p["claim"].update(center=proof_files.hexes([-r1, 30.0, 40.0]), lower=(0.0).hex(), upper=(1e-5).hex())
    refused(p, r"claim.center\[0\]: .* must be > 0")
    p["claim"]["center"][0] = r1.hex()
    refused(p, r"evidence.segment\[0\]\[0\]: .* must be > 0")


def test_a_first_order_row_at_a_negative_leg_length_is_rejected():
    p = sample("largest cube K")
    row = p["evidence"]["first_order"][0][0]
    row["mid"][0] = (-float.fromhex(row["mid"][0])).hex()
    v = checker.check_proof(p)
    assert v.status == "rejected" and "rho1 may be <= 0" in v.reason


# --- 3. a largest cube whose lower bound's center has no assembly mode ---------------------------

@pytest.fixture(scope="module")
def forged_cube():
    """The forgery an earlier checker verified, rebuilt from real pieces: "the largest cube centered in
    [1, 401]^3 has half-width in [100, 104]".  Every leaf of its tree checks (the two diagonal boxes by
    verified witnesses within 1.9 of their centers, the six others by unreachable centers), and its
    lower bound is a genuinely free box (390, 150, 390) +- 100 -- but no joint vector there has an
    assembly mode, and the reachable centers have d of about 2."""
    root, tree, witnesses, covers, segments = [201.0] * 3, "8", [], [], []
    for signs in itertools.product((-1, 1), repeat=3):
        c = [201.0 + 100.0 * s for s in signs]
        if signs[0] == signs[1] == signs[2]:
            tree += "W"
            segments.append(exact_distance(PAPER_ROBOT, c, proof=True).proof["evidence"]["segment"])
            witnesses.append(len(segments) - 1)
        else:
            tree += "U"
            covers.append(unreachable_cover(PAPER_ROBOT, c))
    free = certify_box(PAPER_ROBOT, (390.0, 150.0, 390.0), [100.0] * 3, proof=True).proof
    claim = {"kind": "largest cube", "geometry": proof_files.geometry(PAPER_ROBOT.manipulator), "bounds": [proof_files.hexes([1, 401])] * 3,
             "inside": False, "center": proof_files.hexes([390, 150, 390]), "lower": (100.0).hex(), "upper": (104.0).hex()}
    evidence = {"root": proof_files.hexes(root), "radii": proof_files.hexes([200, 100]), "tree": tree, "segments": segments,
                "witnesses": witnesses, "unreachable": covers, "half_widths": free["claim"]["half_widths"], "free_box": free["evidence"]}
    return proof_files.document(claim, evidence)


def test_the_forged_cube_is_rejected_without_a_mode_box_and_with_a_borrowed_one(forged_cube):
    v = checker.check_proof(forged_cube)
    assert v.status == "rejected" and "needs the evidence's half_widths, free_box and mode" in v.reason
    forged_cube = copy.deepcopy(forged_cube)
    forged_cube["evidence"]["mode"] = sample("largest cube")["evidence"]["mode"]  # a real mode box, of another center
    v = checker.check_proof(forged_cube)
    assert v.status == "rejected" and "not proved to have an assembly mode" in v.reason


def test_the_forged_cube_without_its_lower_bound_is_a_true_claim_and_verifies(forged_cube):
    """The tree alone is sound: with lower = 0 the claim is "at most 104", which is true."""
    forged_cube = copy.deepcopy(forged_cube)
    forged_cube["claim"]["lower"] = (0.0).hex()
    v = checker.check_proof(forged_cube)
    assert v.status == "verified" and "is free" not in v.claim, v


def test_a_real_lower_bound_names_its_mode_box_and_a_moved_one_is_rejected():
    p = sample("largest cube")
    assert checker.check_proof(p).status == "verified"
    mid = p["evidence"]["mode"][0]
    mid[0] = (float.fromhex(mid[0]) + 1e-3).hex()  # 1e-3 off the pose, far more than the box's radius
    assert checker.check_proof(p).reason.startswith("the lower bound's center is not proved to have an assembly mode")


# --- reliability: every input gets a verdict or one line, never a traceback or a hang ------------

HUGE = ["inf", "Infinity", "nan", "0x1." + "f" * 500 + "p+0", "0x1.0000000000000p+2000", "1e400", "0x1p+4", "17", "", "0x1.1p+4"]


@pytest.mark.parametrize("text", HUGE)
@pytest.mark.parametrize("name, field", [("free box", ("claim", "half_widths", 0)), ("free box", ("claim", "center", 1)),
                                         ("free box", ("evidence", "edges", 3)), ("free box", ("evidence", "rho1", 0)),
                                         ("motion", ("claim", "start_box", 1, 0)), ("slice complete", ("evidence", "half_side"))])
def test_a_number_that_is_not_a_canonical_finite_hex_float_is_refused(name, field, text):
    p = sample(name)
    parent = p
    for key in field[:-1]:
        parent = parent[key]
    parent[field[-1]] = text
    with pytest.raises(InvalidProofError, match=r"\.".join(str(k) for k in field[:2])):
        checker.check_proof(p)


@pytest.mark.parametrize("kind", [["free box"], {"kind": "free box"}, 7, None, "free  box", "FREE BOX"])
def test_a_kind_of_another_type_is_refused(kind):
    p = sample("free box")
    p["claim"]["kind"] = kind
    refused(p, "claim.kind: unknown proof kind")


def test_deep_nesting_is_refused_without_recursion():
    p = sample("free box")
    deep = "[" * 1100 + '"L"' + "]" * 1100
    text = raw(p).decode().replace('"cells":["', '"cells":[' + deep + ',"', 1)
    with pytest.raises(InvalidProofError, match="nested deeper"):
        checker.check_bytes(text.encode())
    with pytest.raises(InvalidProofError, match="nested deeper|not valid JSON"):
        checker.check_bytes(b"[" * 100_000 + b"]" * 100_000)
    with pytest.raises(InvalidProofError, match="nested deeper"):
        checker.check_bytes(('{"format": "rprsym-proof/1", "claim": ' + "[" * 20 + "]" * 20 + "}").encode())


def test_a_robust_tree_5000_deep_is_walked_without_recursion():
    """5000 nested splits, each of two copies of the root box (they cover it), and 5001 leaves whose first
    cover is a cheap one that fails: rejected at that cover, after the whole tree was walked."""
    p = sample("robust free box")
    e = p["evidence"]
    e["tree"] = "S" * 5000 + "C" * 5001
    e["nodes"] = [e["nodes"][0]] * 10001
    e["covers"] = [{"rho1": e["covers"][0]["rho1"], "edges": proof_files.hexes([-4, 4]), "cells": ["S"]}] * 5001
    v = checker.check_proof(p)
    assert v.status == "rejected" and "leaf 1 (S)" in v.reason


def test_a_largest_cube_tree_thousands_deep_is_walked_without_recursion():
    p = sample("largest cube")
    p["evidence"]["tree"] = "8" * 3000
    v = checker.check_proof(p)
    assert v.status == "rejected" and "no half-width for depth" in v.reason


def test_a_gzip_bomb_is_refused_as_it_expands(tmp_path):
    """A few hundred kB of gzip that would expand to 96 MiB (or 2 GiB: the same bytes repeated would take
    longer to write, not to refuse): refused past the 64 MiB cap, never held whole."""
    path = tmp_path / "bomb.json.gz"
    chunk = b" " * (1 << 20)
    with gzip.open(path, "wb", compresslevel=9) as f:
        for _ in range(96):
            f.write(chunk)
    assert path.stat().st_size < 1 << 20
    with pytest.raises(InvalidProofError, match="expands past"):
        checker.check(path)


def test_files_that_are_not_regular_or_too_large_are_refused(tmp_path):
    import os

    fifo = tmp_path / "fifo.json"
    os.mkfifo(fifo)
    with pytest.raises(InvalidProofError, match="not a regular file"):
        checker.check(fifo)  # refused without blocking on the FIFO
    big = tmp_path / "big.json"
    with open(big, "wb") as f:
        f.truncate(reader.MAX_FILE_BYTES + 1)
    with pytest.raises(InvalidProofError, match="at most"):
        checker.check(big)


@pytest.mark.parametrize("text, match", [("1e-100000000", "not a plain decimal"), ("0." + "0" * 2000 + "1", "not a plain decimal"),
                                         ("-0.01", "must be >= 0"), ("0x1p-7", "not a plain decimal"), (0.01, "must be a decimal string")])
def test_a_tolerance_that_would_hang_or_is_negative_is_refused_at_once(text, match):
    p = sample("robust free box")
    p["claim"]["tolerance"]["d1"] = text
    refused(p, "claim.tolerance.d1: .*" + match)


def _aggregate(p):
    return p["evidence"]["free_box"]["aggregates"][0]


@pytest.mark.parametrize("name, change, match", [
    ("free box", lambda p: p.__setitem__("extra", 1), "unknown field 'extra'"),
    ("free box", lambda p: p["claim"].pop("center"), "the field 'center' is missing"),
    ("free box", lambda p: p["evidence"].__setitem__("notes", "hello"), "evidence: unknown field 'notes'"),
    ("distance", lambda p: _aggregate(p)["sides"].__setitem__(0, True), r"sides\[0\]: must be -1 or 1, got True"),
    ("distance", lambda p: _aggregate(p)["sides"].__setitem__(0, 0), r"sides\[0\]: must be -1 or 1, got 0"),
    ("distance", lambda p: p["evidence"]["free_box"].__setitem__("aggregates", [_aggregate(p)] * 65), "must have 0 to 64 entries"),
    ("free box", lambda p: p["claim"]["geometry"].__setitem__("d2", "-16.54"), r"geometry.d2: -16.54 must be > 0"),
    ("free box", lambda p: p["claim"]["geometry"].__setitem__("d2", 16.54), "geometry.d2: a length must be a decimal string"),
    ("motion", lambda p: p["evidence"]["steps"][0].__setitem__(0, 0.0), r"steps\[0\]\[0\]: must be an integer"),
    ("slice complete", lambda p: p["evidence"]["strands"][0].__setitem__(0, "beta"), r"strands\[0\]\[0\]: must be one of"),
])
def test_a_field_not_as_declared_is_refused_naming_it(name, change, match):
    p = sample(name)
    change(p)
    refused(p, match)


def test_duplicate_keys_and_json_extensions_are_refused():
    text = raw(sample("free box")).decode()
    with pytest.raises(InvalidProofError, match="duplicate key 'center'"):
        checker.check_bytes(text.replace('"center":', '"center":["0x0.0p+0"],"center":', 1).encode())
    with pytest.raises(InvalidProofError, match="NaN is not JSON"):
        checker.check_bytes(text.replace('"format":', '"x":NaN,"format":', 1).encode())


def test_a_witness_index_out_of_range_or_a_bool_is_refused():
    p = sample("largest cube")
    p["evidence"]["witnesses"][0] = len(p["evidence"]["segments"])
    refused(p, "an index past the end of evidence.segments")
    p["evidence"]["witnesses"][0] = True
    refused(p, r"witnesses\[0\]: must be an integer")


def test_a_geometry_that_is_no_robot_is_rejected():
    p = sample("free box")
    p["claim"]["geometry"].update(d1="1", d2="1", d3="2")  # a flat platform
    assert "make no triangle" in checker.check_proof(p).reason
    p = sample("free box")
    p["claim"]["geometry"].update(a3x="0", a3y="0")  # A3 on A1
    assert "coincides with A1 or A2" in checker.check_proof(p).reason


# --- 3. verdicts a user can rely on ---------------------------------------------------------------

def test_the_verdict_names_the_robot_and_the_claims_numbers_exactly():
    p = sample("free box")
    p["claim"]["half_widths"] = proof_files.hexes([5.9999999999995] * 3)
    v = checker.check_proof(p)
    assert v.status == "verified" and "+- (5.9999999999995, 5.9999999999995, 5.9999999999995)" in v.claim
    assert v.robot == "a2x = 15.91, a3x = 0.0, a3y = 10.0, d1 = 17.04, d2 = 16.54, d3 = 20.84"
    assert v.geometry["d2"] == "16.53999999999999914734871708787977695465087890625"
    p["claim"]["geometry"]["d1"] = str(proof_files.geometry(Manipulator(15.91, 0, 10, 17.040000000000003, 16.54, 20.84))["d1"])
    v = checker.check_proof(p)
    assert "d1 = 17.040000000000003" in v.robot  # the neighbouring double is named as such
    p["claim"]["geometry"]["d1"] = "17.04"  # not a double: printed as written
    assert "d1 = 17.04," in checker.check_proof(p).robot


def test_a_robust_tolerance_is_printed_as_written():
    p = sample("robust free box")
    tiny = "0." + "0" * 999 + "1"
    p["claim"]["tolerance"]["d1"] = tiny  # narrower than proved: still verified, and said as written
    v = checker.check_proof(p)
    assert v.status == "verified" and f"d1 +- {tiny}" in v.claim


def test_a_proof_of_another_robot_is_rejected_when_the_robot_is_given():
    p = sample("free box")
    assert checker.check_proof(p, geometry=Manipulator.paper()).status == "verified"
    other = Manipulator(15.91, 0.0, 10.0, 17.04 + 1e-12, 16.54, 20.84)
    v = checker.check_proof(p, geometry=other)
    assert v.status == "rejected" and "about another robot (d1 differ)" in v.reason


@pytest.mark.parametrize("expect, status", [
    ({"half_widths": 5}, "verified"), ({"half_widths": "6"}, "verified"), ({"half_widths": "6.0000000001"}, "rejected"),
    ({"center": "41.6655,24.8045,44.1449", "half_widths": "5.9,6,6"}, "verified"),
    ({"kind": "singular point in box"}, "rejected"), ({"kind": "free-box", "center": "41.66,24.8,44.1", "half_widths": 5.9}, "verified"),
])
def test_an_expected_claim_must_be_implied(expect, status):
    v = checker.check_proof(sample("free box"), expect=expect)
    assert v.status == status, v.reason
    if status == "rejected":
        assert v.reason.startswith("verified, but not the claim expected")


@pytest.mark.parametrize("expect, match", [({"upper": 3}, "not a field"), ({"half_widths": "1,2"}, "3 numbers, got 2"),
                                           ({"kind": "teapot"}, "not a proof kind"), ({"center": "1e5,1,1"}, "not a plain decimal"),
                                           ({"half_widths": float("nan")}, "not a finite number")])
def test_a_bad_expectation_is_refused(expect, match):
    with pytest.raises(InvalidProofError, match=match):
        checker.check_proof(sample("free box"), expect=expect)


def test_expectations_of_every_kind(forged_cube):
    dist = sample("distance")
    lower = float.fromhex(dist["claim"]["lower"])
    assert checker.check_proof(dist, expect={"lower": lower / 2, "upper": 10}).status == "verified"
    assert checker.check_proof(dist, expect={"lower": lower * 1.0001}).status == "rejected"
    cube = sample("largest cube")
    assert checker.check_proof(cube, expect={"upper": 2, "lower": 1.5}).status == "verified"
    assert checker.check_proof(cube, expect={"inside": "false"}).status == "rejected"  # bounds only cubes inside
    assert checker.check_proof(cube, expect={"bounds": "3,13,8,12,3,14"}).status == "rejected"
    robust = sample("robust free box")
    assert checker.check_proof(robust, tolerance={f: 0.1 for f in proof_files.GEOMETRY_FIELDS}).status == "verified"
    assert checker.check_proof(robust, tolerance={f: 0.3 for f in proof_files.GEOMETRY_FIELDS}).status == "rejected"
    aspects = sample("aspects")
    assert checker.check_proof(aspects, expect={"rho": "17,16.2,16.6"}).status == "verified"
    assert checker.check_proof(aspects, expect={"rho": "17,16.2,16.7"}).status == "rejected"
    change = sample("mode change")
    assert checker.check_proof(change, expect={"changes_mode": True}).status == "verified"
    assert checker.check_proof(sample("motion"), expect={"changes_mode": True}).status == "rejected"
    s = sample("slice complete")
    assert checker.check_proof(s, expect={"rho1": 17, "witness_distance": 1e-3}).status == "verified"
    assert checker.check_proof(s, expect={"rho1": 17.5}).status == "rejected"


def test_the_cli_checks_the_robot_and_the_expectation(tmp_path, capsys):
    path = proof_files.write(tmp_path / "box.json.gz", sample("free box"))
    robot = tmp_path / "robot.toml"
    robot.write_text("[manipulator]\na2x = 15.91\na3x = 0\na3y = 10\nd1 = 17.04\nd2 = 16.54\nd3 = 20.84\n")
    assert main(["check", str(path), "--geometry", str(robot), "--expect", "kind=free-box", "--expect", "half_widths=5"]) == 0
    out = capsys.readouterr().out
    assert "verified: the box (41.6655, 24.8045, 44.1449) +- (6.0, 6.0, 6.0)" in out and "robot: a2x = 15.91" in out
    robot.write_text(robot.read_text().replace("d3 = 20.84", "d3 = 20.85"))
    assert main(["check", str(path), "--geometry", str(robot)]) == 1
    assert "about another robot (d3 differ)" in capsys.readouterr().out
    assert main(["check", str(path), "--expect", "half_widths=7"]) == 1
    assert "the expected box is not inside the box the file proves free" in capsys.readouterr().out
    assert main(["check", str(path), "--expect", "half_widths"]) == 2
    assert main(["check", str(path), "--expect", "radius=3"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 2 and all(line.startswith("rprsym: error: --expect") for line in err)


def test_several_files_one_malformed_exit_2_and_the_others_are_checked(tmp_path, capsys):
    good = proof_files.write(tmp_path / "good.json", sample("singular point in box"))
    bad = tmp_path / "bad.json"
    bad.write_text('{"format": "rprsym-proof/1", "claim": {"kind": ["free box"]}, "evidence": {}}')
    assert main(["check", str(good), str(bad), "--json"]) == 2
    captured = capsys.readouterr()
    assert [r["status"] for r in json.loads(captured.out)] == ["verified", "malformed"]
    assert captured.err.strip() == f"rprsym: error: {bad}: claim.kind: unknown proof kind ['free box'] " \
        "(known: aspects, distance, free box, largest cube, motion, robust free box, singular point in box, slice complete)"


def test_the_api_entry_point_is_the_checker():
    assert rprsym.check is checker.check
