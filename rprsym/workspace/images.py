"""The workspace side: DK images of a joint-space box, their aspects and regular workspace (Figs. 6, 7, 9).

The image of a box B (poses whose leg lengths lie in B) is resolved on a voxel grid
over its bounding region: |B1| in [lo1, hi1] bounds (x, y), alpha is periodic.  A
voxel is in the image when IK of its center lies in B; connected voxels (alpha
wrapping at +-pi) form the components.  Each component's volume is measured twice,
independently: by Monte Carlo in the component's bounding box (IK membership of
uniform random poses, with its standard error), and by the divergence theorem on
its boundary mesh, the zero level of g = max_i |rho_i - c_i| / h_i - 1 (the image of
the box's faces through the DK branches), by marching cubes.

The box is certified first (rprsym.distance.certificates): only a singularity-free box has an image
made of one copy of the box per assembly mode, so only then are voxel pieces that the
grid cut off merged into those copies; otherwise the raw voxel components are returned
and `box_status` says why.

In each component the regular workspace (rprsym.workspace.regular) is measured too.
"""

import dataclasses
import math

import numpy as np
from scipy import ndimage

from ..core.angles import wrap
from ..core.checks import count, require
from ..core.errors import InvalidBoxError
from ..distance.certificates import certify_box, check_box
from ..kinematics.direct import direct_kinematics
from ..model.robot import Robot
from .regular import box_gap, largest_box, largest_disc

CERTIFY_BUDGET = 100_000  # sub-boxes for the joint box's certificate
GRID = 128  # voxels per axis: the mesh volume converges to the Monte Carlo one within 2% here
MIN_GRID, MAX_GRID = 8, 256  # 256^3 voxels take about 2 GB of arrays
MAX_SAMPLES = 10**7  # Monte Carlo samples per component (8 float64 per sample)
# Whether each component has one aspect, from the box's certificate: a certified box has no
# singular pose; a refuted one has a verified sign change of det A between two poses of its image.
PROVED_CONSTANT = {"certified": True, "refuted": False, "undecided": None}


@dataclasses.dataclass(frozen=True)
class Component:
    """One connected component of the image of a joint-space box in the workspace.

    Attributes
    ----------
    aspect : int
        The sign of det A on it.
    volume, volume_error : float
        Its Monte Carlo volume and one standard error, length unit^2 rad.
    mesh_volume : float
        The volume inside its boundary mesh, length unit^2 rad.
    bbox : tuple
        ((x0, x1), (y0, y1), (alpha0, alpha1)).
    regular_box : tuple
        A box of poses inside the component, the same layout.
    regular_disc : dict
        {"center": (x, y), "radius": r, "alpha_range": (a0, a1)}.
    mesh : tuple
        (vertices (n, 3), faces (m, 3)) of its boundary.
    samples : ndarray (k, 3)
        Poses (x, y, alpha) sampled in it.
    """

    aspect: int
    volume: float
    volume_error: float
    mesh_volume: float
    bbox: tuple
    regular_box: tuple
    regular_disc: dict
    mesh: tuple
    samples: np.ndarray


@dataclasses.dataclass(frozen=True)
class Image:
    """The image of a joint-space box in the workspace (x, y, alpha), component by component.

    Attributes
    ----------
    center, half_widths : tuple
        The joint-space box, length unit.
    components : list of Component
        Its connected components.
    aspects_constant : bool or None
        True when the box is certified free (each component keeps its aspect), False when refuted (a
        sign change of det A in it), None when undecided.
    grid : tuple
        The (x, y, alpha) axes of the level-set grid.
    box_status : str
        The joint box's certificate: "certified", "refuted" or "undecided".
    """
    center: tuple
    half_widths: tuple
    components: list
    aspects_constant: bool  # proved: True (box certified), False (refuted: a sign change of det A in it), None (undecided)
    grid: tuple  # (x, y, alpha) axes
    box_status: str  # the joint box's certificate: "certified", "refuted" or "undecided"


def _axes(c, h, grid):
    r = c[0] + h[0]
    x = np.linspace(-r, r, grid)
    a = np.linspace(-np.pi, np.pi, grid, endpoint=False)
    return x, x.copy(), a


def _label_periodic(mask):
    """Connected components of a 3-D mask, periodic along the last axis."""
    labels, n = ndimage.label(mask)
    parent = list(range(n + 1))

    def find(i):
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    both = mask[:, :, 0] & mask[:, :, -1]
    for a, b in zip(labels[:, :, 0][both], labels[:, :, -1][both]):
        ra, rb = find(a), find(b)
        if ra != rb:
            parent[max(ra, rb)] = min(ra, rb)
    roots = np.array([find(i) for i in range(n + 1)])
    unique = np.unique(roots[1:])
    remap = np.zeros(n + 1, dtype=int)
    for k, u in enumerate(unique, start=1):
        remap[roots == u] = k
    return remap[labels], len(unique)


def workspace_image(robot, center, half_widths, grid=GRID, samples=200_000, seed=0):
    """The components of the image of the box center +/- half_widths (see the module rprsym.workspace.images).

    Parameters
    ----------
    robot : Robot or Manipulator
    center, half_widths : sequences of 3 floats
        The joint-space box, length unit.
    grid : int
        Voxels per axis of the pose grid (MIN_GRID to MAX_GRID); a box whose image no voxel centre
        falls in is an InvalidBoxError asking for a finer grid.
    samples : int
        Monte Carlo samples per component (1 to MAX_SAMPLES), for its volume.
    seed : int
        Of the Monte Carlo samples.

    Returns
    -------
    Image
        Its components (aspect, volumes, bounding and regular boxes, mesh) and the box's certificate.

    Examples
    --------
    The cube (20, 20, 20) +- 1 of joint space is certified free: its image is one component per
    assembly mode (4), each of one aspect:

    >>> import rprsym
    >>> image = rprsym.workspace_image(rprsym.Robot.paper(), (20, 20, 20), (1, 1, 1), grid=24, samples=2000)
    >>> image.box_status, [c.aspect for c in image.components]
    ('certified', [1, 1, -1, -1])
    """
    robot = Robot.of(robot)
    c, h = check_box(robot, center, half_widths)
    grid = count(grid, "grid", MIN_GRID, MAX_GRID, InvalidBoxError)
    samples = count(samples, "samples", 1, MAX_SAMPLES, InvalidBoxError)
    require("skimage", purpose="the workspace image")
    x, y, a = _axes(c, h, grid)
    X, Y, A = np.meshgrid(x, y, a, indexing="ij")
    poses = np.stack([X, Y, A], axis=-1)
    g = box_gap(robot, c, h, poses)
    det = robot.kernels.det_a(X, Y, A)
    labels, n = _label_periodic(g <= 0)
    if n == 0 and direct_kinematics(robot, c):  # the image exists (c has a mode) but no voxel centre falls in it
        raise InvalidBoxError(f"a grid of {grid} voxels per axis resolves no part of the box's image (half-widths "
                              f"{h.tolist()} are small against the region the grid spans): use a finer grid")
    free = certify_box(robot, c, h, max_subboxes=CERTIFY_BUDGET).status
    if free == "certified":  # only then is the image one copy of the box per assembly mode
        labels = _merge_to_branches(robot, c, labels, n, (x, y, a), det)
    rng = np.random.default_rng(seed)
    steps = (x[1] - x[0], y[1] - y[0], a[1] - a[0])
    comps = []
    for k in range(1, labels.max() + 1):
        cells = labels == k
        sign = int(np.sign(np.sum(np.sign(det[cells])))) or 1  # the majority; the only one when certified
        comps.append(_component(robot, c, h, g, cells, (x, y, a), steps, sign, rng, samples))
    comps.sort(key=lambda comp: -comp.volume)
    return Image(tuple(c), tuple(h), comps, PROVED_CONSTANT[free], (x, y, a), free)


def _merge_to_branches(robot, center, labels, n, axes, det):
    """One label per DK branch.

    Over a singularity-free box each assembly mode of the center continues to a copy
    of the whole box, so the image has exactly as many components as the center has
    modes.  Voxel pieces that the grid cut off (thin parts) are given to the branch
    of the same aspect whose voxels are nearest.
    """
    x, y, a = axes
    filled = np.argwhere(labels > 0)
    coords = np.column_stack([x[filled[:, 0]], y[filled[:, 1]], a[filled[:, 2]]])
    branch_of = {}
    for k, mode in enumerate(direct_kinematics(robot, center), start=1):
        d = np.abs(coords - mode.pose)
        d[:, 2] = np.abs(wrap(d[:, 2])) * robot.length_scale
        label = labels[tuple(filled[np.argmin(d.max(axis=1))])]
        branch_of.setdefault(label, k)
    if not branch_of:
        return labels
    out = np.zeros_like(labels)
    centroids = {lab: coords[labels[tuple(filled.T)] == lab].mean(axis=0) for lab in range(1, n + 1)}
    for lab in range(1, n + 1):
        cells = labels == lab
        if lab in branch_of:
            out[cells] = branch_of[lab]
            continue
        sign = np.sign(det[cells]).mean()
        same = [b for b in branch_of if np.sign(det[labels == b]).mean() * sign > 0] or list(branch_of)
        nearest = min(same, key=lambda b: np.max(np.abs(centroids[b] - centroids[lab])))
        out[cells] = branch_of[nearest]
    return out


def _component(robot, c, h, g, cells, axes, steps, sign, rng, samples):
    x, y, a = axes
    idx = np.argwhere(cells)
    lo = np.array([x[idx[:, 0].min()], y[idx[:, 1].min()], a[idx[:, 2].min()]]) - np.array(steps)
    hi = np.array([x[idx[:, 0].max()], y[idx[:, 1].max()], a[idx[:, 2].max()]]) + np.array(steps)
    wraps = bool(cells[:, :, 0].any() and cells[:, :, -1].any())
    if wraps:
        lo[2], hi[2] = -np.pi, np.pi
    # Monte Carlo volume: uniform poses in the bounding box, members by IK and aspect
    pts = lo + rng.random((samples, 3)) * (hi - lo)
    member = (box_gap(robot, c, h, pts) <= 0) & (np.sign(robot.kernels.det_a(*pts.T)) == sign)
    box_volume = float(np.prod(hi - lo))
    p = member.mean()
    volume, error = box_volume * p, box_volume * math.sqrt(p * (1 - p) / samples)
    mesh = _boundary_mesh(g, cells, axes)
    bbox = tuple((float(l), float(u)) for l, u in zip(lo, hi))
    return Component(sign, volume, error, _mesh_volume(*mesh), bbox, largest_box(cells, axes), largest_disc(cells, axes), mesh, pts[member])


def _boundary_mesh(g, cells, axes):
    """Marching cubes on the grid's g restricted to the component (the image of the box faces)."""
    from skimage.measure import marching_cubes

    x, y, a = axes
    g = np.where(ndimage.binary_dilation(cells, iterations=2), g, 1.0)
    pad = np.pad(g, 1, constant_values=1.0)  # closes components touching the grid's alpha ends
    spacing = np.array([x[1] - x[0], y[1] - y[0], a[1] - a[0]])
    verts, faces, _, _ = marching_cubes(pad, level=0.0, spacing=tuple(spacing))
    return verts - spacing + np.array([x[0], y[0], a[0]]), faces


def _mesh_volume(verts, faces):
    """|sum over faces of v0 . (v1 x v2)| / 6 (divergence theorem on a closed mesh)."""
    v0, v1, v2 = verts[faces[:, 0]], verts[faces[:, 1]], verts[faces[:, 2]]
    return float(abs(np.einsum("ij,ij->i", v0, np.cross(v1, v2)).sum()) / 6)
