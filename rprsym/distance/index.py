"""The surface index: verified singular points of the joint space in k-d trees (Chebyshev norm).

The singularity surface Sigma (the joint vectors with a singular assembly mode) is sampled by
traced slices every `spacing` in rho1 (rprsym.singular.tracer.trace_branches, not proved complete:
the index traces hundreds of slices, and its bounds need no completeness, only verified points;
a branch the sweep misses only costs seeds), their curves resampled every
`spacing` in (rho2, rho3) and projected back onto S = 0 (Robot.project).  A point is *verified*
in ball arithmetic when it is first used as a bound (`verify`; most points of a tile never are, and
verifying all of them cost three times the tracing): S(rho1, ., .) takes opposite certain signs
at the two ends of a tiny segment across the point, so a true zero of S -- a singular
configuration -- lies on the segment, and the enclosure of its leg lengths bounds how far that
singular joint vector is from the stored one (its slack, about 1e-9 L, rounded up).  A point that
fails (near a critical point of S or a leg of length 0) is never used as a bound.

So for any joint vector c, the Chebyshev distance to a verified index point plus its slack, each
operation rounded up, is a rigorous upper bound of the distance d(c) from c to Sigma, whatever the
index misses; and the nearest points are the seeds of the exact distance (rprsym.distance).

The points of a band of rho1 (TILE slices) form a tile: a scipy cKDTree with p = inf.  Tiles are
built when first needed and kept by the robot (Robot.cached); `build` makes those of a range, and a
query those of the band it needs, on processes (`build_tiles`; one inside a pool's task).  All
lengths scale with the robot: `spacing` defaults to SPACING x L.
"""

import dataclasses
import functools
import math

import numpy as np
from scipy.spatial import cKDTree

from ..core import threads
from ..core.bounds import chebyshev_upper, interval, up, upper
from ..model.robot import Robot
from ..singular.tracer import trace_branches

SPACING = 1 / 64  # slice spacing and point spacing along the curves, a fraction of L
SPACING_RANGE = (1 / 256, 1 / 4)  # the spacings supported: a tile's cost grows as the inverse square
TILE = 4  # slices per tile: a cold query traces the band it needs to within 4 slices (16 cost 1.4-3x more)
CROSSING = 1e-8  # half-length (rad) of the segment across a point whose end signs prove a zero
SLACK_CACHE = 2_000_000  # verified slacks kept per robot (a float each)
FALLBACK = 16  # nearest points of its tile tried where a center's nearest point fails verification


@dataclasses.dataclass(frozen=True)
class Tile:
    """The singular points of the slices k x spacing in one band of rho1, verified when first used.

    band : (lo, hi] of rho1; points : (n, 3) joint vectors; configs : (n, 3) their (rho1,
    theta1, alpha); tree : cKDTree of points.  Their slacks are verified when used (`slacks`).
    """

    band: tuple
    points: np.ndarray
    configs: np.ndarray
    tree: object


def slacks(robot, k, spacing, j):
    """The slacks (m,) of points j of tile k: point i lies within slack (Chebyshev) of a true
    singular joint vector, inf where `verify` fails; each verified once and kept by the robot."""
    t = tile(robot, k, spacing)
    j = [int(i) for i in j]
    todo = sorted({i for i in j if not robot.is_cached("index slack", (k, spacing, i))})
    if todo:
        ok, slack = verify(robot, t.configs[todo])
        for i, good, value in zip(todo, ok, slack):
            robot.cached("index slack", (k, spacing, i), lambda v=float(value) if good else math.inf: v, limit=SLACK_CACHE)
    return np.array([robot.cached("index slack", (k, spacing, i), None, limit=SLACK_CACHE) for i in j])


def _resampled(robot, rho1, branches, spacing):
    """Configs (m, 3) along the traced branches of the slice rho1, every `spacing` of arc in (rho2, rho3), on S = 0."""
    out = []
    for b in branches:
        p = np.vstack([b.points, b.points[:1]])
        c = np.vstack([b.configs, b.configs[:1]])
        arc = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(p, axis=0).T))])
        t = np.arange(0.0, arc[-1], spacing)
        theta, alpha = np.interp(t, arc, c[:, 0]), np.interp(t, arc, c[:, 1])
        theta, alpha = robot.project(rho1, theta, alpha)
        out.append(np.column_stack([np.full(len(t), rho1), theta, alpha]))
    return np.concatenate(out) if out else np.zeros((0, 3))


def verify(robot, configs):
    """Ball-arithmetic proof that each configuration is within a small distance of a singular one.

    Returns (ok (n,) bool, slack (n,)): where ok, S (of the robot as given: its geometry in balls)
    has opposite certain signs at the two float ends of the segment configs +- CROSSING n (n the unit
    (theta1, alpha)-gradient of S, rho1 fixed), so a singular configuration lies on that segment,
    and slack is a float bound (rounded up) of the Chebyshev distance from its joint vector to the
    stored one, `robot.joints_of(configs)`: the enclosure of the leg lengths over the segment's box
    minus the stored ones.
    """
    from flint import arb

    robot = Robot.of(robot)
    z = np.asarray(configs, dtype=float).reshape(-1, 3)
    if not len(z):
        return np.zeros(0, dtype=bool), np.zeros(0)
    balls = robot.balls
    lo, hi, norm = _segments(robot, z)
    joints = robot.joints_of(z)
    slack = np.full(len(z), np.inf)
    for i in np.flatnonzero(norm > 0):
        rho1 = arb(float(z[i, 0]))
        s_lo = balls.slice_function(rho1, arb(float(lo[i, 1])), arb(float(lo[i, 2])))
        s_hi = balls.slice_function(rho1, arb(float(hi[i, 1])), arb(float(hi[i, 2])))
        if not ((s_lo > 0 and s_hi < 0) or (s_lo < 0 and s_hi > 0)):
            continue
        box = (interval(lo[i, 1], hi[i, 1]), interval(lo[i, 2], hi[i, 2]))
        squared = np.asarray(balls.slice_leg_lengths_squared(rho1, *box)).ravel()
        if not all(b > 0 for b in squared):
            continue  # a leg through 0 on the segment: rho = |u| is not smooth there
        slack[i] = max(upper(abs(b.sqrt() - arb(float(q)))) for b, q in zip(squared, joints[i, 1:]))
    ok = np.isfinite(slack)
    return ok, np.where(ok, slack, 0.0)


def _segments(robot, z):
    """The ends (lo, hi) of the segments z +- CROSSING n across configurations z (n, 3), n the unit
    (theta1, alpha)-gradient of S (rho1 fixed), and the gradient's norm (0: no segment)."""
    g = robot.kernels.slice_function_gradient(*z.T)[:, 1:]
    norm = np.hypot(*g.T)
    n = g / np.where(norm > 0, norm, 1.0)[:, None]
    lo, hi = z.copy(), z.copy()
    lo[:, 1:] -= CROSSING * n
    hi[:, 1:] += CROSSING * n
    return lo, hi, norm


def segments(robot, configs):
    """The segments `verify` checks across configurations (n, 3): their ends (lo, hi), (n, 3) each;
    where verify proves a configuration, S has certain opposite signs at its segment's ends."""
    robot = Robot.of(robot)
    lo, hi, _ = _segments(robot, np.asarray(configs, dtype=float).reshape(-1, 3))
    return lo, hi


def witness_upper(robot, configs, centers, weights=None):
    """Rigorous upper bounds (n,) of the weighted distances from centers (n, 3) to the singularity
    surface, from candidate singular configurations (n, 3), one per center: where `verify` proves
    a singular point within slack of the configuration's joint vector q, max_i |q_i - c_i| / w_i
    + slack / min w, every operation rounded up; inf where it does not."""
    robot = Robot.of(robot)
    z = np.asarray(configs, dtype=float).reshape(-1, 3)
    c = np.asarray(centers, dtype=float).reshape(-1, 3)
    w = np.ones(3) if weights is None else np.asarray(weights, dtype=float)
    bound = np.full(len(z), np.inf)
    finite = np.all(np.isfinite(z), axis=1)
    ok, slack = verify(robot, z[finite])
    rows = np.flatnonzero(finite)[ok]
    if len(rows):
        bound[rows] = up(chebyshev_upper(robot.joints_of(z[rows]), c[rows], w) + up(slack[ok] / w.min()))
    return bound


def _tile(robot, k, spacing):
    levels = spacing * np.arange(k * TILE + 1, (k + 1) * TILE + 1)
    configs = np.concatenate([_resampled(robot, float(r), trace_branches(robot, float(r)), spacing) for r in levels])
    points = robot.joints_of(configs)
    tree = cKDTree(points) if len(points) else None
    return Tile((float(k * TILE * spacing), float((k + 1) * TILE * spacing)), points, configs, tree)


def check_spacing(robot, spacing):
    """The index spacing (length unit): SPACING x L by default; InvalidLengthError outside SPACING_RANGE x L."""
    return robot.length(spacing, SPACING, "index spacing", *SPACING_RANGE)


def tile(robot, k, spacing=None):
    """Tile k (rho1 in (k, k + 1] x TILE x spacing) of the robot's index, built once and kept."""
    robot = Robot.of(robot)
    spacing = check_spacing(robot, spacing)
    return robot.cached("surface index", (k, spacing), lambda: _tile(robot, k, spacing), limit=4096)


def tile_numbers(rho1_lo, rho1_hi, spacing):
    """The tiles whose band meets [rho1_lo, rho1_hi] (rho1 > 0)."""
    width = TILE * spacing
    return range(max(0, math.floor(rho1_lo / width)), max(0, math.ceil(rho1_hi / width)))


def build(robot, rho1_range, spacing=None, workers=None, progress=False):
    """Build the tiles covering rho1_range on `workers` processes (one thread each) and keep them
    in the robot; returns the number of verified points."""
    robot = Robot.of(robot)
    spacing = check_spacing(robot, spacing)
    build_tiles(robot, tile_numbers(*rho1_range, spacing), spacing, workers, progress)
    return sum(len(tile(robot, k, spacing).points) for k in tile_numbers(*rho1_range, spacing))


def build_tiles(robot, numbers, spacing, workers=None, progress=False):
    """Build the tiles `numbers` that the robot does not keep yet, on `workers` processes (one thread
    each; the default every CPU, one inside a pool's task: rprsym.core.threads), and keep them."""
    from tqdm import tqdm

    numbers = [k for k in numbers if not robot.is_cached("surface index", (k, spacing))]
    if not numbers:  # a warm query: nothing to build
        return
    workers = threads.count(workers)
    bar = dict(total=len(numbers), desc="surface index", unit="tile", disable=not progress)
    if workers > 1 and len(numbers) > 1:
        with threads.pool(min(workers, len(numbers))) as pool:
            built = list(tqdm(threads.ordered(pool, functools.partial(threads.call_single, _tile, robot, spacing=spacing), numbers), **bar))
        for k, t in zip(numbers, built):
            robot.cached("surface index", (k, spacing), lambda t=t: t, limit=4096)
    else:
        for k in tqdm(numbers, **bar):
            tile(robot, k, spacing)


def nearest(robot, centers, spacing=None, weights=None):
    """The nearest verified singular points to joint vectors (weighted Chebyshev norm).

    Parameters
    ----------
    centers : (n, 3) or (3,) joint vectors
    weights : 3 values > 0, optional (default the cube)

    Returns
    -------
    upper : (n,) max_i |q_i - c_i| / w_i + slack / min w, every operation rounded up: an upper
        bound of the (weighted) distance to the singularity surface (inf where no tile holds a
        verified point)
    points, configs : (n, 3) the nearest points and their configurations (NaN where none)
    """
    robot = Robot.of(robot)
    spacing = check_spacing(robot, spacing)
    c = np.atleast_2d(np.asarray(centers, dtype=float))
    w = np.ones(3) if weights is None else np.asarray(weights, dtype=float)
    n = len(c)
    best = np.full(n, np.inf)
    owner, index = np.full(n, -1), np.zeros(n, dtype=int)  # the winner's tile number and its index there
    searched = set()
    reach = np.full(n, TILE * spacing)
    while True:
        # every point nearer than best has |rho1 - c1| <= best w1: search the tiles of that band
        band = np.where(np.isfinite(best), best * w[0], reach)
        wanted = {k for i in range(n) for k in tile_numbers(c[i, 0] - band[i], c[i, 0] + band[i], spacing)} - searched
        if not wanted:
            missing = ~np.isfinite(best)
            if not missing.any() or reach.max() > 64 * robot.length_scale:
                break
            reach[missing] *= 2
            continue
        build_tiles(robot, sorted(wanted), spacing)  # a cold query's band, on every core
        for k in sorted(wanted):
            searched.add(k)
            t = tile(robot, k, spacing)
            if t.tree is None:
                continue
            d, j = _query(t, c, w)
            better = d < best
            best[better], owner[better], index[better] = d[better], k, j[better]
    return _verified(robot, spacing, c, w, owner, index)


def _verified(robot, spacing, c, w, owner, index):
    """(upper, points, configs) of `nearest` from the winners (tile number, index), verified; a
    winner that fails verification gives way to its tile's nearest verified point among FALLBACK."""
    n = len(c)
    upper_bound = np.full(n, np.inf)
    points, configs = np.full((n, 3), np.nan), np.full((n, 3), np.nan)
    slack = np.full(n, np.inf)
    for k in np.unique(owner[owner >= 0]):
        t = tile(robot, int(k), spacing)
        rows = np.flatnonzero(owner == k)
        j = index[rows]
        sl = slacks(robot, int(k), spacing, j)
        for r in rows[~np.isfinite(sl)]:  # rare: the nearest point is near a critical point of S
            cand = t.tree.query(c[r], k=min(FALLBACK, len(t.points)), p=np.inf)[1]
            good = np.flatnonzero(np.isfinite(slacks(robot, int(k), spacing, cand)))
            index[r] = cand[good[np.argmin(np.max(np.abs(t.points[cand[good]] - c[r]) / w, axis=1))]] if len(good) else -1
        keep = index[rows] >= 0
        rows = rows[keep]
        points[rows], configs[rows] = t.points[index[rows]], t.configs[index[rows]]
        slack[rows] = slacks(robot, int(k), spacing, index[rows])
    found = np.isfinite(slack)
    if found.any():  # the float distances to the points found, and their slacks, added rounded up
        upper_bound[found] = up(chebyshev_upper(points[found], c[found], w) + up(slack[found] / w.min()))
    return upper_bound, points, configs


def _query(t, centers, w):
    """The nearest points of a tile to centers (n, 3) in the weighted Chebyshev norm: (distances, indices)."""
    d0, j0 = t.tree.query(centers, p=np.inf)
    if np.all(w == w[0]):
        return d0 / w[0], j0
    # the weighted nearest is among the points nearer than (weighted distance of the unweighted nearest) x max w
    d, j = np.empty(len(centers)), np.empty(len(centers), dtype=int)
    for i, center in enumerate(centers):
        first = np.max(np.abs(t.points[j0[i]] - center) / w)
        candidates = t.tree.query_ball_point(center, first * w.max(), p=np.inf)
        if j0[i] not in candidates:  # the radius, rounded, can fall an ulp short of the point that set it
            candidates.append(j0[i])
        dist = np.max(np.abs(t.points[candidates] - center) / w, axis=1)
        k = int(np.argmin(dist))
        d[i], j[i] = dist[k], candidates[k]
    return d, j


def neighbours(robot, center, radius, spacing=None):
    """The points (m, 3) and configs (m, 3) of every index point within `radius` (Chebyshev) of
    `center`, sorted by distance, ties by configuration: points of one slice often tie (their rho1
    offset is the largest), and the order must not depend on how the slices are grouped in tiles."""
    robot = Robot.of(robot)
    spacing = check_spacing(robot, spacing)
    c = np.asarray(center, dtype=float)
    pts, cfg = [], []
    for k in tile_numbers(c[0] - radius, c[0] + radius, spacing):
        t = tile(robot, k, spacing)
        if t.tree is None:
            continue
        ids = t.tree.query_ball_point(c, radius, p=np.inf)
        pts.append(t.points[ids])
        cfg.append(t.configs[ids])
    if not pts:
        return np.zeros((0, 3)), np.zeros((0, 3))
    p, q = np.concatenate(pts), np.concatenate(cfg)
    order = np.lexsort((q[:, 2], q[:, 1], q[:, 0], np.max(np.abs(p - c), axis=1)))
    return p[order], q[order]
