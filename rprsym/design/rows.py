"""One row of a design sweep: the certified largest cube of one geometry, never an exception.

Per geometry: the certified largest singularity-free cube over the joint range [0.2 L, 2.5 L]^3 (L
the robot's size; rprsym.cubes.optimum through rprsym.cubes.boxes.optimize_cube's "global"
optimizer), with the proved lower bound (the certified cube's distance), the proved upper bound
and the gap, to the sweep's tolerance (Settings.tolerance, looser than a single robot's default: a
sweep compares many robots).  A row's `status` is the cube's one status (rprsym.cubes.boxes.SafeBox:
"certified" when its joint limits are proved free and it is proved the largest to the gap,
"undecided" otherwise), "invalid" for a geometry that is not a valid robot and "error" for one
whose computation failed, with the reason.  Every number of a row except its timing depends only
on the geometry and the settings, so all back-ends give the same table.
"""

import dataclasses
import hashlib
import json
import time

from ..core import threads
from ..core.checks import count, positive
from ..core.errors import InvalidGeometryError, InvalidSweepError, RprsymError
from ..cubes.boxes import optimize_cube
from ..cubes.optimum import MAX_SIDE, MIN_TOLERANCE
from ..distance.robust import robust_distance
from ..model.geometry import LENGTH_FIELDS, Manipulator
from ..model.robot import JOINT_RANGE, SEARCH_REACH
from ..model.tolerance import Tolerance
from ..version import __version__
from .grid import PARAMETERS, geometry

COLUMNS = PARAMETERS + ("status", "reason", "center1", "center2", "center3", "distance", "upper_bound", "gap", "optimality",
                         "half_width", "modes", "robust_distance", "robust_half_width", "seconds")
ROW_STATUSES = ("certified", "undecided", "refuted", "invalid", "error")


@dataclasses.dataclass(frozen=True)
class Settings:
    """Per-geometry settings of a design sweep (all of them enter the result).

    Attributes
    ----------
    margin, tolerance, spacing : float
        Fractions of each geometry's length scale L (for the paper's robot, L = 20.84: margin 0.104,
        tolerance 0.021, index spacing 0.65): the security value s, the gap each certified search
        proves, the surface index's spacing.
    max_center_boxes : int
        The certified search's budget of boxes of centers, per geometry.
    joint_range : tuple
        (lo, hi): every leg's stroke, as fractions of L (rprsym.model.robot.JOINT_RANGE by default).
    geometry_tolerance : Tolerance or None
        A manufacturing tolerance in the geometries' length unit (one process for every design, so not a
        fraction of L): with it each row has the proved lower bound of d_delta at its center and the
        half-width left after the margin (robust_half_width).

    Examples
    --------
    >>> from rprsym.design.rows import Settings
    >>> Settings(tolerance=0.01).margin
    0.005
    """

    margin: float = 0.005  # security value s of Eq. (9)
    tolerance: float = 1e-3  # the gap each geometry's certified search proves
    spacing: float = 1 / 32  # the surface index's spacing: coarser than a single robot's, cheaper to build
    max_center_boxes: int = 20_000
    joint_range: tuple = JOINT_RANGE
    geometry_tolerance: Tolerance = None

    def __post_init__(self):
        lo, hi = (positive(v, "joint range fraction", InvalidSweepError, high=SEARCH_REACH) for v in self.joint_range)
        if hi <= lo:
            raise InvalidSweepError(f"joint range fractions {self.joint_range} must be (lo, hi) with lo < hi")
        if hi - lo > MAX_SIDE:
            raise InvalidSweepError(f"joint range fractions {self.joint_range} span {hi - lo:.3g} L: the certified search "
                                    f"covers sides up to {MAX_SIDE:g} L (its cost grows with the range's volume)")
        object.__setattr__(self, "joint_range", (lo, hi))
        positive(self.margin, "margin fraction", InvalidSweepError, high=1.0)
        positive(self.tolerance, "tolerance fraction", InvalidSweepError, low=MIN_TOLERANCE, high=1.0)
        positive(self.spacing, "index spacing fraction", InvalidSweepError)
        count(self.max_center_boxes, "max_center_boxes", 1, 10**8, InvalidSweepError)
        if self.geometry_tolerance is not None and not isinstance(self.geometry_tolerance, Tolerance):
            raise InvalidSweepError(f"geometry_tolerance must be a rprsym Tolerance or None, got {self.geometry_tolerance!r}")


def evaluate(point, settings=Settings(), base=None):
    """One result row for a grid point (never raises).

    It runs with one thread (rprsym.core.threads.single), as every back-end's worker does: a
    threaded BLAS may round a matrix product differently with the thread count, and the
    table must not depend on the back-end.
    """
    with threads.single():
        return _evaluate(point, settings, base)


def _evaluate(point, settings, base):
    row = {k: point.get(k) for k in PARAMETERS}  # None (JSON null, an empty CSV cell): not swept
    start = time.perf_counter()
    try:
        m = geometry(point, base)
        L = m.scale
        b = optimize_cube(m, None, "global", margin=settings.margin * L, tolerance=settings.tolerance * L,
                          spacing=settings.spacing * L, max_center_boxes=settings.max_center_boxes,
                          bounds=[tuple(v * L for v in settings.joint_range)] * 3)
        o = b.optimality
        row.update(status=b.status, reason="", center1=b.center[0], center2=b.center[1], center3=b.center[2],
                   distance=b.distance.distance, upper_bound=o.upper_bound, gap=o.gap, optimality=o.status, half_width=b.half_widths[0],
                   modes=b.certificate.modes)
        if settings.geometry_tolerance is not None:
            row.update(_robust(m, b, settings))
    except RprsymError as exc:
        row.update(status="invalid", reason=str(exc))
    except Exception as exc:  # a failed geometry is a row, never a crashed sweep
        row.update(status="error", reason=f"{type(exc).__name__}: {exc}")
    row["seconds"] = time.perf_counter() - start
    return {k: row.get(k) for k in COLUMNS}


def _robust(m, b, settings):
    """The robust columns of a row: d_delta's proved lower bound at the row's center and what the margin
    leaves of it; a tolerance that makes some built robot invalid is the row's reason, not its status."""
    try:
        rd = robust_distance(m, b.center, settings.geometry_tolerance)
    except InvalidGeometryError as exc:
        return {"reason": f"geometry tolerance: {exc}"}
    h = rd.lower if rd.lower > 0 else None
    return {"robust_distance": h, "robust_half_width": h - b.margin if h is not None and h > b.margin else None}


def row_key(point, settings, base):
    """The journal key of a grid point: a hash of the point, the base geometry, the settings and the rprsym version."""
    base = base or Manipulator.paper()
    record = {"point": {k: float(v) for k, v in sorted(point.items())}, "base": [getattr(base, k) for k in LENGTH_FIELDS],
              "settings": dataclasses.asdict(settings), "rprsym": __version__}
    return hashlib.sha256(json.dumps(record, sort_keys=True).encode()).hexdigest()
