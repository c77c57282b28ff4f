"""Uncertified fine-step continuation of an assembly mode: nearest root of the direct kinematics.

The joint path is sampled densely; at every sample the direct kinematics gives all assembly modes
(rprsym.kinematics.direct, batched), and the tracked one is the mode nearest the previous pose.  It is an
independent second method for rprsym.motion.tracking (no ball arithmetic, no Newton continuation): fast,
used to screen candidate paths before they are certified and to cross-check the certified tracker
in the tests.  It cannot prove anything: between two samples a branch may be lost unnoticed.  It
reports the motion "lost" where the nearest mode jumps (it is farther than `jump` x L, or it
changes aspect), which on a fine sample is where the tracked mode meets a fold.
"""

import dataclasses

import numpy as np

from ..core.angles import wrap
from ..core.checks import positive
from ..core.errors import InvalidPathError
from ..kinematics.direct import direct_kinematics_batch
from ..model.robot import Robot, check_poses
from .tracking import check_waypoints

SPACING = 2e-3  # default sample spacing along the path, a fraction of L (joint-space length)
MAX_SAMPLES = 10**7  # samples of one path (a batch of direct kinematics each)
JUMP = 0.05  # a step of the tracked pose beyond this (units of L; radians for alpha) is a lost branch


@dataclasses.dataclass(frozen=True)
class Continuation:
    """status "followed" or "lost"; s : (n,) path parameters [0, 1] of the samples followed;
    poses : (n, 3); aspects : (n,); end_mode : 1-based index at the last waypoint (None if lost)."""

    status: str
    s: np.ndarray
    poses: np.ndarray
    aspects: np.ndarray
    end_mode: int


def samples(waypoints, spacing):
    """(s, rho): joint vectors every `spacing` (length unit) along the polyline, waypoints included."""
    w = np.asarray(waypoints, dtype=float)
    seg = np.linalg.norm(np.diff(w, axis=0), axis=1)
    total = seg.sum()
    s, rho = [np.zeros(1)], [w[:1]]
    start = 0.0
    for k, length in enumerate(seg):
        if length == 0:
            continue
        n = max(1, int(np.ceil(length / spacing)))
        t = np.arange(1, n + 1) / n
        s.append((start + t * length) / total)
        rho.append(w[k] + t[:, None] * (w[k + 1] - w[k]))
        start += length
    return np.concatenate(s), np.concatenate(rho)


def follow(robot, waypoints, start_pose, spacing=None, jump=JUMP):
    """Follow the mode at `start_pose` (at waypoints[0]) by nearest roots; see the module rprsym.motion.continuation.

    spacing : the samples' spacing along the path (length unit; default SPACING x L); jump : the
    largest step of the tracked pose that is not a lost branch (a fraction of L, radians for alpha).
    """
    return follow_all(robot, waypoints, [start_pose], spacing, jump)[0]


def follow_all(robot, waypoints, start_poses, spacing=None, jump=JUMP):
    """`follow` for several start poses on one path (one batch of direct kinematics); a list of Continuation."""
    robot = Robot.of(robot)
    w = check_waypoints(waypoints, robot)
    spacing = robot.length(spacing, SPACING, "continuation spacing")
    jump = positive(jump, "continuation jump", InvalidPathError)
    total = float(np.sum(np.linalg.norm(np.diff(w, axis=0), axis=1)))
    if total / spacing > MAX_SAMPLES:
        raise InvalidPathError(f"the path of length {total:.4g} needs {total / spacing:.3g} samples at spacing {spacing:.3g}: "
                               f"more than the supported {MAX_SAMPLES:g}")
    poses = np.array([check_poses(p, robot) for p in start_poses]).reshape(-1, 3)
    s, rho = samples(w, spacing)
    return _chains(robot, s, direct_kinematics_batch(robot, rho), poses, jump)


def _chains(robot, s, dk, start, jump):
    """The nearest-root chains of the start poses (P, 3) along the samples, all at once: one pass
    over the samples, each step the (P, 6) pose gaps (units of L, radians for alpha)."""
    units = np.array([robot.length_scale, robot.length_scale, 1.0])
    aspect = np.sign(robot.kernels.det_a(*start.T)).astype(int)
    P = len(start)
    track = np.empty((len(s), P, 3))
    pose, alive, length, last = start.copy(), np.ones(P, bool), np.zeros(P, int), np.zeros(P, int)
    for i in range(len(s)):
        n = dk.count[i]
        if n == 0:
            break
        d = dk.poses[i, :n][None] - pose[:, None]  # (P, n, 3)
        d[..., 2] = wrap(d[..., 2])
        gap = (np.abs(d) / units).max(axis=2)
        j = np.argmin(gap, axis=1)
        ok = alive & (gap[np.arange(P), j] <= jump) & (dk.det_sign[i, j] == aspect)
        alive = ok
        if not alive.any():
            break
        pose = np.where(ok[:, None], dk.poses[i, j], pose)
        track[i], last = pose, np.where(ok, j, last)
        length += ok
    out = []
    for k in range(P):
        followed = length[k] == len(s)
        out.append(Continuation("followed" if followed else "lost", s[:length[k]], track[:length[k], k].copy(),
                                np.full(length[k], aspect[k], dtype=int), int(last[k]) + 1 if followed else None))
    return out
