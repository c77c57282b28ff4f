"""Brute-force singular points of a slice, independent of the tracer: the reference of the
completeness tests and the baseline of benchmarks/run.py."""

import numpy as np

from ..core.checks import count
from ..core.errors import InvalidSliceError
from ..model.robot import Robot
from .tracer import check_rho1

MAX_GRID = 4000  # grid points per axis (16e6 evaluations of S)


def grid_sample(robot, rho1, n=1200):
    """Brute-force singular points of a slice, independent of the tracer: sign changes of S
    between neighbours of an n x n (theta1, alpha) grid, linearly interpolated and mapped
    by Eq. (6).  Returns (k, 2) points (rho2, rho3).  The reference for completeness tests
    and the baseline of benchmarks/run.py."""
    robot = Robot.of(robot)
    rho1, n = check_rho1(rho1, robot), count(n, "grid", 2, MAX_GRID, InvalidSliceError)
    grid = np.linspace(-np.pi, np.pi, n, endpoint=False)
    T, A = np.meshgrid(grid, grid, indexing="ij")
    S = robot.kernels.slice_function(rho1, T, A)
    points = []
    for axis in (0, 1):
        S2 = np.roll(S, -1, axis=axis)
        i, j = np.nonzero(S * S2 < 0)
        w = S[i, j] / (S[i, j] - S2[i, j]) * (2 * np.pi / n)
        points.append(np.column_stack([grid[i] + w * (axis == 0), grid[j] + w * (axis == 1)]))
    c = np.concatenate(points)
    return robot.kernels.slice_leg_lengths(rho1, c[:, 0], c[:, 1])
