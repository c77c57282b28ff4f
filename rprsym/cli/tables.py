"""What every command shares: the robot of --geometry, the plain-text table, and table-or-JSON output."""

import json
import sys

from ..core.errors import UsageError
from ..model.geometry import LENGTH_FIELDS, Manipulator
from ..model.robot import Robot
from ..model.tolerance import Tolerance
from . import deprecated


def table(headers, rows):
    """Plain-text table: numbers right-aligned (floats to 10 significant digits), text left-aligned."""
    cells = [[f"{v:.10g}" if isinstance(v, float) else str(v) for v in row] for row in rows]
    numeric = [bool(rows) and all(isinstance(r[i], (int, float)) for r in rows) for i in range(len(headers))]
    widths = [max([len(h)] + [len(r[i]) for r in cells]) for i, h in enumerate(headers)]

    def line(values):
        return "  ".join(v.rjust(w) if num else v.ljust(w) for v, w, num in zip(values, widths, numeric)).rstrip()

    return "\n".join([line(headers), line(["-" * w for w in widths])] + [line(r) for r in cells])


TOLERANT = ("cubes.cmd_certify", "cubes.cmd_distance", "cubes.cmd_box", "studies.cmd_sweep")  # the commands that read a geometry's [tolerance]


def robot_of(args):
    """The robot of --geometry (default: the paper's; an empty path is an error, not the default),
    sharing the caches of a robot of that geometry this process already holds (Robot.shared).  A
    [tolerance] table that the command does not use is said so on stderr (its results are nominal)."""
    if args.geometry is None:
        return Robot.shared(Manipulator.paper())
    robot = Robot.shared(Manipulator.from_toml(args.geometry))
    if getattr(args, "func", None) not in TOLERANT and Tolerance.from_toml(args.geometry) is not None:
        print("rprsym: note: the geometry's [tolerance] is used by certify, distance, box and sweep only: these results are the "
              "drawing's", file=sys.stderr)
    return robot


def tolerance_of(args, robot):
    """The built robots' Tolerance: --geometry-tolerance DELTA (every length +- DELTA), else the geometry
    file's [tolerance] table, else None; checked against the robot (every built robot valid)."""
    if getattr(args, "geometry_tolerance", None) is not None:
        t = Tolerance.uniform(args.geometry_tolerance)
    elif args.geometry is not None:
        t = Tolerance.from_toml(args.geometry)
    else:
        t = None
    return None if t is None or t.exact else t.check(robot.manipulator)


def joint_range(args):
    """--range: None (the default), 2 numbers (every leg) or 6 (lo, hi per leg)."""
    if args.range is None:
        return None
    if len(args.range) == 2:
        return [tuple(args.range)] * 3
    if len(args.range) == 6:
        return [tuple(args.range[i:i + 2]) for i in (0, 2, 4)]
    raise UsageError(f"--range takes 2 numbers (every leg) or 6 (lo hi per leg), got {len(args.range)}")


def value_header(robot):
    """The value column's header of a quantity/value table, naming the robot's length unit if it has one."""
    unit = robot.manipulator.unit
    return f"value (lengths in {unit})" if unit else "value"


def in_unit(robot, name, power=1):
    """A column header with the robot's unit, when it has one: "x [mm]", "area [mm^2]"."""
    unit = robot.manipulator.unit
    return f"{name} [{unit}{'' if power == 1 else f'^{power}'}]" if unit else name


def lengths_text(manipulator):
    """A robot's six lengths as text: "a2x=15.91, a3x=0.0, ..." (each the float's repr)."""
    return ", ".join(f"{k}={getattr(manipulator, k)!r}" for k in LENGTH_FIELDS)


def tolerance_text(tolerance):
    """The lengths a Tolerance moves, as text: "a2x +-0.02, d1 +-0.01"."""
    return ", ".join(f"{k} +-{v:g}" for k, v in tolerance.widths.items() if v)


def emit(args, payload, text):
    """Print the JSON payload (--json: sorted keys, never NaN; moved fields under their old names too,
    rprsym.cli.deprecated) or the text."""
    if args.json:
        payload = deprecated.old_fields(getattr(args, "command", None), payload)
    print(json.dumps(payload, indent=2, sort_keys=True, allow_nan=False) if args.json else text)


def vector(v, digits=9):
    """A vector rounded for a table cell: [1.0, 2.5, 3.125]."""
    return str([round(float(x), digits) for x in v])


def parenthesized(v, digits=4):
    """A vector as (1.0000, 2.5000, 3.1250)."""
    return "(" + ", ".join(f"{x:.{digits}f}" for x in v) + ")"
