"""The paper's future work: a cube center whose image holds the largest regular workspace box."""

import numpy as np

from ..cubes.boxes import check_margin
from ..cubes.pattern_search import hooke_jeeves
from ..distance.exact import exact_distance
from ..model.robot import Robot
from .images import workspace_image
from .regular import regular_volume

STEP = 0.1  # optimize_regular's initial Hooke-Jeeves step, a fraction of L
FINAL_STEP = 0.025  # and its final step


def optimize_regular(robot, start, margin=None, step=None, final_step=None, grid=64):
    """The paper's future work: the joint-space center whose maximal cube has the largest
    regular box in one of its workspace components.

    Hooke-Jeeves over the center (steps default STEP x L down to FINAL_STEP x L); at each
    center the cube is the exact (uncertified) distance minus the margin (default
    rprsym.cubes.boxes.MARGIN x L), its image is resolved on a grid x grid x grid voxel grid, and the
    objective is the largest regular-box volume over the components.  The result's image
    is on the same grid, so start and result compare like for like.
    Returns (center, cube half-width, Image).
    """
    robot = Robot.of(robot)
    margin = check_margin(robot, margin)
    step = robot.length(step, STEP, "step")
    final_step = robot.length(final_step, FINAL_STEP, "final step")

    def objective(c):
        if np.any(np.asarray(c) <= 0):
            return 0.0
        h = exact_distance(robot, c, certify=False).distance - margin
        if h <= 0 or np.any(np.asarray(c) - h <= 0):
            return 0.0
        im = workspace_image(robot, c, [h] * 3, grid=grid, samples=2000)
        return max((regular_volume(comp) for comp in im.components), default=0.0)

    best = hooke_jeeves(objective, start, step=step, reduction=0.5, final_step=final_step).x
    h = exact_distance(robot, best).distance - margin
    return best, h, workspace_image(robot, best, [h] * 3, grid=grid)
