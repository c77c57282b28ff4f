"""Regular workspace (the paper's future work): in a component of a box's image, the largest
axis-aligned box in (x, y, alpha) and the largest cylinder (a disc in (x, y) held over an
orientation interval, by volume pi r^2 (a1 - a0)).  Both are found on the voxel grid and verified
by sampling: every sampled pose of them maps by IK into the joint box and keeps the aspect.
"""

import math

import numpy as np
from scipy import ndimage

from ..core.checks import count
from ..core.errors import InvalidBoxError
from ..distance.certificates import check_box
from ..kinematics.inverse import leg_lengths
from ..model.robot import Robot

MAX_SAMPLES = 10**7  # samples of a verification (8 float64 per sample)


def box_gap(robot, center, half, poses):
    """max_i |rho_i - c_i| / h_i - 1: <= 0 exactly on the image of the box."""
    rho = leg_lengths(robot, poses)
    return np.max(np.abs(rho - center) / half, axis=-1) - 1.0


def largest_box(cells, axes, seeds=8):
    """Largest axis-aligned voxel box inside the component (greedy): grown face by face,
    while the new face stays inside, from each of the `seeds` deepest voxels of the
    chessboard distance transform; the largest result wins.  Sizes are compared in voxels (the
    grid's steps are the same for every candidate) and ties go to the first seed in the grid's
    order: the same box on every machine, whatever the steps' last digits."""
    depth = ndimage.distance_transform_cdt(cells, metric="chessboard")
    order = np.argsort(-depth.ravel(), kind="stable")[:seeds]
    best, best_size = None, -1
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
        size = math.prod(int(u - l) for l, u in zip(lo, hi))
        if size > best_size:
            best, best_size = (lo, hi), size
    lo, hi = best
    return tuple((float(ax[l]), float(ax[u])) for ax, l, u in zip(axes, lo, hi))


def largest_disc(cells, axes):
    """Largest cylinder: over contiguous alpha intervals, the largest disc inside every slice.
    Sizes are compared in voxels, ties to the first found, as in `largest_box`."""
    x, y, a = axes
    best = (0.0, None, None, None)
    n = cells.shape[2]
    for i in range(n):
        common = cells[:, :, i].copy()
        for j in range(i, n):
            common &= cells[:, :, j]
            if not common.any():
                break
            dist = ndimage.distance_transform_edt(common)
            k = np.unravel_index(np.argmax(dist), dist.shape)
            r = float(dist[k]) - 1.0  # in voxels, a voxel short of the boundary, conservatively
            size = r * r * (j - i)
            if r > 0 and size > best[0]:
                best = (size, (float(x[k[0]]), float(y[k[1]])), r * (x[1] - x[0]), (float(a[i]), float(a[j])))
    _, center, radius, alpha_range = best
    return {"center": center, "radius": radius, "alpha_range": alpha_range}  # None where no disc fits


def verify_regular(robot, center, half_widths, component, samples=5000, seed=1):
    """Fraction of sampled poses of the regular box and disc that map into the joint box with the aspect."""
    robot = Robot.of(robot)
    c, h = check_box(robot, center, half_widths)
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
        return (box_gap(robot, c, h, p) <= 0) & (np.sign(robot.kernels.det_a(*p.T)) == component.aspect)

    return float(ok(box_pts).mean()), float(ok(disc_pts).mean())


def regular_volume(component):
    """Volume of the regular box of a component (length^2 rad)."""
    return float(np.prod([hi - lo for lo, hi in component.regular_box]))
