"""Intervals on float arrays (rprsym.core.intervals): every result encloses the exact one.

Against exact rationals (+ - * /), against arb at 300 bits (sqrt, sin, cos and the kernels at points)
and against many sampled float values of the kernels over random boxes of random robots and scales.
"""

import ast
import pathlib
from fractions import Fraction

import numpy as np
import pytest
from flint import arb, ctx
from hypothesis import given
from hypothesis import strategies as st

from rprsym import Manipulator, kernels
from rprsym.core.intervals import Interval, check_arithmetic
from rprsym.model.balls import geometry_balls

GENERATED = pathlib.Path(kernels.__file__).parent / "_generated"
floats = st.floats(min_value=-1e6, max_value=1e6, allow_nan=False)


def _holds(interval, exact):
    """lo <= exact <= hi for a Fraction (the bounds may be infinite)."""
    lo, hi = float(interval.lo), float(interval.hi)
    return (lo == -np.inf or Fraction(lo) <= exact) and (hi == np.inf or exact <= Fraction(hi))


@given(floats, floats, floats, floats)
def test_the_four_operations_enclose_the_exact_rational_results(a, b, c, d):
    x, y = Interval(min(a, b), max(a, b)), Interval(min(c, d), max(c, d))
    for u in (min(a, b), max(a, b)):
        for v in (min(c, d), max(c, d)):
            fu, fv = Fraction(u), Fraction(v)
            assert _holds(x + y, fu + fv) and _holds(x - y, fu - fv) and _holds(x * y, fu * fv)
            if v != 0 and not (y.lo <= 0 <= y.hi):
                assert _holds(x / y, fu / fv)
    sq = x.square()  # one variable squared: >= 0
    assert _holds(sq, Fraction(a) ** 2) and _holds(sq, Fraction(b) ** 2) and float(sq.lo) >= 0
    # one Interval object as two factors is two variables over one range: every product of its end points
    assert _holds(x * x, Fraction(a) * Fraction(b))


def test_one_interval_given_for_two_arguments_is_two_variables():
    """The reviewer's case: theta1 and alpha given the same object; x * x was taken for a square (their
    sines, kept on the object, were one object too), and some of such enclosures came out
    narrower than with two objects: an enclosure must not depend on which objects hold the ranges."""
    m = Manipulator.paper()
    geometry = {k: Interval.enclosing(v) for k, v in geometry_balls(m).items()}
    rng = np.random.default_rng(0)
    lo = rng.uniform(-3, 3, 50)
    hi = lo + rng.uniform(0, 2, 50)
    T = Interval(lo, hi)
    R = Interval(np.full(50, 20.0), np.full(50, 21.0))
    out = kernels.slice_function_geometry_gradient(R, T, T, **geometry)
    apart = kernels.slice_function_geometry_gradient(R, T, Interval(lo.copy(), hi.copy()), **geometry)
    assert np.array_equal(out.lo, apart.lo) and np.array_equal(out.hi, apart.hi)
    r, t1, t2 = (rng.uniform(a, b, (2000, 50)) for a, b in ((20.0, 21.0), (lo, hi), (lo, hi)))
    values = kernels.slice_function_geometry_gradient(r, t1, t2, **m.kernel_geometry)  # (2000, 50, 6)
    slack = 1e-9 * np.abs(values).max()
    assert np.all(values >= out.lo - slack) and np.all(values <= out.hi + slack)


@pytest.fixture
def precise():
    old = ctx.prec
    ctx.prec = 300
    yield
    ctx.prec = old


def _contains_ball(lo, hi, ball):
    """The 300-bit ball's midpoint, within 1e-90 relative of the exact value, lies in [lo, hi]."""
    mid = arb(ball).mid()
    return bool(arb(float(lo)) <= mid and mid <= arb(float(hi)))


def test_sin_cos_and_sqrt_enclose_the_exact_values_at_points(precise):
    rng = np.random.default_rng(0)
    x = np.concatenate([rng.uniform(-10, 10, 2000), np.arange(-8, 9) * np.pi / 4, [0.0, 1e-300, 5e-324, 1e6, 2.0**40]])
    s, c = np.sin(Interval(x)), np.cos(Interval(x))
    r = np.sqrt(Interval(np.abs(x)))
    for i, v in enumerate(x):
        a = arb(float(v))
        assert _contains_ball(s.lo[i], s.hi[i], a.sin()) and _contains_ball(c.lo[i], c.hi[i], a.cos())
        assert _contains_ball(r.lo[i], r.hi[i], abs(a).sqrt())
    assert np.max((s.hi - s.lo)[:2000]) < 2e-14  # tens of ulps: the reduction and the polynomial's rounding bound


def test_sin_and_cos_over_intervals_hold_every_sampled_value_and_their_extrema():
    rng = np.random.default_rng(1)
    a = rng.uniform(-7, 7, 2000)
    b = a + rng.uniform(0, 3, 2000) * rng.integers(0, 2, 2000)  # some point intervals
    t = np.linspace(a, b, 300)
    for f in (np.sin, np.cos):
        out = f(Interval(a, b))
        assert np.all(f(t) >= out.lo) and np.all(f(t) <= out.hi)
    assert np.all(np.sin(Interval(-0.1, 2 * np.pi + 0.1)).lo == -1.0)


def _number(node):
    """The exact value of a literal number or a negated one (a node), else None."""
    if isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.USub):
        value = _number(node.operand)
        return None if value is None else -value
    return Fraction(node.value) if isinstance(node, ast.Constant) and isinstance(node.value, (int, float)) else None


def test_the_generated_kernels_literals_are_dyadic():
    """Intervals take a kernel's Python numbers as exact: each must be a float exactly (1/2, -1.0),
    or a new kernel's 1/3 would enter unenclosed."""
    for path in GENERATED.glob("*.py"):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.BinOp) and isinstance(node.op, ast.Div) and None not in (_number(node.left), _number(node.right)):
                q = _number(node.left) / _number(node.right)  # -1/3 parses as (-1)/3
                assert Fraction(float(q)) == q, (path.name, ast.unparse(node))
            if isinstance(node, ast.Call) and node.args and all(_number(a) is not None for a in node.args):
                raise AssertionError(f"{path.name}: {ast.unparse(node)} is a rounded float the kernels would take as exact")
            if isinstance(node, ast.Constant) and isinstance(node.value, float):
                assert Fraction(node.value) == Fraction(repr(node.value)), (path.name, node.value)


CERTIFICATE_KERNELS = ("slice_function", "slice_function_gradient", "slice_leg_lengths", "slice_leg_lengths_squared",
                       "slice_leg_lengths_jacobian", "slice_function_geometry_gradient", "slice_leg_lengths_geometry_jacobian")


def _robot(seed):
    rng = np.random.default_rng(seed)
    scale = 10.0 ** rng.uniform(-3, 3)
    while True:
        d1, d2, d3 = rng.uniform(0.3, 1.0, 3)
        if d1 + d2 > d3 and d2 + d3 > d1 and d1 + d3 > d2:
            break
    return Manipulator(a2x=scale * rng.uniform(0.5, 1.5), a3x=scale * rng.uniform(-0.5, 1.0), a3y=scale * rng.uniform(0.3, 1.2),
                       d1=scale * d1, d2=scale * d2, d3=scale * d3)


@pytest.mark.parametrize("seed", range(4))
def test_the_kernels_on_intervals_hold_the_exact_value_at_the_midpoint_and_every_sample(seed, precise):
    """Random boxes of (rho1, theta1, alpha) on a random robot (scale 1e-3 to 1e3): every interval
    result holds the 300-bit arb value at the box's midpoint and the float values at 64 samples (to
    their own rounding, 1e-11 of the kernel's largest value)."""
    m = _robot(seed) if seed else Manipulator.paper()
    L = max(m.a2x, m.d1, m.d2, m.d3, abs(m.a3x) + m.a3y)
    geometry = {k: Interval.enclosing(v) for k, v in geometry_balls(m).items()}
    rng = np.random.default_rng(seed)
    n = 60
    lo = np.column_stack([rng.uniform(0.2, 2.5, n) * L, rng.uniform(-np.pi, np.pi, n), rng.uniform(-np.pi, np.pi, n)])
    width = np.column_stack([rng.uniform(0, 0.2, n) * L, rng.uniform(0, 0.5, n), rng.uniform(0, 0.5, n)]) * rng.integers(0, 2, (n, 1))
    hi = lo + width
    X = [Interval(lo[:, j], hi[:, j]) for j in range(3)]
    samples = lo[:, None, :] + rng.random((n, 64, 3)) * width[:, None, :]
    ball_geometry = geometry_balls(m)
    for name in CERTIFICATE_KERNELS:
        kernel = getattr(kernels, name)
        out = kernel(*X, **geometry)
        values = kernel(*np.moveaxis(samples, -1, 0), **m.kernel_geometry)  # (n, 64, ...)
        slack = 1e-11 * np.max(np.abs(values))  # the float values' own rounding, at the kernel's scale
        assert np.all(values >= out.lo[:, None] - slack) and np.all(values <= out.hi[:, None] + slack), name
        mids = 0.5 * (lo + hi)
        for i in range(0, n, 7):
            ball = np.asarray(kernel(*(arb(float(v)) for v in mids[i]), **ball_geometry), dtype=object).ravel()
            for j, b in enumerate(ball):
                assert _contains_ball(out.lo[i].ravel()[j], out.hi[i].ravel()[j], b), (name, i, j)


def test_this_process_rounds_to_nearest_and_keeps_subnormals():
    check_arithmetic()


def test_an_interval_keeps_its_own_copy_of_the_bounds():
    """The reviewer's case: the caller's buffer changed after Interval(a, b) changed the interval, and
    its sine, kept on it, no longer held sin over the new range."""
    a, b = np.array([0.0]), np.array([0.1])
    x = Interval(a, b)
    np.sin(x)
    b[:] = 3.0
    assert float(x.hi[0]) == 0.1 and float(np.sin(x).hi[0]) < 0.2


def test_a_nan_bound_is_never_certain():
    """The reviewer's case: [nan, 2] ** -1 gave [0.5, nan], which `positive` called certain."""
    x = Interval(np.array([np.nan, 1.0]), np.array([2.0, np.nan]))
    for y in (x ** -1, 1.0 / x, x, x * x, x + 1.0):
        assert not np.any(y.positive()) and not np.any(y.negative())
    with np.errstate(invalid="ignore"):  # 0 x inf
        assert not np.any((Interval(0.0) * Interval(-np.inf, np.inf)).positive())
