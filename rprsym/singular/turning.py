"""Turning points of a slice's curve: where two alpha-roots of S merge and the curve folds back in theta1.

Turning points (S = dS/dalpha = 0) are located by bisection on the exact root count between
samples, then polished by Newton on (S, S_alpha).  A loop narrower than the sample spacing holds
an extremum of S; extrema are the sign changes of dS/dtheta1 along the tracks of alpha-critical
points (`critical_thetas`), and their theta1 join the samples, so such a loop changes the count
and is found too.
"""

import numpy as np

from ..core.angles import wrap
from ..kinematics import trigpoly
from .function import padded

TURNING_WIDTH = 2e-3  # theta1-bracket width at which bisection hands over to Newton on (S, S_alpha)


def critical_thetas(f, theta):
    """theta1 of the critical points of S: sign changes of S_theta along alpha-critical tracks.

    Each alpha-critical point at sample i is followed to the nearest one at sample i+1.
    """
    crit = padded(f.alpha_critical(theta))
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
    tc, _, ok = newton_critical(f, 0.5 * (theta[i] + theta_next[i]), crit[i, k])
    return wrap(tc[ok])


def newton_critical(f, theta1, alpha, steps=20):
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


def bisect_counts(f, a, b, ca, cb, width):
    """Narrow brackets [a, b] whose alpha-root counts differ (ca != cb) to `width`, keeping every
    half in which the count still changes (a bracket may hold several turning points)."""
    while a.size and np.max(b - a) > width:
        mid = 0.5 * (a + b)
        cm = f.root_counts(wrap(mid))
        lo, hi = cm != ca, cm != cb  # change in the left half, in the right half
        a, b, ca, cb = (
            np.concatenate([a[lo], mid[hi]]),
            np.concatenate([mid[lo], b[hi]]),
            np.concatenate([ca[lo], cm[hi]]),
            np.concatenate([cm[lo], cb[hi]]),
        )
    return a, b, ca, cb


def polish_folds(f, a, b):
    """Newton on (S, S_alpha) from each bracket's midpoint and its alpha-critical point of least
    |S|; returns (points (k, 2), converged inside its bracket (k,))."""
    mid = wrap(0.5 * (a + b))
    crit = f.alpha_critical(mid)
    keep = np.array([c.size > 0 for c in crit], dtype=bool)
    a0 = np.array([c[np.argmin(np.abs(trigpoly.evaluate(f.alpha_coefficients(t), c)))] for t, c in zip(mid, crit) if c.size])
    if not keep.any():
        return np.zeros((0, 2)), np.zeros(0, dtype=bool), keep
    t, al = newton_fold(f, mid[keep], a0)
    s, _, sa = f.gradient(t, al)
    offset = wrap(t - a[keep])
    inside = (offset >= -1e-9) & (offset <= (b - a)[keep] + 1e-9)
    ok = inside & (np.abs(s) <= 1e-10 * f.scale) & (np.abs(sa) <= 1e-8 * f.scale)
    # where Newton left the bracket, the bracket itself (narrow by then) locates the fold
    t, al = np.where(ok, t, mid[keep]), np.where(ok, al, a0)
    return np.column_stack([t, al]), ok, keep


def turning_points(f, theta, counts):
    """(theta*, alpha*) where the number of alpha-roots changes.

    Brackets are bisected on the exact root count to TURNING_WIDTH, then polished by Newton
    on (S, S_alpha); a bracket whose Newton result is not a fold inside it is bisected further
    (to 1e-12) and polished again.
    """
    right = np.concatenate([theta[1:], theta[:1] + 2 * np.pi])
    nxt = np.roll(counts, -1)
    flagged = counts != nxt
    a, b, ca, cb = bisect_counts(f, theta[flagged], right[flagged], counts[flagged], nxt[flagged], TURNING_WIDTH)
    points, ok, keep = polish_folds(f, a, b)
    if len(points) and not ok.all():
        idx = np.flatnonzero(keep)[~ok]
        a2, b2, _, _ = bisect_counts(f, a[idx], b[idx], ca[idx], cb[idx], 1e-12)
        more, ok2, _ = polish_folds(f, a2, b2)
        points = np.concatenate([points[ok], more])
    if not len(points):
        return np.zeros((0, 2))
    points = points[np.argsort(points[:, 0])]
    distinct = np.concatenate([[True], np.diff(points[:, 0]) > 1e-9])
    return points[distinct]


def newton_fold(f, theta1, alpha, steps=8):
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
