"""Optimization of the link dimensions for the largest certified cube (differential evolution)."""

from ..core.errors import InvalidSweepError
from .grid import PARAMETERS
from .rows import Settings, evaluate


def optimize(bounds, settings=Settings(), maxiter=5, popsize=6, seed=0, base=None):
    """Link dimensions maximizing the certified cube's half-width within `bounds`.

    Differential evolution (scipy) over the named parameters, each candidate evaluated as a sweep
    row (rprsym.design.rows.evaluate; uncertified or failed geometries score 0).  A heuristic: the
    best point found is not proved the best design.

    Parameters
    ----------
    bounds : dict
        {name: (lo, hi)}, names of rprsym.design.grid.PARAMETERS (lengths in the base's unit).
    settings : Settings
        Every candidate's computation settings.
    maxiter, popsize, seed : int
        Differential evolution's generations, population factor and seed.
    base : Manipulator, optional
        The geometry whose other lengths stay fixed (default the paper's robot).

    Returns
    -------
    (dict, dict)
        The best point found and its sweep row.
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
