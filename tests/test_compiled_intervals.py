"""The compiled interval path (numba) gives the NumPy path's bounds and verdicts, bit for bit.

rprsym.core.compiled_intervals, rprsym.model.compiled_kernels and rprsym.distance.compiled_subboxes
compile the very pair operations the NumPy Intervals use; these tests hold them to that: equal bounds
of sin and cos and of every interval twin over random robots (scales 1e-3 to 1e3) and boxes, equal
sub-box verdicts (with a tolerance, with contact hints), and equal certificates with
RPRSYM_INTERVALS=numpy and without.  If a compiled operation rounded differently, or a twin evaluated
in another order, an equality here would break.
"""

import contextlib
import os
import pathlib

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from conftest import PAPER_ROBOT, manipulators, scaled
from rprsym import Robot, kernels
from rprsym.core import intervals
from rprsym.core.intervals import Interval
from rprsym.distance import forms
from rprsym.distance.certificates import certify_box
from rprsym.distance.contacts import nearby_contacts
from rprsym.distance.exact import exact_distance
from rprsym.distance.subboxes import Subboxes
from rprsym.model.balls import geometry_balls
from rprsym.model.tolerance import Tolerance

pytest.importorskip("numba")
from rprsym.core import compiled_intervals  # noqa: E402
from rprsym.distance import compiled_subboxes  # noqa: E402
from rprsym.model import compiled_kernels  # noqa: E402

EDGE_CENTER = (20.26966861807677, 40.8953676704966, 31.24383660747275)  # an edge contact (rho2, rho3): tests/test_distance.py


@contextlib.contextmanager
def numpy_path():
    """The NumPy Intervals run inside (RPRSYM_INTERVALS=numpy), the compiled ones after."""
    os.environ["RPRSYM_INTERVALS"] = "numpy"
    try:
        assert not compiled_intervals.enabled()
        yield
    finally:
        del os.environ["RPRSYM_INTERVALS"]
    assert compiled_intervals.enabled()


def _same(a, b):
    """Equal bounds, NaN where NaN."""
    return np.array_equal(a.lo, b.lo, equal_nan=True) and np.array_equal(a.hi, b.hi, equal_nan=True)


def _boxes(rng, n, L):
    """n random boxes of (rho1, theta1, alpha), some of them points, some a whole turn wide."""
    lo = np.column_stack([rng.uniform(0.05, 2.5, n) * L, rng.uniform(-7, 7, n), rng.uniform(-7, 7, n)])
    width = np.column_stack([rng.uniform(0, 0.3, n) * L, rng.uniform(0, 1.0, n), rng.uniform(0, 1.0, n)])
    width *= rng.choice([0.0, 1e-9, 1.0, 7.0], (n, 1), p=[0.2, 0.1, 0.6, 0.1])
    return lo, lo + width


def test_compiled_sine_and_cosine_are_the_numpy_bounds():
    rng = np.random.default_rng(0)
    a = np.concatenate([rng.uniform(-40, 40, 3000), np.arange(-16, 17) * np.pi / 4, [0.0, 5e-324, -1e-300, 1e6]])
    b = a + rng.uniform(0, 4, a.size) * rng.integers(0, 2, a.size)
    s, c = compiled_intervals.sin_cos(Interval(a, b))
    with numpy_path():
        x = Interval(a, b)
        assert _same(np.sin(x), s) and _same(np.cos(x), c)
        for i in range(0, a.size, 97):  # the one-box function, run by Python, is the same too
            assert intervals.sin_cos(a[i], b[i]) == (s.lo[i], s.hi[i], c.lo[i], c.hi[i])


@settings(max_examples=12)
@given(manipulators(), st.sampled_from([1e-3, 1.0, 1e3]), st.integers(0, 2**32 - 1))
def test_every_interval_twin_gives_the_numpy_kernels_bounds(m, unit, seed):
    m = scaled(m, unit)
    geometry = {k: Interval.enclosing(v) for k, v in geometry_balls(m).items()}
    lo, hi = _boxes(np.random.default_rng(seed), 200, m.scale)
    for name in kernels.interval_twins():
        X = [Interval(lo[:, j], hi[:, j]) for j in range(3)]
        compiled = compiled_kernels.evaluate(name, X, geometry)
        with numpy_path():
            expected = getattr(kernels, name)(*[Interval(lo[:, j], hi[:, j]) for j in range(3)], **geometry)
        assert compiled.shape == expected.shape and _same(compiled, expected), name


def _numpy_verdicts(problem, lo, hi):
    """Each sub-box's verdict by Subboxes' NumPy tests, in the certificate's order (L, S, then F)."""
    X = [Interval(lo[:, j], hi[:, j]) for j in range(3)]
    M = problem.points(X, 0.5 * (lo + hi))
    with np.errstate(invalid="ignore", over="ignore", divide="ignore"):
        tests = [problem.legs_outside(X, M), problem.singular_free(X, M), problem.aggregates.positive(X, M)]
    out = np.zeros(len(lo), dtype=np.int8)
    for verdict, pruned in zip((compiled_subboxes.F, compiled_subboxes.S, compiled_subboxes.L), tests[::-1]):
        out[pruned] = verdict
    return out


@pytest.mark.parametrize("case", ["plain", "tolerance", "contacts", "metres"])
def test_the_compiled_tests_give_each_subbox_the_numpy_verdict(case):
    robot, c, h, tolerance, contacts = PAPER_ROBOT, (20.0, 20.0, 20.0), (2.0, 2.0, 2.0), None, ()
    if case == "tolerance":
        tolerance = Tolerance.uniform(0.02)
    if case == "contacts":
        c, h = EDGE_CENTER, (2.9, 2.9, 2.9)
        contacts = nearby_contacts(robot, c)
    if case == "metres":
        robot = Robot(scaled(PAPER_ROBOT.manipulator, 1e-3))
        c, h = tuple(1e-3 * v for v in c), tuple(1e-3 * v for v in h)
    problem = Subboxes(robot, np.array(c), np.array(h), tolerance, contacts)
    with numpy_path():  # its IntervalKernels choose the NumPy kernels as they are built
        reference = Subboxes(robot, np.array(c), np.array(h), tolerance, contacts)
    assert problem.intervals.k.compiled and not reference.intervals.k.compiled
    rng = np.random.default_rng(1)
    n = 4000
    turn, rho = 2 * np.pi, problem.hi[0] - problem.lo[0]
    width = rng.choice([1, 1 / 4, 1 / 32, 1 / 128], (n, 3)) * np.array([rho, turn / 48, turn / 48])
    start = np.column_stack([problem.lo[0] + rng.uniform(0, 1, n) * (rho - width[:, 0]), rng.uniform(-np.pi, np.pi, (n, 2))])
    if contacts:  # half of them near the contacts' configurations, where the aggregates prune
        near = np.array([k.config for k in contacts])[rng.integers(0, len(contacts), n // 2)]
        start[: n // 2] = near - rng.uniform(0, 1, (n // 2, 3)) * width[: n // 2]
    lo, hi = start, start + width
    compiled = compiled_subboxes.prune(problem, lo, hi, 0.5 * (lo + hi))
    with numpy_path():
        expected = _numpy_verdicts(reference, lo, hi)
    assert np.array_equal(compiled, expected)
    assert len(set(expected)) >= 3  # the test exercises several tests, not only one
    if contacts:
        assert np.any(expected == compiled_subboxes.F)


def test_the_verdicts_do_not_depend_on_the_thread_count(monkeypatch):
    """A batch split among threads (chunks of at least PARALLEL_BATCH sub-boxes) gets each sub-box's
    verdict of one thread."""
    problem = Subboxes(PAPER_ROBOT, np.array([20.0, 20.0, 20.0]), np.full(3, 2.0), None, ())
    lo, hi = _boxes(np.random.default_rng(5), 5000, PAPER_ROBOT.length_scale)
    lo[:, 0], hi[:, 0] = problem.lo[0], problem.hi[0]
    mids = 0.5 * (lo + hi)
    verdicts = {}
    for count in ("1", "2", "7"):
        monkeypatch.setenv("RPRSYM_THREADS", count)
        verdicts[count] = compiled_subboxes.prune(problem, lo, hi, mids)
    assert np.array_equal(verdicts["1"], verdicts["2"]) and np.array_equal(verdicts["1"], verdicts["7"])
    assert len(set(verdicts["1"])) >= 2


def _record(cert):
    witness = None if cert.witness is None else tuple(cert.witness)
    return cert.status, cert.subboxes, witness, cert.modes


@pytest.mark.parametrize("batch", [1, 128])
def test_certificates_are_the_same_on_either_path(batch):
    hints = nearby_contacts(PAPER_ROBOT, EDGE_CENTER)
    cases = [((20, 20, 20), (1, 1, 1), {}), ((20, 20, 20), (4, 4, 4), {}), (EDGE_CENTER, (2.9,) * 3, {"contacts": hints}),
             ((20, 20, 20), (1, 1, 1), {"tolerance": Tolerance.uniform(0.01)})]
    for c, h, options in cases:
        compiled = certify_box(PAPER_ROBOT, c, h, interval_batch=batch, **options)
        with numpy_path():
            assert _record(certify_box(PAPER_ROBOT, c, h, interval_batch=batch, **options)) == _record(compiled)


def test_a_proof_is_the_same_on_either_path_and_verifies():
    """A proof's search tests its batches in intervals too (each leaf then confirmed in balls): the same
    proof document, leaf for leaf, compiled or not, and `rprsym check` verifies it."""
    from rprsym.proofs.checker import check_proof

    hints = nearby_contacts(PAPER_ROBOT, EDGE_CENTER)
    for c, h, options in [((20, 20, 20), (1, 1, 1), {}), (EDGE_CENTER, (2.9,) * 3, {"contacts": hints})]:
        compiled = certify_box(PAPER_ROBOT, c, h, proof=True, **options)
        with numpy_path():
            plain = certify_box(PAPER_ROBOT, c, h, proof=True, **options)
        assert _record(plain) == _record(compiled) and plain.proof == compiled.proof
        assert check_proof(compiled.proof).status == "verified"


@pytest.mark.parametrize("numpy", [False, True])
def test_an_interval_verdict_reaches_a_proof_only_where_balls_confirm_it(monkeypatch, numpy):
    """Intervals that called every sub-box free of S (a wrong enclosure) cannot certify a box that holds
    a singular point: each leaf is tested again in balls, so the search still refutes it, and a free box's
    proof still verifies."""
    from rprsym.distance import certificates
    from rprsym.proofs.checker import check_proof

    if numpy:
        monkeypatch.setenv("RPRSYM_INTERVALS", "numpy")
    real = certificates._verdicts

    def lying(problem, box_lo, box_hi, mids, in_intervals):
        if in_intervals:
            return np.full(len(box_lo), compiled_subboxes.S, dtype=np.int8)
        return real(problem, box_lo, box_hi, mids, in_intervals)

    monkeypatch.setattr(certificates, "_verdicts", lying)
    assert certify_box(PAPER_ROBOT, (20, 20, 20), (4, 4, 4), proof=True).status == "refuted"
    free = certify_box(PAPER_ROBOT, (20, 20, 20), (1, 1, 1), proof=True)
    assert free.status == "certified" and check_proof(free.proof).status == "verified"


@settings(max_examples=10)
@given(manipulators(), st.sampled_from([1e-3, 1.0, 1e3]), st.floats(0.8, 2.2), st.floats(0.003, 0.1))
def test_a_random_robots_certificate_is_the_same_on_either_path(m, unit, reach, half):
    """A robot nobody tuned for, in mm, m or km: a box around a joint vector of its workspace, certified,
    refuted or undecided alike on both paths, with the same sub-box count and witness."""
    robot = Robot(scaled(m, unit))
    L = robot.length_scale
    center = robot.joints_of(np.array([reach * L, 0.7, -0.4]))
    h = np.full(3, half * L)
    if np.any(center - h <= 0):
        return
    compiled = certify_box(robot, center, h, max_subboxes=40_000)
    with numpy_path():
        assert _record(certify_box(robot, center, h, max_subboxes=40_000)) == _record(compiled)


def test_the_exact_distance_is_the_same_on_either_path():
    compiled = exact_distance(PAPER_ROBOT, EDGE_CENTER)
    with numpy_path():
        assert exact_distance(PAPER_ROBOT, EDGE_CENTER) == compiled


def test_a_slice_of_an_interval_keeps_its_sine_and_cosine():
    x = Interval(np.array([0.0, 1.0, 2.0]), np.array([0.5, 1.5, 2.5]))
    s, c = np.sin(x), np.cos(x)
    part = x[1:]
    assert _same(np.sin(part), s[1:]) and _same(np.cos(part), c[1:])


def test_a_sum_of_terms_is_summed_from_the_left_with_no_zero_added():
    terms = [Interval(0.1, 0.2), Interval(1e-17), Interval(-0.3, 0.0)]
    assert _same(forms.total(terms), (terms[0] + terms[1]) + terms[2])
    assert forms.total([terms[0]]) is terms[0] and forms.total([]) == 0


def test_the_compiled_caches_are_keyed_by_every_source_and_the_compile_options(monkeypatch, tmp_path):
    """numba's own cache key holds neither the callees' code nor the compile options: a stale loop
    would survive an edit of either.  Every compiled file is in SOURCES, and a byte more in any of
    them, or in rprsym.core.jit (the options), moves the cache."""
    from rprsym.core import interval_ops, jit

    sources = compiled_subboxes.SOURCES
    twins = {pathlib.Path(box.__code__.co_filename).resolve() for _, box, _, _ in kernels.interval_twins().values()}
    used = {pathlib.Path(m.__file__).resolve() for m in (interval_ops, intervals, compiled_intervals, compiled_kernels, compiled_subboxes, kernels)}
    assert twins | used <= set(sources) and set(compiled_kernels.SOURCES) <= set(sources)
    copies = []
    for i, path in enumerate((jit.OPTIONS_SOURCE, *sources)):
        copies.append(tmp_path / f"{i}.py")
        copies[-1].write_bytes(path.read_bytes())
    monkeypatch.setattr(jit, "OPTIONS_SOURCE", copies[0])
    seen = {jit.cache_dir(copies[1:])}
    for copy in copies:
        copy.write_bytes(copy.read_bytes() + b"\n")
        seen.add(jit.cache_dir(copies[1:]))
    assert len(seen) == len(copies) + 1
    a, b = tmp_path / "a", tmp_path / "b"  # contents moved across a file boundary: another key
    a.write_bytes(b"xy"), b.write_bytes(b"z")
    first = jit.cache_dir([a, b])
    a.write_bytes(b"x"), b.write_bytes(b"yz")
    assert jit.cache_dir([a, b]) != first


@pytest.mark.parametrize("value, error", [("nmupy", "must be numba, numpy or empty"), ("1", "must be numba, numpy or empty")])
def test_a_wrong_choice_of_intervals_is_refused_by_name(monkeypatch, value, error):
    from rprsym.core.errors import InvalidValueError

    monkeypatch.setenv("RPRSYM_INTERVALS", value)
    with pytest.raises(InvalidValueError, match=error):
        certify_box(PAPER_ROBOT, (20, 20, 20), (1, 1, 1))
    monkeypatch.setenv("RPRSYM_INTERVALS", " NumPy ")
    assert not compiled_intervals.enabled()
    monkeypatch.setenv("RPRSYM_INTERVALS", "numba")
    assert compiled_intervals.enabled()


def test_asking_for_numba_without_it_names_the_extra(monkeypatch):
    from rprsym.core import jit
    from rprsym.core.errors import MissingExtraError

    monkeypatch.setattr(jit, "available", lambda: False)
    monkeypatch.setenv("RPRSYM_INTERVALS", "numba")
    with pytest.raises(MissingExtraError, match="rprsym\\[fast\\]"):
        compiled_intervals.enabled()
    monkeypatch.setenv("RPRSYM_INTERVALS", "")
    assert not compiled_intervals.enabled()


def test_decorating_on_threads_leaves_numbas_cache_dir_as_it_was():
    """jit.njit sets numba's one global CACHE_DIR while it decorates: threads decorating at once must
    neither mix their directories nor leave one behind."""
    import concurrent.futures

    from rprsym.core import jit

    numba = jit.load()
    before = numba.config.CACHE_DIR
    decorate = jit.njit(compiled_subboxes.SOURCES)

    def one(i):
        def f(x):
            return x + i
        return decorate(f)

    with concurrent.futures.ThreadPoolExecutor(8) as pool:
        list(pool.map(one, range(64)))
    assert numba.config.CACHE_DIR == before
