"""The first-order bound of the distance over a box of centers (rprsym.distance.first_order).

What would break: a Krawczyk test or a bound that is not an upper bound (the exact distance at a
center of the box, an independent SLSQP computation, would exceed it), weights that do not minimize
the bound (scipy's linear program finds a lower one), a bound no tighter than U(c) + r (the search
would gain nothing), an edge or face contact's offset left out.
"""

import itertools

import numpy as np
import pytest
from conftest import PAPER_ROBOT, manipulators
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from flint import arb
from scipy.optimize import linprog

from rprsym import Robot
from rprsym.cubes import optimum
from rprsym.distance import first_order
from rprsym.distance.certificates import certify_box
from rprsym.distance.contacts import nearby_contacts
from rprsym.distance.exact import exact_distance
from rprsym.model.balls import BallKernels

EX1_RIDGE = (42.481, 25.583, 44.821)  # on the ridge around Example 1's largest cube, d = 7.04 (a box the search meets)
EX1_TARGET = 7.059  # the search's lower bound + tolerance there (the default range's: 7.05694 + 0.00208)
EDGE = (42.31, 33.6, 33.74)  # its nearest contact is an edge contact
CUSP_EDGE = (14.35, 33.47, 32.65)  # its nearest contact is an edge contact on a cuspidal edge of the surface


def points(c, r):
    c = np.asarray(c, dtype=float)
    return [c] + [c + r * np.array(s) for s in itertools.product((-1, 1), repeat=3)]


def refuted_beyond(robot, c, r, value):
    """Each cube x +- 1.01 value, x the center or a corner of c +- r, holds a verified singular point (if the
    bound were too low by more than 1%, some would be certified free instead)."""
    return all(certify_box(robot, x, [1.01 * value] * 3).status == "refuted" for x in points(c, r))


def proved_lower(robot, c, r):
    """The certified exact distances' proved lower bounds at the center and the 8 corners of c +- r (an
    uncertified exact distance can miss the nearest contact when d is below the index's spacing: it is
    not a lower bound)."""
    lows = []
    for x in points(c, r):
        d = exact_distance(robot, x)
        assert d.status == "certified", (x, d.status)
        lows.append(d.lower)
    return lows


def bound(robot, c, r, target=np.inf):
    return first_order.box_bound(robot, BallKernels(robot.manipulator), np.asarray(c, dtype=float), r, nearby_contacts(robot, c), target)


@settings(max_examples=40)
@given(st.integers(1, 7), st.floats(1e-3, 0.5), st.integers(0, 2**32 - 1))
def test_the_weights_reach_the_linear_programs_minimum(n, r, seed):
    """min over the simplex of sum lambda a + r |sum lambda g|_1, by vertex enumeration, against HiGHS."""
    rng = np.random.default_rng(seed)
    a = 7 + rng.uniform(0, 0.1, n)
    g = rng.normal(size=(n, 3))
    lam = first_order.weights(a, g, r, -np.inf)
    assert lam.min() >= 0 and lam.sum() == pytest.approx(1)
    f = lam @ a + r * np.abs(lam @ g).sum()
    A_ub = np.block([[g.T, -np.eye(3)], [-g.T, -np.eye(3)]])
    lp = linprog(np.concatenate([a, np.full(3, r)]), A_ub=A_ub, b_ub=np.zeros(6), A_eq=np.concatenate([np.ones(n), np.zeros(3)])[None],
                 b_eq=[1.0], bounds=[(0, None)] * (n + 3), method="highs")
    assert f <= lp.fun + 1e-12


def test_a_single_contact_is_kept_when_it_reaches_the_target():
    a, g = np.array([7.0, 7.01]), np.array([[1.0, 0, 0], [-1.0, 0, 0]])
    assert first_order.weights(a, g, 0.1, 7.2).tolist() == [1.0, 0.0]
    assert first_order.weights(a, g, 0.1, 7.0).tolist() == pytest.approx([0.5, 0.5])  # the slopes cancel


def test_the_jacobians_enclosure_holds_the_jacobian_at_every_sampled_point_of_the_box():
    """J(U) by the mean-value form (Hessians over U) against the float Jacobian at 2000 points of U."""
    c = np.array(EX1_RIDGE)
    system = first_order.follow_system(PAPER_ROBOT, c, nearby_contacts(PAPER_ROBOT, c)[0])
    d, _, u, _ = system
    rad = first_order.follow_over(BallKernels(PAPER_ROBOT.manipulator), c, 0.04, system).rad
    J = first_order.jacobian(BallKernels(PAPER_ROBOT.manipulator), [arb(m, w) for m, w in zip(u, rad)], u, d)
    lo = np.array([[float(J[i, j].lower()) for j in range(4)] for i in range(4)])
    hi = np.array([[float(J[i, j].upper()) for j in range(4)] for i in range(4)])
    k = PAPER_ROBOT.kernels
    z = u[:3] + np.random.default_rng(0).uniform(-1, 1, (2000, 3)) * np.array(rad[:3])
    legs, grad = k.slice_leg_lengths_jacobian(*z.T), k.slice_function_gradient(*z.T)
    sampled = np.concatenate([legs, grad[:, None, :]], axis=1)  # rows 2-4, z-columns
    slack = 1e-12 * np.abs(sampled).max(axis=0)  # the floats' own rounding
    assert np.all(sampled >= lo[1:, :3] - slack) and np.all(sampled <= hi[1:, :3] + slack)
    assert np.all(hi[1:, :3] - lo[1:, :3] < 0.2 * np.abs(sampled).max(axis=0) + 1)  # and it is narrow (the direct enclosure is not)


@pytest.mark.parametrize("r", [0.0234, 0.04])
def test_the_bound_holds_over_a_ridge_box_and_sets_it_aside_where_the_lipschitz_bound_cannot(r):
    """Example 1's ridge (a box of the search, r = 0.0234, and a larger one): vertex contacts balance,
    their slopes cancel, and the bound reaches the search's target where d(c) + r misses it."""
    value, kept = bound(PAPER_ROBOT, EX1_RIDGE, r, EX1_TARGET)
    d = proved_lower(PAPER_ROBOT, EX1_RIDGE, r)
    assert max(d) <= value <= EX1_TARGET < d[0] + r
    assert len(kept) >= 2 and all(row.offset == 0 for row, _ in kept)  # vertex contacts, weighed together


def test_an_edge_contact_counts_its_offset():
    value, kept = bound(PAPER_ROBOT, EDGE, 0.02)
    rows = [row for row, _ in kept]
    assert any(0 in row.signs for row in rows)
    offset = max(row.offset for row in rows)
    assert 0 < offset <= value
    assert refuted_beyond(PAPER_ROBOT, EDGE, 0.02, value)  # its certified distance ends undecided (an edge contact)


def test_no_bound_where_it_cannot_reach_the_target_or_the_box_is_too_large():
    assert bound(PAPER_ROBOT, EX1_RIDGE, 0.01, target=6.0) == (np.inf, None)  # below d(c): hopeless
    contact = nearby_contacts(PAPER_ROBOT, EX1_RIDGE)[0]
    system = first_order.follow_system(PAPER_ROBOT, np.array(EX1_RIDGE), contact)
    assert first_order.follow_over(BallKernels(PAPER_ROBOT.manipulator), np.array(EX1_RIDGE), 20.0, system) is None


def test_a_contact_on_a_cuspidal_edge_is_not_followed():
    """There dq/dz is singular along the fold and the follow system with it (condition ~1e16): the
    Krawczyk test fails at every radius, and no bound is claimed."""
    c = np.array(CUSP_EDGE)
    contact = nearby_contacts(PAPER_ROBOT, c)[0]
    assert contact.kind == "edge"
    system = first_order.follow_system(PAPER_ROBOT, c, contact)
    assert all(first_order.follow_over(BallKernels(PAPER_ROBOT.manipulator), c, r, system) is None for r in (1e-3, 1e-2))


@pytest.mark.slow
@settings(max_examples=3)
@given(manipulators(), st.floats(0.6, 1.1))
def test_the_bound_holds_on_random_robots(m, fraction):
    """Random robots and scales, boxes of centers of radius 0.1 and 0.5 d(c) (beyond d(c) the box meets the
    surface and t would reach 0): wherever a bound is proved, every cube around the box's center and
    corners 1% larger than it holds a verified singular point.  (A nearest contact on a cuspidal edge
    is not followed: such robots are skipped.)"""
    robot = Robot(m)
    L = robot.length_scale
    c = optimum.reachable_start(robot, robot.joint_range([(fraction * L, (fraction + 0.3) * L)] * 3))
    d = exact_distance(robot, c, certify=False).distance
    proved = [(r, value) for r in (0.1 * d, 0.5 * d) for value, kept in [bound(robot, c, r)] if kept is not None]
    assume(proved)
    assert all(refuted_beyond(robot, c, r, value) for r, value in proved)
