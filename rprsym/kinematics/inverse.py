"""Inverse kinematics, det(A) and aspects, vectorized over many poses.

Poses are arrays (..., 3) of (x, y, alpha): B1 and the angle of B1->B2, radians; joint vectors
(..., 3) of leg lengths (rho1, rho2, rho3).
"""

import numpy as np

from ..core.evaluate import evaluate
from ..model.robot import Robot, check_poses


def leg_lengths(robot, poses, threads=None):
    """Inverse kinematics: leg lengths (..., 3) of poses (..., 3) = (x, y, alpha).

    robot : Robot or Manipulator; threads : see rprsym.core.evaluate.  InvalidPoseError on bad poses.
    """
    robot = Robot.of(robot)
    p = check_poses(poses, robot)
    return evaluate(robot.kernels.leg_lengths, p[..., 0], p[..., 1], p[..., 2], threads=threads)


def det_a(robot, poses, threads=None):
    """det(A) of Eq. (2) at poses (..., 3), length unit^4 ((-8 rho1 rho2 rho3) x Eq. (4)); zero on singular poses."""
    robot = Robot.of(robot)
    p = check_poses(poses, robot)
    return evaluate(robot.kernels.det_a, p[..., 0], p[..., 1], p[..., 2], threads=threads)


def aspect(robot, poses, threads=None):
    """Sign of det(A), +1 or -1 (0 only on an exactly singular pose): the aspect of each pose."""
    return np.sign(det_a(robot, poses, threads)).astype(int)
