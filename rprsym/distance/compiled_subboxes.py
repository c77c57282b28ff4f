"""The free-box certificate's tests of a batch of sub-boxes in intervals, compiled with numba.

rprsym.distance.subboxes tests a batch of sub-boxes in Intervals (rprsym.core.intervals): test L,
test S and the KKT aggregates, each a few hundred NumPy calls over the whole batch, about 2 ms of
fixed cost whatever the batch's size.  Here the same tests run one sub-box at a time in a loop that
numba compiles (the optional extra ``rprsym[fast]``): the kernels' box twins
(``kernels.interval_twins()``), the pair operations of rprsym.core.interval_ops and the one-box sine
and cosine of rprsym.core.intervals, in the order subboxes evaluates them (its sums from the left,
rprsym.distance.forms).  So each sub-box gets the very bounds, and the very verdict, of the NumPy
path (tests/test_compiled_intervals.py checks it over random robots, boxes, tolerances and contacts), and which
path runs is a matter of speed only.

`prune(problem, box_lo, box_hi, mids)` gives each sub-box's verdict: KEPT, or pruned by test L, test
S or an aggregate (F), as the NumPy path would in that order.
"""

import concurrent.futures
import functools
import pathlib

import numpy as np

from ..core import compiled_intervals, intervals, jit, threads
from ..core import interval_ops as iv
from ..core.intervals import Interval
from ..model import compiled_kernels

KEPT, L, S, F = 0, 1, 2, 3  # a sub-box's verdict
PARALLEL_BATCH = 512  # sub-boxes a thread takes at least (~0.6 ms): a smaller share costs more to start than it saves
SOURCES = compiled_kernels.SOURCES + (pathlib.Path(__file__).resolve(),)  # what the compiled loop is built from
BOXES = ("slice_leg_lengths_squared", "slice_leg_lengths_jacobian", "slice_leg_lengths", "slice_function",
         "slice_function_gradient", "slice_leg_lengths_geometry_jacobian", "slice_function_geometry_gradient")
# the kernels' box twins, as Python: `_compiled` replaces each with its compiled version
(slice_leg_lengths_squared_box, slice_leg_lengths_jacobian_box, slice_leg_lengths_box, slice_function_box,
 slice_function_gradient_box, slice_leg_lengths_geometry_jacobian_box,
 slice_function_geometry_gradient_box) = (compiled_kernels.twins()[name][1] for name in BOXES)


def _pair(array, j):
    return (array[j, 0], array[j, 1])


def _geometry(array):
    """The six geometry pairs of a (6, 2) array."""
    return (_pair(array, 0), _pair(array, 1), _pair(array, 2), _pair(array, 3), _pair(array, 4), _pair(array, 5))


def _columns(x0, x1, x2):
    """A box twin's coordinate columns: (rho1, theta1, alpha, sin theta1, cos theta1, sin alpha, cos alpha)."""
    t = intervals.sin_cos(x1[0], x1[1])
    a = intervals.sin_cos(x2[0], x2[1])
    return (x0, x1, x2, (t[0], t[1]), (t[2], t[3]), (a[0], a[1]), (a[2], a[3]))


def _below(b, t):
    return b[1] < t and not np.isnan(b[0])


def _above(b, t):
    return b[0] > t and not np.isnan(b[1])


def _excludes_zero(b):
    return _above(b, 0.0) or _below(b, 0.0)


def _along_lengths(dg, start, columns, offsets):
    """forms.along_lengths on one box: dg[start:start + 6] the pairs of df/dg; columns (n, 6, 2) and
    offsets (n, 2) the lengths' terms ((0, 0) for none, as 0 + ... in forms.total)."""
    if columns.shape[0] == 0:
        return (0.0, 0.0)
    out = (0.0, 0.0)
    for l in range(columns.shape[0]):
        inner = iv.mul(dg[start], _pair(columns[l], 0))
        for j in range(1, 6):
            inner = iv.add(inner, iv.mul(dg[start + j], _pair(columns[l], j)))
        term = iv.mul(inner, _pair(offsets, l))
        out = term if l == 0 else iv.add(out, term)
    return out


def _mean_value(at, d, start, offsets):
    """at + d[start] off0 + d[start + 1] off1 + d[start + 2] off2, summed as forms.total."""
    s = iv.mul(d[start], offsets[0])
    s = iv.add(s, iv.mul(d[start + 1], offsets[1]))
    s = iv.add(s, iv.mul(d[start + 2], offsets[2]))
    return iv.add(at, s)


def _legs_outside(X, M, cx, cm, K, E, bounds, squares, lengths, columns, offsets):
    """Subboxes.legs_outside on one box."""
    r = slice_leg_lengths_squared_box(*cx, *K)
    if (_below(r[0], squares[0, 1]) or _above(r[0], squares[1, 1]) or _below(r[1], squares[0, 2])
            or _above(r[1], squares[1, 2])):
        return True
    off = (iv.sub(X[0], M[0]), iv.sub(X[1], M[1]), iv.sub(X[2], M[2]))
    dz = slice_leg_lengths_jacobian_box(*cx, *K)
    drawing = slice_leg_lengths_box(*cm, *E)
    # without lengths, a tuple of the same type (numba types both branches alike), never read
    dg = slice_leg_lengths_geometry_jacobian_box(*cx, *K) if lengths else dz + dz
    for k in range(2):
        b = _mean_value(drawing[k], dz, 3 * k, off)
        if lengths:
            b = iv.add(b, _along_lengths(dg, 6 * k, columns, offsets))
        if _below(b, bounds[0, k + 1]) or _above(b, bounds[1, k + 1]):
            return True
    return False


def _singular_free(X, M, cx, cm, K, E, lengths, columns, offsets):
    """The verdict of Subboxes.singular_free on one box."""
    if _excludes_zero(slice_function_box(*cx, *K)[0]):
        return True
    grad = slice_function_gradient_box(*cx, *K)
    off = (iv.sub(X[0], M[0]), iv.sub(X[1], M[1]), iv.sub(X[2], M[2]))
    if _excludes_zero(_mean_value(slice_function_box(*cm, *K)[0], grad, 0, off)):
        return True
    if not lengths:
        return False
    dg = slice_function_geometry_gradient_box(*cx, *K)
    s = iv.add(_mean_value(slice_function_box(*cm, *E)[0], grad, 0, off), _along_lengths(dg, 0, columns, offsets))
    return _excludes_zero(s)


def _aggregate_positive(X, M, cx, cm, E, bounds, weights, sides, mus):
    """Aggregates.positive on one box (weights, sides (n, 3) and mus (n,) its items; bounds the box's)."""
    legs = slice_leg_lengths_box(*cm, *E)
    at = slice_function_box(*cm, *E)[0]
    dz = slice_leg_lengths_jacobian_box(*cx, *E)
    ds = slice_function_gradient_box(*cx, *E)
    off = (iv.sub(X[0], M[0]), iv.sub(X[1], M[1]), iv.sub(X[2], M[2]))
    rho = (M[0], legs[0], legs[1])
    for a in range(weights.shape[0]):
        mu = (mus[a], mus[a])
        f = iv.mul(at, mu)
        t, first = (0.0, 0.0), True
        for i in range(3):
            if weights[a, i] > 0:
                w = weights[a, i] * sides[a, i]
                b = bounds[1, i] if sides[a, i] > 0 else bounds[0, i]
                term = iv.mul(iv.sub(rho[i], (b, b)), (w, w))
                t, first = (term if first else iv.add(t, term)), False
        f = iv.add(f, t)
        for j in range(3):
            u, first = (0.0, 0.0), True
            for i in range(3):
                if weights[a, i] > 0:
                    w = weights[a, i] * sides[a, i]
                    if i == 0:  # d rho1/dz = (1, 0, 0): a float, as in Aggregates.positive
                        v = w * (1.0 if j == 0 else 0.0)
                        term = (v, v)
                    else:
                        term = iv.mul(dz[3 * (i - 1) + j], (w, w))
                    u, first = (term if first else iv.add(u, term)), False
            f = iv.add(f, iv.mul(iv.add(iv.mul(ds[j], mu), u), off[j]))
        if f[0] > 0 and not np.isnan(f[1]):
            return True
    return False


def _prune_loop(box_lo, box_hi, mids, k_geometry, e_geometry, bounds, squares, lengths, columns, offsets,
                weights, sides, mus, out):
    """out[i] = the verdict of sub-box i (KEPT, L, S or F), in the NumPy path's order of tests."""
    K, E = _geometry(k_geometry), _geometry(e_geometry)
    for i in range(box_lo.shape[0]):
        X = ((box_lo[i, 0], box_hi[i, 0]), (box_lo[i, 1], box_hi[i, 1]), (box_lo[i, 2], box_hi[i, 2]))
        M = ((mids[i, 0], mids[i, 0]), (mids[i, 1], mids[i, 1]), (mids[i, 2], mids[i, 2]))
        cx, cm = _columns(X[0], X[1], X[2]), _columns(M[0], M[1], M[2])
        if _legs_outside(X, M, cx, cm, K, E, bounds, squares, lengths, columns, offsets):
            out[i] = 1
        elif _singular_free(X, M, cx, cm, K, E, lengths, columns, offsets):
            out[i] = 2
        elif weights.shape[0] > 0 and _aggregate_positive(X, M, cx, cm, E, bounds, weights, sides, mus):
            out[i] = 3
        else:
            out[i] = 0


@functools.cache
def _compiled():
    """_prune_loop compiled with its callees (numba; cached on disk with their sources)."""
    decorate = jit.njit(SOURCES, nogil=True)
    base = compiled_intervals.compiled()
    scope = {"iv": base["iv"], "intervals": jit.namespace("intervals", {"sin_cos": base["sin_cos_box"]})}
    scope.update({f"{name}_box": compiled_kernels.compiled_twins(name)[1] for name in BOXES})
    for name in ("_pair", "_geometry", "_columns", "_below", "_above", "_excludes_zero", "_along_lengths",
                 "_mean_value", "_legs_outside", "_singular_free", "_aggregate_positive", "_prune_loop"):
        scope[name] = decorate(jit.rebuilt(globals()[name], scope))
    return scope["_prune_loop"]


def _bounds(x):
    """(lo, hi) of an Interval or a float as a pair of floats."""
    x = Interval.of(x)
    return float(x.lo), float(x.hi)


def prune(problem, box_lo, box_hi, mids):
    """Each sub-box's verdict (KEPT, L, S or F; (n,) int8) of the certificate's tests (a
    subboxes.Subboxes) on the sub-boxes box_lo, box_hi (n, 3), with midpoints mids (n, 3).  A batch of
    at least 2 x PARALLEL_BATCH runs in chunks on rprsym.core.threads.count() threads (one inside a
    pool's task); each verdict depends on its sub-box alone, so not on the thread count."""
    a = problem.intervals
    k = np.array([_bounds(a.k.geometry[g]) for g in ("a2x", "a3x", "a3y", "d1", "b3x", "b3y")])
    e = np.array([_bounds(a.exact.geometry[g]) for g in ("a2x", "a3x", "a3y", "d1", "b3x", "b3y")])
    lengths = a.lengths is not None
    terms = a.lengths or []
    columns = np.array([[_bounds(c[j]) for j in range(6)] for c, _ in terms]).reshape(len(terms), 6, 2)
    offsets = np.array([_bounds(o) for _, o in terms]).reshape(len(terms), 2)
    items = problem.aggregates.items
    weights = np.array([a_ for a_, _, _ in items], dtype=float).reshape(len(items), 3)
    sides = np.array([s for _, s, _ in items], dtype=float).reshape(len(items), 3)
    mus = np.array([float(mu) for _, _, mu in items], dtype=float)
    out = np.empty(len(box_lo), dtype=np.int8)
    boxes = [np.ascontiguousarray(x, dtype=float) for x in (box_lo, box_hi, mids)]
    constants = (k, e, np.array(a.bounds, dtype=float), np.array(a.squares, dtype=float), lengths, columns, offsets,
                 weights, sides, mus)

    loop = _compiled()  # compiled (or loaded) here, once, before any thread starts

    def run(rows):  # the loop releases the GIL (nogil): chunks of rows run on threads at once
        loop(*(x[rows] for x in boxes), *constants, out[rows])

    workers = min(threads.count(), len(out) // PARALLEL_BATCH)
    cuts = np.linspace(0, len(out), max(workers, 1) + 1).astype(int)
    chunks = [slice(int(i), int(j)) for i, j in zip(cuts[:-1], cuts[1:])]
    if len(chunks) == 1:
        run(chunks[0])
    else:
        with concurrent.futures.ThreadPoolExecutor(len(chunks)) as pool:
            list(pool.map(run, chunks))
    return out
