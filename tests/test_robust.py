"""Certificates and distances under manufacturing tolerances (rprsym.model.tolerance, rprsym.distance.robust).

Each robust result is checked by an independent path: the nominal code, robot by robot, on built robots
drawn from the tolerance box (its corners, random ones by hypothesis, the witness robot).
"""

import json

import numpy as np
import pytest
from conftest import PAPER_ROBOT, scaled
from hypothesis import given, settings
from hypothesis import strategies as st

from rprsym import Manipulator, Robot
from rprsym.cli.main import main
from rprsym.core.errors import GeometryFileError, InvalidCubeError, InvalidGeometryError
from rprsym.distance.certificates import certify_box
from rprsym.distance.contacts import local_contact, nearby_contacts
from rprsym.distance.exact import exact_distance
from rprsym.distance.robust import certify_robust, robust_distance
from rprsym.model.geometry import LENGTH_FIELDS
from rprsym.model.tolerance import Tolerance

L = PAPER_ROBOT.length_scale
M = PAPER_ROBOT.manipulator
FREE = ((35.0, 25.0, 45.0), (3.0, 3.0, 3.0))  # a box far from the singularities (d = 5.23 at its center)
CENTER = (20.0, 20.0, 20.0)  # d = 1.11
DELTA = 1e-3 * L


@pytest.fixture(scope="module")
def robust():
    return robust_distance(PAPER_ROBOT, CENTER, Tolerance.uniform(DELTA))


def test_a_free_box_is_free_for_every_built_robot_and_each_corner_agrees():
    t = Tolerance.uniform(DELTA)
    cert = certify_robust(PAPER_ROBOT, *FREE, t)
    assert cert.status == "certified" and cert.tolerance_boxes >= 1
    for corner in list(t.corners(M))[::16]:  # 4 of the 64 corners, the nominal certifier on each
        assert t.contains(M, corner)
        assert certify_box(Robot(corner), *FREE).status == "certified"


def test_no_tolerance_is_the_nominal_certificate():
    assert certify_robust(PAPER_ROBOT, *FREE, Tolerance()).status == certify_box(PAPER_ROBOT, *FREE).status == "certified"
    big = certify_robust(PAPER_ROBOT, CENTER, [1.2] * 3, Tolerance())  # d = 1.11 < 1.2
    assert big.status == "refuted" and big.witness_robot == M


@pytest.mark.slow
def test_a_box_past_the_drawing_is_refuted_with_a_built_robot_and_its_singular_point():
    c = certify_robust(PAPER_ROBOT, CENTER, [1.2] * 3, Tolerance.uniform(DELTA))
    assert c.status == "refuted" and Tolerance.uniform(DELTA).contains(M, c.witness_robot)
    assert np.all(np.abs(np.array(c.witness) - CENTER) <= 1.2)
    assert exact_distance(Robot(c.witness_robot), c.witness, certify=False).distance < 1e-6 * L  # on its surface


@pytest.mark.slow
def test_the_robust_distance_bounds_hold_for_the_witness_and_the_extreme_robots(robust):
    assert robust.status == "certified" and 0 < robust.lower <= robust.upper <= robust.nominal.upper
    t = Tolerance.uniform(DELTA)
    assert t.contains(M, robust.witness_robot)
    for built in (robust.witness_robot, t.shifted(M, dict.fromkeys(LENGTH_FIELDS, 1.0))):
        d = exact_distance(Robot(built), CENTER)
        assert d.status == "certified" and d.upper >= robust.lower  # no built robot is singular within the robust cube
    # the first-order prediction of the margin against the proved one (the lower bound is conservative)
    margin = robust.nominal.distance - robust.upper
    assert 0 <= margin <= robust.first_order * 1.5 and robust.nominal.distance - robust.lower >= margin


@pytest.mark.parametrize("k", [1.0, 1e-3, 1e3])
def test_a_contacts_geometry_gradient_is_its_finite_difference(k):
    # the envelope theorem (KKT multipliers times dS/dg) against the contact itself followed to robots with
    # one length moved by +- 1e-6 L: central differences, error O(1e-12) from the step and O(1e-10) from
    # rounding; the gradient is dimensionless, so the same in every unit
    robot = Robot(scaled(M, k))
    c = np.array(CENTER) * k
    contact = nearby_contacts(robot, c)[0]
    assert contact.geometry_gradient is not None
    step = 1e-6 * robot.length_scale
    fd = []
    for f in LENGTH_FIELDS:
        moved = [Robot(Manipulator(**{**{g: getattr(robot.manipulator, g) for g in LENGTH_FIELDS}, f: getattr(robot.manipulator, f) + s * step}))
                 for s in (-1.0, 1.0)]
        d = [local_contact(r, c, contact.config).distance for r in moved]
        fd.append((d[1] - d[0]) / (2 * step))
    assert np.allclose(contact.geometry_gradient, fd, rtol=0, atol=1e-6)
    assert abs(np.linalg.norm(fd)) > 0.1  # not a trivial agreement


@pytest.mark.slow
def test_the_first_order_prediction_is_the_witness_robots_drop_where_delta_is_small(robust):
    # at +- 1e-3 L the second-order terms are measured at 2.5e-4 of the drop; 1% would catch a wrong sign,
    # a missing length or a wrong contact (the old sum of one-parameter drops was 30% off)
    drop = robust.nominal.distance - robust.upper
    assert robust.first_order > 0 and abs(drop / robust.first_order - 1) < 0.01


@pytest.mark.slow
@settings(max_examples=2)
@given(st.lists(st.floats(-1.0, 1.0), min_size=6, max_size=6))
def test_random_built_robots_stay_outside_the_robust_cube(robust, signs):
    t = Tolerance.uniform(DELTA)
    built = t.shifted(M, dict(zip(LENGTH_FIELDS, signs)))
    assert t.contains(M, built)
    d = exact_distance(Robot(built), CENTER)
    assert d.status == "certified" and d.upper >= robust.lower


def test_a_scaled_robot_with_a_scaled_tolerance_gives_the_same_certificate():
    metres = Robot(scaled(M, 1e-3))
    c = certify_robust(metres, np.array(FREE[0]) * 1e-3, np.array(FREE[1]) * 1e-3, Tolerance.uniform(DELTA * 1e-3))
    assert c.status == "certified"


@pytest.mark.parametrize("make, message", [
    (lambda: Tolerance.uniform(-1.0), "must be >= 0"),
    (lambda: Tolerance.uniform(float("nan")), "geometry tolerance"),
    (lambda: Tolerance(d1=float("inf")), "tolerance on d1"),
    (lambda: Tolerance.uniform(16.0).check(M), "a2x <= 0"),
    (lambda: Tolerance(d3=13.0).check(M), "flat"),
    (lambda: Tolerance(a3x=0.5, a3y=10.5).check(M), "A3 on A1"),
])
def test_bad_tolerances_are_refused_naming_the_value(make, message):
    with pytest.raises(InvalidGeometryError, match=message):
        make()


def test_the_geometry_file_tolerance_table(tmp_path, capsys):
    path = tmp_path / "robot.toml"
    path.write_text(M.to_toml() + "\n[tolerance]\nd1 = 0.01\nd2 = 0.01\n")
    assert Manipulator.from_toml(path) == M and Tolerance.from_toml(path) == Tolerance(d1=0.01, d2=0.01)
    assert main(["certify", "35", "25", "45", "--half-widths", "3", "3", "3", "--geometry", str(path), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["status"] == "certified" and out["tolerance_boxes"] >= 1
    assert main(["dk", "17", "16.2", "16.6", "--geometry", str(path)]) == 0  # a command that does not read the tolerance says so
    assert "used by certify, distance, box and sweep only" in capsys.readouterr().err
    (tmp_path / "bad.toml").write_text(M.to_toml() + "\n[tolerance]\nd4 = 0.01\n")
    with pytest.raises(GeometryFileError, match="unknown key"):
        Tolerance.from_toml(tmp_path / "bad.toml")
    assert main(["certify", "35", "25", "45", "--half-widths", "3", "3", "3", "--geometry", str(tmp_path / "bad.toml")]) == 2
    assert main(["certify", "35", "25", "45", "--half-widths", "3", "3", "3", "--geometry-tolerance", "20"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 2 and "a2x <= 0" in err
    assert main(["distance", "20", "20", "20", "--geometry-tolerance", "0.02", "--proof", str(tmp_path / "p.json")]) == 2


@pytest.mark.slow
def test_a_robot_in_kilometres_with_its_tolerance_scaled_has_the_same_robust_distance(robust):
    # every step is in units of L, so only rounding differs: the bounds agree to 1e-9 relative (a
    # certificate's verdict at a tried cube size would have to flip at a float's rounding to differ more)
    k = 1e3
    big = robust_distance(Robot(scaled(M, k)), np.array(CENTER) * k, Tolerance.uniform(DELTA * k))
    assert big.status == robust.status == "certified"
    for a, b in ((big.lower, robust.lower), (big.upper, robust.upper), (big.first_order, robust.first_order)):
        assert a / k == pytest.approx(b, rel=1e-9)
    assert np.allclose(big.sensitivity, robust.sensitivity, rtol=0, atol=1e-9)


@pytest.mark.slow
def test_the_robust_distance_does_not_depend_on_the_thread_count(robust):
    # SLSQP's and lstsq's BLAS calls round differently on 1 and 2 threads (measured: 1e-13 relative);
    # every bound is still proved, and they agree far within the bisection's resolution
    from rprsym.core import threads

    with threads.single():
        one = robust_distance(Robot(M), CENTER, Tolerance.uniform(DELTA))
    assert one.status == robust.status == "certified" and one.witness_robot == robust.witness_robot
    for a, b in ((one.lower, robust.lower), (one.upper, robust.upper), (one.first_order, robust.first_order)):
        assert a == pytest.approx(b, rel=1e-9)



@pytest.mark.slow
def test_the_margin_curve_reuses_a_given_nominal_distance_and_gives_the_same_rows(monkeypatch):
    # the report passes the example's certified distance (with its proof): no second exact distance
    import dataclasses

    from rprsym.distance import robust as robust_module

    nominal = exact_distance(PAPER_ROBOT, CENTER, proof=True)
    computed = robust_module.margin_curve(PAPER_ROBOT, CENTER, [DELTA], proofs=[])

    def refuse(*args, **kwargs):
        raise AssertionError("the nominal distance was computed again")

    monkeypatch.setattr(robust_module, "exact_distance", refuse)
    proofs = []
    assert robust_module.margin_curve(PAPER_ROBOT, CENTER, [DELTA], proofs=proofs, nominal=nominal) == computed
    assert {side for _, side, _ in proofs} == {"lower", "upper"}
    with pytest.raises(AssertionError, match="computed again"):  # a nominal without its proof cannot serve the proofs
        robust_module.margin_curve(PAPER_ROBOT, CENTER, [DELTA], proofs=[], nominal=dataclasses.replace(nominal, proof=None))
    with pytest.raises(AssertionError, match="computed again"):  # nor the robust distance's upper proof
        robust_distance(PAPER_ROBOT, CENTER, Tolerance.uniform(DELTA), proof=True, nominal=dataclasses.replace(nominal, proof=None))
    moved = dataclasses.replace(nominal, center=(20.0, 20.0, 20.5))
    for call in (lambda: robust_module.margin_curve(PAPER_ROBOT, CENTER, [DELTA], nominal=moved),
                 lambda: robust_distance(PAPER_ROBOT, CENTER, Tolerance.uniform(DELTA), nominal=moved)):
        with pytest.raises(InvalidCubeError, match=r"at \[20.0, 20.0, 20.5\]"):  # another center's distance is refused
            call()



def test_a_cube_just_below_d_is_refuted_at_the_first_order_worst_robot_first():
    """Issue 35: 1e-4 below d at (20, 20, 20), +-0.001 on every length, the drawing's cover, the
    tolerance box's splits and the corners ran first: 869392 sub-boxes (90 s) before "refuted"."""
    from rprsym.distance.exact import exact_distance
    from rprsym.distance.robust import certify_robust
    from rprsym.proofs.checker import check_proof

    robot = Robot.paper()
    d = exact_distance(robot, (20, 20, 20)).distance
    r = certify_robust(robot, (20, 20, 20), [d - 1e-4] * 3, 0.001, proof=True)
    assert r.status == "refuted" and r.subboxes < 20_000
    assert check_proof(r.proof).status == "verified"
