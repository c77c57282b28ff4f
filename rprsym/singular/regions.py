"""The regions of a slice: the plane (rho2, rho3) divided by the singular curves, each region with its
number of real assembly modes (0, 2, 4 or 6)."""

import dataclasses

import numpy as np

from ..core.checks import count, vector
from ..core.errors import InvalidSliceError
from ..kinematics.direct import direct_kinematics_batch

MAX_GRID = 1000  # cells per axis of the mode-count grid (each cell one direct kinematics)


@dataclasses.dataclass(frozen=True)
class Regions:
    """The slice plane divided by its singular curves, each region with its number of assembly modes.

    rho2, rho3 : (n,) cell centers; modes : (n, n) DK mode count at (rho2[i], rho3[j]);
    labels : (n, n) region index per cell (-1 never); regions : list of dicts
    {"modes": k, "area": a (length unit^2), "point": [rho2, rho3]} (a cell of the region).
    """

    rho2: np.ndarray
    rho3: np.ndarray
    modes: np.ndarray
    labels: np.ndarray
    regions: list


def mode_regions(slice_, grid=200, extent=None, threads=None):
    """Label the regions of a slice by their number of real assembly modes (0, 2, 4, 6).

    The direct kinematics counts modes on a grid x grid array of cells over
    `extent` ((rho2_max, rho3_max); default: the branches' bounding box plus 10%);
    connected cells of equal count form a region (scipy.ndimage.label).  Cells the
    curves cross may carry an odd count; they are left out of the regions.  threads: of the
    direct kinematics (rprsym.core.threads.count()).
    """
    from scipy import ndimage

    grid = count(grid, "region grid", 2, MAX_GRID, InvalidSliceError)
    if extent is None:
        pts = slice_.points if len(slice_.points) else np.array([[slice_.manipulator.scale] * 2])
        extent = 1.1 * pts.max(axis=0)
    else:
        extent = vector(extent, "region extent (rho2_max, rho3_max)", InvalidSliceError, length=2)
        if np.any(extent <= 0):
            raise InvalidSliceError(f"region extent {extent.tolist()} must be > 0")
    rho2 = (np.arange(grid) + 0.5) * extent[0] / grid
    rho3 = (np.arange(grid) + 0.5) * extent[1] / grid
    R2, R3 = np.meshgrid(rho2, rho3, indexing="ij")
    q = np.column_stack([np.full(R2.size, slice_.rho1), R2.ravel(), R3.ravel()])
    modes = direct_kinematics_batch(slice_.manipulator, q, threads=threads).count.reshape(R2.shape)
    labels = np.full(modes.shape, -1)
    found = []
    cell = (extent[0] / grid) * (extent[1] / grid)
    for k in np.unique(modes):
        if k % 2:
            continue
        lab, n = ndimage.label(modes == k)
        for j in range(1, n + 1):
            cells = np.argwhere(lab == j)
            center = cells[np.argmin(np.sum((cells - cells.mean(axis=0)) ** 2, axis=1))]
            labels[lab == j] = len(found)
            found.append({"modes": int(k), "area": float(len(cells) * cell), "point": [float(rho2[center[0]]), float(rho3[center[1]])]})
    return Regions(rho2, rho3, modes, labels, found)
