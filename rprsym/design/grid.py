"""The grid of a design sweep: parameters, their values, and the geometry of a grid point.

A sweep varies any of a2x, a3x, a3y, d1, d2, d3 (overrides of a base robot, the paper's by
default) or `scale` (all lengths multiplied).
"""

import numpy as np

from ..core.errors import InvalidSweepError
from ..model.geometry import LENGTH_FIELDS, Manipulator

PARAMETERS = LENGTH_FIELDS + ("scale",)
MAX_VALUES = 10_000  # values of one parameter
MAX_POINTS = 10_000  # geometries of one sweep (each takes seconds to minutes)


def parse_param(spec):
    """'d1=12:22:11' -> ('d1', 11 values from 12 to 22); 'd1=15' -> ('d1', [15.0])."""
    shape = f"parameter {spec!r} must look like name=start:stop:count or name=value"
    name, sep, rng = str(spec).partition("=")
    name, parts = name.strip(), rng.split(":")
    if not sep or len(parts) not in (1, 3):
        raise InvalidSweepError(shape)
    if name not in PARAMETERS:
        raise InvalidSweepError(f"unknown parameter {name!r}: use one of {', '.join(PARAMETERS)}")
    try:
        ends = [float(x) for x in parts[:2]]
    except ValueError:
        raise InvalidSweepError(shape) from None
    if not all(np.isfinite(ends)):
        raise InvalidSweepError(f"parameter {spec!r}: {name} must be finite")
    if len(parts) == 1:
        return name, ends
    if not parts[2].strip().isdigit():
        raise InvalidSweepError(f"parameter {spec!r}: the count {parts[2]!r} must be a whole number")
    (lo, hi), n = ends, int(parts[2])
    if n < 1:
        raise InvalidSweepError(f"parameter {spec!r}: the count {n} must be >= 1 (empty range)")
    if n > MAX_VALUES:
        raise InvalidSweepError(f"parameter {spec!r}: the count {n} is above the limit {MAX_VALUES}")
    if n > 1 and hi <= lo:
        raise InvalidSweepError(f"parameter {spec!r}: empty range (stop {hi:g} <= start {lo:g})")
    return name, [float(v) for v in np.linspace(lo, hi, n)]


def grid(parameters):
    """All combinations of {name: values}: a list of {name: value} dicts, in a fixed order;
    InvalidSweepError beyond MAX_POINTS geometries."""
    names = list(parameters)
    if len(set(names)) != len(names):
        raise InvalidSweepError("a parameter is given twice")
    size = int(np.prod([len(parameters[n]) for n in names], dtype=float))
    if size > MAX_POINTS:
        raise InvalidSweepError(f"the grid has {size} geometries, above the limit {MAX_POINTS}: sweep it in parts")
    mesh = np.meshgrid(*[parameters[n] for n in names], indexing="ij")
    return [{n: float(m.ravel()[i]) for n, m in zip(names, mesh)} for i in range(mesh[0].size)] if names else [{}]


def geometry(point, base=None):
    """The Manipulator of a grid point: base (default: the paper's robot) with overrides, then scale."""
    base = base or Manipulator.paper()
    values = {k: getattr(base, k) for k in LENGTH_FIELDS}
    values.update({k: v for k, v in point.items() if k != "scale"})
    s = point.get("scale", 1.0)
    return Manipulator(**{k: v * s for k, v in values.items()}, name="sweep")
