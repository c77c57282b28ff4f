"""Paths in pose space that stay in one aspect and within joint limits: the candidates a certified
tracker then follows (rprsym.motion.point_to_point, rprsym.motion.mode_change).

A pose (x, y, alpha) is admissible when det A has the aspect's sign there and every leg length lies
within the limits.  `route` joins two admissible poses by the straight segment when its samples are
all admissible, else by the shortest path through a grid of the pose space (x and y around the two
poses, alpha periodic) whose nodes and edge samples are admissible (scipy's Dijkstra on the grid's
26-neighbour graph, built with whole-array kernel evaluations).  Samples are not a proof: the tracker
certifies the motion, and where it refuses, a finer grid is tried (`GRIDS`).  `joint_path` turns a pose
path into the joint waypoints the tracker follows; a path between two poses of one joint vector is a
closed joint path, which is how a mode change inside an aspect is planned.
"""

import itertools

import numpy as np

GRIDS = (16, 24, 32)  # pose-grid points per axis, coarse to fine (each refines where the last was refused)
SEGMENT_SAMPLES = 8  # samples per straight pose segment checked for the aspect and the limits
EDGE_SAMPLES = 3  # interior samples per grid edge
DENSE = 8  # joint waypoints per pose segment of a path handed to the tracker (DENSER where it refuses)
DENSER = 32
CONDITION = 0.05  # the weight of closeness to singularity in an edge's cost (see _penalty)


def admissible(robot, poses, aspect, limits):
    """(...,) True where the poses (..., 3) have det A of sign `aspect` and every leg within `limits` (3, 2)."""
    x, y, a = poses[..., 0], poses[..., 1], poses[..., 2]
    rho = robot.kernels.leg_lengths(x, y, a)
    ok = np.sign(robot.kernels.det_a(x, y, a)) == aspect
    return ok & np.all((rho >= limits[:, 0]) & (rho <= limits[:, 1]), axis=-1)


def segment_ok(robot, a, b, aspect, limits, n=SEGMENT_SAMPLES):
    """True when n + 1 evenly spaced samples of the pose segment a -> b are admissible."""
    t = np.linspace(0, 1, n + 1)[:, None]
    return bool(np.all(admissible(robot, a + t * (b - a), aspect, limits)))


def route(robot, p0, p1, aspect, limits, grid):
    """Pose waypoints p0, ..., p1 ((m, 3)): straight, or the shortest path through the admissible pose
    grid of `grid` points per axis; None when the grid holds no such path."""
    if segment_ok(robot, p0, p1, aspect, limits):
        return np.array([p0, p1])
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import dijkstra

    axes, nodes = _grid(robot, p0, p1, limits, grid)
    step = np.array([ax[1] - ax[0] for ax in axes])
    units = np.array([robot.length_scale, robot.length_scale, 1.0])
    ok = admissible(robot, nodes, aspect, limits)
    index = np.arange(nodes.shape[0] * nodes.shape[1] * nodes.shape[2]).reshape(nodes.shape[:3])
    rows, cols, costs = [], [], []
    for d in _half_neighbourhood():
        src, dst = _pairs(index, d)
        a, b = nodes.reshape(-1, 3)[src], nodes.reshape(-1, 3)[dst]
        b = a + np.asarray(d) * step  # the neighbour's pose, alpha continued across the period
        keep = ok.ravel()[src] & ok.ravel()[dst]
        t = (np.arange(1, EDGE_SAMPLES + 1) / (EDGE_SAMPLES + 1))[None, :, None]
        keep[keep] &= np.all(admissible(robot, a[keep, None] + t * (b[keep, None] - a[keep, None]), aspect, limits), axis=1)
        length = np.linalg.norm(np.asarray(d) * step / units)
        rows.append(src[keep]), cols.append(dst[keep]), costs.append(length * _penalty(robot, 0.5 * (a[keep] + b[keep])))
    n = index.size
    ends = [_attach(robot, p, nodes, ok, step, aspect, limits) for p in (p0, p1)]
    for k, (near, poses) in enumerate(ends):
        rows.append(np.full(len(near), n + k)), cols.append(near)
        costs.append(np.linalg.norm((poses - (p0, p1)[k]) / units, axis=1))
    graph = coo_matrix((np.concatenate(costs), (np.concatenate(rows), np.concatenate(cols))), shape=(n + 2, n + 2))
    dist, pred = dijkstra(graph, directed=False, indices=n, return_predecessors=True)
    if not np.isfinite(dist[n + 1]):
        return None
    chain, i = [n + 1], n + 1
    while i != n:
        i = pred[i]
        chain.append(i)
    path = _unwrapped([p1 if i == n + 1 else p0 if i == n else nodes.reshape(-1, 3)[i] for i in chain[::-1]], p0)
    return _shortcut(robot, path, aspect, limits, float(np.min(step / units)))


def candidates(robot, p0, p1, aspect, limits, first=GRIDS[0]):
    """The pose paths to try from p0 to p1, coarse to fine: `route` on the grid `first`, then on each finer
    one of GRIDS (a path a grid cannot find is skipped); yields (grid, poses)."""
    seen = []
    for grid in [first] + [g for g in GRIDS if g > first]:
        poses = route(robot, p0, p1, aspect, limits, grid)
        if poses is None or any(len(poses) == len(q) and np.array_equal(poses, q) for q in seen):
            continue
        seen.append(poses)
        yield grid, poses


def _shortcut(robot, poses, aspect, limits, step):
    """The path with runs of waypoints replaced by one straight segment where that segment is admissible
    at samples `step`/2 apart (step: the grid's spacing, in units of L and rad) and keeps as far from the
    singularities as the waypoints it replaces (its smallest |det N| at least theirs): the grid's zigzags
    removed, its clearance kept.  Greedy, from each kept waypoint to the farthest one it can reach."""
    units = np.array([robot.length_scale, robot.length_scale, 1.0])
    conditioning = _conditioning(robot, poses)

    def ok(i, j):
        n = max(2, int(np.ceil(np.max(np.abs(poses[j] - poses[i]) / units / (0.5 * step)))))
        t = np.linspace(0, 1, n + 1)[:, None]
        samples = poses[i] + t * (poses[j] - poses[i])
        return bool(np.all(admissible(robot, samples, aspect, limits))
                    and _conditioning(robot, samples).min() >= 0.9 * conditioning[i:j + 1].min())

    out, i = [poses[0]], 0
    while i < len(poses) - 1:
        j = next(j for j in range(len(poses) - 1, i, -1) if j == i + 1 or ok(i, j))
        out.append(poses[j])
        i = j
    return np.array(out)


def _conditioning(robot, poses):
    """(n,) |det N| at the poses, N = diag(1/(2 rho_i)) A diag(1, 1, 1/L): about 1 far from singularities, 0 on them."""
    x, y, a = poses[:, 0], poses[:, 1], poses[:, 2]
    rho = robot.kernels.leg_lengths(x, y, a)
    return np.abs(robot.kernels.det_a(x, y, a)) / (8 * np.prod(rho, axis=-1) * robot.length_scale)


def _penalty(robot, poses):
    """(n,) an edge's cost per unit length at its midpoints: 1 + CONDITION / |det N| (_conditioning), so
    the shortest path keeps away from the singularities the tracker would have to pass near."""
    return 1.0 + CONDITION / np.maximum(_conditioning(robot, poses), 1e-12)


def joint_path(robot, poses, dense=DENSE):
    """The joint waypoints ((n, 3), leg lengths) of a pose path, `dense` per pose segment."""
    poses = np.asarray(poses, dtype=float)
    t = np.linspace(0, 1, dense, endpoint=False)[:, None]
    fine = np.concatenate([a + t * (b - a) for a, b in zip(poses[:-1], poses[1:])] + [poses[-1:]])
    return robot.kernels.leg_lengths(fine[:, 0], fine[:, 1], fine[:, 2])


def _grid(robot, p0, p1, limits, grid):
    """The grid's axes and nodes (grid, grid, grid, 3): B1 within the first leg's limits of A1 (a square
    around it), alpha over one period from p0's."""
    reach = float(limits[0, 1])
    xs = np.linspace(-reach, reach, grid)
    ys = np.linspace(-reach, reach, grid)
    alphas = p0[2] - np.pi + 2 * np.pi * np.arange(grid) / grid
    return (xs, ys, alphas), np.stack(np.meshgrid(xs, ys, alphas, indexing="ij"), axis=-1)


def _half_neighbourhood():
    """The 13 offsets of a 3 x 3 x 3 neighbourhood that come first in lexicographic order's other half."""
    return [d for d in itertools.product((-1, 0, 1), repeat=3) if d > (0, 0, 0)]


def _pairs(index, d):
    """(src, dst) flat indices of the grid pairs at offset d, alpha periodic (the last layer's neighbour
    is the first)."""
    g = index.shape
    i, j, k = np.meshgrid(*(np.arange(n) for n in g), indexing="ij")
    ii, jj, kk = i + d[0], j + d[1], (k + d[2]) % g[2]
    inside = (ii >= 0) & (ii < g[0]) & (jj >= 0) & (jj < g[1])
    return index[i[inside], j[inside], k[inside]], index[ii[inside], jj[inside], kk[inside]]


def _attach(robot, p, nodes, ok, step, aspect, limits):
    """The grid nodes within one step of the pose p (alpha modulo 2 pi) joined to it by admissible segments:
    (their flat indices, their poses with alpha taken nearest p's)."""
    flat = nodes.reshape(-1, 3)
    near_alpha = flat[:, 2] + 2 * np.pi * np.round((p[2] - flat[:, 2]) / (2 * np.pi))
    poses = np.column_stack([flat[:, :2], near_alpha])
    close = np.flatnonzero(ok.ravel() & np.all(np.abs(poses - p) <= step * 1.01, axis=1))
    good = [c for c in close if segment_ok(robot, p, poses[c], aspect, limits, EDGE_SAMPLES + 1)]
    return np.array(good, dtype=int), poses[good].reshape(-1, 3)


def _unwrapped(poses, p0):
    """The path's poses with alpha made continuous (each within pi of the last), from p0's."""
    out = [np.asarray(poses[0], dtype=float)]
    for p in poses[1:]:
        p = np.asarray(p, dtype=float).copy()
        p[2] = out[-1][2] + (p[2] - out[-1][2] + np.pi) % (2 * np.pi) - np.pi
        out.append(p)
    return np.array(out)
