"""Hooke and Jeeves' pattern search (the paper's ref. [10]), a derivative-free local maximizer."""

import dataclasses
import math

import numpy as np

from ..core.checks import number, positive
from ..core.errors import InvalidSearchError

MAX_REDUCTIONS = 10_000  # step reductions from step to final_step: bounds the run time


@dataclasses.dataclass(frozen=True)
class PatternSearch:
    """Result of `hooke_jeeves`: the best point, its value, the final step and the evaluation count."""

    x: np.ndarray
    value: float
    step: float
    evaluations: int


def hooke_jeeves(f, start, *, step, final_step, reduction=0.5, min_gain=0.0):
    """Maximize f by Hooke and Jeeves' pattern search.

    Exploratory moves +-step along each axis from the base point; a success is followed by
    pattern moves x + (x - x_old) while they keep improving; a failure multiplies the step
    by `reduction` until it falls below `final_step`.  The result is a point that no
    exploratory move of the last step size improves: a local maximum on the lattice of the
    last step, not in general a local maximum of f (at a ridge of a max-min function every
    axis move may fail while an oblique one succeeds).

    A move improves when it raises f by more than `min_gain`.  With min_gain above the
    rounding error of f, ties (a max-min function is flat where the center moves along an
    active face) are never broken by rounding, so the path does not depend on the last bits
    of the arithmetic (thread counts, libraries, the order of operations).

    Parameters
    ----------
    f : callable
        Objective of a point (ndarray of shape start's).
    start : array_like
        Initial point.
    step, final_step : float
        Initial and smallest exploratory step, in the units of the point (> 0).
    reduction : float
        Step factor after a failed exploration, in (0, 1).
    min_gain : float
        The least rise of f that counts as an improvement (>= 0).

    InvalidSearchError, naming the setting, unless step >= final_step > 0, 0 < reduction < 1,
    min_gain >= 0 and the step needs at most MAX_REDUCTIONS reductions to reach final_step.
    """
    step = positive(step, "Hooke-Jeeves step", InvalidSearchError)
    final_step = positive(final_step, "Hooke-Jeeves final step", InvalidSearchError, high=step)
    reduction = number(reduction, "Hooke-Jeeves reduction", InvalidSearchError)
    if not 0 < reduction < 1:
        raise InvalidSearchError(f"Hooke-Jeeves reduction = {reduction!r} must be in (0, 1)")
    if number(min_gain, "Hooke-Jeeves min gain", InvalidSearchError) < 0:
        raise InvalidSearchError(f"Hooke-Jeeves min gain = {min_gain!r} must be >= 0")
    if math.log(step / final_step) > MAX_REDUCTIONS * -math.log(reduction):
        raise InvalidSearchError(f"Hooke-Jeeves would reduce its step {step:g} to {final_step:g} by {reduction:g} "
                                 f"more than {MAX_REDUCTIONS} times: raise the final step or lower the reduction")
    count = 0

    def value(x):
        nonlocal count
        count += 1
        return f(x)

    def explore(x, fx, h):
        x = x.copy()
        for i in range(len(x)):
            for sign in (1.0, -1.0):
                trial = x.copy()
                trial[i] += sign * h
                ft = value(trial)
                if ft > fx + min_gain:
                    x, fx = trial, ft
                    break
        return x, fx

    x = np.asarray(start, dtype=float)
    fx = value(x)
    last = step
    while step >= final_step:
        last = step
        y, fy = explore(x, fx, step)
        if fy > fx + min_gain:
            while True:  # pattern moves
                z = y + (y - x)
                x, fx = y, fy
                y, fy = explore(z, value(z), step)
                if fy <= fx + min_gain:
                    break
        else:
            step *= reduction
    return PatternSearch(x, fx, last, count)
