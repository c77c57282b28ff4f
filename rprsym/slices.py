"""Joint-space singular curves of a slice rho1 = const (Section IV, Steps 1-3, Fig. 3).

The singular set of the slice is the zero set of the slice function
S(theta1, alpha) = rho2 rho3 Eq4 = -det(A)/(8 rho1) (derivations/elimination.py) on
the torus of (theta1, alpha), mapped to (rho2, rho3) by Eq. (6).  For fixed theta1,
S is a trigonometric polynomial of degree 2 in alpha, so its <= 4 real roots are
found exactly (rprsym.trigpoly).  The tracer is a sweep in theta1:

1. Turning points (S = dS/dalpha = 0, where two alpha-roots merge and the curve
   folds back in theta1) are located by bisection on the exact root count between
   samples, then polished by Newton on (S, S_alpha).  A loop narrower than the
   sample spacing holds an extremum of S; extrema are the sign changes of
   dS/dtheta1 along the tracks of alpha-critical points, and their theta1 join the
   samples, so such a loop changes the count and is found too.
2. Between consecutive turning points the count is constant and the roots, sorted
   around the circle, keep their cyclic order: tracks follow by cyclic matching.
   Samples cluster towards the turning points, where roots move like a square root.
3. Tracks join at turning points (the merging pair) or pass across them; the
   result is a set of closed curves on the torus, each a branch.
4. Every segment whose image in (rho2, rho3) deviates from its chord by more than
   CHORD_RTOL x L (L the robot's length scale) is split at its midpoint, projected onto
   S = 0 (Robot.project).
5. Cusps (three assembly modes coalesce, a triple root of the DK polynomial) are
   where the image velocity J T (T the tangent of the curve, J = d(rho2, rho3)/
   d(theta1, alpha)) vanishes and reverses: sign changes of J T . J T_previous.

Units: lengths in the robot's unit, angles in radians.  Traced slices are kept by the
robot (`Robot.cached`): tracing the same slice of the same Robot twice costs nothing, and
the arrays of a Slice are read-only.
"""

import dataclasses

import numpy as np

from . import trigpoly
from .angles import wrap
from .checks import REACH, count, number, vector
from .errors import RprsymError
from .geometry import Manipulator
from .kinematics import direct_kinematics_batch
from .model import Robot

SAMPLES = 360  # initial theta1 samples over the circle
# Max distance of a curve point from its polyline chord in (rho2, rho3), as a fraction of L
# (about 1e-3 for the paper's robot, L = 20.84).
CHORD_RTOL = 5e-5
RESIDUAL_RTOL = 1e-10  # |S| / (coefficient scale of S) on every vertex
ROOT_MERGE = 1e-9  # alpha-roots closer than this (rad) are one (double) root
TURNING_WIDTH = 2e-3  # theta1-bracket width at which bisection hands over to Newton on (S, S_alpha)
MAX_REGION_GRID = 1000  # cells per axis of the mode-count grid (each cell one direct kinematics)
# A sign flip of the image velocity within this distance (relative to the robot) of
# rho2 = 0 or rho3 = 0 is the fold of rho_i = |u_i| through u_i = 0, not a cusp.
AXIS_GAP = 1e-3


class InvalidSliceError(RprsymError, ValueError):
    """A slice request with a bad value (rho1 not finite or not positive)."""


@dataclasses.dataclass(frozen=True)
class Branch:
    """One closed singular curve of a slice.

    configs : (n, 2) array of (theta1, alpha), radians, alpha unwrapped along the curve.
    points : (n, 2) array of (rho2, rho3), the image by Eq. (6); the polyline closes
        from the last vertex back to the first.
    closed : always True (every singular curve of a slice is closed on the torus).
    """

    configs: np.ndarray
    points: np.ndarray
    closed: bool = True


@dataclasses.dataclass(frozen=True)
class Cusp:
    """A cusp of a slice: joint vector, configuration and the DK triple-root residuals.

    rho : (rho1, rho2, rho3); theta1, alpha : configuration (radians); pose : (x, y, alpha)
    of B1; triple_root : |P|, |P'|, |P''| at alpha over the DK coefficient scale.
    """

    rho: tuple
    theta1: float
    alpha: float
    pose: tuple
    triple_root: tuple


@dataclasses.dataclass(frozen=True)
class Slice:
    """All singular curves of the slice rho1 = const of a manipulator.

    branches : tuple of Branch; cusps : tuple of Cusp; turning_points : (k, 2) array of
    (theta1, alpha) where the curve folds back in theta1.
    """

    manipulator: Manipulator
    rho1: float
    branches: tuple
    cusps: tuple
    turning_points: np.ndarray

    @property
    def points(self):
        """All vertices as one (n, 2) array of (rho2, rho3)."""
        return np.concatenate([b.points for b in self.branches]) if self.branches else np.zeros((0, 2))


def check_rho1(rho1, robot=None):
    """rho1 as a float: finite, > 0 and, given the robot, at most REACH x L."""
    value = number(rho1, "rho1", InvalidSliceError)
    if value <= 0:
        raise InvalidSliceError(f"rho1 = {value} must be finite and > 0")
    if robot is not None and value > REACH * robot.length_scale:
        raise InvalidSliceError(f"rho1 = {value} is above the supported {REACH:g} L = {REACH * robot.length_scale:.4g}")
    return value


class _SliceFunction:
    """S(theta1, alpha) at fixed rho1 with its derivatives, for the tracer's sweeps."""

    def __init__(self, robot, rho1):
        self.robot, self.rho1, self.k = robot, rho1, robot.kernels
        self.scale = robot.slice_scale(rho1)

    def alpha_coefficients(self, theta1):
        return self.k.slice_alpha_fourier(self.rho1, np.asarray(theta1, dtype=float))

    def alpha_coefficients_dtheta(self, theta1):
        return self.k.slice_alpha_fourier_dtheta1(self.rho1, np.asarray(theta1, dtype=float))

    def derivatives(self, theta1, alpha):
        """S, S_theta, S_alpha, S_theta_alpha, S_alpha_alpha at arrays of points."""
        c, ct = self.alpha_coefficients(theta1), self.alpha_coefficients_dtheta(theta1)
        ev = trigpoly.evaluate
        return ev(c, alpha), ev(ct, alpha), ev(c, alpha, 1), ev(ct, alpha, 1), ev(c, alpha, 2)

    def gradient(self, theta1, alpha):
        """S, S_theta, S_alpha at arrays of points (the harmonics of alpha computed once)."""
        c, ct = self.alpha_coefficients(theta1), self.alpha_coefficients_dtheta(theta1)
        h = trigpoly.harmonics(2, np.asarray(alpha, dtype=float))
        return trigpoly.combine(c, h, 0), trigpoly.combine(ct, h, 0), trigpoly.combine(c, h, 1)

    def roots(self, theta1):
        """alpha-roots at each theta1: list of sorted arrays, duplicates merged."""
        return _grouped(len(theta1), *trigpoly.real_roots_batch(self.alpha_coefficients(theta1)))

    def alpha_critical(self, theta1):
        """alpha-critical points (S_alpha = 0) at each theta1: list of sorted arrays."""
        d = trigpoly.derivative(self.alpha_coefficients(theta1))
        return _grouped(len(theta1), *trigpoly.real_roots_batch(d))

    def project(self, theta1, alpha):
        return self.robot.project(self.rho1, theta1, alpha)

    def image(self, theta1, alpha):
        return self.k.slice_leg_lengths(self.rho1, theta1, alpha)


def _grouped(n, row, x):
    """Per-row sorted roots with near-duplicates (circularly) merged: a list of n arrays."""
    order = np.lexsort((x, row))
    row, x = row[order], x[order]
    same_row = np.concatenate([[False], row[1:] == row[:-1]])
    keep = ~(same_row & (np.diff(x, prepend=-np.inf) <= ROOT_MERGE))
    row, x = row[keep], x[keep]
    starts = np.searchsorted(row, np.arange(n + 1))
    first, last = starts[:-1], starts[1:] - 1
    has_two = last > first
    wrap = np.zeros(n, dtype=bool)
    wrap[has_two] = x[first[has_two]] + 2 * np.pi - x[last[has_two]] <= ROOT_MERGE
    keep = np.ones(len(x), dtype=bool)
    keep[first[wrap]] = False
    return np.split(x[keep], np.searchsorted(row[keep], np.arange(1, n)))


def _padded(groups, width=4):
    """List of arrays -> (n, width) array padded with NaN."""
    out = np.full((len(groups), width), np.nan)
    for i, g in enumerate(groups):
        out[i, : len(g)] = g
    return out


def _critical_thetas(f, theta):
    """theta1 of the critical points of S: sign changes of S_theta along alpha-critical tracks.

    Each alpha-critical point at sample i is followed to the nearest one at sample i+1.
    """
    crit = _padded(f.alpha_critical(theta))
    n = len(theta)
    nxt = np.roll(np.arange(n), -1)
    theta_next = theta[nxt] + np.where(nxt == 0, 2 * np.pi, 0.0)
    ok = ~np.isnan(crit)
    st = np.where(ok, f.derivatives(np.repeat(theta[:, None], 4, axis=1), np.nan_to_num(crit))[1], np.nan)
    gap = np.abs(wrap(crit[:, :, None] - crit[nxt][:, None, :]))
    gap = np.where(np.isnan(gap), np.inf, gap)
    partner = np.argmin(gap, axis=2)
    st_next = np.take_along_axis(st[nxt], partner, axis=1)
    with np.errstate(invalid="ignore"):
        flips = ok & np.isfinite(np.min(gap, axis=2)) & (np.sign(st) != np.sign(st_next))
    i, k = np.nonzero(flips)
    tc, _, ok = _newton_critical(f, 0.5 * (theta[i] + theta_next[i]), crit[i, k])
    return wrap(tc[ok])


def _newton_critical(f, theta1, alpha, steps=20):
    """Critical points of S (grad S = 0) near arrays (theta1, alpha), by Newton on the gradient.

    S_theta_theta comes from central differences of the generated S_theta (h = 1e-6:
    Newton needs only an approximate Hessian).  Returns (theta1, alpha, converged).
    """
    done = np.zeros(len(theta1), dtype=bool)
    for _ in range(steps):
        if len(theta1) == 0:
            break
        c, ct = f.alpha_coefficients(theta1), f.alpha_coefficients_dtheta(theta1)
        h = 1e-6
        ctt = (f.alpha_coefficients_dtheta(theta1 + h) - f.alpha_coefficients_dtheta(theta1 - h)) / (2 * h)
        ev = trigpoly.evaluate
        g = np.stack([ev(ct, alpha), ev(c, alpha, 1)], axis=-1)
        H = np.stack([np.stack([ev(ctt, alpha), ev(ct, alpha, 1)], -1), np.stack([ev(ct, alpha, 1), ev(c, alpha, 2)], -1)], -2)
        singular = np.linalg.det(H) == 0
        H[singular] = np.eye(2)
        step = np.linalg.solve(H, g[..., None])[..., 0]
        step[singular] = 0.0
        theta1, alpha = theta1 - step[:, 0], alpha - step[:, 1]
        done = np.max(np.abs(step), axis=1) < 1e-13
        if np.all(done):
            break
    return theta1, alpha, done


def _bisect_counts(f, a, b, ca, cb, width):
    """Narrow brackets [a, b] whose alpha-root counts differ (ca != cb) to `width`, keeping every
    half in which the count still changes (a bracket may hold several turning points)."""
    while a.size and np.max(b - a) > width:
        mid = 0.5 * (a + b)
        cm = np.array([len(r) for r in f.roots(wrap(mid))])
        lo, hi = cm != ca, cm != cb  # change in the left half, in the right half
        a, b, ca, cb = (
            np.concatenate([a[lo], mid[hi]]),
            np.concatenate([mid[lo], b[hi]]),
            np.concatenate([ca[lo], cm[hi]]),
            np.concatenate([cm[lo], cb[hi]]),
        )
    return a, b, ca, cb


def _polish_folds(f, a, b):
    """Newton on (S, S_alpha) from each bracket's midpoint and its alpha-critical point of least
    |S|; returns (points (k, 2), converged inside its bracket (k,))."""
    mid = wrap(0.5 * (a + b))
    crit = f.alpha_critical(mid)
    keep = np.array([c.size > 0 for c in crit], dtype=bool)
    a0 = np.array([c[np.argmin(np.abs(trigpoly.evaluate(f.alpha_coefficients(t), c)))] for t, c in zip(mid, crit) if c.size])
    if not keep.any():
        return np.zeros((0, 2)), np.zeros(0, dtype=bool), keep
    t, al = _newton_fold(f, mid[keep], a0)
    s, _, sa = f.gradient(t, al)
    offset = wrap(t - a[keep])
    inside = (offset >= -1e-9) & (offset <= (b - a)[keep] + 1e-9)
    ok = inside & (np.abs(s) <= 1e-10 * f.scale) & (np.abs(sa) <= 1e-8 * f.scale)
    # where Newton left the bracket, the bracket itself (narrow by then) locates the fold
    t, al = np.where(ok, t, mid[keep]), np.where(ok, al, a0)
    return np.column_stack([t, al]), ok, keep


def _turning_points(f, theta, counts):
    """(theta*, alpha*) where the number of alpha-roots changes.

    Brackets are bisected on the exact root count to TURNING_WIDTH, then polished by Newton
    on (S, S_alpha); a bracket whose Newton result is not a fold inside it is bisected further
    (to 1e-12) and polished again.
    """
    right = np.concatenate([theta[1:], theta[:1] + 2 * np.pi])
    nxt = np.roll(counts, -1)
    flagged = counts != nxt
    a, b, ca, cb = _bisect_counts(f, theta[flagged], right[flagged], counts[flagged], nxt[flagged], TURNING_WIDTH)
    points, ok, keep = _polish_folds(f, a, b)
    if len(points) and not ok.all():
        idx = np.flatnonzero(keep)[~ok]
        a2, b2, _, _ = _bisect_counts(f, a[idx], b[idx], ca[idx], cb[idx], 1e-12)
        more, ok2, _ = _polish_folds(f, a2, b2)
        points = np.concatenate([points[ok], more])
    if not len(points):
        return np.zeros((0, 2))
    points = points[np.argsort(points[:, 0])]
    distinct = np.concatenate([[True], np.diff(points[:, 0]) > 1e-9])
    return points[distinct]


def _newton_fold(f, theta1, alpha, steps=8):
    """Newton on (S, S_alpha) = 0 from bracketed turning points (arrays)."""
    for _ in range(steps):
        s, st, sa, sta, saa = f.derivatives(theta1, alpha)
        det = st * saa - sa * sta
        safe = np.where(det == 0, 1.0, det)
        d_theta = np.where(det == 0, 0.0, (s * saa - sa * sa) / safe)
        d_alpha = np.where(det == 0, 0.0, (st * sa - sta * s) / safe)
        theta1, alpha = theta1 - d_theta, alpha - d_alpha
        if np.max(np.abs(np.concatenate([d_theta, d_alpha]))) < 1e-14:
            break
    return wrap(theta1), wrap(alpha)


def _interval_tracks(f, a, b, count, per_radian=60):
    """Tracks (list of (m, 2) arrays of (theta1, alpha), alpha unwrapped) on the open interval (a, b)."""
    m = max(8, int(per_radian * (b - a)))
    u = np.linspace(0, 1, m + 2)[1:-1]
    u = np.concatenate([[2e-3], u, [1 - 2e-3]])
    theta = a + (b - a) * (1 - np.cos(np.pi * u)) / 2  # clustered towards both turning points
    roots = f.roots(wrap(theta))
    keep = [i for i, r in enumerate(roots) if len(r) == count]
    if count == 0 or not keep:
        return []
    theta = theta[keep]
    R = np.array([roots[i] for i in keep])  # (m, count), each row sorted
    # Between samples the roots keep their cyclic order: position p continues at (p + shift) % count.
    costs = np.stack([np.sum(np.abs(wrap(np.roll(R[1:], -s, axis=1) - R[:-1])), axis=1) for s in range(count)], axis=1)
    shift = np.concatenate([[0], np.cumsum(np.argmin(costs, axis=1))])
    labels = (np.arange(count)[None, :] + shift[:, None]) % count
    tracks = []
    for k in range(count):
        alpha = np.unwrap(R[np.arange(len(theta)), labels[:, k]])
        tracks.append(np.column_stack([theta, alpha]))
    return tracks


def _join(tracks_by_interval, turning, intervals):
    """Join track ends into closed curves on the torus.

    Each track has a start end (at its interval's left turning point) and a finish end.
    At a turning point, two ends on the same side within the fold are joined through
    the fold vertex; the others are joined across by nearest alpha.
    """
    tracks = [t for ts in tracks_by_interval for t in ts]
    owner = [i for i, ts in enumerate(tracks_by_interval) for _ in ts]
    link = {}
    fold_vertex = {}
    n_int = len(intervals)
    for j in range(n_int):
        left_ends = [(k, "finish") for k, o in enumerate(owner) if o == (j - 1) % n_int]
        right_ends = [(k, "start") for k, o in enumerate(owner) if o == j]
        fold = turning[j] if turning is not None else None

        def alpha_at(end):
            k, side = end
            return tracks[k][-1 if side == "finish" else 0, 1]

        left_ends = sorted(left_ends, key=alpha_at)
        right_ends = sorted(right_ends, key=alpha_at)
        if fold is not None and len(left_ends) != len(right_ends):
            bigger = left_ends if len(left_ends) > len(right_ends) else right_ends
            gaps = np.abs(wrap(np.array([alpha_at(e) for e in bigger]) - fold[1]))
            pair = [bigger[i] for i in np.argsort(gaps)[:2]]
            link[pair[0]], link[pair[1]] = pair[1], pair[0]
            fold_vertex[pair[0]] = fold_vertex[pair[1]] = tuple(fold)
            bigger[:] = [e for e in bigger if e not in pair]
        used = set()
        for e in left_ends:
            a = alpha_at(e)
            options = [r for r in right_ends if r not in used]
            if not options:
                break
            r = min(options, key=lambda r: abs(wrap(alpha_at(r) - a)))
            used.add(r)
            link[e], link[r] = r, e
    return tracks, link, fold_vertex


def _walk(tracks, link, fold_vertex):
    """Closed polylines (theta1, alpha) from tracks and their end links."""
    seen, curves = set(), []
    for k0 in range(len(tracks)):
        if k0 in seen:
            continue
        pieces, k, side = [], k0, "start"
        while True:
            seen.add(k)
            body = tracks[k] if side == "start" else tracks[k][::-1]
            pieces.append(body)
            exit_end = (k, "finish" if side == "start" else "start")
            if exit_end in fold_vertex:
                pieces.append(np.array([fold_vertex[exit_end]]))
            nxt = link.get(exit_end)
            if nxt is None or nxt[0] == k0 and nxt[1] == "start":
                break
            k, side = nxt
            if k in seen:
                break
        curve = np.concatenate(pieces)
        curve[:, 1] = np.unwrap(curve[:, 1])
        curve[:, 0] = np.unwrap(curve[:, 0])
        curves.append(curve)
    return curves


def _refine(f, curve):
    """Insert projected midpoints until every image chord is within CHORD_RTOL x L.

    Only the segments split in the previous round (the new halves) are examined again.
    """
    tolerance = CHORD_RTOL * f.robot.length_scale
    active = np.ones(len(curve), dtype=bool)  # segment i runs from vertex i to vertex i+1
    for _ in range(30):
        idx = np.flatnonzero(active)
        if idx.size == 0:
            break
        a, b = curve[idx], curve[(idx + 1) % len(curve)]
        mt, ma = f.project(*(a + wrap(b - a) / 2).T)
        p, q, r = f.image(a[:, 0], a[:, 1]), f.image(b[:, 0], b[:, 1]), f.image(mt, ma)
        chord = q - p
        length2 = np.sum(chord**2, axis=1)
        along = np.clip(np.sum((r - p) * chord, axis=1) / np.where(length2 > 0, length2, 1.0), 0, 1)
        bad = np.hypot(*(r - p - along[:, None] * chord).T) > tolerance
        split = np.zeros(len(curve), dtype=bool)
        split[idx[bad]] = True
        inserted = np.full((len(curve), 2), np.nan)
        inserted[idx[bad]] = np.column_stack([mt, ma])[bad]
        # interleave vertex i and, where split, the midpoint of segment i
        out = np.column_stack([curve, inserted]).reshape(-1, 2)
        keep = np.column_stack([np.ones(len(curve), dtype=bool), split]).ravel()
        curve = out[keep]
        active = np.column_stack([split, split]).ravel()[keep]
    return curve


def _image_velocity(f, theta1, alpha):
    """J T: the image in (rho2, rho3) of the curve tangent T = (-S_alpha, S_theta)."""
    _, st, sa = f.gradient(theta1, alpha)
    J = f.k.slice_leg_lengths_jacobian(f.rho1, theta1, alpha)[..., 1:]
    T = np.stack([-sa, st], axis=-1)
    return np.einsum("...ij,...j->...i", J, T)


def _cusps(f, curve):
    """Cusps on a closed curve: sign changes of J T against its neighbour's, located by Illinois.

    Returns an (k, 2) array of (theta1, alpha).
    """
    w = _image_velocity(f, curve[:, 0], curve[:, 1])
    nxt = np.roll(np.arange(len(curve)), -1)
    flips = np.flatnonzero(np.sum(w * w[nxt], axis=1) < 0)
    # The fold of rho_i = |u_i| where the curve passes through u_i = 0 also reverses the
    # image: there rho_i at an end of the segment is within the segment's image length.
    ends_a, ends_b = f.image(*curve[flips].T), f.image(*curve[nxt[flips]].T)
    reach = np.hypot(*(ends_b - ends_a).T) + AXIS_GAP * f.robot.length_scale
    flips = flips[np.minimum(ends_a, ends_b).min(axis=1) > reach]
    p, w0 = curve[flips], w[flips]
    delta = wrap(curve[nxt[flips]] - p)

    def point(s):
        return f.project(p[:, 0] + s * delta[:, 0], p[:, 1] + s * delta[:, 1])

    def g(s):
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.nan_to_num(np.sum(_image_velocity(f, *point(s)) * w0, axis=1))

    lo, hi = np.zeros(len(p)), np.ones(len(p))
    g_lo, g_hi = g(lo), g(hi)
    s, side = lo, np.zeros(len(p))
    for _ in range(60):
        previous = s
        s = hi - g_hi * (hi - lo) / np.where(g_hi == g_lo, 1.0, g_hi - g_lo)
        g_s = g(s)
        left = np.sign(g_s) == np.sign(g_lo)  # s replaces lo
        # Illinois: when the same end is replaced twice running, halve the other end's value
        g_hi = np.where(left, np.where(side == 1, g_hi / 2, g_hi), g_s)
        g_lo = np.where(left, g_s, np.where(side == -1, g_lo / 2, g_lo))
        lo, hi = np.where(left, s, lo), np.where(left, hi, s)
        side = np.where(left, 1, -1)
        if np.all((hi - lo <= 1e-10) | (g_s == 0) | (np.abs(s - previous) <= 1e-10)):
            break
    return np.column_stack(point(s)) if len(p) else np.zeros((0, 2))


def _cusp_record(f, theta1, alpha):
    config = np.array([f.rho1, theta1, alpha])
    rho = tuple(map(float, f.robot.joints_of(config)))
    coeffs = f.robot.dk_coefficients(np.array(rho))
    scale = trigpoly.coefficient_scale(coeffs)
    pose = tuple(map(float, f.robot.pose_of(config)))
    residual = tuple(float(abs(trigpoly.evaluate(coeffs, pose[2], k)) / scale) for k in range(3))
    return Cusp(rho, float(wrap(theta1)), pose[2], pose, residual)


def trace(robot, rho1):
    """All singular curves of the slice rho1 = const, their turning points and cusps.

    Parameters
    ----------
    robot : Robot or Manipulator
    rho1 : float
        Length of leg 1, > 0.

    Returns
    -------
    Slice
        branches: closed polylines in (rho2, rho3) (and their (theta1, alpha)), every
        vertex on S = 0 to RESIDUAL_RTOL and chords within CHORD_RTOL x L; cusps.
        Kept by the robot: the same Robot returns the same (read-only) Slice again.
    """
    robot = Robot.of(robot)
    rho1 = check_rho1(rho1, robot)
    return robot.cached("slice", rho1, lambda: _trace(robot, rho1))


def _trace(robot, rho1):
    f = _SliceFunction(robot, rho1)
    theta = np.linspace(-np.pi, np.pi, SAMPLES, endpoint=False)
    extra = _critical_thetas(f, theta)
    theta = np.unique(np.concatenate([theta, extra])) if extra.size else theta
    counts = np.array([len(r) for r in f.roots(theta)])
    turning = _turning_points(f, theta, counts)
    if len(turning):
        order = np.argsort(turning[:, 0])
        turning = turning[order]
        edges = np.concatenate([turning[:, 0], turning[:1, 0] + 2 * np.pi])
        intervals = list(zip(edges[:-1], edges[1:]))
        mids = np.array([0.5 * (a + b) for a, b in intervals])
        interval_counts = [len(r) for r in f.roots(wrap(mids))]
        tracks = [_interval_tracks(f, a, b, c) for (a, b), c in zip(intervals, interval_counts)]
        folds = turning
    else:
        intervals = [(-np.pi, np.pi)]
        tracks = [_interval_tracks(f, -np.pi, np.pi, int(counts[0]))]
        folds = None
    tracks, link, fold_vertex = _join(tracks, folds, intervals)
    curves = [_refine(f, c) for c in _walk(tracks, link, fold_vertex)]
    branches, cusps = [], []
    for c in curves:
        for t, a in _cusps(f, c):
            cusps.append(_cusp_record(f, t, a))
        branches.append(Branch(c, f.image(c[:, 0], c[:, 1])))
    return Slice(robot.manipulator, rho1, tuple(branches), tuple(cusps), turning)


def grid_sample(robot, rho1, n=1200):
    """Brute-force singular points of a slice, independent of the tracer: sign changes of S
    between neighbours of an n x n (theta1, alpha) grid, linearly interpolated and mapped
    by Eq. (6).  Returns (k, 2) points (rho2, rho3).  The reference for completeness tests
    and the baseline of benchmarks/run.py."""
    robot = Robot.of(robot)
    rho1, n = check_rho1(rho1, robot), count(n, "grid", 2, MAX_REGION_GRID * 4, InvalidSliceError)
    grid = np.linspace(-np.pi, np.pi, n, endpoint=False)
    T, A = np.meshgrid(grid, grid, indexing="ij")
    S = robot.kernels.slice_function(rho1, T, A)
    points = []
    for axis in (0, 1):
        S2 = np.roll(S, -1, axis=axis)
        i, j = np.nonzero(S * S2 < 0)
        w = S[i, j] / (S[i, j] - S2[i, j]) * (2 * np.pi / n)
        points.append(np.column_stack([grid[i] + w * (axis == 0), grid[j] + w * (axis == 1)]))
    c = np.concatenate(points)
    return robot.kernels.slice_leg_lengths(rho1, c[:, 0], c[:, 1])


def residuals(slice_):
    """|S| / scale on every vertex of every branch (the tracer's RESIDUAL_RTOL check)."""
    robot = Robot(slice_.manipulator)
    if not slice_.branches:
        return np.zeros(0)
    c = np.concatenate([b.configs for b in slice_.branches])
    return np.abs(robot.kernels.slice_function(slice_.rho1, c[:, 0], c[:, 1])) / robot.slice_scale(slice_.rho1)


@dataclasses.dataclass(frozen=True)
class Regions:
    """The slice plane divided by its singular curves, each region with its number of assembly modes.

    rho2, rho3 : (n,) cell centres; modes : (n, n) DK mode count at (rho2[i], rho3[j]);
    labels : (n, n) region index per cell (-1 never); regions : list of dicts
    {"modes": k, "area": a (length unit^2), "point": [rho2, rho3]} (a cell of the region).
    """

    rho2: np.ndarray
    rho3: np.ndarray
    modes: np.ndarray
    labels: np.ndarray
    regions: list


def regions(slice_, resolution=200, extent=None, threads=None):
    """Label the regions of a slice by their number of real assembly modes (0, 2, 4, 6).

    The DK of the foundation counts modes on a resolution x resolution grid over
    `extent` ((rho2_max, rho3_max); default: the branches' bounding box plus 10%);
    connected cells of equal count form a region (scipy.ndimage.label).  Cells the
    curves cross may carry an odd count; they are left out of the regions.  threads: of the
    direct kinematics (rprsym.threads.count()).
    """
    from scipy import ndimage

    resolution = count(resolution, "region resolution", 2, MAX_REGION_GRID, InvalidSliceError)
    if extent is None:
        pts = slice_.points if len(slice_.points) else np.array([[slice_.manipulator.scale] * 2])
        extent = 1.1 * pts.max(axis=0)
    else:
        extent = vector(extent, "region extent (rho2_max, rho3_max)", InvalidSliceError, length=2)
        if np.any(extent <= 0):
            raise InvalidSliceError(f"region extent {extent.tolist()} must be > 0")
    rho2 = (np.arange(resolution) + 0.5) * extent[0] / resolution
    rho3 = (np.arange(resolution) + 0.5) * extent[1] / resolution
    R2, R3 = np.meshgrid(rho2, rho3, indexing="ij")
    q = np.column_stack([np.full(R2.size, slice_.rho1), R2.ravel(), R3.ravel()])
    modes = direct_kinematics_batch(slice_.manipulator, q, threads=threads).count.reshape(R2.shape)
    labels = np.full(modes.shape, -1)
    found = []
    cell = (extent[0] / resolution) * (extent[1] / resolution)
    for k in np.unique(modes):
        if k % 2:
            continue
        lab, n = ndimage.label(modes == k)
        for j in range(1, n + 1):
            cells = np.argwhere(lab == j)
            centre = cells[np.argmin(np.sum((cells - cells.mean(axis=0)) ** 2, axis=1))]
            labels[lab == j] = len(found)
            found.append({"modes": int(k), "area": float(len(cells) * cell), "point": [float(rho2[centre[0]]), float(rho3[centre[1]])]})
    return Regions(rho2, rho3, modes, labels, found)
