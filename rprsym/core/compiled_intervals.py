"""The interval arithmetic compiled with numba (the optional extra ``rprsym[fast]``), box by box.

`Interval`'s operators run on whole arrays, each a few NumPy calls: about 2 ms of fixed cost per
batch of the certificates, whatever its size.  Compiled, one box at a time, the same operations
cost a few nanoseconds each.  What is compiled is the very source that runs without numba: the
pair operations of rprsym.core.interval_ops and the one-box sine and cosine of
rprsym.core.intervals (`sin_cos`), rebuilt (rprsym.core.jit.rebuilt) to call each other's compiled
versions.  So the compiled results are the NumPy ones, equal floats (tests/test_compiled_intervals.py:
only a NaN's payload and a zero's sign may differ, which no bound or verdict reads), and which one
runs is a matter of speed only.

Interval.sin and Interval.cos use `sin_cos` where `enabled()`.  `compile_twin` compiles a generated
kernel's interval twin (rprsym.model.compiled_kernels) the same way.  The on-disk cache is keyed by
SOURCES and rprsym.core.jit (which sets the compile options).  numba is imported the first time something here is compiled, never at import.
"""

import functools
import pathlib

import numpy as np

from . import interval_ops, intervals, jit

HERE = pathlib.Path(__file__).resolve().parent
# every source compiled into the functions here (numba's cache is keyed by all of them: rprsym.core.jit)
ENVIRONMENT = "RPRSYM_INTERVALS"
SOURCES = (HERE / "bounds.py", HERE / "interval_ops.py", HERE / "intervals.py", HERE / "compiled_intervals.py")


def enabled():
    """True where the compiled arithmetic is used, by the environment variable RPRSYM_INTERVALS: unset
    or empty, where numba is installed; "numba", always (MissingExtraError without it); "numpy", never
    (the NumPy arrays; the results are the same).  InvalidValueError for any other value."""
    return jit.chosen(ENVIRONMENT, "numba", "numpy")


def _sin_cos_loop(lo, hi, out):
    """out[:, i] = (sin lo, sin hi, cos lo, cos hi) over [lo[i], hi[i]] (intervals.sin_cos)."""
    for i in range(lo.shape[0]):
        out[0, i], out[1, i], out[2, i], out[3, i] = intervals.sin_cos(lo[i], hi[i])


@functools.cache
def compiled(sources=SOURCES):
    """{name: compiled function}: the pair operations ("iv", a namespace), the sine-cosine loop
    ("sin_cos") and intervals.sin_cos ("sin_cos_box"), compiled with the cache of `sources`."""
    decorate = jit.njit(sources, nogil=True)
    bounds = {name: decorate(getattr(intervals, name)) for name in ("up", "down")}  # core.bounds' functions
    ops = {}
    for name in interval_ops.OPERATIONS:
        ops[name] = decorate(jit.rebuilt(getattr(interval_ops, name), {**bounds, **ops}))
    iv = jit.namespace("interval_ops", ops)
    scope = {"ops": iv, **bounds}
    for name in ("sin_cos_at", "may_hold", "sin_cos"):
        scope[name] = decorate(jit.rebuilt(getattr(intervals, name), scope))
    loop = decorate(jit.rebuilt(_sin_cos_loop, {"intervals": jit.namespace("intervals", scope)}))
    return {"iv": iv, "sin_cos": loop, "sin_cos_box": scope["sin_cos"]}


def sin_cos(x):
    """(sin, cos) of an Interval x as Intervals, compiled: the bounds of Interval.sin and Interval.cos."""
    lo, hi = np.broadcast_arrays(x.lo, x.hi)
    flat_lo, flat_hi = np.ascontiguousarray(lo, dtype=float).ravel(), np.ascontiguousarray(hi, dtype=float).ravel()
    out = np.empty((4, flat_lo.size))
    compiled()["sin_cos"](flat_lo, flat_hi, out)
    out = out.reshape((4,) + lo.shape)
    return intervals.Interval.of_arrays(out[0], out[1]), intervals.Interval.of_arrays(out[2], out[3])


def compile_twin(loop, box, sources):
    """A generated kernel's interval twins compiled, (loop, box): the box's `iv` calls go to the
    compiled pair operations, the loop's to the compiled box; cached with `sources` (this module's
    and the twins' own)."""
    decorate = jit.njit(sources, nogil=True)
    box = decorate(jit.rebuilt(box, {"iv": compiled()["iv"]}))
    return decorate(jit.rebuilt(loop, {box.__name__: box})), box
