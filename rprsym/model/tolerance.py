"""Manufacturing tolerances: the box of the six lengths within which every built robot lies.

A robot is made within tolerances: each of a2x, a3x, a3y, d1, d2, d3 within +- delta_i of its drawing
(length unit of the robot).  Every manipulator whose six parameters lie in that box is "a built robot";
a certificate under tolerance holds for all of them (rprsym.distance.robust).  The box is given as a
`[tolerance]` table of the geometry TOML (any of the six keys; the others are exact) or uniformly
(`Tolerance.uniform(delta)`, the CLI's `--geometry-tolerance DELTA`).  Every built robot must be a
valid manipulator: `check` refuses a box that holds a flat platform, A2 off the positive x-axis or A3 on
A1 or A2.
"""

import dataclasses
import itertools
import math
from collections.abc import Mapping
from fractions import Fraction

from ..core.checks import number
from ..core.errors import GeometryFileError, InvalidGeometryError
from .geometry import LENGTH_FIELDS, Manipulator, read_document


@dataclasses.dataclass(frozen=True)
class Tolerance:
    """The half-widths of the box of built robots around a drawing.

    A built robot's lengths lie within the drawing's +- these (length unit, >= 0), independently.

    Attributes
    ----------
    a2x, a3x, a3y, d1, d2, d3 : float
        The tolerance of each length of `rprsym.Manipulator`, length unit, >= 0.

    Examples
    --------
    >>> from rprsym.model.tolerance import Tolerance
    >>> Tolerance.uniform(0.05).d1
    0.05
    """

    a2x: float = 0.0
    a3x: float = 0.0
    a3y: float = 0.0
    d1: float = 0.0
    d2: float = 0.0
    d3: float = 0.0

    def __post_init__(self):
        for field in LENGTH_FIELDS:
            value = number(getattr(self, field), f"tolerance on {field}", InvalidGeometryError)
            if value < 0:
                raise InvalidGeometryError(f"tolerance on {field} = {value!r} must be >= 0")
            object.__setattr__(self, field, value)

    @classmethod
    def uniform(cls, delta):
        """Every length +- delta."""
        d = number(delta, "geometry tolerance", InvalidGeometryError)
        if d < 0:
            raise InvalidGeometryError(f"geometry tolerance = {d!r} must be >= 0")
        return cls(*([d] * len(LENGTH_FIELDS)))

    @classmethod
    def from_mapping(cls, table, source="tolerance"):
        """From a mapping of some of a2x, a3x, a3y, d1, d2, d3 (GeometryFileError for an unknown key)."""
        if not isinstance(table, Mapping):
            raise GeometryFileError(f"{source}: [tolerance] must be a table of a2x, a3x, a3y, d1, d2, d3, got {table!r}")
        unknown = sorted(set(table) - set(LENGTH_FIELDS))
        if unknown:
            raise GeometryFileError(f"{source}: [tolerance] has unknown key(s) {', '.join(unknown)}")
        return cls(**dict(table))

    @classmethod
    def from_toml(cls, path):
        """The [tolerance] table of a geometry file, or None when it has none."""
        document = read_document(path)
        return cls.from_mapping(document["tolerance"], str(path)) if "tolerance" in document else None

    @property
    def widths(self):
        """{field: half-width}."""
        return {f: getattr(self, f) for f in LENGTH_FIELDS}

    @property
    def exact(self):
        """True when every half-width is 0: the only built robot is the drawing."""
        return not any(self.widths.values())

    def check(self, manipulator):
        """InvalidGeometryError unless every robot of the box is a valid manipulator (named by the value)."""
        m, t = manipulator, self
        lo = {f: getattr(m, f) - getattr(t, f) for f in LENGTH_FIELDS}
        hi = {f: getattr(m, f) + getattr(t, f) for f in LENGTH_FIELDS}
        if lo["a2x"] <= 0:
            raise InvalidGeometryError(f"tolerance on a2x = {t.a2x!r}: a built robot has a2x <= 0 (a2x = {m.a2x!r})")
        for f in ("d1", "d2", "d3"):
            if lo[f] <= 0:
                raise InvalidGeometryError(f"tolerance on {f} = {getattr(t, f)!r}: a built robot has {f} <= 0")
        for a, b, c in (("d1", "d2", "d3"), ("d2", "d3", "d1"), ("d3", "d1", "d2")):
            if lo[a] + lo[b] <= hi[c]:
                raise InvalidGeometryError(f"tolerances on d1, d2, d3 = {t.d1!r}, {t.d2!r}, {t.d3!r}: a built robot's platform is "
                                           f"flat ({c} can reach {a} + {b})")
        near_a1 = lo["a3x"] <= 0 <= hi["a3x"] and lo["a3y"] <= 0 <= hi["a3y"]
        gap_lo, gap_hi = lo["a3x"] - hi["a2x"], hi["a3x"] - lo["a2x"]
        near_a2 = gap_lo <= 0 <= gap_hi and lo["a3y"] <= 0 <= hi["a3y"]
        if near_a1 or near_a2:
            raise InvalidGeometryError(f"tolerances on a2x, a3x, a3y = {t.a2x!r}, {t.a3x!r}, {t.a3y!r}: a built robot has A3 on "
                                       f"{'A1' if near_a1 else 'A2'}")
        return self

    def corners(self, manipulator):
        """The built robots at the box's corners (over the parameters with a tolerance), as Manipulators."""
        free = [f for f in LENGTH_FIELDS if getattr(self, f) > 0]
        for signs in itertools.product((-1.0, 1.0), repeat=len(free)):
            yield self.shifted(manipulator, dict(zip(free, signs)))

    def shifted(self, manipulator, signs):
        """The built robot with each parameter moved by sign x its tolerance (signs: {field: -1..1}),
        each float rounded towards the drawing where rounding would leave the box."""
        values = {}
        for f in LENGTH_FIELDS:
            nominal, width = getattr(manipulator, f), getattr(self, f)
            v = nominal + signs.get(f, 0.0) * width
            while abs(Fraction(v) - Fraction(nominal)) > Fraction(width):
                v = math.nextafter(v, nominal)
            values[f] = v
        return Manipulator(**values, name=manipulator.name)

    def contains(self, manipulator, built):
        """True when `built` lies in the box around `manipulator` (exactly, as rationals)."""
        return all(abs(Fraction(getattr(built, f)) - Fraction(getattr(manipulator, f))) <= Fraction(getattr(self, f)) for f in LENGTH_FIELDS)

