"""The joint-space singularity surface for rho1 in a range (Section IV, Step 4, Fig. 4).

Two products, both without a CAD tool:

- the stack of traced slices (rprsym.singular.tracer.trace_slice), as a point set (NPZ);
- a triangle mesh: marching cubes (scikit-image) on the slice function
  S(rho1, theta1, alpha) over a periodic grid in (theta1, alpha), each vertex
  projected back onto S = 0 at its own rho1 (Robot.project, as the tracer does) and
  mapped to joint space by Eq. (6).  Vertices are on the surface to the tracer's
  RESIDUAL_RTOL; the mesh is exported through trimesh (STL, PLY, OBJ).

The default range of rho1 is (0, DEFAULT_RANGE x L], L the robot's length scale
((0, 50] for the paper's robot, as its Fig. 4).
"""

import dataclasses
import functools
import importlib

import numpy as np

from ..core import output, threads
from ..core.checks import REACH, count, require, vector
from ..core.errors import InvalidSurfaceError
from ..model.robot import Robot
from .tracer import trace_slice

MESH_FORMATS = {".stl", ".ply", ".obj"}
DEFAULT_RANGE = 2.4  # rho1 in (0, 2.4 L]: 50.0 for the paper's robot (L = 20.84)
MAX_LEVELS = 5000  # traced slices or mesh levels
MAX_GRID = 2048  # mesh angle samples per turn
MAX_CELLS = 5e7  # mesh grid points (8 bytes each, a few arrays of them)


@dataclasses.dataclass(frozen=True)
class Surface:
    """The singularity surface of a manipulator over a range of rho1 (the paper's Fig. 5).

    Attributes
    ----------
    manipulator : Manipulator
        The robot.
    rho1_range : tuple
        (lo, hi), length unit.
    vertices : ndarray (n, 3)
        Joint vectors (rho1, rho2, rho3) on the surface, length unit.
    faces : ndarray (m, 3)
        Vertex indices of the mesh's triangles.
    configs : ndarray (n, 3)
        The vertices' (rho1, theta1, alpha), length unit and rad.
    slices : tuple of Slice
        The traced stack (may be empty).
    points : ndarray (k, 3)
        The traced slices' vertices as joint vectors (a property), length unit.
    """

    manipulator: object
    rho1_range: tuple
    vertices: np.ndarray
    faces: np.ndarray
    configs: np.ndarray
    slices: tuple

    @property
    def points(self):
        """The traced slices as one (k, 3) array of (rho1, rho2, rho3)."""
        parts = [np.column_stack([np.full(len(s.points), s.rho1), s.points]) for s in self.slices if len(s.points)]
        return np.concatenate(parts) if parts else np.zeros((0, 3))

    def save_mesh(self, path):
        """Write the mesh as STL, PLY or OBJ (by suffix) through trimesh, atomically; returns the path."""
        path = mesh_path(path)
        trimesh = _optional("trimesh")
        with output.atomic(path) as tmp:
            trimesh.Trimesh(self.vertices, self.faces, process=False).export(tmp)
        return path

    def save_points(self, path):
        """Write the traced slices as NPZ, atomically: points (k, 3), and each slice's rho1 and cusps."""
        path = points_path(path)
        cusps = [c.rho for s in self.slices for c in s.cusps]
        with output.atomic(path) as tmp:
            np.savez_compressed(
                tmp,
                points=self.points,
                rho1=np.array([s.rho1 for s in self.slices]),
                cusps=np.array(cusps).reshape(-1, 3),
            )
        return path


def _optional(module):
    """Import a module of the mesh extra, with a clear error naming the extra when it is missing."""
    require(module, purpose="meshing")
    return importlib.import_module(module)


def mesh_path(path):
    """The mesh output path, checked before the work: a writable .ply, .stl or .obj file."""
    return output.file(path, MESH_FORMATS, "mesh")


def points_path(path):
    """The point-set output path, checked before the work: a writable .npz file."""
    return output.file(path, {".npz"}, "points file")


def check_range(robot, rho1_range, number, what="slices", limit=MAX_LEVELS):
    """(lo, hi) of a rho1 range (default (0, DEFAULT_RANGE x L]) and a count of `what` in it;
    InvalidSurfaceError naming a bad value (a range beyond REACH x L, more than `limit`)."""
    if rho1_range is None:
        rho1_range = (0.0, DEFAULT_RANGE * robot.length_scale)
    lo, hi = vector(rho1_range, "rho1 range", InvalidSurfaceError, length=2)
    if lo < 0 or hi <= lo:
        raise InvalidSurfaceError(f"rho1 range ({lo:g}, {hi:g}] must be finite, non-negative and non-empty")
    if hi > REACH * robot.length_scale:
        raise InvalidSurfaceError(f"rho1 range ({lo:g}, {hi:g}] reaches beyond the supported {REACH:g} L = {REACH * robot.length_scale:.4g}")
    count(number, f"number of {what}", 1, limit, InvalidSurfaceError)
    return float(lo), float(hi)


def slice_levels(rho1_range, n):
    """n levels of rho1 evenly spaced in the half-open range (lo, hi], hi included."""
    lo, hi = rho1_range
    return lo + (hi - lo) * np.arange(1, n + 1) / n


def mesh_surface(robot, rho1_range=None, levels=100, grid=128):
    """Marching-cubes mesh of the singularity surface, vertices projected onto it.

    rho1_range : (lo, hi), default (0, DEFAULT_RANGE x L]; levels : rho1 levels in (lo, hi];
    grid : samples of theta1 and alpha per turn.
    Returns (vertices (n, 3) in joint space, faces (m, 3), configs (n, 3)).
    """
    marching_cubes = _optional("skimage.measure").marching_cubes
    robot = Robot.of(robot)
    lo, hi = check_range(robot, rho1_range, levels, "levels")
    grid = count(grid, "angle samples per turn", 8, MAX_GRID, InvalidSurfaceError)
    if levels * (grid + 1) ** 2 > MAX_CELLS:
        raise InvalidSurfaceError(f"{levels} levels x {grid + 1}^2 samples is above the supported {MAX_CELLS:g} grid points (memory)")
    r = slice_levels((lo, hi), levels)
    angles = np.linspace(-np.pi, np.pi, grid + 1)  # closed: the last sample repeats the first
    R, T, A = np.meshgrid(r, angles, angles, indexing="ij")
    S = robot.kernels.slice_function(R, T, A)
    S /= np.max(np.abs(S), axis=(1, 2), keepdims=True)  # per level, so one iso-value fits all rho1
    verts, faces, _, _ = marching_cubes(S, level=0.0)
    rho1 = np.interp(verts[:, 0], np.arange(levels), r)
    theta1 = np.interp(verts[:, 1], np.arange(grid + 1), angles)
    alpha = np.interp(verts[:, 2], np.arange(grid + 1), angles)
    theta1, alpha = robot.project(rho1, theta1, alpha)
    configs = np.column_stack([rho1, theta1, alpha])
    return robot.joints_of(configs), faces.astype(np.int64), configs


def trace_levels(robot, levels, workers=None, progress=False):
    """The traced slices at `levels` of rho1: on `workers` processes (one thread each, default
    rprsym.core.threads.count()) when there are enough of them to pay off, else in this process."""
    from tqdm import tqdm

    robot, workers = Robot.of(robot), threads.count(workers)
    bar = dict(total=len(levels), desc="slices", unit="slice", disable=not progress)
    if workers <= 1 or len(levels) < 20:
        return [trace_slice(robot, r) for r in tqdm(levels, **bar)]
    with threads.pool(workers) as pool:
        task = functools.partial(threads.call_single, trace_slice, robot)
        traced = list(tqdm(threads.ordered(pool, task, levels, chunksize=max(1, len(levels) // (8 * workers))), **bar))
    return traced


def build_surface(robot, rho1_range=None, slices=50, levels=100, grid=128, progress=True, workers=None):
    """The singularity surface: traced slices and a mesh (see the module rprsym.singular.surface).

    Parameters
    ----------
    robot : Robot or Manipulator
    rho1_range : (lo, hi), optional
        Half-open range (lo, hi] of rho1 (default (0, DEFAULT_RANGE x L]: (0, 50] for the
        paper's robot, as its Fig. 4).
    slices : int
        Number of traced slices, evenly spaced in (lo, hi].
    levels, grid : int
        Marching-cubes resolution: rho1 levels and angle samples per turn.
    progress : bool
        Show a tqdm progress bar over the slices.
    workers : int, optional
        Processes tracing the slices, one thread each (default rprsym.core.threads.count();
        1 traces in this process).

    Examples
    --------
    A coarse surface of the paper's robot (4 slices, a 24^3 level-set grid):

    >>> import rprsym
    >>> surface = rprsym.build_surface(rprsym.Robot.paper(), slices=4, levels=20, grid=24, progress=False, workers=1)
    >>> len(surface.slices), surface.vertices.shape[1], surface.faces.shape[1]
    (4, 3, 3)
    """
    robot = Robot.of(robot)
    lo, hi = check_range(robot, rho1_range, slices)
    stack = trace_levels(robot, slice_levels((lo, hi), slices), workers, progress)
    vertices, faces, configs = mesh_surface(robot, (lo, hi), levels, grid)
    return Surface(robot.manipulator, (lo, hi), vertices, faces, configs, tuple(stack))


def surface_residuals(surface):
    """|S| / scale at every mesh vertex (scale: the slice function's coefficient scale at that rho1)."""
    robot = Robot(surface.manipulator)
    r, t, a = surface.configs.T
    return np.abs(robot.kernels.slice_function(r, t, a)) / robot.slice_scale(r)
