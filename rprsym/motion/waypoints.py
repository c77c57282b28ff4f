"""Joint-path files: CSV with columns rho1, rho2, rho3, one waypoint a row, an optional header line."""

import csv
import io

import numpy as np

from ..core.checks import read_regular_file
from ..core.errors import WaypointFileError

MAX_FILE_SIZE = 1 << 26  # bytes (about a million waypoints)
HEADER = ("rho1", "rho2", "rho3")


def read_csv(path):
    """Waypoints (n, 3) from a CSV file (the module rprsym.motion.waypoints); else WaypointFileError naming the line.

    A value that is not a finite number > 0 is named with its line here; rprsym.motion.tracking's
    check_waypoints checks the rest (the path's size and reach).
    """
    data = read_regular_file(path, "waypoint file", WaypointFileError, MAX_FILE_SIZE)
    try:
        text = data.decode("utf-8-sig")
    except UnicodeDecodeError:
        raise WaypointFileError(f"waypoint file {path} is not UTF-8 text") from None
    rows = []
    for number, row in enumerate(csv.reader(io.StringIO(text)), 1):
        cells = [c.strip() for c in row]
        if not any(cells) or cells[0].startswith("#"):
            continue
        if not rows and tuple(c.lower() for c in cells) == HEADER:
            continue
        if len(cells) != 3:
            raise WaypointFileError(f"{path} line {number}: expected 3 values rho1, rho2, rho3, got {len(cells)}")
        try:
            values = [float(c) for c in cells]
        except ValueError:
            raise WaypointFileError(f"{path} line {number}: not a number in {row!r}") from None
        if not all(np.isfinite(v) and v > 0 for v in values):
            raise WaypointFileError(f"{path} line {number}: leg lengths must be finite and > 0, got {values}")
        rows.append(values)
    if not rows:
        raise WaypointFileError(f"{path} holds no waypoint")
    return np.array(rows)
