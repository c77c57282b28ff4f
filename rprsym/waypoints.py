"""Joint-path files: CSV with columns rho1, rho2, rho3, one waypoint a row, an optional header line."""

import csv
import io
import pathlib

import numpy as np

from .errors import RprsymError

MAX_FILE_SIZE = 1 << 26  # bytes (about a million waypoints)
HEADER = ("rho1", "rho2", "rho3")


class WaypointFileError(RprsymError, ValueError):
    """A waypoint file that cannot be read or is malformed (the message names the file and the line)."""


def read_csv(path):
    """Waypoints (n, 3) from a CSV file (see the module docstring); WaypointFileError naming the line otherwise.

    The values are only parsed here: rprsym.tracking.check_waypoints checks them (finite, > 0, n >= 2).
    """
    p = pathlib.Path(path) if path not in (None, "") else None
    if p is None:
        raise WaypointFileError(f"waypoint file must be a path, got {path!r}")
    try:
        if not p.is_file():
            raise WaypointFileError(f"waypoint file {p} is not a regular file" if p.exists() else f"cannot read waypoint file {p}: no such file")
        if p.stat().st_size > MAX_FILE_SIZE:
            raise WaypointFileError(f"waypoint file {p} is larger than {MAX_FILE_SIZE >> 20} MiB")
        text = p.read_bytes().decode("utf-8-sig")
    except UnicodeDecodeError:
        raise WaypointFileError(f"waypoint file {p} is not UTF-8 text") from None
    except OSError as exc:
        raise WaypointFileError(f"cannot read waypoint file {p}: {exc.strerror}") from None
    rows = []
    for number, row in enumerate(csv.reader(io.StringIO(text)), 1):
        cells = [c.strip() for c in row]
        if not any(cells) or cells[0].startswith("#"):
            continue
        if not rows and tuple(c.lower() for c in cells) == HEADER:
            continue
        if len(cells) != 3:
            raise WaypointFileError(f"{p} line {number}: expected 3 values rho1, rho2, rho3, got {len(cells)}")
        try:
            rows.append([float(c) for c in cells])
        except ValueError:
            raise WaypointFileError(f"{p} line {number}: not a number in {row!r}") from None
    if not rows:
        raise WaypointFileError(f"{p} holds no waypoint")
    return np.array(rows)
