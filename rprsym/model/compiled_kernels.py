"""The certificates' kernels on Intervals, compiled with numba (the optional extra ``rprsym[fast]``).

`evaluate(name, args, geometry)` gives what ``kernels.<name>(*args, **geometry)`` gives on Intervals
(rprsym.core.intervals), the same bounds (equal floats), from the kernel's generated interval twin
(``kernels.interval_twins()``) compiled by rprsym.core.compiled_intervals: one box at a time, a few
nanoseconds an operation, where the NumPy kernel pays a few NumPy calls an operation over the whole
batch.  sin and cos of the angles are the Intervals' own (compiled too, and kept on each Interval:
one enclosure serves every kernel of a batch).

rprsym.model.balls.IntervalKernels calls this where rprsym.core.compiled_intervals.enabled() (numba
installed; RPRSYM_INTERVALS=numpy keeps the NumPy kernels, whose results are the same).
"""

import functools
import pathlib

import numpy as np

from .. import kernels
from ..core import compiled_intervals
from ..core.intervals import Interval

GENERATED = pathlib.Path(kernels.__file__).resolve().parent / "_generated"
SOURCES = compiled_intervals.SOURCES + (GENERATED / "slice_intervals.py", GENERATED / "sensitivity_intervals.py",
                                        GENERATED.parent / "kernels.py", pathlib.Path(__file__).resolve())


@functools.cache
def twins():
    """kernels.interval_twins(), read once."""
    return kernels.interval_twins()


def has_twin(name):
    """True when kernel `name` has an interval twin."""
    return name in twins()


@functools.cache
def compiled_twins(name):
    """Kernel `name`'s interval twins (on a batch, on one box), compiled (numba; cached on disk)."""
    loop, box, _, _ = twins()[name]
    return compiled_intervals.compile_twin(loop, box, SOURCES)


def evaluate(name, args, geometry):
    """kernels.<name>(*args, **geometry) on Intervals, compiled: an Interval of shape (n,) + the kernel's
    output shape.  args: the coordinates (Intervals or floats, broadcast to (n,)); geometry: the
    kernels' geometry {a2x, ..., b3y: Interval}."""
    _, _, columns, shape = twins()[name]
    coordinates = [Interval.of(a) for a in args]
    n = np.broadcast_shapes(*(c.shape for c in coordinates))
    named = dict(zip(columns, coordinates))
    for angle in [c for c in columns[: len(coordinates)] if c in ("theta1", "theta2", "theta3", "alpha")]:
        named[f"sin_{angle}"], named[f"cos_{angle}"] = np.sin(named[angle]), np.cos(named[angle])  # kept on the Interval
    lo = np.empty(n + (len(columns),))
    hi = np.empty_like(lo)
    for j, c in enumerate(columns):
        lo[..., j], hi[..., j] = named[c].lo, named[c].hi
    g = np.array([[geometry[k].lo, geometry[k].hi] for k in ("a2x", "a3x", "a3y", "d1", "b3x", "b3y")], dtype=float)
    lo, hi = lo.reshape(-1, len(columns)), hi.reshape(-1, len(columns))
    size = int(np.prod(shape))
    out_lo, out_hi = np.empty((lo.shape[0], size)), np.empty((lo.shape[0], size))
    compiled_twins(name)[0](lo, hi, g, out_lo, out_hi)
    return Interval.of_arrays(out_lo.reshape(n + shape), out_hi.reshape(n + shape))
