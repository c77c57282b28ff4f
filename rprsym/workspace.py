"""The workspace side: DK images of a joint-space box, their aspects and regular workspace (Figs. 6, 7, 9).

The image of a box B (poses whose leg lengths lie in B) is resolved on a voxel grid
over its bounding region: |B1| in [lo1, hi1] bounds (x, y), alpha is periodic.  A
voxel is in the image when IK of its centre lies in B; connected voxels (alpha
wrapping at +-pi) form the components.  Each component's volume is measured twice,
independently: by Monte Carlo in the component's bounding box (IK membership of
uniform random poses, with its standard error), and by the divergence theorem on
its boundary mesh, the zero level of g = max_i |rho_i - c_i| / h_i - 1 (the image of
the box's faces through the DK branches), by marching cubes.

The box is certified first (rprsym.certify): only a singularity-free box has an image
made of one copy of the box per assembly mode, so only then are voxel pieces that the
grid cut off merged into those copies; otherwise the raw voxel components are returned
and `box_status` says why.

Regular workspace (the paper's future work): in each component, the largest
axis-aligned box in (x, y, alpha) and the largest cylinder (a disc in (x, y) held
over an orientation interval, by volume pi r^2 (a1 - a0)).  Both are verified by
sampling: every sampled pose of them maps by IK into B and keeps the aspect.
"""

import dataclasses
import math

import numpy as np
from scipy import ndimage

from .angles import wrap
from .boxes import check_margin
from .certify import InvalidBoxError, check_box
from .certify import box as certify_box
from .checks import count, require
from .distance import exact_distance
from .kinematics import direct_kinematics, leg_lengths
from .model import Robot
from .pattern_search import hooke_jeeves

CERTIFY_BUDGET = 100_000  # sub-boxes for the joint box's certificate
GRID = 128  # voxels per axis: the mesh volume converges to the Monte Carlo one within 2% here
MIN_GRID, MAX_GRID = 8, 256  # 256^3 voxels take about 2 GB of arrays
MAX_SAMPLES = 10**7  # Monte Carlo samples per component (8 float64 per sample)
# Whether each component has one aspect, from the box's certificate: a certified box has no
# singular pose; a refuted one has a verified sign change of det A between two poses of its image.
PROVED_CONSTANT = {"certified": True, "refuted": False, "undecided": None}


@dataclasses.dataclass(frozen=True)
class Component:
    """One connected component of the image of a joint-space box.

    aspect : sign of det(A) on it; volume : Monte Carlo volume (length^2 rad) and
    volume_error (one standard error); mesh_volume : from the boundary mesh;
    bbox : ((x0, x1), (y0, y1), (a0, a1)); regular_box : the same layout;
    regular_disc : {"center": (x, y), "radius": r, "alpha_range": (a0, a1)};
    mesh : (vertices (n, 3), faces (m, 3)) of its boundary; samples : (k, 3) poses.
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
    center: tuple
    half_widths: tuple
    components: list
    aspects_constant: bool  # proved: True (box certified), False (refuted: a sign change of det A in it), None (undecided)
    grid: tuple  # (x, y, alpha) axes
    box_status: str  # the joint box's certificate: "certified", "refuted" or "undecided"


def _g(robot, center, half, poses):
    """max_i |rho_i - c_i| / h_i - 1: <= 0 exactly on the image of the box."""
    rho = leg_lengths(robot, poses)
    return np.max(np.abs(rho - center) / half, axis=-1) - 1.0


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


def image(robot, center, half_widths, grid=GRID, samples=200_000, seed=0):
    """The components of the image of the box center +/- half_widths (see the module docstring).

    robot : Robot or Manipulator; grid : voxels per axis (MIN_GRID to MAX_GRID); samples :
    Monte Carlo samples per component (1 to MAX_SAMPLES); seed : of the Monte Carlo samples.
    """
    robot = Robot.of(robot)
    c, h = check_box(center, half_widths, robot)
    grid = count(grid, "grid", MIN_GRID, MAX_GRID, InvalidBoxError)
    samples = count(samples, "samples", 1, MAX_SAMPLES, InvalidBoxError)
    require("skimage", purpose="the workspace image")
    x, y, a = _axes(c, h, grid)
    X, Y, A = np.meshgrid(x, y, a, indexing="ij")
    poses = np.stack([X, Y, A], axis=-1)
    g = _g(robot, c, h, poses)
    det = robot.kernels.det_a(X, Y, A)
    labels, n = _label_periodic(g <= 0)
    free = certify_box(robot, c, h, max_boxes=CERTIFY_BUDGET).status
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

    Over a singularity-free box each assembly mode of the centre continues to a copy
    of the whole box, so the image has exactly as many components as the centre has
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
    member = (_g(robot, c, h, pts) <= 0) & (np.sign(robot.kernels.det_a(*pts.T)) == sign)
    box_volume = float(np.prod(hi - lo))
    p = member.mean()
    volume, error = box_volume * p, box_volume * math.sqrt(p * (1 - p) / samples)
    mesh = _boundary_mesh(g, cells, axes)
    bbox = tuple((float(l), float(u)) for l, u in zip(lo, hi))
    return Component(sign, volume, error, _mesh_volume(*mesh), bbox, _regular_box(cells, axes), _regular_disc(cells, axes), mesh, pts[member])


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


def _regular_box(cells, axes, seeds=8):
    """Largest axis-aligned voxel box inside the component (greedy): grown face by face,
    while the new face stays inside, from each of the `seeds` deepest voxels of the
    chessboard distance transform; the largest result (physical volume) wins."""
    depth = ndimage.distance_transform_cdt(cells, metric="chessboard")
    order = np.argsort(depth.ravel())[::-1][:seeds]
    steps = [ax[1] - ax[0] for ax in axes]
    best, best_volume = None, -1.0
    for flat in order:
        lo = list(np.unravel_index(flat, depth.shape))
        hi = list(lo)
        grown = True
        while grown:
            grown = False
            for d in range(3):
                for side in (0, 1):
                    tl, th = lo.copy(), hi.copy()
                    if side == 0 and tl[d] > 0:
                        tl[d] -= 1
                    elif side == 1 and th[d] < cells.shape[d] - 1:
                        th[d] += 1
                    else:
                        continue
                    if cells[tl[0] : th[0] + 1, tl[1] : th[1] + 1, tl[2] : th[2] + 1].all():
                        lo, hi, grown = tl, th, True
        volume = np.prod([(u - l) * st for l, u, st in zip(lo, hi, steps)])
        if volume > best_volume:
            best, best_volume = (lo, hi), volume
    lo, hi = best
    return tuple((float(ax[l]), float(ax[u])) for ax, l, u in zip(axes, lo, hi))


def _regular_disc(cells, axes):
    """Largest cylinder: over contiguous alpha intervals, the largest disc inside every slice."""
    x, y, a = axes
    best = (0.0, None, None, None)
    n = cells.shape[2]
    for i in range(n):
        common = cells[:, :, i].copy()
        for j in range(i, n):
            common &= cells[:, :, j]
            if not common.any():
                break
            dist = ndimage.distance_transform_edt(common) * (x[1] - x[0])
            k = np.unravel_index(np.argmax(dist), dist.shape)
            r = float(dist[k]) - (x[1] - x[0])  # a voxel short of the boundary, conservatively
            volume = math.pi * r * r * (a[j] - a[i])
            if r > 0 and volume > best[0]:
                best = (volume, (float(x[k[0]]), float(y[k[1]])), r, (float(a[i]), float(a[j])))
    _, centre, radius, alpha_range = best
    return {"center": centre, "radius": radius, "alpha_range": alpha_range}  # None where no disc fits


def verify_regular(robot, center, half_widths, component, samples=5000, seed=1):
    """Fraction of sampled poses of the regular box and disc that map into the joint box with the aspect."""
    robot = Robot.of(robot)
    c, h = check_box(center, half_widths, robot)
    samples = count(samples, "samples", 1, MAX_SAMPLES, InvalidBoxError)
    rng = np.random.default_rng(seed)
    lo = np.array([b[0] for b in component.regular_box])
    hi = np.array([b[1] for b in component.regular_box])
    box_pts = lo + rng.random((samples, 3)) * (hi - lo)
    disc = component.regular_disc
    r = disc["radius"] * np.sqrt(rng.random(samples))
    t = rng.uniform(0, 2 * np.pi, samples)
    a0, a1 = disc["alpha_range"]
    disc_pts = np.column_stack([disc["center"][0] + r * np.cos(t), disc["center"][1] + r * np.sin(t), rng.uniform(a0, a1, samples)])

    def ok(p):
        return (_g(robot, c, h, p) <= 0) & (np.sign(robot.kernels.det_a(*p.T)) == component.aspect)

    return float(ok(box_pts).mean()), float(ok(disc_pts).mean())


def singularity_conic(robot, alpha):
    """(c_xx, c_xy, c_yy, c_x, c_y, c_1) of det(A) = 0 in (x, y) at platform angle alpha (..., 6)."""
    return Robot.of(robot).kernels.singularity_conic(np.asarray(alpha, dtype=float))


def singularity_mesh(robot, bounds, grid=90):
    """The workspace singularity surface det(A) = 0 over bounds ((x0, x1), (y0, y1)) and alpha in
    [-pi, pi]: marching cubes on det(A) normalized per alpha level (grid samples per axis).

    Returns (vertices (n, 3) of (x, y, alpha), faces (m, 3)).
    """
    from skimage.measure import marching_cubes

    robot = Robot.of(robot)
    (x0, x1), (y0, y1) = bounds
    xs, ys, al = np.linspace(x0, x1, grid), np.linspace(y0, y1, grid), np.linspace(-np.pi, np.pi, grid)
    X, Y, A = np.meshgrid(xs, ys, al, indexing="ij")
    D = robot.kernels.det_a(X, Y, A)
    D = D / np.max(np.abs(D), axis=(0, 1), keepdims=True)
    verts, faces, _, _ = marching_cubes(D, 0.0, spacing=(xs[1] - xs[0], ys[1] - ys[0], al[1] - al[0]))
    return verts + np.array([xs[0], ys[0], al[0]]), faces


def regular_volume(component):
    """Volume of the regular box of a component (length^2 rad)."""
    return float(np.prod([hi - lo for lo, hi in component.regular_box]))


STEP = 0.1  # optimize_regular's initial Hooke-Jeeves step, a fraction of L
FINAL_STEP = 0.025  # and its final step


def optimize_regular(robot, start, margin=None, step=None, final_step=None, grid=64):
    """The paper's future work: the joint-space centre whose maximal cube has the largest
    regular box in one of its workspace components.

    Hooke-Jeeves over the centre (steps default STEP x L down to FINAL_STEP x L); at each
    centre the cube is the exact (uncertified) distance minus the margin (default
    rprsym.boxes.MARGIN x L), its image is resolved on a grid x grid x grid voxel grid, and the
    objective is the largest regular-box volume over the components.  The result's image
    is on the same grid, so start and result compare like for like.
    Returns (centre, cube half-width, Image).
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
        im = image(robot, c, [h] * 3, grid=grid, samples=2000)
        return max((regular_volume(comp) for comp in im.components), default=0.0)

    best = hooke_jeeves(objective, start, step=step, reduction=0.5, final_step=final_step).x
    h = exact_distance(robot, best).distance - margin
    return best, h, image(robot, best, [h] * 3, grid=grid)
