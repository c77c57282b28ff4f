"""Newton on the contact's KKT system (rprsym.distance.kkt_newton) finds SLSQP's contacts, faster.

Each Newton contact must be a local minimum that SLSQP, started on it, does not leave; the exact
distance must be the same with Newton and with SLSQP alone, on random robots in any unit; and the
plain-Python path (what runs without numba) must give the compiled path's contacts.  If Newton
accepted a saddle, a farther KKT point or a degenerate one, or its units depended on the robot's
length scale, one of these would break.
"""

import json
import os
import subprocess
import sys

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from conftest import PAPER_ROBOT, ROOT, manipulators, scaled
from rprsym import Robot
from rprsym.distance import contacts, index, kkt_newton
from rprsym.distance.exact import exact_distance

pytest.importorskip("numba")

SCALES = st.sampled_from([1e-3, 1.0, 1e3])


def _seeds(robot, center):
    """The seeds nearby_contacts refines at a center (unit weights)."""
    w = np.ones(3)
    spacing = index.check_spacing(robot, None)
    upper, point, _ = index.nearest(robot, center, spacing, w)
    return contacts.seeds(robot, center, w, spacing, float(np.max(np.abs(point[0] - center))))


def _centers(robot, rng, n):
    """n centers at 0.7 to 2.2 L from the base: inside the reach of most robots."""
    return rng.uniform(0.7, 2.2, (n, 3)) * robot.length_scale


@settings(max_examples=6, deadline=None)
@given(manipulators(), SCALES)
def test_a_newton_contact_is_a_local_minimum_slsqp_keeps(m, k):
    robot, w = Robot(scaled(m, k)), np.ones(3)
    L = robot.length_scale
    rng = np.random.default_rng(3)
    for c in _centers(robot, rng, 3):
        for seed in _seeds(robot, c)[:3]:
            found = kkt_newton.newton_contact(robot, c, w, seed)
            if found is None:
                continue
            newton = contacts.contact_at(robot, c, w, found)
            again = contacts.local_contact(robot, c, found, w, newton=False)
            assert newton.gradient is not None
            assert contacts.same_contact(newton, again, L)
            assert abs(newton.distance - again.distance) <= 1e-9 * L
            assert newton.distance <= np.max(np.abs(robot.joints_of(seed) - c)) + 1e-12 * L


def test_newton_replaces_slsqp_for_most_seeds_of_the_paper_robot():
    """The speed-up is real: Newton, not the fallback, gives most contacts (about 70% here)."""
    rng = np.random.default_rng(0)
    outcomes = [kkt_newton.newton_contact(PAPER_ROBOT, c, np.ones(3), s) is not None
                for c in rng.uniform(15, 45, (12, 3)) for s in _seeds(PAPER_ROBOT, c)]
    assert len(outcomes) >= 30 and np.mean(outcomes) >= 0.55


def test_the_uncertified_distance_is_slsqps_where_newton_would_reach_a_farther_minimum():
    """At this center Newton from the second seed reaches a vertex minimum 0.0079 of whose multipliers
    is one bound's, 0.14 (0.7% of L) farther than the edge contact SLSQP descends to: MIN_MULTIPLIER and MAX_TRAVEL
    send that seed to SLSQP, and the uncertified distance is SLSQP's (4.5127, not 4.6540)."""
    c = np.array([42.54211004485092, 50.72165139264095, 30.039640693956194])
    with_newton = exact_distance(PAPER_ROBOT, c, certify=False).distance
    os.environ["RPRSYM_CONTACTS"] = "slsqp"
    try:
        alone = exact_distance(PAPER_ROBOT, c, certify=False).distance
    finally:
        del os.environ["RPRSYM_CONTACTS"]
    assert abs(with_newton - alone) <= 1e-9 * PAPER_ROBOT.length_scale
    assert round(alone, 4) == 4.5127


@settings(max_examples=5, deadline=None)
@given(manipulators(), SCALES)
def test_the_exact_distance_is_the_same_with_newton_and_with_slsqp_alone(m, k):
    robot = Robot(scaled(m, k))
    rng = np.random.default_rng(4)
    for c in _centers(robot, rng, 4):
        try:
            with_newton = exact_distance(robot, c, certify=False)
        except Exception:  # noqa: BLE001 (a center out of this robot's reach: not this test's subject)
            continue
        os.environ["RPRSYM_CONTACTS"] = "slsqp"
        try:
            assert not kkt_newton.enabled()
            alone = exact_distance(robot, c, certify=False)
        finally:
            del os.environ["RPRSYM_CONTACTS"]
        assert abs(with_newton.distance - alone.distance) <= 1e-9 * robot.length_scale
        np.testing.assert_allclose(with_newton.witness, alone.witness, atol=1e-6 * robot.length_scale)


def test_a_farther_or_degenerate_newton_point_is_not_taken(monkeypatch):
    """Where Newton's point is farther than the seed, local_contact takes SLSQP's contact instead."""
    c, w, seed = np.full(3, 20.0), np.ones(3), np.array([20.0, 1.0, 0.5])
    reference = contacts.local_contact(PAPER_ROBOT, c, seed, w, newton=False)
    far = np.array(reference.config) + np.array([5.0, 0.3, 0.2])
    theta, alpha = PAPER_ROBOT.project(far[0], far[1], far[2])
    monkeypatch.setattr(kkt_newton, "newton_contact", lambda *a: np.array([far[0], float(theta), float(alpha)]))
    contact = contacts.local_contact(PAPER_ROBOT, c, seed, w, newton=True)
    assert contacts.same_contact(contact, reference, PAPER_ROBOT.length_scale)


PLAIN = """
import json, sys
import numpy as np
from rprsym import Robot
from rprsym.distance import contacts
robot = Robot.paper()
out = []
for c, seed in json.loads(sys.argv[1]):
    k = contacts.local_contact(robot, np.array(c), np.array(seed), np.ones(3), newton=True)
    out.append([k.distance, list(k.witness), list(k.multipliers), list(k.geometry_gradient or [])])
print(json.dumps(out))
"""


def test_the_plain_python_path_gives_the_compiled_contacts():
    """NUMBA_DISABLE_JIT=1 runs the same functions as Python (what runs without numba's compiler)."""
    rng = np.random.default_rng(1)
    cases = [(c.tolist(), s.tolist()) for c in rng.uniform(15, 45, (3, 3)) for s in _seeds(PAPER_ROBOT, c)[:2]]
    env = dict(os.environ, NUMBA_DISABLE_JIT="1", PYTHONPATH=str(ROOT))
    run = subprocess.run([sys.executable, "-c", PLAIN, json.dumps(cases)], env=env, capture_output=True, text=True, check=True)
    L = PAPER_ROBOT.length_scale
    for (c, seed), (d, witness, lam, geometry) in zip(cases, json.loads(run.stdout)):
        k = contacts.local_contact(PAPER_ROBOT, np.array(c), np.array(seed), np.ones(3), newton=True)
        assert abs(k.distance - d) <= 1e-12 * L
        np.testing.assert_allclose(k.witness, witness, atol=1e-10 * L)
        np.testing.assert_allclose(k.multipliers, lam, atol=1e-8)
        np.testing.assert_allclose(k.geometry_gradient or [], geometry, atol=1e-8)


@pytest.mark.parametrize("curvature, minimum", [(1.0, True), (-1.0, False), (0.0, False)])
def test_the_second_order_check_tells_a_minimum_from_a_saddle(curvature, minimum):
    """A face contact (one bound active) on a surface S = theta1 whose bound q_1 = rho1 curves by
    `curvature`: the tangent directions (d rho1 = d t, d alpha) see the Lagrangian's Hessian lambda
    curvature I, a minimum only where it is positive definite."""
    active, signs, m = np.array([0, 1, 2]), np.array([1.0, 1.0, 1.0]), 1
    x = np.zeros(8)
    x[4], x[5] = 1.0, 0.0  # lambda_1 = 1 (w_1 = 1), mu = 0
    dq, hq, s = np.eye(3), np.zeros((3, 3, 3)), np.zeros(13)
    hq[0] = curvature * np.eye(3)
    s[2] = 1.0  # grad S = e_theta1
    assert kkt_newton._strict_minimum(x, active, signs, m, dq, hq, s) is minimum


WITHOUT_NUMBA = """
import json, sys
sys.modules["numba"] = None  # as if the extra were not installed: import numba fails
import numpy as np
from rprsym import Robot
from rprsym.distance import kkt_newton
from rprsym.distance.exact import exact_distance
assert not kkt_newton.enabled()
robot = Robot.paper()
print(json.dumps([exact_distance(robot, c, certify=False).distance for c in json.loads(sys.argv[1])]))
"""


def test_without_numba_slsqp_alone_gives_the_same_distances():
    centers = np.random.default_rng(2).uniform(15, 45, (4, 3))
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    run = subprocess.run([sys.executable, "-c", WITHOUT_NUMBA, json.dumps(centers.tolist())], env=env,
                         capture_output=True, text=True, check=True)
    for c, d in zip(centers, json.loads(run.stdout)):
        assert abs(exact_distance(PAPER_ROBOT, c, certify=False).distance - d) <= 1e-9 * PAPER_ROBOT.length_scale


def test_rprsym_contacts_chooses_and_refuses_a_typo(monkeypatch):
    from rprsym.core import jit
    from rprsym.core.errors import InvalidValueError, MissingExtraError

    monkeypatch.setenv("RPRSYM_CONTACTS", "slqsp")
    with pytest.raises(InvalidValueError, match="RPRSYM_CONTACTS = 'slqsp' must be newton, slsqp or empty"):
        exact_distance(PAPER_ROBOT, (35, 25, 45), certify=False)
    monkeypatch.setenv("RPRSYM_CONTACTS", " SLSQP ")
    assert not kkt_newton.enabled()
    monkeypatch.setenv("RPRSYM_CONTACTS", "newton")
    assert kkt_newton.enabled()
    monkeypatch.setattr(jit, "available", lambda: False)
    with pytest.raises(MissingExtraError, match="rprsym\\[fast\\]"):
        kkt_newton.enabled()
    monkeypatch.setenv("RPRSYM_CONTACTS", "")
    assert not kkt_newton.enabled()


def test_slsqp_unless_chosen_keeps_a_users_choice_and_restores(monkeypatch):
    monkeypatch.delenv("RPRSYM_CONTACTS", raising=False)
    with kkt_newton.slsqp_unless_chosen():
        assert os.environ["RPRSYM_CONTACTS"] == "slsqp" and not kkt_newton.enabled()
    assert "RPRSYM_CONTACTS" not in os.environ
    monkeypatch.setenv("RPRSYM_CONTACTS", "")
    with kkt_newton.slsqp_unless_chosen():
        assert os.environ["RPRSYM_CONTACTS"] == "slsqp"
    assert os.environ["RPRSYM_CONTACTS"] == ""
    monkeypatch.setenv("RPRSYM_CONTACTS", "newton")
    with kkt_newton.slsqp_unless_chosen():
        assert kkt_newton.enabled()
    assert os.environ["RPRSYM_CONTACTS"] == "newton"


@pytest.mark.parametrize("center, weights, config, message", [
    ((35, 25, float("nan")), (1, 1, 1), (30.3, -0.24, 0.1), "center .* is not finite"),
    ((35, 25, 45), (1, -1, 1), (30.3, -0.24, 0.1), "weights must be 3 finite values > 0"),
    ((35, 25, 45), (1, 1, 1), (1.0, 2.0), "must have a last axis of length 3"),
    ((35, 25, 45), (1, 1, 1), (float("inf"), 0, 0), "is not finite"),
    ((-1, 25, 45), (1, 1, 1), (30.3, -0.24, 0.1), "leg length <= 0"),
])
def test_bad_input_to_the_kkt_functions_is_refused_by_name(center, weights, config, message):
    from rprsym.core.errors import InvalidCubeError
    from rprsym.distance import kkt

    for call in (kkt.kkt_point, kkt_newton.newton_contact):
        with pytest.raises(InvalidCubeError, match=message):
            call(PAPER_ROBOT, center, weights, config)
