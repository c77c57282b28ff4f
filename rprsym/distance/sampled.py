"""The paper's Eq. (7): the distance to a sampled singularity surface, an upper bound of the true one.

The surface is sampled by traced slices every `resolution` in rho1, their curves resampled every
`resolution` in (rho2, rho3).  Sampled surfaces are kept by the robot (`Robot.cached`) and are
read-only; `resolution` defaults to RESOLUTION x L (L / 40, 0.521 for the paper's robot).
"""

import math

import numpy as np

from ..core.errors import InvalidCubeError
from ..model.robot import Robot
from ..singular.tracer import trace_branches
from .chebyshev import check_center, check_weights, chebyshev, record

RESOLUTION = 1 / 40  # default sampled-surface spacing, a fraction of L (0.521 for the paper's robot)
# The sampled distance's spacing (fractions of L): the cost grows as its inverse square.
RESOLUTION_RANGE = (1 / 2000, 1.0)


def slice_samples(robot, k, resolution):
    """Points (n, 3) and configs (n, 3) of the traced slice rho1 = k x resolution, resampled every `resolution`."""
    rho1 = k * resolution
    pts, cfg = [], []
    for b in trace_branches(robot, rho1):
        p = np.vstack([b.points, b.points[:1]])
        c = np.vstack([b.configs, b.configs[:1]])
        arc = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(p, axis=0).T))])
        t = np.arange(0.0, arc[-1], resolution)
        pts.append(np.column_stack([np.interp(t, arc, p[:, 0]), np.interp(t, arc, p[:, 1])]))
        cfg.append(np.column_stack([np.interp(t, arc, c[:, 0]), np.interp(t, arc, c[:, 1])]))
    if not pts:
        return np.zeros((0, 3)), np.zeros((0, 3))
    p, c = np.concatenate(pts), np.concatenate(cfg)
    r = np.full(len(p), rho1)
    return np.column_stack([r, p]), np.column_stack([r, c])


def sampled_surface(robot, rho1_range, resolution):
    """Points (n, 3) and configs (n, 3) of the surface sampled every `resolution` (length unit).

    The rho1 levels are the multiples k x resolution inside rho1_range; the arrays are
    read-only and kept by the robot (optimizers ask for the same windows many times).
    """
    robot = Robot.of(robot)
    lo, hi = rho1_range
    first, last = max(1, math.ceil(lo / resolution)), math.floor(hi / resolution)

    def stack():
        parts = [robot.cached("slice samples", (k, resolution), lambda k=k: slice_samples(robot, k, resolution), limit=4096)
                 for k in range(first, last + 1)]
        if not parts:
            return np.zeros((0, 3)), np.zeros((0, 3))
        return np.concatenate([p for p, _ in parts]), np.concatenate([c for _, c in parts])

    return robot.cached("sampled surface", (first, last, resolution), stack, limit=256)




def sampled_distance(robot, center, *, weights=None, resolution=None):
    """The paper's Eq. (7): min over sampled singular points of the (weighted) Chebyshev distance.

    Parameters
    ----------
    robot : Robot or Manipulator
    center : 3 leg lengths, the center Q0
    weights : 3 values > 0, optional
        The box shape (default the cube, (1, 1, 1)).
    resolution : float, optional
        Spacing of the rho1 levels and of the points along each slice's curves (length
        unit; default RESOLUTION x L).

    Returns
    -------
    Distance (method "sampled", status "not tried")

    Examples
    --------
    >>> import rprsym
    >>> d = rprsym.sampled_distance(rprsym.Robot.paper(), (20, 20, 20))
    >>> round(d.distance, 2), d.status
    (1.24, 'uncertified')

    The sampled distance is an upper bound of the exact one (1.1126 here, `exact_distance`).
    """
    robot = Robot.of(robot)
    c, w = check_center(center, robot), check_weights(weights)
    resolution = robot.length(resolution, RESOLUTION, "resolution", *RESOLUTION_RANGE)
    radius = 0.25 * c.max()
    while True:
        pts, cfg = sampled_surface(robot, (c[0] - radius * w[0], c[0] + radius * w[0]), resolution)
        d = chebyshev(pts, c, w) if len(pts) else np.array([math.inf])
        i = int(np.argmin(d))
        if d[i] <= radius or radius > 4 * c.max():
            break
        radius *= 2
    if not np.isfinite(d[i]):
        raise InvalidCubeError(f"no singular point found near {c.tolist()} (resolution {resolution:g})")
    return record(robot, c, w, float(d[i]), pts[i], cfg[i], "sampled")
