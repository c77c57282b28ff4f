"""The surface index, the max-min ascent and the certified largest cube, each checked independently:
index bounds against exact distances, the ascent's end against random directions, the branch and
bound against a brute-force grid and against cubes found elsewhere, determinism, bad input."""

import json
import subprocess
import sys

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from rprsym import InvalidRangeError, Robot, kernels
from rprsym.cli.main import main
from rprsym.core.errors import InvalidCubeError, InvalidSearchError
from rprsym.cubes import ascent, boxes, optimum
from rprsym.distance import contacts, index
from rprsym.distance.certificates import certify_box, unreachable_cover
from rprsym.distance.exact import exact_distance
from rprsym.kinematics.verified import count_modes
from rprsym.model.paper import PAPER

from conftest import PAPER_ROBOT, ROOT, manipulators

EX1_OPTIMUM = (41.6655, 24.8045, 44.1449)  # the ascent's end from Example 1's Q0, to 4 decimals


@pytest.mark.slow
def test_index_points_are_singular_and_their_bound_is_an_upper_bound():
    """The index's bound u(c) is an upper bound of d(c), checked by a computation that knows nothing of
    the index: the certifier finds a singular point in the box of half-width u(c) (1 + 1e-3) around c
    (a bound too small by a bug would leave that box free, and the certificate would say so)."""
    robot = PAPER_ROBOT
    t = index.tile(robot, 3)
    slack = index.slacks(robot, 3, index.check_spacing(robot, None), range(0, len(t.points), 50))
    assert len(t.points) > 1000 and np.isfinite(slack).mean() > 0.99 and 0 < slack[np.isfinite(slack)].max() < 1e-7 * robot.length_scale
    with pytest.raises(ValueError, match="read-only"):
        t.points[0, 0] = 0.0
    residual = np.abs(robot.kernels.slice_function(*t.configs.T)) / robot.slice_scale(t.configs[:, 0])
    assert residual.max() <= 1e-10
    np.testing.assert_allclose(robot.joints_of(t.configs), t.points, rtol=0, atol=1e-12 * robot.length_scale)
    rng = np.random.default_rng(0)
    centers = rng.uniform(15, 45, (4, 3))
    upper, points, _ = index.nearest(robot, centers)
    for c, u, p in zip(centers, upper, points):
        assert u == pytest.approx(np.max(np.abs(p - c)), abs=2e-7 * robot.length_scale)
        assert certify_box(robot, c, [u * (1 + 1e-3)] * 3).status == "refuted"


def test_verification_refuses_a_point_off_the_surface():
    robot = PAPER_ROBOT
    t = index.tile(robot, 3)
    moved = t.configs[:20].copy()
    moved[:, 2] += 0.05  # off the curve
    ok, _ = index.verify(robot, moved)
    assert not ok.any()
    ok, slack = index.verify(robot, t.configs[:20])
    assert ok.all() and slack.max() < 1e-7 * robot.length_scale


@pytest.mark.slow
def test_contact_gradients_match_finite_differences():
    c = np.array(PAPER["ex2.Q0"])
    for w in (None, (1.2, 0.9, 1 / 1.08)):
        d = exact_distance(PAPER_ROBOT, c, weights=w, certify=False)
        k = contacts.local_contact(PAPER_ROBOT, c, d.config, w)
        assert k.kind == "vertex" and k.gradient is not None
        assert sum(abs(g) * (w or (1, 1, 1))[i] for i, g in enumerate(k.gradient)) == pytest.approx(1.0, rel=1e-9)
        h = 1e-5
        for i in range(3):
            e = np.zeros(3)
            e[i] = h
            fd = (contacts.local_contact(PAPER_ROBOT, c + e, k.config, w).distance
                  - contacts.local_contact(PAPER_ROBOT, c - e, k.config, w).distance) / (2 * h)
            assert fd == pytest.approx(k.gradient[i], abs=1e-6)


@pytest.mark.slow
def test_followed_contacts_are_singular_points_near_the_exact_ones():
    c = np.array(EX1_OPTIMUM)
    near = contacts.nearby_contacts(PAPER_ROBOT, c)[:4]
    centers = c + np.random.default_rng(1).uniform(-0.2, 0.2, (30, 3))
    bounds, configs = contacts.follow(PAPER_ROBOT, centers, near)
    assert np.isfinite(bounds).all()
    for i, center in enumerate(centers):
        exact = [contacts.local_contact(PAPER_ROBOT, center, k.config).distance for k in near]
        np.testing.assert_allclose(bounds[i], exact, rtol=0, atol=1e-8)
    ok, _ = index.verify(PAPER_ROBOT, configs.reshape(-1, 3))
    assert ok.all()


@pytest.fixture(scope="module")
def ex1_ascent():
    return ascent.ascend(PAPER_ROBOT, PAPER["ex1.Q0"])


@pytest.mark.slow
def test_the_ascent_ends_at_a_local_maximum(ex1_ascent):
    """No random direction improves d beyond 1e-9: at a KKT point of the max-min, d falls (to
    first order) in every direction."""
    a = ex1_ascent
    assert a.stop == "kkt" and len(a.contacts) >= 4 and a.distance.status == "certified"
    c = np.array(a.center)
    rng = np.random.default_rng(2)
    for u in rng.normal(size=(24, 3)):
        u /= np.max(np.abs(u))
        for h in (1e-3, 1e-5):
            assert exact_distance(PAPER_ROBOT, c + h * u, certify=False).distance <= a.distance.distance + 1e-9


@pytest.mark.slow
def test_the_ascent_is_the_same_under_tiny_perturbations_of_the_start(ex1_ascent):
    b = ascent.ascend(PAPER_ROBOT, np.array(PAPER["ex1.Q0"]) * (1 + 1e-9), certify=False)
    np.testing.assert_allclose(b.center, ex1_ascent.center, rtol=0, atol=1e-7)
    assert b.distance.distance == pytest.approx(ex1_ascent.distance.distance, abs=1e-7)


@pytest.mark.slow
def test_the_ascent_and_the_search_do_not_depend_on_the_thread_count():
    code = ("import json, numpy as np\n"
            "from rprsym import Robot\nfrom rprsym.cubes import ascent, optimum\n"
            "r = Robot.paper()\n"
            "a = ascent.ascend(r, (41.2, 25.1, 43.8), certify=False)\n"
            "o = optimum.largest_cube(r, (41.6, 24.8, 44.1), bounds=[(41.1, 42.1), (24.3, 25.3), (43.6, 44.6)], tolerance=0.01)\n"
            "print(json.dumps([list(a.center), a.distance.distance, list(o.center), o.lower_bound, o.upper_bound, o.center_boxes]))\n")
    out = []
    for n in ("1", "2"):
        env = {"OPENBLAS_NUM_THREADS": n, "OMP_NUM_THREADS": n, "MKL_NUM_THREADS": n, "RPRSYM_THREADS": n, "PATH": ""}
        done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, cwd=ROOT, check=True)
        out.append(json.loads(done.stdout))
    (a1, d1, c1, l1, u1, n1), (a2, d2, c2, l2, u2, n2) = out
    np.testing.assert_allclose(a1, a2, rtol=0, atol=1e-7)
    assert abs(d1 - d2) <= 1e-7 and n1 == n2
    np.testing.assert_allclose(c1, c2, rtol=0, atol=1e-7)
    assert abs(l1 - l2) <= 1e-7 and abs(u1 - u2) <= 1e-7


@pytest.mark.slow
def test_the_certified_search_agrees_with_a_brute_force_grid():
    """A small range near Example 1's optimum, off-center (the optimum is not the range's center) and
    searched from one of its corners: the best exact distance over a 4^3 grid of the range lies below
    the proved upper bound, and the proved lower bound is within the tolerance of it."""
    c, tol = np.array(EX1_OPTIMUM), 0.01
    bounds = [(v - 0.5, v + 0.7) for v in c]
    start = [lo + 0.1 for lo, _ in bounds]
    o = optimum.largest_cube(PAPER_ROBOT, start, bounds=bounds, tolerance=tol)
    assert o.status == "certified" and o.gap <= tol
    grid = np.stack(np.meshgrid(*[np.linspace(lo, hi, 4) for lo, hi in bounds], indexing="ij"), axis=-1).reshape(-1, 3)
    best = max(exact_distance(PAPER_ROBOT, q, certify=False).distance for q in grid)
    assert best <= o.upper_bound + 1e-9
    assert o.lower_bound >= best - tol
    assert o.distance.status == "certified" and o.lower_bound <= o.distance.distance
    assert certify_box(PAPER_ROBOT, o.center, [o.lower_bound] * 3).status == "certified"


@pytest.mark.slow
def test_no_cube_found_independently_beats_the_proved_upper_bound():
    """Hundreds of random centers over Example 1's range: none holds a cube above the upper bound,
    and the cube at the optimum found at a finer tolerance is within the bounds (to the gap)."""
    q0 = np.array(PAPER["ex1.Q0"])
    bounds = [(v - 7, v + 7) for v in q0]  # the optimum (41.67, 24.80, 44.14) is inside, off-center
    tolerance = 2e-3 * PAPER_ROBOT.length_scale
    o = optimum.largest_cube(PAPER_ROBOT, q0, bounds=bounds, tolerance=tolerance)
    assert o.status == "certified" and o.gap <= tolerance
    best = exact_distance(PAPER_ROBOT, EX1_OPTIMUM).distance
    assert best - tolerance <= o.lower_bound and best <= o.upper_bound
    rng = np.random.default_rng(5)
    for q in q0 + rng.uniform(-7, 7, (200, 3)):
        if boxes.objective(PAPER_ROBOT, "exact", None)(q) > 0:
            assert exact_distance(PAPER_ROBOT, q, certify=False).distance <= o.upper_bound + 1e-9


@pytest.mark.slow
@settings(max_examples=1)
@given(manipulators(), st.floats(0.6, 1.1))
def test_the_certified_search_on_random_robots(m, fraction):
    """A random robot: the status says what the bounds prove (certified exactly when the gap is within
    the tolerance), the lower bound's cube is proved free by the certifier, and no center of a grid
    over the range has an exact distance above the proved upper bound."""
    robot = Robot(m)
    L = robot.length_scale
    c = optimum.reachable_start(robot, robot.joint_range([(fraction * L, (fraction + 0.3) * L)] * 3))
    bounds = [(v - 0.1 * L, v + 0.1 * L) for v in c]
    o = optimum.largest_cube(robot, c, bounds=bounds, tolerance=1e-3 * L, max_center_boxes=3000)
    assert 0 < o.lower_bound <= o.upper_bound
    assert (o.status == "certified") == (o.upper_bound - o.lower_bound <= 1e-3 * L)
    assert certify_box(robot, o.center, [o.lower_bound] * 3).status == "certified"
    grid = np.stack(np.meshgrid(*[np.linspace(lo, hi, 3) for lo, hi in bounds], indexing="ij"), axis=-1).reshape(-1, 3)
    for q in grid:
        if boxes.objective(robot, "exact", None)(q) > 0:
            assert exact_distance(robot, q, certify=False).distance <= o.upper_bound + 1e-9 * L


def test_the_reachability_proof_agrees_with_the_verified_mode_count():
    """The search's "no assembly mode" (a cover of the torus where a leg length is out of reach)
    against the DK sextic's proved root count, an independent method, on a grid of joint vectors."""
    assert unreachable_cover(PAPER_ROBOT, (1.0, 1.0, 100.0)) is not None
    assert unreachable_cover(PAPER_ROBOT, (35.0, 25.0, 45.0)) is None  # it has two assembly modes
    grid = np.stack(np.meshgrid(*[np.linspace(2, 48, 6)] * 3, indexing="ij"), axis=-1).reshape(-1, 3)
    for q in grid:
        modes = count_modes(PAPER_ROBOT, q)
        covered = unreachable_cover(PAPER_ROBOT, q, max_subboxes=2000 if modes else 20_000) is not None
        assert not (covered and modes), q  # a proof of no mode where the sextic has roots: unsound
        assert covered or modes != 0, q  # a joint vector proved unreachable by the count, not by the cover


@pytest.mark.slow
def test_a_budget_that_runs_out_is_a_result_with_both_bounds():
    """Out of budget: "undecided", and both bounds still hold -- the lower one by the certifier, the
    upper one against exact distances at a few centers of the range."""
    c = np.array(EX1_OPTIMUM)
    bounds = [(v - 3, v + 3) for v in c]
    o = optimum.largest_cube(PAPER_ROBOT, c, bounds=bounds, max_center_boxes=50)
    assert o.status == "undecided" and o.center_boxes >= 50 and o.upper_bound - o.lower_bound > o.tolerance
    assert certify_box(PAPER_ROBOT, o.center, [o.lower_bound] * 3).status == "certified"
    for q in c + np.random.default_rng(8).uniform(-3, 3, (6, 3)):
        if boxes.objective(PAPER_ROBOT, "exact", None)(q) > 0:
            assert exact_distance(PAPER_ROBOT, q, certify=False).distance <= o.upper_bound + 1e-9


@pytest.mark.parametrize("kwargs, error, message", [
    ({"bounds": [(40, 30)] * 3}, InvalidRangeError, "empty or inverted"),
    ({"bounds": [(-1, 30)] * 3}, InvalidRangeError, "leg length <= 0"),
    ({"bounds": [(1, 2)]}, InvalidRangeError, "3 finite pairs"),
    ({"tolerance": 0.0}, ValueError, "tolerance = 0.0"),
    ({"max_center_boxes": 0}, InvalidSearchError, r"max_center_boxes = 0"),
])
def test_bad_search_input_is_rejected(kwargs, error, message):
    with pytest.raises(error, match=message):
        optimum.largest_cube(PAPER_ROBOT, EX1_OPTIMUM, **kwargs)


def test_a_start_without_assembly_mode_is_rejected():
    with pytest.raises(InvalidCubeError, match="no assembly mode"):
        ascent.ascend(PAPER_ROBOT, (5.0, 50.0, 5.0))
    with pytest.raises(InvalidCubeError, match="no assembly mode"):
        optimum.largest_cube(PAPER_ROBOT, (5.0, 50.0, 5.0))


@pytest.mark.slow
def test_box_cli_json_fields(capsys):
    c = EX1_OPTIMUM
    argv = ["box", *map(str, c), "--optimizer", "global", "--range", *[str(x) for v in c for x in (v - 0.5, v + 0.5)],
            "--tolerance", "0.02", "--json"]
    assert main(argv) == 0
    data = json.loads(capsys.readouterr().out)
    assert {"status", "center", "distance", "optimality", "contacts", "half_widths", "joint_limits", "certificate"} <= set(data)
    o = data["optimality"]
    assert data["status"] == o["status"] == data["certificate"]["status"] == "certified" and o["gap"] <= 0.02
    assert o["upper_bound"] >= data["distance"]["distance"] - 2e-6 and all(k["kind"] in {"vertex", "edge", "face"} for k in data["contacts"])


@pytest.mark.parametrize("argv, message", [
    (["box", "35", "25", "45", "--optimizer", "global", "--range", "40", "30"], "empty or inverted"),
    (["box", "35", "25", "45", "--optimizer", "global", "--range", "-1", "60"], "leg length <= 0"),
    (["box", "35", "25", "45", "--optimizer", "global", "--range", "1", "2", "3"], "--range takes 2 numbers"),
    (["box", "35", "25", "45", "--optimizer", "global", "--tolerance", "0"], "tolerance = 0.0"),
    (["box", "35", "25", "45", "--optimizer", "global", "--max-center-boxes", "0"], "must be >= 1"),
    (["box", "5", "50", "5"], "no assembly mode"),
])
def test_box_cli_errors(capsys, argv, message):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and message in err


def test_kernels_documented_default_range():
    assert PAPER_ROBOT.joint_range().tolist() == [[0.2 * 20.84, 2.5 * 20.84]] * 3
    assert kernels.DERIVATIONS  # the index and the search use only public kernels


@pytest.mark.slow
def test_a_cube_inside_the_range_stays_inside_it():
    """With inside=True the whole cube lies in the range: the half-width is at most the center's
    distance to the range's faces, and the certified search proves it the largest such cube."""
    c = np.array(EX1_OPTIMUM)
    bounds = [(v - 8.0, v + 3.0) for v in c]  # the free cube of d = 7.06 does not fit: 3 < 7.06
    b = boxes.optimize_cube(PAPER_ROBOT, c, "global", margin=0.01, bounds=bounds, inside=True, tolerance=0.02)
    lo, hi = np.array(bounds).T
    center, half = np.array(b.center), np.array(b.half_widths)
    assert np.all(center - half >= lo - 1e-9) and np.all(center + half <= hi + 1e-9)
    assert b.optimality.status == "certified" and b.optimality.gap <= 0.02
    assert half[0] <= b.distance.distance and b.certificate.status == "certified" and b.status == "certified"


def test_the_progress_shows_the_gap_closing_and_is_closed_by_an_interrupt(monkeypatch, capsys):
    """The bar shows the proved bounds and the queue, not the budget; an interrupt mid-search leaves it
    closed, so whatever is printed next starts a line of its own."""
    calls = {"n": 0}
    split = optimum._children

    def interrupted(*args):
        calls["n"] += 1
        if calls["n"] == 4:
            raise KeyboardInterrupt
        return split(*args)

    monkeypatch.setattr(optimum, "_children", interrupted)
    with pytest.raises(KeyboardInterrupt):
        optimum.largest_cube(PAPER_ROBOT, (41.6655, 24.8045, 44.1449), bounds=[(38, 45), (21, 28), (41, 48)], progress=True)
    err = capsys.readouterr().err
    last = err.replace("\r", "\n").rstrip("\n").splitlines()[-1]
    assert err.endswith("\n") and "boxes of centers" in last and "gap" in last and "queued" in last
    assert "100000" not in err  # the budget is a limit, not the goal
