"""The manipulator geometry: a validated, immutable description of a planar 3-RPR robot.

Frame (docs/concepts.md): origin at A1, x-axis through A2, so A1 = (0, 0),
A2 = (a2x, 0) with a2x > 0, A3 = (a3x, a3y).  The platform triangle has sides
d1 = |B1B2|, d2 = |B2B3|, d3 = |B1B3|; beta is its angle at B1 (law of cosines),
with B3 to the left of B1->B2, so in the platform frame (origin B1, x-axis along
B1->B2) B3 = d3 (cos beta, sin beta).
"""

import dataclasses
import json
import math
import sys
import unicodedata
from collections.abc import Mapping

from ..core.checks import MAX_LENGTH, MIN_SCALE, number, read_regular_file
from ..core.errors import GeometryFileError, InvalidGeometryError

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - exercised on Python 3.10 only
    import tomli as tomllib

LENGTH_FIELDS = ("a2x", "a3x", "a3y", "d1", "d2", "d3")
# Relative tolerance under which a platform counts as flat or two base points as coincident:
# a few hundred ulps, far below any machining tolerance, far above rounding in the inputs.
DEGENERACY_RTOL = 1e-12
MAX_FILE_SIZE = 1 << 20  # bytes: a geometry file is a few lines
MAX_NAME = 200  # characters of a robot's name
MAX_UNIT = 12  # characters of a length unit's name


def read_document(path):
    """The TOML document of a geometry file (its [manipulator] table, and [tolerance] if any).

    GeometryFileError for a path that is not a regular, readable UTF-8 text file of at most
    MAX_FILE_SIZE bytes (a FIFO or a device is refused before it is opened), or malformed TOML.
    """
    data = read_regular_file(path, "geometry file", GeometryFileError, MAX_FILE_SIZE)
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError:
        raise GeometryFileError(f"geometry file {path} is not UTF-8 text") from None
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise GeometryFileError(f"{path}: malformed TOML: {exc}") from None


@dataclasses.dataclass(frozen=True)
class Manipulator:
    """A planar 3-RPR manipulator (length unit arbitrary but shared by all values).

    Parameters
    ----------
    a2x : float
        x-coordinate of A2 (A2 = (a2x, 0)), > 0.
    a3x, a3y : float
        Coordinates of A3.
    d1, d2, d3 : float
        Platform sides |B1B2|, |B2B3|, |B1B3|, > 0, a non-flat triangle.
    name : str, optional
        A label, carried into files and reports.
    unit : str, optional
        The length unit's name ("mm", "m", ...), a label printed with lengths; rprsym computes the same
        in any unit (every default length is a fraction of the robot's length scale L = `scale`).

    Raises
    ------
    InvalidGeometryError
        Naming the offending value: non-finite or non-positive lengths, a2x <= 0,
        a platform that violates the triangle inequality or is flat, A3 on A1 or A2.

    Examples
    --------
    A robot in millimetres (docs/examples/robot_mm.toml); beta is the platform's angle at B1, rad:

    >>> from rprsym import Manipulator
    >>> m = Manipulator(a2x=400, a3x=150, a3y=300, d1=100, d2=120, d3=90, unit="mm")
    >>> round(m.beta, 6)
    1.363765
    >>> Manipulator.paper().d3
    20.84
    """

    a2x: float
    a3x: float
    a3y: float
    d1: float
    d2: float
    d3: float
    name: str = ""
    unit: str = ""

    def __post_init__(self):
        for field in LENGTH_FIELDS:
            value = number(getattr(self, field), field, InvalidGeometryError)
            if abs(value) > MAX_LENGTH:
                raise InvalidGeometryError(f"{field} = {value!r} is above the supported magnitude {MAX_LENGTH:g}")
            object.__setattr__(self, field, value)
        if not isinstance(self.name, str):
            raise InvalidGeometryError(f"name must be a string, got {self.name!r}")
        if len(self.name) > MAX_NAME or any(unicodedata.category(ch) in ("Cc", "Cf", "Cs", "Co", "Cn") for ch in self.name):
            raise InvalidGeometryError(f"name {self.name[:MAX_NAME]!r} must be at most {MAX_NAME} printable characters")
        if not isinstance(self.unit, str) or len(self.unit) > MAX_UNIT or any(not (ch.isalnum() or ch in "µ_.") for ch in self.unit):
            raise InvalidGeometryError(f"unit {self.unit!r} must be a short name (at most {MAX_UNIT} letters or digits, e.g. \"mm\")")
        for field in ("d1", "d2", "d3"):
            if getattr(self, field) <= 0:
                raise InvalidGeometryError(f"{field} = {getattr(self, field)} must be positive")
        if self.a2x <= 0:
            raise InvalidGeometryError(f"a2x = {self.a2x} must be > 0: the frame puts A2 on the positive x-axis")
        self._check_platform()
        self._check_base()
        if self.scale < MIN_SCALE:
            raise InvalidGeometryError(f"the robot's size {self.scale!r} is below the supported {MIN_SCALE:g}: give it in a smaller unit")

    def _check_platform(self):
        sides = {"d1": self.d1, "d2": self.d2, "d3": self.d3}
        longest = max(sides, key=sides.get)
        others = sum(v for k, v in sides.items() if k != longest)
        excess = others - sides[longest]
        if excess < -DEGENERACY_RTOL * sides[longest]:
            raise InvalidGeometryError(
                f"platform sides d1={self.d1}, d2={self.d2}, d3={self.d3} violate the triangle inequality"
                f" ({longest} = {sides[longest]} > sum of the other two = {others})"
            )
        if excess <= DEGENERACY_RTOL * sides[longest]:
            raise InvalidGeometryError(
                f"platform sides d1={self.d1}, d2={self.d2}, d3={self.d3} make a flat triangle"
                f" ({longest} = sum of the other two)"
            )

    def _check_base(self):
        scale = max(self.a2x, abs(self.a3x), abs(self.a3y))
        if math.hypot(self.a3x, self.a3y) <= DEGENERACY_RTOL * scale:
            raise InvalidGeometryError(f"A3 = ({self.a3x}, {self.a3y}) coincides with A1 = (0, 0)")
        if math.hypot(self.a3x - self.a2x, self.a3y) <= DEGENERACY_RTOL * scale:
            raise InvalidGeometryError(f"A3 = ({self.a3x}, {self.a3y}) coincides with A2 = ({self.a2x}, 0)")

    @classmethod
    def from_points(cls, A1, A2, A3, B1, B2, B3, name="", unit=""):
        """The robot of six points in a designer's own coordinates: A1, A2, A3 the base's (any world
        frame), B1, B2, B3 the platform's (any platform frame), each (x, y) in one length unit.

        The frame, and the transforms of poses between it and rprsym's, are
        ``rprsym.model.frames.Frame.of(A1, A2, A3, B1, B2, B3)``; a platform given clockwise (B3 to the
        right of B1 -> B2) is the reflection of rprsym's robot, with the same joint space.

        Examples
        --------
        >>> m = Manipulator.from_points((100, 50), (500, 50), (250, 350), (0, 0), (100, 0), (-20, 88), unit="mm")
        >>> round(m.a2x, 9), round(m.a3x, 9), round(m.a3y, 9), round(m.d1, 9)
        (400.0, 150.0, 300.0, 100.0)
        """
        from .frames import Frame

        return cls(**Frame.of(A1, A2, A3, B1, B2, B3).lengths, name=name, unit=unit)

    @classmethod
    def paper(cls):
        """The robot of Zein, Wenger and Chablat (Section IV): A2 = (15.91, 0), A3 = (0, 10)."""
        return cls(a2x=15.91, a3x=0.0, a3y=10.0, d1=17.04, d2=16.54, d3=20.84, name="paper")

    @property
    def beta(self):
        """Platform angle at B1 between B1->B2 and B1->B3, radians, in (0, pi) (law of cosines)."""
        cos_beta = (self.d1**2 + self.d3**2 - self.d2**2) / (2 * self.d1 * self.d3)
        return math.acos(min(1.0, max(-1.0, cos_beta)))

    @property
    def base(self):
        """Base points A1, A2, A3 as a tuple of (x, y) pairs."""
        return ((0.0, 0.0), (self.a2x, 0.0), (self.a3x, self.a3y))

    @property
    def b3(self):
        """B3 in the platform frame (origin B1, x-axis along B1->B2): d3 (cos beta, sin beta)."""
        return (self.d3 * math.cos(self.beta), self.d3 * math.sin(self.beta))

    @property
    def scale(self):
        """A characteristic length: the largest base or platform dimension."""
        return max(self.a2x, math.hypot(self.a3x, self.a3y), self.d1, self.d2, self.d3)

    @property
    def kernel_geometry(self):
        """Keyword arguments (a2x, a3x, a3y, d1, b3x, b3y) of the generated kernels."""
        b3x, b3y = self.b3
        return {"a2x": self.a2x, "a3x": self.a3x, "a3y": self.a3y, "d1": self.d1, "b3x": b3x, "b3y": b3y}

    @classmethod
    def from_mapping(cls, table, source="geometry"):
        """Build from a mapping with keys a2x, a3x, a3y, d1, d2, d3 and optional name.

        Raises GeometryFileError for a table that is not a mapping or has missing or unknown keys,
        InvalidGeometryError for bad values.
        """
        if not isinstance(table, Mapping):
            raise GeometryFileError(f"{source}: [manipulator] must be a table of a2x, a3x, a3y, d1, d2, d3, got {table!r}")
        missing = [k for k in LENGTH_FIELDS if k not in table]
        unknown = sorted(set(table) - set(LENGTH_FIELDS) - {"name", "unit"})
        if missing:
            raise GeometryFileError(f"{source}: [manipulator] is missing {', '.join(missing)}")
        if unknown:
            hint = " (the length unit's key is unit, e.g. unit = \"mm\")" if "units" in unknown else ""
            raise GeometryFileError(f"{source}: [manipulator] has unknown key(s) {', '.join(unknown)}{hint}")
        return cls(**{k: table[k] for k in LENGTH_FIELDS}, name=table.get("name", ""), unit=table.get("unit", ""))

    @classmethod
    def from_toml(cls, path):
        """Read a geometry file: a TOML document with one [manipulator] table (docs/formats.md) and an
        optional [tolerance] table (rprsym.model.tolerance); GeometryFileError as `read_document`."""
        document = read_document(path)
        extra = sorted(set(document) - {"manipulator", "tolerance"})  # [tolerance]: rprsym.model.tolerance
        if "manipulator" not in document or not isinstance(document["manipulator"], dict):
            raise GeometryFileError(f"{path}: no [manipulator] table")
        if extra:
            raise GeometryFileError(f"{path}: unknown table or key(s) {', '.join(extra)} beside [manipulator] and [tolerance]")
        return cls.from_mapping(document["manipulator"], source=str(path))

    def to_toml(self):
        """The geometry as TOML text that from_toml reads back to an equal Manipulator."""
        lines = ["[manipulator]"]
        if self.name:
            lines.append(f"name = {json.dumps(self.name)}")  # a JSON string is a TOML basic string
        if self.unit:
            lines.append(f"unit = {json.dumps(self.unit)}")
        lines += [f"{k} = {getattr(self, k)!r}" for k in LENGTH_FIELDS]
        return "\n".join(lines) + "\n"
