"""The workspace singularities: det(A) = 0 is a conic in (x, y) at fixed alpha
(derivations/workspace_conic.py), and the surface it sweeps over alpha (Fig. 7)."""

import numpy as np

from ..model.robot import Robot


def singularity_conic(robot, alpha):
    """(c_xx, c_xy, c_yy, c_x, c_y, c_1) of det(A) = 0 in (x, y) at platform angle alpha (..., 6)."""
    return Robot.of(robot).kernels.singularity_conic(np.asarray(alpha, dtype=float))


def singularity_mesh(robot, bounds, grid=90):
    """The workspace singularity surface det(A) = 0 over bounds ((x0, x1), (y0, y1)) and alpha in
    [-pi, pi]: marching cubes on det(A) normalized per alpha level (grid samples per axis).

    Returns (vertices (n, 3) of (x, y, alpha), faces (m, 3)).
    """
    from skimage.measure import marching_cubes

    robot = Robot.of(robot)
    (x0, x1), (y0, y1) = bounds
    xs, ys, al = np.linspace(x0, x1, grid), np.linspace(y0, y1, grid), np.linspace(-np.pi, np.pi, grid)
    X, Y, A = np.meshgrid(xs, ys, al, indexing="ij")
    D = robot.kernels.det_a(X, Y, A)
    D = D / np.max(np.abs(D), axis=(0, 1), keepdims=True)
    verts, faces, _, _ = marching_cubes(D, 0.0, spacing=(xs[1] - xs[0], ys[1] - ys[0], al[1] - al[0]))
    return verts + np.array([xs[0], ys[0], al[0]]), faces
