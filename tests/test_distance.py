"""Distances and certificates (Section V.A), each checked by an independent computation."""

import dataclasses
import json

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from rprsym import Manipulator, Robot, direct_kinematics, leg_lengths
from rprsym.cli.main import main
from rprsym.core.errors import InvalidBoxError, InvalidCubeError
from rprsym.distance.certificates import certify_box
from rprsym.distance import index
from rprsym.distance.contacts import nearby_contacts
from rprsym.distance.exact import CERTIFY_GAP, distance, exact_distance
from rprsym.distance.sampled import sampled_distance
from rprsym.kinematics import trigpoly
from rprsym.model.paper import PAPER
from rprsym.model.tolerance import Tolerance
from rprsym.singular.tracer import trace_slice

from conftest import PAPER_ROBOT, manipulators



def assert_singular(m, rho, pose):
    """The joint vector is a DK double root at the pose: P and P' vanish at its alpha."""
    np.testing.assert_allclose(leg_lengths(m, pose), rho, rtol=1e-9)
    c = Robot.of(m).dk_coefficients(np.array(rho))
    scale = trigpoly.coefficient_scale(c)
    assert abs(trigpoly.evaluate(c, pose[2])) / scale <= 1e-9
    assert abs(trigpoly.evaluate(c, pose[2], 1)) / scale <= 1e-6


def assert_exact(m, center, d):
    """The cube slightly smaller certifies, slightly larger is refuted with a verified witness, and
    dense sampling of the surface around the witness finds nothing closer."""
    robot = Robot.of(m)
    c = np.array(center)
    L = robot.length_scale
    # the proved bounds: the lower one's cube certifies again; a cube 1e-9 L past the upper one holds
    # the verified singular point, so no certificate may pass it.  Their width: the certified gap and
    # the witness's slack (its crossing segment, +- CROSSING rad, moves the legs by a few CROSSING L)
    assert d.lower <= d.distance <= d.upper and d.upper - d.lower <= (CERTIFY_GAP + 4 * index.CROSSING) * L
    assert certify_box(robot, c, [d.lower] * 3).status == "certified"
    # (a budget: near the contact a refutation may need a deep cover; "undecided" is not "certified" either)
    assert certify_box(robot, c, [d.upper + 1e-9 * L] * 3, max_subboxes=20_000).status != "certified"
    assert certify_box(robot, c, [d.distance * (1 - 1e-4)] * 3).status == "certified"
    over = certify_box(robot, c, [d.distance * (1 + 1e-3)] * 3)
    assert over.status == "refuted"
    assert np.max(np.abs(np.array(over.witness) - c)) <= d.distance * (1 + 1e-3)
    assert_singular(robot, over.witness, over.witness_pose)
    r1, t1, a1 = d.config
    rng = np.random.default_rng(0)
    for radius in (1e-3, 1e-2, 1e-1):
        r = np.clip(r1 + radius * robot.length_scale * rng.uniform(-1, 1, 4000), 1e-3 * robot.length_scale, None)
        t = t1 + rng.uniform(-radius, radius, 4000)
        a = a1 + rng.uniform(-radius, radius, 4000)
        tt, aa = robot.project(r, t, a)
        on = np.abs(robot.kernels.slice_function(r, tt, aa)) <= 1e-10 * robot.slice_scale(r)
        q = robot.joints_of(np.column_stack([r, tt, aa])[on])
        assert on.mean() > 0.5
        assert np.min(np.max(np.abs(q - c), axis=1)) >= d.distance - 1e-9 * robot.length_scale


@pytest.mark.slow
@pytest.mark.parametrize("example", ["ex1", "ex2"])
def test_exact_distance_of_the_paper_examples(example):
    q0 = PAPER[f"{example}.Q0"]
    d = exact_distance(PAPER_ROBOT, q0)
    assert d.status == "certified" and d.contact in {"vertex", "edge", "face"}
    assert_singular(PAPER_ROBOT, d.witness, d.pose)
    assert abs(np.max(np.abs(np.array(d.witness) - q0)) - d.distance) <= 1e-9
    assert_exact(PAPER_ROBOT, q0, d)
    # the paper's sampled value is an upper bound of the exact one
    assert d.distance <= PAPER[f"{example}.dmin_at_Q0"]


@pytest.mark.slow
@settings(max_examples=1)
@given(manipulators(), st.floats(0.3, 1.0), st.floats(0.3, 1.0), st.floats(0.3, 1.0))
def test_exact_distance_on_random_robots(m, f1, f2, f3):
    center = np.array([f1, f2, f3]) * m.scale * 1.2 + 2.0
    d = exact_distance(m, center)
    assert d.status == "certified"
    assert_exact(m, center, d)
    assert_singular(m, d.witness, d.pose)


@pytest.mark.slow
def test_sampled_distance_is_an_upper_bound_that_converges():
    q0 = PAPER["ex1.Q0"]
    exact = exact_distance(PAPER_ROBOT, q0, certify=False).distance
    coarse = sampled_distance(PAPER_ROBOT, q0, resolution=1.0).distance
    fine = sampled_distance(PAPER_ROBOT, q0, resolution=0.25).distance
    assert exact <= fine <= coarse
    assert fine - exact < coarse - exact


@pytest.mark.slow
def test_distance_functions_take_the_same_keywords():
    """weights and resolution are keyword-only in both, so they cannot be swapped by position."""
    q0 = PAPER["ex2.Q0"]
    w = (1.0, 2.0, 0.5)
    a = sampled_distance(PAPER_ROBOT, q0, weights=w, resolution=1.0)
    b = exact_distance(PAPER_ROBOT, q0, weights=w, spacing=1.0, certify=False)
    assert a.weights == b.weights == w and b.distance <= a.distance
    assert (a.status, b.status) == ("uncertified", "uncertified")
    with pytest.raises(TypeError):
        exact_distance(PAPER_ROBOT, q0, w)


@pytest.mark.slow
def test_the_papers_published_cubes_contain_singular_points():
    for example in ("ex1", "ex2"):
        center, d_min, s = PAPER[f"{example}.center_optimized"], PAPER[f"{example}.dmin_optimized"], PAPER[f"{example}.margin"]
        cert = certify_box(PAPER_ROBOT, center, [d_min - s] * 3)
        assert cert.status == "refuted"
        assert np.max(np.abs(np.array(cert.witness) - center)) < d_min - s
        assert_singular(PAPER_ROBOT, cert.witness, cert.witness_pose)


def test_certifier_refutes_boxes_around_known_singular_points():
    s = trace_slice(PAPER_ROBOT, 30.0)
    rng = np.random.default_rng(3)
    points = s.points[rng.choice(len(s.points), 8, replace=False)]
    for p in points:
        if p.min() < 2.0:
            continue
        c = certify_box(PAPER_ROBOT, [30.0, *p], [0.05, 0.05, 0.05])
        assert c.status == "refuted"


@pytest.mark.slow
def test_certifier_certifies_clearly_regular_boxes_with_constant_modes():
    c = np.array(PAPER["ex2.Q0"])
    d = exact_distance(PAPER_ROBOT, c, certify=False).distance
    cert = certify_box(PAPER_ROBOT, c, [d / 2] * 3)
    assert cert.status == "certified"
    rng = np.random.default_rng(4)
    inside = c + rng.uniform(-d / 2, d / 2, (30, 3))
    assert {len(direct_kinematics(PAPER_ROBOT, q)) for q in inside} == {cert.modes}


def test_certifier_budget_gives_undecided():
    c = certify_box(PAPER_ROBOT, PAPER["ex1.Q0"], [5.2, 5.2, 5.2], max_subboxes=3000)
    assert c.status == "undecided" and c.witness is None


EDGE_CENTER = (20.26966861807677, 40.8953676704966, 31.24383660747275)  # an edge contact (rho2, rho3), d = 2.96986


def test_an_edge_contacts_kkt_aggregate_prunes_what_the_leg_tests_need_tiny_boxes_for():
    """The box d - CERTIFY_GAP L at an edge contact: without hints the L and S tests resolve the curve
    where the two legs trade places down to the gap (1.8e5 sub-boxes); the contact's aggregate prunes
    around it, and the certificate is the same."""
    contact = nearby_contacts(PAPER_ROBOT, EDGE_CENTER)[0]
    assert contact.kind == "edge" and contact.surface_multiplier is not None
    h = [contact.distance - CERTIFY_GAP * PAPER_ROBOT.length_scale] * 3
    without = certify_box(PAPER_ROBOT, EDGE_CENTER, h, max_subboxes=60_000)
    hinted = certify_box(PAPER_ROBOT, EDGE_CENTER, h, contacts=[contact])
    assert without.status == "undecided" and hinted.status == "certified" and hinted.subboxes < 20_000


@pytest.mark.slow
@pytest.mark.parametrize("k", [1e-3, 1e3])
def test_the_edge_contacts_aggregate_works_in_any_unit(k):
    """The paper's robot in millimetres or kilometres: the same edge contact, its aggregate the same
    help (its multipliers come from the contact's stationarity in units of L), the proof verified."""
    from conftest import scaled
    from rprsym.proofs import checker

    robot = Robot(scaled(PAPER_ROBOT.manipulator, k))
    d = exact_distance(robot, np.array(EDGE_CENTER) * k, proof=True)
    assert d.status == "certified" and d.contact == "edge"
    assert np.isclose(d.distance / k, 2.969857304551219, rtol=1e-9)
    assert "aggregates" in d.proof["evidence"]["free_box"] and checker.check_proof(d.proof).status == "verified"
    assert d.proof["evidence"]["free_box"]["cells"] and sum(map(len, d.proof["evidence"]["free_box"]["cells"])) < 40_000


@settings(max_examples=6, deadline=None)
@given(st.floats(0.0, 10.0), st.floats(0.0, 10.0), st.floats(-1e-2, 1e-2))
def test_aggregates_of_any_multipliers_never_certify_a_singular_box(a1, a2, mu):
    """Any weights >= 0 and mu make a sound aggregate: with the edge contact's multipliers replaced by
    arbitrary ones, a box around a singular point stays refuted and a free one certified."""
    contact = nearby_contacts(PAPER_ROBOT, EDGE_CENTER)[0]
    bogus = dataclasses.replace(contact, multipliers=(a1, a2 + 1e-3), surface_multiplier=mu)
    d = contact.distance
    assert certify_box(PAPER_ROBOT, EDGE_CENTER, [d * (1 + 1e-3)] * 3, contacts=[contact, bogus]).status == "refuted"
    assert certify_box(PAPER_ROBOT, EDGE_CENTER, [d * (1 - 1e-3)] * 3, contacts=[bogus]).status == "certified"


@pytest.mark.slow
def test_seven_unit_cube_with_a_tiny_margin_certifies():
    b = exact_distance(PAPER_ROBOT, (41.8457, 25.0, 44.3438))
    assert b.distance > 7.0
    cert = certify_box(PAPER_ROBOT, b.center, [b.distance * (1 - 1e-3)] * 3)
    assert cert.status == "certified"


@pytest.mark.parametrize(
    "call, message",
    [
        (lambda: certify_box(PAPER_ROBOT, [35, 25, float("nan")], [1, 1, 1]), "not finite"),
        (lambda: certify_box(PAPER_ROBOT, [35, -25, 45], [1, 1, 1]), "leg length <= 0"),
        (lambda: certify_box(PAPER_ROBOT, [35, 25, 45], [1, 0, 1]), "must be > 0"),
        (lambda: certify_box(PAPER_ROBOT, [3, 25, 45], [4, 1, 1]), "reaches a leg length <= 0"),
        (lambda: certify_box(PAPER_ROBOT, [35, 25, 45], [1, 1, 1], contacts=[[35, 0.1, 0.2]]), "must be an rprsym.distance.contacts.Contact"),
        (lambda: certify_box(PAPER_ROBOT, [35, 25, 45], [1, 1, 1], contacts=7), "a list of Contacts, got 7"),
        (lambda: certify_box(PAPER_ROBOT, [35, 25, 45], [1, 1, 1], contacts=[], tolerance=Tolerance.uniform(1e-3)),
         "not with a tolerance"),
        (lambda: distance(PAPER_ROBOT, [35, 25, 45], method="guess"), "unknown distance method"),
        (lambda: exact_distance(PAPER_ROBOT, [0, 25, 45]), "leg length <= 0"),
        (lambda: sampled_distance(PAPER_ROBOT, [35, 25, 45], resolution=-1.0), "resolution = -1.0"),
        (lambda: sampled_distance(PAPER_ROBOT, [35, 25, 45], weights=[1, 1]), "weights"),
    ],
)
def test_bad_input_is_rejected(call, message):
    with pytest.raises((InvalidBoxError, InvalidCubeError, ValueError)) as info:
        call()
    assert message in str(info.value)


@pytest.mark.slow
def test_distance_and_certify_cli(capsys):
    assert main(["distance", "30", "50", "35", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert set(data) >= {"center", "distance", "witness", "contact", "method", "status"} and data["method"] == "exact"
    assert data["status"] == "certified"
    assert main(["certify", "30", "50", "35", "--half-widths", "1", "1", "1", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["status"] == "certified" and data["witness"] is None and data["modes"] >= 2 and data["subboxes"] > 0
    assert main(["certify", "30", "50", "35", "--half-widths", "1", "1", "1"]) == 0
    assert "certified" in capsys.readouterr().out


@pytest.mark.parametrize(
    "argv, message",
    [
        (["certify", "35", "25", "45", "--half-widths", "1", "-1", "1"], "must be > 0"),
        (["distance", "35", "inf", "45"], "not a finite number"),
        (["distance", "35", "25", "45", "--method", "sampled", "--resolution", "0"], "resolution = 0.0 must be a finite length > 0"),
    ],
)
def test_cli_errors(capsys, argv, message):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and message in err


@pytest.mark.slow
def test_a_manipulator_is_accepted_where_a_robot_is():
    q0 = PAPER["ex2.Q0"]
    a = sampled_distance(Manipulator.paper(), q0, resolution=1.0)
    b = sampled_distance(PAPER_ROBOT, q0, resolution=1.0)
    assert a == b


def test_a_weighted_nearest_point_is_found_where_the_rounded_radius_misses_it(monkeypatch):
    # the weighted nearest point is searched within (its unweighted nearest's weighted distance) x max w;
    # here that product rounds an ulp below the point's own distance (found by a random search)
    robot = Robot(Manipulator.paper())
    config = np.array([20.0, -3.1022342510326784, -3.1330581801219886])  # a singular configuration of the slice rho1 = 20
    point = robot.joints_of(config)
    center, weights = np.array([21.0967934471621, 54.86255613293678, 42.27124376362725]), np.array([1.26, 1.38, 0.6])
    from scipy.spatial import cKDTree

    alone = index.Tile((0.0, 100.0), point[None], config[None], cKDTree(point[None]))
    monkeypatch.setattr(index, "tile", lambda robot, k, spacing=None: alone)
    upper, points, _ = index.nearest(robot, center, weights=weights)
    assert np.array_equal(points[0], point) and np.max(np.abs(point - center) / weights) <= upper[0] < np.inf


@pytest.mark.slow
def test_a_cold_query_builds_its_band_on_processes_and_finds_the_same(monkeypatch):
    """The tiles a cold query needs are built on every core (index.build_tiles): the same tiles, the
    same nearest points and bounds as one process building them one by one."""
    c = np.array([[35.0, 25.0, 45.0], [30.0, 50.0, 35.0]])
    calls = []
    build = index.build_tiles
    monkeypatch.setattr(index, "build_tiles", lambda *a, **k: calls.append(len(a[1])) or build(*a, **k))
    monkeypatch.setenv("RPRSYM_THREADS", "2")
    pooled = Robot(Manipulator.paper())
    a = index.nearest(pooled, c)
    monkeypatch.setenv("RPRSYM_THREADS", "1")
    serial = Robot(Manipulator.paper())
    b = index.nearest(serial, c)
    assert max(calls) > 1  # a band of several tiles was asked for at once
    for x, y in zip(a, b):
        np.testing.assert_array_equal(x, y)
    spacing = index.check_spacing(pooled, None)
    built = [k for k in range(256) if pooled.is_cached("surface index", (k, spacing))]
    assert len(built) > 4 and built == [k for k in range(256) if serial.is_cached("surface index", (k, spacing))]
    for k in built:
        np.testing.assert_array_equal(index.tile(pooled, k).configs, index.tile(serial, k).configs)
