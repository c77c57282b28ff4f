"""The journal of a design sweep: sweep.jsonl, one JSON row per line, each appended and synced to disk
as soon as its geometry is done; and sweep.csv, the table, rewritten atomically when a sweep stops.

A row is reused only when its key -- the hash of the grid point, the base geometry, the settings
and the rprsym version -- matches, so a rerun with another margin or base robot never returns
stale rows.  A journal that is not a regular file (a FIFO, a device, a link to one) or holds a
line that is not a row of this version is refused with the line's number.
"""

import csv
import json
import math
import os

from ..core import output
from ..core.checks import read_regular_file
from ..core.errors import InvalidSweepError
from .rows import COLUMNS, ROW_STATUSES

JOURNAL, TABLE = "sweep.jsonl", "sweep.csv"
MAX_JOURNAL = 1 << 30  # bytes: 10^4 rows are a few MB


def load_journal(path):
    """{key: row} of a sweep journal (empty when there is none); a truncated last line (an
    interrupted write) is ignored, any other line that is not a row of this version is an
    InvalidSweepError naming it, and so is a journal that is not a regular file."""
    if not path.exists():
        return {}
    lines = read_regular_file(path, "sweep journal", InvalidSweepError, MAX_JOURNAL).split(b"\n")
    rows = {}
    for number, line in enumerate(lines, 1):
        if not line.strip():
            continue
        try:
            row = json.loads(line)
        except ValueError:
            row = None
        if is_row(row):
            rows[row.pop("key")] = row
        elif number < len(lines):  # complete lines end with a newline: this one is corrupt
            raise InvalidSweepError(f"{path} line {number} is not a sweep row (a corrupt file, or not written by this rprsym sweep)")
    return rows


TEXT_COLUMNS = ("status", "reason", "optimality")


def is_row(row):
    """A journal line's JSON is a row: its key and every column, text where text belongs, numbers (or
    null) elsewhere, and a known status."""
    if not isinstance(row, dict) or set(row) != {"key", *COLUMNS} or not isinstance(row["key"], str):
        return False
    if row["status"] not in ROW_STATUSES or not isinstance(row["reason"], str):
        return False
    if row["optimality"] is not None and not isinstance(row["optimality"], str):
        return False
    numbers = [row[c] for c in COLUMNS if c not in TEXT_COLUMNS]
    return all(v is None or (isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)) for v in numbers)


class Journal:
    """Appends rows to sweep.jsonl, each in one write, flushed and synced to disk before the next."""

    def __init__(self, path):
        self.path = path
        data = path.read_bytes() if path.exists() else b""  # load_journal checked it first
        self.fh = path.open("ab")
        if data and not data.endswith(b"\n"):  # drop the truncated last line of an interrupted write
            self.fh.truncate(data.rfind(b"\n") + 1)

    def append(self, key, row):
        self.fh.write((json.dumps({"key": key, **row}, sort_keys=True) + "\n").encode())
        self.fh.flush()
        os.fsync(self.fh.fileno())

    def close(self):
        self.fh.close()


def write_table(path, rows):
    """sweep.csv of `rows`, written atomically."""
    with output.atomic(path) as tmp, tmp.open("w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=COLUMNS)
        w.writeheader()
        w.writerows(rows)


def check_out_dir(out_dir):
    """The sweep's output folder and its files, checked before the work (InvalidOutputError)."""
    out_dir = output.directory(out_dir, "sweep folder")
    for name in (JOURNAL, TABLE):
        output.file(out_dir / name, what="sweep file")
    return out_dir
