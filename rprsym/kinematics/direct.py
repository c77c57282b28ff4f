"""Direct kinematics: all real assembly modes of joint vectors, vectorized over many of them.

Joint vectors are arrays (..., 3) of leg lengths (rho1, rho2, rho3) > 0; poses (x, y, alpha) are B1
and the angle of B1->B2, radians.  derivations/elimination.py reduces the
problem to the trigonometric polynomial P(alpha) of degree 3 (at most 6 real roots)
with B1 = (X/D, Y/D).  Its real roots are isolated without a chart singularity:

1. rprsym.kinematics.trigpoly.real_roots_batch finds the critical points of P in a half-angle
   chart rotated away from them (alpha = pi is an ordinary point; the plain
   tan(alpha/2) sextic loses its leading coefficient there);
2. between two consecutive critical points P is monotone: a sign change brackets
   exactly one root; a critical point where |P| is at rounding level is a double
   root (two modes coalescing, a singularity);
3. each root gives B1 = (X/D, Y/D), or, where the linear system degenerates
   (|D| tiny), the intersections of the circles of legs 1 and 2; every candidate is
   polished by Newton on the constraint equations (1) and kept only if its leg
   lengths reproduce rho to DK_TOLERANCE; duplicates are merged.
"""

import concurrent.futures
import dataclasses
import functools

import numpy as np

from ..core import threads as _threads
from ..core.angles import wrap
from ..core.errors import InvalidJointVectorError, InvalidValueError
from ..model.robot import Robot, check_joint_vectors
from .trigpoly import real_roots_batch

MAX_MODES = 6
# A solution is kept when |IK(pose) - rho| <= DK_TOLERANCE * max(L, max rho), L the robot's
# length scale.  Newton on Eq. (1) reaches ~1e-14 at regular poses; 1e-9 leaves room near
# double roots, where the pose is only determined to sqrt(rounding) but its leg lengths
# still match.
DK_TOLERANCE = 1e-9
# A critical point of P with |P| below this fraction of its largest coefficient is tried
# as a double root; the leg-length test (DK_TOLERANCE) then keeps it or not.  Joint
# vectors computed on the singularity surface carry |P| of that order from rounding.
DOUBLE_ROOT_CANDIDATE = 1e-8
# Two solutions closer than this (relative to the robot's size) are one assembly mode.
DUPLICATE_RTOL = 1e-7
CHUNK = 8192


@dataclasses.dataclass(frozen=True)
class AssemblyMode:
    """One solution of the direct kinematics.

    Attributes
    ----------
    x, y : float
        B1's position, length unit.
    alpha : float
        The angle of B1 -> B2 from the x-axis, rad, in [-pi, pi).
    det_sign : int
        The aspect: the sign of det A (+1 or -1).
    pose : (x, y, alpha)
        The three together.
    """

    x: float
    y: float
    alpha: float
    det_sign: int

    @property
    def pose(self):
        return (self.x, self.y, self.alpha)


@dataclasses.dataclass(frozen=True)
class DirectKinematicsBatch:
    """All real assembly modes of N joint vectors.

    Attributes
    ----------
    rho : ndarray (N, 3)
        The joint vectors (rho1, rho2, rho3), length unit.
    poses : ndarray (N, 6, 3)
        Solutions (x, y, alpha) sorted by alpha in [-pi, pi); rows past count[i] are NaN.
    det_sign : ndarray (N, 6) of int
        Aspect of each solution; 0 past count[i].
    count : ndarray (N,) of int
        Number of real assembly modes (0 to 6; even except on singularities).
    """

    rho: np.ndarray
    poses: np.ndarray
    det_sign: np.ndarray
    count: np.ndarray

    def modes(self, i):
        """The solutions of joint vector i as a list of AssemblyMode."""
        return [AssemblyMode(*map(float, self.poses[i, k]), int(self.det_sign[i, k])) for k in range(self.count[i])]


def direct_kinematics(robot, rho):
    """All real assembly modes of one joint vector, sorted by alpha (mode 1 first): the order `rprsym dk`
    prints and every other command numbers them in (rprsym.kinematics.direct: the roots of the
    direct-kinematics polynomial, each polished and checked).

    Parameters
    ----------
    robot : Robot or Manipulator
    rho : (rho1, rho2, rho3)
        The leg lengths, length unit.

    Returns
    -------
    list of AssemblyMode
        Each with its pose (x, y: B1, length unit; alpha: the angle of B1 -> B2, rad in [-pi, pi)) and
        det_sign (its aspect); empty when the robot cannot reach rho.

    Examples
    --------
    >>> from rprsym import Robot, direct_kinematics
    >>> modes = direct_kinematics(Robot.paper(), (17.0, 16.2, 16.6))
    >>> len(modes), [m.det_sign for m in modes]
    (6, [-1, 1, 1, -1, -1, 1])
    """
    robot = Robot.of(robot)
    rho = check_joint_vectors(rho, robot)
    if rho.shape != (3,):
        raise InvalidJointVectorError(f"expected one joint vector of 3 leg lengths, got shape {rho.shape}")
    return direct_kinematics_batch(robot, rho[None, :], threads=1).modes(0)


def direct_kinematics_batch(robot, rho, threads=None, backend="numpy"):
    """All real assembly modes of many joint vectors at once (rprsym.kinematics.direct explains how).

    Parameters
    ----------
    robot : Robot or Manipulator
    rho : array_like (N, 3)
        Joint vectors (rho1, rho2, rho3), length unit.
    threads : int, optional
        Threads (default rprsym.core.threads.count()): chunks of CHUNK joint vectors run in parallel
        (NumPy's batched kernels release the GIL); the result does not depend on the thread count.
    backend : "numpy" or "numba"
        "numpy" (the default, the reference) or "numba": the same steps as one compiled loop
        (rprsym.kinematics.compiled, the extra ``rprsym[fast]``), ~8x faster on large batches; the same
        counts, aspects and poses to rounding, but within rounding of the singularity surface, where a
        double root may come out as one mode or as two ~sqrt(rounding) L apart.

    Returns
    -------
    DirectKinematicsBatch
        ``rho`` (N, 3); ``poses`` (N, 6, 3), each row's modes (x, y, alpha) sorted by alpha, the rows past
        ``count[i]`` NaN (det_a, aspect and leg_lengths accept that padding); ``det_sign`` (N, 6), each
        mode's aspect, 0 past the count; ``count`` (N,), the number of modes (0 to 6);
        ``modes(i)``, row i as a list of AssemblyMode.

    Examples
    --------
    >>> from rprsym import Manipulator, direct_kinematics_batch
    >>> b = direct_kinematics_batch(Manipulator.paper(), [[17.0, 16.2, 16.6], [20.0, 25.0, 20.0], [1.0, 1.0, 60.0]])
    >>> b.count.tolist(), b.poses.shape
    ([6, 2, 0], (3, 6, 3))
    >>> b.det_sign[1].tolist()
    [1, -1, 0, 0, 0, 0]
    """
    robot = Robot.of(robot)
    rho = check_joint_vectors(rho, robot).reshape(-1, 3)
    chunks = [rho[i : i + CHUNK] for i in range(0, len(rho), CHUNK)] or [rho]
    solve = functools.partial(_chunk_solver(backend), robot)
    workers = _threads.count(threads)
    if len(chunks) == 1 or workers == 1:
        parts = [solve(c) for c in chunks]
    else:
        with concurrent.futures.ThreadPoolExecutor(workers) as pool:
            parts = list(pool.map(solve, chunks))
    poses, signs, counts = (np.concatenate(p) for p in zip(*parts))
    return DirectKinematicsBatch(rho, poses, signs, counts)


def _chunk_solver(backend):
    if backend == "numpy":
        return _solve_chunk
    if backend == "numba":
        from . import compiled  # only here: importing numba costs ~0.3 s, which NumPy users need not pay

        compiled.require()
        return functools.partial(compiled.solve_chunk, dk_tolerance=DK_TOLERANCE, touch=DOUBLE_ROOT_CANDIDATE,
                                 duplicate_rtol=DUPLICATE_RTOL, max_modes=MAX_MODES)
    raise InvalidValueError(f"backend must be 'numpy' or 'numba', got {backend!r}")


def _tolerance(robot, rho):
    """DK_TOLERANCE in length units for joint vectors rho (n, 3): relative to max(L, max rho)."""
    return DK_TOLERANCE * np.maximum(robot.length_scale, rho.max(axis=-1))


def _circle_fallback(robot, alpha, rho):
    """Poses at angle alpha from circle 1 (|B1| = rho1) and circle 2 (|B1 + d1 e - A2| = rho2)."""
    m = robot.manipulator
    center = np.array([m.a2x - m.d1 * np.cos(alpha), -m.d1 * np.sin(alpha)])
    dist = np.hypot(*center)
    if dist == 0:
        return []
    along = (rho[0] ** 2 - rho[1] ** 2 + dist**2) / (2 * dist)
    h2 = rho[0] ** 2 - along**2
    if h2 < -_tolerance(robot, rho) ** 2:
        return []
    h = np.sqrt(max(h2, 0.0))
    u = center / dist
    foot = along * u
    normal = np.array([-u[1], u[0]])
    return [(*(foot + s * h * normal), alpha) for s in (1.0, -1.0)]


def _newton_polish(robot, poses, rho, max_steps=8):
    """Newton on Eq. (1) with J = A, until |IK - rho| meets DK_TOLERANCE or max_steps.

    A step is kept only where it lowers the residual, so a near-singular J (near a
    double root) cannot throw a good pose away.  Returns (poses, residual).
    """
    k = robot.kernels
    p = poses.copy()
    goal = 1e-5 * _tolerance(robot, rho)  # rounding level (1e-14 relative): stop early where reached

    def residual(q, r):
        return np.max(np.abs(k.leg_lengths(q[:, 0], q[:, 1], q[:, 2]) - r), axis=1)

    res = residual(p, rho)
    active = np.flatnonzero(res > goal)
    for _ in range(max_steps):
        if active.size == 0:
            break
        q, r = p[active], rho[active]
        F = k.constraint_residuals(q[:, 0], q[:, 1], q[:, 2], r[:, 0], r[:, 1], r[:, 2])
        J = k.jacobian_a(q[:, 0], q[:, 1], q[:, 2])
        regular = np.abs(np.linalg.det(J)) > 1e-300
        J[~regular] = np.eye(3)
        step = np.linalg.solve(J, -F[..., None])[..., 0]  # (dx, dy, d alpha)
        step[~regular] = 0.0
        trial = q + step
        trial_res = residual(trial, r)
        better = trial_res < res[active]
        p[active[better]], res[active[better]] = trial[better], trial_res[better]
        active = active[better & (trial_res > goal[active])]
    return p, res


def _solve_chunk(robot, rho):
    n = len(rho)
    if n == 0:
        return np.zeros((0, MAX_MODES, 3)), np.zeros((0, MAX_MODES), dtype=int), np.zeros(0, dtype=int)
    coefficients = robot.dk_coefficients(rho)
    row, alpha = real_roots_batch(coefficients, touch=DOUBLE_ROOT_CANDIDATE)
    r = rho[row]
    X, Y, D = np.moveaxis(robot.kernels.platform_position(alpha, r[:, 0], r[:, 1], r[:, 2]), -1, 0)
    # Near D = 0 the quotient X/D loses digits (X, Y -> 0 too): intersect circles instead.
    degenerate = np.abs(D) <= 1e-6 * robot.length_scale**2
    with np.errstate(divide="ignore", invalid="ignore"):
        poses = np.stack([X / D, Y / D, alpha], axis=1)
    extra_rows, extra = [], []
    for i in np.flatnonzero(degenerate):
        for pose in _circle_fallback(robot, alpha[i], r[i]):
            extra_rows.append(row[i])
            extra.append(pose)
    poses, row = poses[~degenerate], row[~degenerate]
    if extra:
        poses = np.concatenate([poses, np.array(extra)])
        row = np.concatenate([row, np.array(extra_rows, dtype=int)])
    poses, res = _newton_polish(robot, poses, rho[row])
    good = res <= _tolerance(robot, rho[row])
    return _collect(robot, n, row[good], poses[good])


def _collect(robot, n, row, poses):
    """Group solutions per joint vector, merge duplicates, sort by alpha, attach aspects."""
    poses = poses.copy()
    poses[:, 2] = wrap(poses[:, 2])
    order = np.lexsort((poses[:, 2], row))
    row, poses = row[order], poses[order]
    starts = np.searchsorted(row, np.arange(n + 1))
    slot = np.arange(len(row)) - starts[row]
    width = max(int(slot.max()) + 1 if len(row) else 1, 1)
    grid = np.full((n, width, 3), np.nan)
    grid[row, slot] = poses
    # A solution is a duplicate when it is the same mode as any earlier one of its row: twins are
    # not always neighbours in alpha (at D = 0 one root alpha gives two poses, and a double root
    # gives each twice, interleaved), and the last may twin the first across alpha = +-pi.
    L = robot.length_scale

    def same(a, b):
        gap = np.abs(a - b)
        with np.errstate(invalid="ignore"):
            gap[..., 2] = L * np.abs(wrap(gap[..., 2]))
            return np.max(gap, axis=-1) <= DUPLICATE_RTOL * L  # NaN (empty slot): never

    duplicate = np.zeros(grid.shape[:2], dtype=bool)
    for offset in range(1, width):
        duplicate[:, offset:] |= same(grid[:, offset:], grid[:, :-offset])
    keep = ~np.isnan(grid[..., 0]) & ~duplicate
    count = np.minimum(keep.sum(axis=1), MAX_MODES)
    rank = np.cumsum(keep, axis=1) - 1
    out = np.full((n, MAX_MODES, 3), np.nan)
    take = keep & (rank < MAX_MODES)
    out[np.nonzero(take)[0], rank[take]] = grid[take]
    signs = np.zeros((n, MAX_MODES), dtype=int)
    filled = ~np.isnan(out[..., 0])
    signs[filled] = np.sign(robot.kernels.det_a(*out[filled].T)).astype(int)
    return out, signs, count
