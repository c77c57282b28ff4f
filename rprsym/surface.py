"""The joint-space singularity surface for rho1 in a range (Section IV, Step 4, Fig. 4).

Two products, both without a CAD tool:

- the stack of traced slices (rprsym.slices.trace), as a point set (NPZ);
- a triangle mesh: marching cubes (scikit-image) on the slice function
  S(rho1, theta1, alpha) over a periodic grid in (theta1, alpha), each vertex
  projected back onto S = 0 at its own rho1 (Newton along grad S, as the tracer
  does) and mapped to joint space by Eq. (6).  Vertices are on the surface to the
  tracer's RESIDUAL_RTOL; the mesh is exported through trimesh (STL, PLY, OBJ).
"""

import dataclasses
import math
import pathlib

import numpy as np

from . import slices as _slices
from ._generated import slice as _slice
from .errors import RprsymError

MESH_FORMATS = {".stl", ".ply", ".obj"}


class InvalidSurfaceError(RprsymError, ValueError):
    """A bad surface request: empty or inverted range, no slices, unknown mesh format."""


@dataclasses.dataclass(frozen=True)
class Surface:
    """The singularity surface of a manipulator over rho1_range.

    vertices : (n, 3) joint vectors (rho1, rho2, rho3) on the surface.
    faces : (m, 3) vertex indices.
    configs : (n, 3) the vertices' (rho1, theta1, alpha).
    slices : list of rprsym.slices.Slice, the traced stack (may be empty).
    """

    manipulator: object
    rho1_range: tuple
    vertices: np.ndarray
    faces: np.ndarray
    configs: np.ndarray
    slices: list

    def points(self):
        """The traced slices as one (k, 3) array of (rho1, rho2, rho3)."""
        parts = [np.column_stack([np.full(len(s.points), s.rho1), s.points]) for s in self.slices if len(s.points)]
        return np.concatenate(parts) if parts else np.zeros((0, 3))

    def save_mesh(self, path):
        """Write the mesh as STL, PLY or OBJ (by suffix) through trimesh."""
        trimesh = _optional("trimesh")
        path = pathlib.Path(path)
        check_mesh_path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        trimesh.Trimesh(self.vertices, self.faces, process=False).export(path)
        return path

    def save_points(self, path):
        """Write the traced slices as NPZ: points (k, 3), and each slice's rho1 and cusps."""
        cusps = [c.rho for s in self.slices for c in s.cusps]
        np.savez_compressed(
            path,
            points=self.points(),
            rho1=np.array([s.rho1 for s in self.slices]),
            cusps=np.array(cusps).reshape(-1, 3),
        )
        return pathlib.Path(path)


def _optional(module):
    """Import an optional dependency of the mesh extra, with a clear error when it is missing."""
    import importlib

    try:
        return importlib.import_module(module)
    except ImportError:
        raise RprsymError(f"meshing needs {module.split('.')[0]}: pip install 'rprsym[mesh]'") from None


def check_mesh_path(path):
    if pathlib.Path(path).suffix.lower() not in MESH_FORMATS:
        raise InvalidSurfaceError(f"unknown mesh format {pathlib.Path(path).suffix!r} for {path}: use .ply, .stl or .obj")


def check_range(rho1_range, count, what="slices"):
    try:
        lo, hi = (float(v) for v in rho1_range)
    except (TypeError, ValueError):
        raise InvalidSurfaceError(f"rho1 range must be two numbers, got {rho1_range!r}") from None
    if not (math.isfinite(lo) and math.isfinite(hi)) or lo < 0 or hi <= lo:
        raise InvalidSurfaceError(f"rho1 range ({lo:g}, {hi:g}] must be finite, non-negative and non-empty")
    if not isinstance(count, int) or count < 1:
        raise InvalidSurfaceError(f"number of {what} must be a positive integer, got {count!r}")
    return lo, hi


def slice_levels(rho1_range, n):
    """n levels of rho1 evenly spaced in the half-open range (lo, hi], hi included."""
    lo, hi = rho1_range
    return lo + (hi - lo) * np.arange(1, n + 1) / n


def mesh(manipulator, rho1_range=(0.0, 50.0), levels=100, grid=128):
    """Marching-cubes mesh of the singularity surface, vertices projected onto it.

    levels : rho1 levels in (lo, hi]; grid : samples of theta1 and alpha per turn.
    Returns (vertices (n, 3) in joint space, faces (m, 3), configs (n, 3)).
    """
    marching_cubes = _optional("skimage.measure").marching_cubes
    lo, hi = check_range(rho1_range, levels, "levels")
    r = slice_levels((lo, hi), levels)
    angles = np.linspace(-np.pi, np.pi, grid + 1)  # closed: the last sample repeats the first
    R, T, A = np.meshgrid(r, angles, angles, indexing="ij")
    S = _slice.slice_function(R, T, A, **manipulator.kernel_geometry)
    S /= np.max(np.abs(S), axis=(1, 2), keepdims=True)  # per level, so one iso-value fits all rho1
    verts, faces, _, _ = marching_cubes(S, level=0.0)
    rho1 = np.interp(verts[:, 0], np.arange(levels), r)
    theta1 = np.interp(verts[:, 1], np.arange(grid + 1), angles)
    alpha = np.interp(verts[:, 2], np.arange(grid + 1), angles)
    theta1, alpha = _project(manipulator, rho1, theta1, alpha)
    rho23 = _slice.slice_leg_lengths(rho1, theta1, alpha, **manipulator.kernel_geometry)
    return np.column_stack([rho1, rho23]), faces.astype(np.int64), np.column_stack([rho1, theta1, alpha])


def _project(manipulator, rho1, theta1, alpha, steps=8):
    """Newton projection onto S(rho1, ., .) = 0 at fixed rho1, along the (theta1, alpha) gradient."""
    geo = manipulator.kernel_geometry
    for _ in range(steps):
        s = _slice.slice_function(rho1, theta1, alpha, **geo)
        g = _slice.slice_function_gradient(rho1, theta1, alpha, **geo)[..., 1:]
        g2 = np.sum(g**2, axis=-1)
        step = np.where(g2 > 0, s / np.where(g2 > 0, g2, 1.0), 0.0)
        theta1, alpha = theta1 - step * g[..., 0], alpha - step * g[..., 1]
    return theta1, alpha


def _trace_all(manipulator, levels, workers, progress):
    """Trace the slices, on `workers` processes when there are enough of them to pay off."""
    import concurrent.futures
    import functools

    from tqdm import tqdm

    bar = dict(total=len(levels), desc="slices", unit="slice", disable=not progress)
    if workers <= 1 or len(levels) < 20:
        return [_slices.trace(manipulator, r) for r in tqdm(levels, **bar)]
    with concurrent.futures.ProcessPoolExecutor(workers) as pool:
        chunks = pool.map(functools.partial(_slices.trace, manipulator), levels, chunksize=max(1, len(levels) // (8 * workers)))
        return list(tqdm(chunks, **bar))


def build(manipulator, rho1_range=(0.0, 50.0), slices=50, levels=100, grid=128, progress=True, workers=None):
    """The singularity surface: traced slices and a mesh (see the module docstring).

    Parameters
    ----------
    rho1_range : (lo, hi)
        Half-open range (lo, hi] of rho1 (default (0, 50], as the paper).
    slices : int
        Number of traced slices, evenly spaced in (lo, hi].
    levels, grid : int
        Marching-cubes resolution: rho1 levels and angle samples per turn.
    progress : bool
        Show a tqdm progress bar over the slices.
    workers : int, optional
        Processes tracing the slices (default: the CPU count; 1 traces in this process).
    """
    import os

    lo, hi = check_range(rho1_range, slices)
    traced = _trace_all(manipulator, slice_levels((lo, hi), slices), workers or os.cpu_count() or 1, progress)
    vertices, faces, configs = mesh(manipulator, (lo, hi), levels, grid)
    return Surface(manipulator, (lo, hi), vertices, faces, configs, traced)


def residuals(surface):
    """|S| / scale at every mesh vertex (scale: the slice function's coefficient scale at that rho1)."""
    geo = surface.manipulator.kernel_geometry
    r, t, a = surface.configs.T
    s = np.abs(_slice.slice_function(r, t, a, **geo))
    out = np.empty_like(s)
    for value in np.unique(r):
        sel = r == value
        out[sel] = s[sel] / _slices._SliceFunction(surface.manipulator, float(value)).scale
    return out
