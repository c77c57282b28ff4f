"""Design sweeps: every geometry of a grid of link dimensions, on one of three back-ends.

Back-ends: "serial"; "processes" (concurrent.futures); "dask" (dask.distributed: a LocalCluster,
or a scheduler address for a real cluster).  Each geometry runs with one thread
(rprsym.core.threads.single) and becomes a row (rprsym.design.rows), so every back-end gives the
same table.  Every length setting is a fraction of each geometry's L, so a sweep over `scale`
compares like with like.  With an output folder, the rows go to its journal as they finish
(rprsym.design.journal): an interrupted sweep (Ctrl-C, a killed worker) keeps every finished row
and the same command resumes it.
"""

import concurrent.futures
import logging
import os

from ..core import threads
from ..core.checks import require
from ..core.errors import InvalidSweepError, SweepStoppedError
from .grid import grid
from .journal import JOURNAL, TABLE, Journal, check_out_dir, load_journal, write_table
from .rows import Settings, evaluate, row_key


def sweep(parameters, settings=Settings(), backend="serial", out_dir=None, workers=None, scheduler=None, progress=True, base=None):
    """The certified largest cube of every robot of a grid of link dimensions (rprsym.design.sweep).

    Parameters
    ----------
    parameters : mapping or list of (name, values)
        The swept parameters: a2x, a3x, a3y, d1, d2, d3 or scale (every length times it), each with
        its values (rprsym.design.grid.grid); the others are the base robot's.
    settings : rprsym.design.rows.Settings
        Each robot's search, in fractions of its own L: margin, tolerance, range, spacing, budget, and
        an optional geometry tolerance.
    backend : "serial", "processes" or "dask"
        Where the robots run (each on one thread); the rows are the same on every back-end.
    out_dir : path, optional
        A folder for sweep.jsonl (the journal: rows already there under the same key are reused, every
        new row appended as it is done, so an interrupted sweep resumes) and sweep.csv.
    workers : int, optional
        Processes or Dask workers (default the CPU count).
    scheduler : str, optional
        A Dask scheduler's address (default a local cluster).
    progress : bool
        Show a tqdm bar over the robots.
    base : Manipulator, optional
        The robot the parameters change (default the paper's).

    Returns
    -------
    list of dict
        One row per grid point, in grid order: the robot's lengths, its cube's center, distance, half-width,
        joint limits, status and gap (rprsym.design.rows.evaluate).

    Examples
    --------
    >>> from rprsym import sweep
    >>> from rprsym.design.rows import Settings
    >>> rows = sweep({"d1": [16.0, 17.04]}, Settings(tolerance=1e-2), progress=False)  # doctest: +SKIP
    >>> [r["status"] for r in rows]                                                              # doctest: +SKIP
    ['certified', 'certified']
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
