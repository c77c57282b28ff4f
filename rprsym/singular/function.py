"""The slice function S(theta1, alpha) at fixed rho1, with its derivatives and its alpha-roots.

For fixed theta1, S is a trigonometric polynomial of degree 2 in alpha
(kernels.slice_alpha_fourier), so its <= 4 real roots are found exactly
(rprsym.kinematics.trigpoly).  The tracer, its turning points and its cusps evaluate S here.
"""

import numpy as np

from ..kinematics import trigpoly

ROOT_MERGE = 1e-9  # alpha-roots closer than this (rad) are one (double) root


class SliceFunction:
    """S(theta1, alpha) at fixed rho1 with its derivatives, for the tracer's sweeps."""

    def __init__(self, robot, rho1):
        self.robot, self.rho1, self.k = robot, rho1, robot.kernels
        self.scale = robot.slice_scale(rho1)

    def alpha_coefficients(self, theta1):
        return self.k.slice_alpha_fourier(self.rho1, np.asarray(theta1, dtype=float))

    def alpha_coefficients_dtheta(self, theta1):
        return self.k.slice_alpha_fourier_dtheta1(self.rho1, np.asarray(theta1, dtype=float))

    def derivatives(self, theta1, alpha):
        """S, S_theta, S_alpha, S_theta_alpha, S_alpha_alpha at arrays of points."""
        c, ct = self.alpha_coefficients(theta1), self.alpha_coefficients_dtheta(theta1)
        ev = trigpoly.evaluate
        return ev(c, alpha), ev(ct, alpha), ev(c, alpha, 1), ev(ct, alpha, 1), ev(c, alpha, 2)

    def gradient(self, theta1, alpha):
        """S, S_theta, S_alpha at arrays of points (the harmonics of alpha computed once)."""
        c, ct = self.alpha_coefficients(theta1), self.alpha_coefficients_dtheta(theta1)
        h = trigpoly.harmonics(2, np.asarray(alpha, dtype=float))
        return trigpoly.combine(c, h, 0), trigpoly.combine(ct, h, 0), trigpoly.combine(c, h, 1)

    def roots(self, theta1):
        """alpha-roots at each theta1: list of sorted arrays, duplicates merged."""
        return grouped(len(theta1), *trigpoly.real_roots_batch(self.alpha_coefficients(theta1)))

    def root_counts(self, theta1):
        """The number of alpha-roots at each theta1 (n,), duplicates merged: len of each of `roots`."""
        row, _ = merged(len(theta1), *trigpoly.real_roots_batch(self.alpha_coefficients(theta1)))
        return np.bincount(row, minlength=len(theta1))

    def alpha_critical(self, theta1):
        """alpha-critical points (S_alpha = 0) at each theta1: list of sorted arrays."""
        d = trigpoly.derivative(self.alpha_coefficients(theta1))
        return grouped(len(theta1), *trigpoly.real_roots_batch(d))

    def project(self, theta1, alpha):
        return self.robot.project(self.rho1, theta1, alpha)

    def image(self, theta1, alpha):
        return self.k.slice_leg_lengths(self.rho1, theta1, alpha)


def grouped(n, row, x):
    """Per-row sorted roots with near-duplicates (circularly) merged: a list of n arrays."""
    row, x = merged(n, row, x)
    ends = np.searchsorted(row, np.arange(n + 1))
    return [x[a:b] for a, b in zip(ends[:-1].tolist(), ends[1:].tolist())]  # np.split's pieces, at a third of its cost


def merged(n, row, x):
    """(row, x) sorted by row then x, near-duplicates of a row (circularly) merged."""
    order = np.lexsort((x, row))
    row, x = row[order], x[order]
    same_row = np.concatenate([[False], row[1:] == row[:-1]])
    keep = ~(same_row & (np.diff(x, prepend=-np.inf) <= ROOT_MERGE))
    row, x = row[keep], x[keep]
    starts = np.searchsorted(row, np.arange(n + 1))
    first, last = starts[:-1], starts[1:] - 1
    has_two = last > first
    wrap = np.zeros(n, dtype=bool)
    wrap[has_two] = x[first[has_two]] + 2 * np.pi - x[last[has_two]] <= ROOT_MERGE
    keep = np.ones(len(x), dtype=bool)
    keep[first[wrap]] = False
    return row[keep], x[keep]


def padded(groups, width=4):
    """List of arrays -> (n, width) array padded with NaN."""
    out = np.full((len(groups), width), np.nan)
    for i, g in enumerate(groups):
        out[i, : len(g)] = g
    return out
