"""Inverse kinematics, det(A) and aspects, vectorized over many poses.

Poses are arrays (..., 3) of (x, y, alpha): B1 and the angle of B1->B2, radians; joint vectors
(..., 3) of leg lengths (rho1, rho2, rho3).
"""

import numpy as np

from ..core.evaluate import evaluate
from ..model.robot import Robot, check_poses


def leg_lengths(robot, poses, threads=None):
    """Inverse kinematics: the leg lengths of poses.

    Parameters
    ----------
    robot : Robot or Manipulator
    poses : array_like (..., 3)
        Poses (x, y, alpha): B1's position (length unit) and the angle of B1 -> B2 (rad).  Rows that are
        all NaN (the padding of `direct_kinematics_batch`'s poses) give NaN.
    threads : int, optional
        Threads of the chunked evaluation (rprsym.core.evaluate; default the CPU count).

    Returns
    -------
    ndarray (..., 3)
        (rho1, rho2, rho3), length unit.

    Raises
    ------
    InvalidPoseError
        For a pose that is not finite (but for NaN padding) or beyond REACH x L of the base.

    Examples
    --------
    >>> from rprsym import Manipulator, leg_lengths
    >>> leg_lengths(Manipulator.paper(), (10.0, 12.0, 0.7)).round(6)
    array([15.620499, 24.056183, 24.834227])
    """
    robot = Robot.of(robot)
    p, padded = _poses(poses, robot)
    out = evaluate(robot.kernels.leg_lengths, p[..., 0], p[..., 1], p[..., 2], threads=threads)
    out[padded] = np.nan
    return out


def det_a(robot, poses, threads=None):
    """det(A) of Eq. (2): zero exactly on singular poses.

    det(A) = -8 rho1 rho2 rho3 x Eq. (4) (derivations/velocity_model.py), A = dF/d(x, y, alpha) of the
    loop-closure equations F_i = |B_i - A_i|^2 - rho_i^2.

    Parameters
    ----------
    robot : Robot or Manipulator
    poses : array_like (..., 3)
        Poses (x, y, alpha), as `leg_lengths` takes them (all-NaN rows give NaN).
    threads : int, optional
        Threads of the chunked evaluation.

    Returns
    -------
    ndarray (...)
        det(A), length unit^4.

    Examples
    --------
    >>> from rprsym import Manipulator, det_a
    >>> round(float(det_a(Manipulator.paper(), (10.0, 12.0, 0.7))), 2)
    -438215.61
    """
    robot = Robot.of(robot)
    p, padded = _poses(poses, robot)
    out = np.asarray(evaluate(robot.kernels.det_a, p[..., 0], p[..., 1], p[..., 2], threads=threads), dtype=float)
    out[padded] = np.nan
    return out[()] if out.ndim == 0 else out


def aspect(robot, poses, threads=None):
    """The aspect of each pose: the sign of det(A).

    Parameters
    ----------
    robot : Robot or Manipulator
    poses : array_like (..., 3)
        Poses (x, y, alpha) (all-NaN rows give 0).
    threads : int, optional
        Threads of the chunked evaluation.

    Returns
    -------
    ndarray (...) of int
        +1 or -1 (0 only on an exactly singular pose, or a padding row).  A motion that keeps its sign
        meets no singularity; two modes of opposite aspects cannot be joined without one.

    Examples
    --------
    >>> from rprsym import Manipulator, aspect, direct_kinematics
    >>> m = Manipulator.paper()
    >>> [int(aspect(m, mode.pose)) for mode in direct_kinematics(m, (17.0, 16.2, 16.6))]
    [-1, 1, 1, -1, -1, 1]
    """
    return np.nan_to_num(np.sign(det_a(robot, poses, threads)), nan=0.0).astype(int)


def _poses(poses, robot):
    """The poses checked, all-NaN rows (direct_kinematics_batch's padding) set aside: (the poses with those
    rows at a valid placeholder, the mask of those rows)."""
    try:
        values = np.asarray(poses, dtype=float)
    except (TypeError, ValueError):
        values = None
    if values is None or values.ndim == 0 or values.shape[-1] != 3:
        p = check_poses(poses, robot)  # the clear error
        return p, np.zeros(p.shape[:-1], dtype=bool)
    padded = np.all(np.isnan(values), axis=-1)
    if np.any(padded):
        values = values.copy()
        values[padded] = 0.0
    return check_poses(values, robot), padded
