"""Motion proofs ("motion", "aspects"): the tracker's chained Krawczyk boxes and two modes of opposite
aspects, checked by rprsym.proofs.motion, which shares no code with the tracker.

Tampering draws its target with hypothesis: a tracking step dropped, a step's box moved off the
tracked branch, the path claimed past its last certified step, the end box swapped, a mode change
claimed for a loop that returns to its start mode, a box of the aspects moved or swapped, the
geometry changed.
"""

import copy

import numpy as np
import pytest
from conftest import PAPER_ROBOT
from hypothesis import given, settings
from hypothesis import strategies as st

from rprsym import direct_kinematics
from rprsym.cli.main import main
from rprsym.core import proof_files
from rprsym.motion import mode_change, tracking
from rprsym.motion.evidence import mode_change_proof, motion_proof
from rprsym.proofs import checker

Q = np.array([17.0, 16.2, 16.6])  # a 6-mode joint vector of the slice rho1 = 17
CUSP = np.array([15.96297361832481, 26.596306885952036])  # a cusp of that slice


@pytest.fixture(scope="module")
def loop():
    return mode_change.circle(17.0, CUSP, Q, 1.0, -1)


@pytest.fixture(scope="module")
def change(loop):
    """The loop around the cusp: a certified motion from mode 2 to another mode."""
    m = tracking.track(PAPER_ROBOT, loop, start_mode=2)
    assert m.status == "regular" and m.end_mode != 2
    return motion_proof(PAPER_ROBOT, m, changes_mode=True)


@pytest.fixture(scope="module")
def aspects():
    modes = direct_kinematics(PAPER_ROBOT, Q)
    k, l = next((i, j) for i in range(1, 7) for j in range(i + 1, 7) if modes[i - 1].det_sign != modes[j - 1].det_sign)
    plan = mode_change.mode_change(PAPER_ROBOT, Q, k, l)
    assert plan.status == "impossible"
    return mode_change_proof(PAPER_ROBOT, plan)


def verdict(proof):
    return checker.check_proof(proof)


def test_fresh_proofs_verify(change, aspects):
    v = verdict(change)
    assert (v.status, v.kind) == ("verified", "motion") and "a non-singular change of assembly mode" in v.claim, v
    assert v.pieces == len(change["evidence"]["steps"]) > 10
    v = verdict(aspects)
    assert (v.status, v.kind) == ("verified", "aspects") and "opposite aspects" in v.claim, v
    assert change["claim"]["waypoints"][0] == change["claim"]["waypoints"][-1]  # the loop closes exactly at Q


def test_a_loop_back_to_its_own_mode_is_no_mode_change(loop):
    """A small loop that encircles no cusp returns the tracked mode: the motion verifies, the claim
    that it changes the mode is rejected."""
    small = mode_change.circle(17.0, Q[1:] + [0.5, 0.0], Q, 1.0, 1)
    m = tracking.track(PAPER_ROBOT, small, start_mode=1)
    assert m.status == "regular" and m.end_mode == 1
    assert verdict(motion_proof(PAPER_ROBOT, m)).status == "verified"
    v = verdict(motion_proof(PAPER_ROBOT, m, changes_mode=True))
    assert v.status == "rejected" and "not certainly another one" in v.reason


@settings(max_examples=8)
@given(st.integers(0, 10**6))
def test_a_dropped_step_is_rejected(change, pick):
    tampered = copy.deepcopy(change)
    steps = tampered["evidence"]["steps"]
    del steps[pick % len(steps)]
    if pick % len(change["evidence"]["steps"]) == len(steps):  # the last one: the end box no longer matches
        tampered["claim"]["end_box"] = steps[-1][3:5]
    assert verdict(tampered).status == "rejected"


@settings(max_examples=8)
@given(st.integers(0, 10**6), st.integers(0, 2), st.sampled_from([-3.0, 3.0]))
def test_a_step_box_moved_off_the_branch_is_rejected(change, pick, axis, shift):
    """A step's box moved by three of its radii: it no longer holds the last step's end."""
    tampered = copy.deepcopy(change)
    steps = tampered["evidence"]["steps"]
    n = pick % len(steps)
    mid, rad = steps[n][3], steps[n][4]
    mid[axis] = (float.fromhex(mid[axis]) + shift * float.fromhex(rad[axis])).hex()
    if n == len(steps) - 1:
        tampered["claim"]["end_box"] = [list(mid), list(rad)]
    assert verdict(tampered).status == "rejected"


def test_the_path_claimed_past_its_last_step_is_rejected(change):
    tampered = copy.deepcopy(change)
    w = tampered["claim"]["waypoints"]
    w.append(proof_files.hexes(np.array([float.fromhex(x) for x in w[-1]]) * (1 + 1e-9)))
    assert "do not reach the last waypoint" in verdict(tampered).reason


@pytest.mark.parametrize("what", ["end box is the start box", "start box at another mode", "end box a hair smaller"])
def test_swapped_boxes_are_rejected(change, what):
    tampered = copy.deepcopy(change)
    c = tampered["claim"]
    if what == "end box is the start box":
        c["end_box"] = c["start_box"]
    elif what == "start box at another mode":
        end = tampered["evidence"]["steps"][-1][3]
        c["start_box"][0] = list(end)  # the end mode's pose, at the same joint vector
    else:
        c["end_box"][1] = [(float.fromhex(r) * (1 - 1e-9)).hex() for r in c["end_box"][1]]
    assert verdict(tampered).status == "rejected"


@settings(max_examples=6)
@given(st.integers(0, 1), st.integers(0, 2), st.sampled_from([-3.0, 3.0]))
def test_an_aspect_box_moved_off_its_mode_is_rejected(aspects, which, axis, shift):
    tampered = copy.deepcopy(aspects)
    c = tampered["claim"]["configurations"][which]
    c["mid"][axis] = (float.fromhex(c["mid"][axis]) + shift * float.fromhex(c["rad"][axis])).hex()
    assert verdict(tampered).status == "rejected"


def test_two_boxes_of_one_aspect_are_rejected(aspects):
    tampered = copy.deepcopy(aspects)
    tampered["claim"]["configurations"][1] = tampered["claim"]["configurations"][0]
    assert "not certainly opposite" in verdict(tampered).reason


@pytest.mark.parametrize("which", ["change", "aspects"])
def test_another_geometry_is_rejected(request, which):
    tampered = copy.deepcopy(request.getfixturevalue(which))
    g = tampered["claim"]["geometry"]
    g["d2"] = repr(float(g["d2"]) * (1 + 1e-6))
    assert verdict(tampered).status == "rejected"


def test_the_cli_writes_motion_proofs(tmp_path, capsys, loop):
    csv = tmp_path / "loop.csv"
    csv.write_text("\n".join(",".join(repr(float(v)) for v in q) for q in loop) + "\n")
    assert main(["path", str(csv), "--start-mode", "2", "--proof", str(tmp_path / "path.json.gz"), "--json"]) == 0
    capsys.readouterr()
    modes = direct_kinematics(PAPER_ROBOT, Q)
    k, l = next((i, j) for i in range(1, 7) for j in range(i + 1, 7) if modes[i - 1].det_sign != modes[j - 1].det_sign)
    assert main(["mode-change", *map(str, Q), "--from", str(k), "--to", str(l), "--proof", str(tmp_path / "mc.json")]) == 0
    capsys.readouterr()
    assert main(["check", str(tmp_path / "path.json.gz"), str(tmp_path / "mc.json")]) == 0
    assert capsys.readouterr().out.count("verified:") == 2
