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
geometry runs with one thread (rprsym.threads.single).  Rows are written to
`sweep.csv` and `sweep.jsonl` in the output folder; a rerun skips the geometries
already there (resumable).  Every number a row holds except its timing depends only
on the geometry and the settings, so all back-ends give the same table.
"""

import concurrent.futures
import csv
import dataclasses
import json
import math
import pathlib
import time

import numpy as np

from . import boxes, threads
from .errors import RprsymError
from .geometry import LENGTH_FIELDS, Manipulator

PARAMETERS = LENGTH_FIELDS + ("scale",)
COLUMNS = PARAMETERS + ("status", "reason", "center1", "center2", "center3", "distance", "upper_bound", "gap", "optimality",
                         "half_width", "modes", "seconds")


class InvalidSweepError(RprsymError, ValueError):
    """A bad parameter specification or sweep request (the message names it)."""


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


def parse_param(spec):
    """'d1=12:22:11' -> ('d1', 11 values from 12 to 22); 'd1=15' -> ('d1', [15.0])."""
    name, sep, rng = str(spec).partition("=")
    name = name.strip()
    if not sep:
        raise InvalidSweepError(f"parameter {spec!r} must look like name=start:stop:count or name=value")
    if name not in PARAMETERS:
        raise InvalidSweepError(f"unknown parameter {name!r}: use one of {', '.join(PARAMETERS)}")
    parts = rng.split(":")
    try:
        numbers = [float(parts[0])] if len(parts) == 1 else [float(parts[0]), float(parts[1]), int(parts[2])]
    except (ValueError, IndexError):
        raise InvalidSweepError(f"parameter {spec!r} must look like name=start:stop:count or name=value") from None
    if len(parts) not in (1, 3):
        raise InvalidSweepError(f"parameter {spec!r} must look like name=start:stop:count or name=value")
    if len(parts) == 1:
        values = numbers
    else:
        lo, hi, n = numbers
        if n < 1:
            raise InvalidSweepError(f"parameter {spec!r}: the count {n} must be >= 1 (empty range)")
        if n > 1 and hi <= lo:
            raise InvalidSweepError(f"parameter {spec!r}: empty range (stop {hi:g} <= start {lo:g})")
        values = list(np.linspace(lo, hi, n))
    if not all(math.isfinite(v) for v in values):
        raise InvalidSweepError(f"parameter {spec!r} has a non-finite value")
    return name, [float(v) for v in values]


def grid(parameters):
    """All combinations of {name: values}: a list of {name: value} dicts, in a fixed order."""
    names = list(parameters)
    if len(set(names)) != len(names):
        raise InvalidSweepError("a parameter is given twice")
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
    row = {k: point.get(k, "") for k in PARAMETERS}
    start = time.perf_counter()
    try:
        m = geometry(point, base)
        L = m.scale
        b = boxes.optimize_cube(m, None, "global", margin=settings.margin * L, tolerance=settings.tolerance * L,
                                resolution=settings.resolution * L, budget=settings.budget)
        o = b.optimality
        row.update(status=b.certificate.status, reason="", center1=b.center[0], center2=b.center[1], center3=b.center[2],
                   distance=b.distance.distance, upper_bound=o.upper_bound, gap=o.gap, optimality=o.status, half_width=b.half_widths[0],
                   modes=b.certificate.modes if b.certificate.modes is not None else "")
    except RprsymError as exc:
        row.update(status="invalid", reason=str(exc))
    except Exception as exc:  # a failed geometry is a row, never a crashed sweep
        row.update(status="error", reason=f"{type(exc).__name__}: {exc}")
    row["seconds"] = time.perf_counter() - start
    return {k: row.get(k, "") for k in COLUMNS}


def _key(row):
    return tuple(float(row[k]) if row[k] not in ("", None) else None for k in PARAMETERS)


def _load(path):
    if not path.exists():
        return []
    with path.open(newline="") as fh:
        return list(csv.DictReader(fh))


def _write(out_dir, rows):
    out_dir.mkdir(parents=True, exist_ok=True)
    with (out_dir / "sweep.csv").open("w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=COLUMNS)
        w.writeheader()
        w.writerows(rows)
    with (out_dir / "sweep.jsonl").open("w") as fh:
        for r in rows:
            fh.write(json.dumps({k: r[k] for k in COLUMNS}, sort_keys=True) + "\n")


def sweep(parameters, settings=Settings(), backend="serial", out_dir=None, workers=2, scheduler=None, progress=True, base=None):
    """Evaluate every grid point (see the module docstring); returns the rows in grid order."""
    from tqdm import tqdm

    points = grid(parameters)
    out_dir = pathlib.Path(out_dir) if out_dir else None
    done = {}
    if out_dir:
        for r in _load(out_dir / "sweep.csv"):
            done[_key(r)] = r
    todo = [p for p in points if _key({k: p.get(k, "") for k in PARAMETERS}) not in done]
    bar = tqdm(total=len(todo), desc="geometries", unit="robot", disable=not progress)
    results = {}

    def collect(row):
        results[_key(row)] = row
        bar.update()

    if backend == "serial":
        for p in todo:
            collect(evaluate(p, settings, base))
    elif backend == "processes":
        with concurrent.futures.ProcessPoolExecutor(workers) as pool:
            for f in concurrent.futures.as_completed([pool.submit(evaluate, p, settings, base) for p in todo]):
                collect(f.result())
    elif backend == "dask":
        _dask_map(todo, settings, base, workers, scheduler, collect)
    else:
        raise InvalidSweepError(f"unknown back-end {backend!r}: use serial, processes or dask")
    bar.close()
    rows = []
    for p in points:
        k = _key({q: p.get(q, "") for q in PARAMETERS})
        rows.append(results.get(k) or done[k])
    if out_dir:
        _write(out_dir, rows)
    return rows


def _dask_map(points, settings, base, workers, scheduler, collect):
    try:
        from dask.distributed import Client, LocalCluster, as_completed
    except ImportError:
        raise RprsymError("the dask back-end needs dask.distributed: pip install 'rprsym[dask]'") from None
    cluster = None if scheduler else LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None)
    client = Client(scheduler or cluster)
    try:
        futures = client.map(evaluate, points, settings=settings, base=base, pure=False)
        for f in as_completed(futures):
            collect(f.result())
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
