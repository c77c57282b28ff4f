"""Design studies: sweeps and optimization of the link dimensions for the largest certified cube.

A sweep evaluates every geometry of a grid over any of a2x, a3x, a3y, d1, d2, d3
(overrides of a base robot, the paper's by default) or `scale` (all lengths
multiplied).  Per geometry: the certified largest singularity-free cube over the joint
range [0.2 L, 2.5 L]^3 (L the robot's size; rprsym.optimum through
rprsym.boxes.optimize_cube's "global" optimizer), each row with the proved lower bound (the
certified cube's distance), the proved upper bound and the gap, to the sweep's tolerance
(Settings.tolerance, looser than a single robot's default: a sweep compares many robots).
A geometry that is invalid, or whose computation fails, becomes a row with the reason; the
sweep never crashes on one.

Every length setting is a fraction of each geometry's L, so a sweep over `scale` compares
like with like.  Back-ends: "serial"; "processes" (concurrent.futures); "dask"
(dask.distributed: a LocalCluster, or a scheduler address for a real cluster); each
geometry runs with one thread (rprsym.threads.single).  Every number a row holds except
its timing depends only on the geometry and the settings, so all back-ends give the same table.

Output folder: `sweep.jsonl` is the sweep's journal, one JSON row per line, each appended and
flushed to disk as soon as its geometry is done, so an interrupted sweep (Ctrl-C, a killed
worker) keeps every finished row; a rerun skips the rows already there.  A row is reused only
when its key -- the hash of the grid point, the base geometry, the settings and the rprsym
version -- matches, so a rerun with another margin or base robot never returns stale rows.
`sweep.csv` is this sweep's table, rewritten (atomically) when the sweep ends or stops.
"""

import concurrent.futures
import csv
import dataclasses
import hashlib
import json
import logging
import os
import time

import numpy as np

from . import boxes, output, threads
from .checks import count, positive, require
from .errors import RprsymError
from .geometry import LENGTH_FIELDS, Manipulator
from .version import __version__

PARAMETERS = LENGTH_FIELDS + ("scale",)
COLUMNS = PARAMETERS + ("status", "reason", "center1", "center2", "center3", "distance", "upper_bound", "gap", "optimality",
                         "half_width", "modes", "seconds")
MAX_VALUES = 10_000  # values of one parameter
MAX_POINTS = 10_000  # geometries of one sweep (each takes seconds to minutes)
JOURNAL, TABLE = "sweep.jsonl", "sweep.csv"


class InvalidSweepError(RprsymError, ValueError):
    """A bad parameter specification or sweep request (the message names it)."""


class SweepStoppedError(RprsymError, RuntimeError):
    """A sweep stopped by a failed worker; its finished rows are in the journal."""


@dataclasses.dataclass(frozen=True)
class Settings:
    """Per-geometry computation settings (all of them enter the result).

    margin, tolerance, resolution : fractions of each geometry's length scale L (for the paper's
    robot, L = 20.84: margin 0.104, tolerance 0.021, index spacing 0.65); budget : boxes of
    centres per geometry.
    """

    margin: float = 0.005  # security value s of Eq. (9)
    tolerance: float = 1e-3  # the gap each geometry's certified search proves
    resolution: float = 1 / 32  # the surface index's spacing: coarser than a single robot's, cheaper to build
    budget: int = 20_000

    def __post_init__(self):
        positive(self.margin, "margin fraction", InvalidSweepError, high=1.0)
        positive(self.tolerance, "tolerance fraction", InvalidSweepError, low=1e-9, high=1.0)
        positive(self.resolution, "index spacing fraction", InvalidSweepError)
        count(self.budget, "budget", 1, 10**8, InvalidSweepError)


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


def evaluate(point, settings=Settings(), base=None):
    """One result row for a grid point (never raises).

    It runs with one thread (rprsym.threads.single), as every back-end's worker does: a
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
        b = boxes.optimize_cube(m, None, "global", margin=settings.margin * L, tolerance=settings.tolerance * L,
                                resolution=settings.resolution * L, budget=settings.budget)
        o = b.optimality
        row.update(status=b.certificate.status, reason="", center1=b.center[0], center2=b.center[1], center3=b.center[2],
                   distance=b.distance.distance, upper_bound=o.upper_bound, gap=o.gap, optimality=o.status, half_width=b.half_widths[0],
                   modes=b.certificate.modes)
    except RprsymError as exc:
        row.update(status="invalid", reason=str(exc))
    except Exception as exc:  # a failed geometry is a row, never a crashed sweep
        row.update(status="error", reason=f"{type(exc).__name__}: {exc}")
    row["seconds"] = time.perf_counter() - start
    return {k: row.get(k) for k in COLUMNS}


def row_key(point, settings, base):
    """The journal key of a grid point: a hash of the point, the base geometry, the settings and the rprsym version."""
    base = base or Manipulator.paper()
    record = {"point": {k: float(v) for k, v in sorted(point.items())}, "base": [getattr(base, k) for k in LENGTH_FIELDS],
              "settings": dataclasses.asdict(settings), "rprsym": __version__}
    return hashlib.sha256(json.dumps(record, sort_keys=True).encode()).hexdigest()


def load_journal(path):
    """{key: row} of a sweep journal (empty when there is none); a truncated last line (an
    interrupted write) is ignored, any other unreadable line is an InvalidSweepError."""
    if not path.exists():
        return {}
    try:
        lines = path.read_bytes().split(b"\n")
    except OSError as exc:
        raise InvalidSweepError(f"cannot read the sweep journal {path}: {exc.strerror}") from None
    rows = {}
    for number, line in enumerate(lines, 1):
        if not line.strip():
            continue
        try:
            row = json.loads(line)
            ok = isinstance(row, dict) and set(row) == {"key", *COLUMNS}
        except ValueError:
            ok = row = False
        if ok:
            rows[row.pop("key")] = row
        elif number < len(lines):  # complete lines end with a newline: this one is corrupt
            raise InvalidSweepError(f"{path} line {number} is not a sweep row (a corrupt file, or not written by rprsym sweep)")
    return rows


class Journal:
    """Appends rows to sweep.jsonl, each in one write, flushed and synced to disk before the next."""

    def __init__(self, path):
        self.path = path
        data = path.read_bytes() if path.exists() else b""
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


def sweep(parameters, settings=Settings(), backend="serial", out_dir=None, workers=2, scheduler=None, progress=True, base=None):
    """Evaluate every grid point (see the module docstring); returns the rows in grid order.

    With `out_dir`, rows already in its journal under the same key are reused and every new row
    is appended as soon as it is done; when the sweep stops early (an interrupt, a failed
    worker) the finished rows stay in the journal and in sweep.csv, and the error propagates.
    """
    from tqdm import tqdm

    if backend not in ("serial", "processes", "dask"):
        raise InvalidSweepError(f"unknown back-end {backend!r}: use serial, processes or dask")
    if backend == "dask":
        require("dask.distributed", purpose="the dask back-end")
    points = grid(parameters)
    keys = [row_key(p, settings, base) for p in points]
    workers = threads.count(workers)
    journal, done = None, {}
    if out_dir is not None:
        out_dir = check_out_dir(out_dir)
        out_dir.mkdir(parents=True, exist_ok=True)
        done = {k: r for k, r in load_journal(out_dir / JOURNAL).items() if k in set(keys)}
        journal = Journal(out_dir / JOURNAL)
    todo = [(k, p) for k, p in zip(keys, points) if k not in done]
    bar = tqdm(total=len(todo), desc="geometries", unit="robot", disable=not progress)

    def collect(key, row):
        done[key] = row
        if journal is not None:
            journal.append(key, row)
        bar.update()

    try:
        _run(backend, todo, settings, base, workers, scheduler, collect)
    finally:
        bar.close()
        if journal is not None:
            journal.close()
            write_table(out_dir / TABLE, [done[k] for k in keys if k in done])
    return [done[k] for k in keys]


def _run(backend, todo, settings, base, workers, scheduler, collect):
    """collect(key, row) for each (key, point) of `todo`, on the back-end."""
    if backend == "serial":
        for key, p in todo:
            collect(key, evaluate(p, settings, base))
    elif backend == "processes":
        with threads.pool(workers) as pool:
            futures = {pool.submit(evaluate, p, settings, base): (key, p) for key, p in todo}
            for f in concurrent.futures.as_completed(futures):
                collect(futures[f][0], _result(f, futures[f][1]))
    else:
        _dask_map(todo, settings, base, workers, scheduler, collect)


def _result(future, point):
    """The row of a finished task; SweepStopped when its worker failed (a killed process)."""
    try:
        return future.result()
    except Exception as exc:  # evaluate never raises: this is the worker or the pool failing
        raise SweepStoppedError(f"the worker computing {point} failed ({type(exc).__name__}: {exc}); "
                                "the finished rows are kept: rerun to resume") from None


def _dask_map(todo, settings, base, workers, scheduler, collect):
    from dask.distributed import Client, LocalCluster, as_completed

    if not scheduler:
        # An interrupted local cluster kills its busy workers: their semaphores are then reported
        # "leaked" by multiprocessing's tracker (a process of its own, hence the environment),
        # and every cancelled task logs a warning. Neither is news to the user who pressed Ctrl-C.
        os.environ.setdefault("PYTHONWARNINGS", "ignore::UserWarning:multiprocessing.resource_tracker")
    cluster = None if scheduler else LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None,
                                                  silence_logs=logging.CRITICAL)
    client = Client(scheduler or cluster)
    try:
        futures = {client.submit(evaluate, p, settings, base, pure=False): (key, p) for key, p in todo}
        for f in as_completed(futures):
            collect(futures[f][0], _result(f, futures[f][1]))
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


def optimize(bounds, settings=Settings(), maxiter=5, popsize=6, seed=0, base=None):
    """Link dimensions maximizing the certified cube's half-width within `bounds` ({name: (lo, hi)}).

    Differential evolution over the named parameters, each candidate evaluated as a sweep
    row (uncertified or failed geometries score 0).  Returns (best point, its row).
    """
    from scipy.optimize import differential_evolution

    names = list(bounds)
    for n in names:
        if n not in PARAMETERS:
            raise InvalidSweepError(f"unknown parameter {n!r}: use one of {', '.join(PARAMETERS)}")
    cache = {}

    def score(v):
        point = {n: float(x) for n, x in zip(names, v)}
        row = evaluate(point, settings, base)
        cache[tuple(v)] = (point, row)
        return -(float(row["half_width"]) if row["status"] == "certified" else 0.0)

    res = differential_evolution(score, [bounds[n] for n in names], maxiter=maxiter, popsize=popsize, seed=seed, polish=False, init="sobol")
    return cache[tuple(res.x)]
