"""The free-box certificate's tests of a batch of sub-boxes of slice coordinates (rho1, theta1, alpha).

`Subboxes` holds what a certificate of one box tests its sub-boxes with (rprsym.distance.certificates,
which searches the cover): test L (a leg's enclosure misses the box), test S (S has no zero), the
KKT aggregates (rprsym.distance.aggregates), and a witness from a sign change of S.  A batch is
either balls (object arrays of arb, one sub-box at a time: what the checker verifies) or Intervals
on float arrays (rprsym.core.intervals, the batch at once): the same enclosures and mean-value forms,
each a proof.
"""

import dataclasses

import numpy as np
from flint import arb

from ..core.bounds import down, up
from ..core.intervals import Interval
from ..model.balls import BallKernels, IntervalKernels
from ..model.geometry import LENGTH_FIELDS
from . import aggregates
from .forms import along_lengths, total


def rounded(c, h, outwards):
    """Float bounds of the box c +/- h, rounded then moved one ulp outwards (to prune) or inwards (a witness)."""
    sign = 1 if outwards else -1
    return np.nextafter(c - h, -sign * np.inf), np.nextafter(c + h, sign * np.inf)


def balls(lo, hi):
    """Object array of arb balls holding [lo, hi] elementwise (the union of the exact end points)."""
    return np.array([arb(float(a)).union(arb(float(b))) for a, b in zip(lo, hi)], dtype=object)


def intervals(lo, hi):
    """The Interval [lo, hi] (float arrays, exact end points)."""
    return Interval(lo, hi)


def _points(values):
    return np.array([arb(float(v)) for v in values], dtype=object)


def _length_terms(ball_kernels, tolerance):
    """[(dg/dl's column l over every built robot (6 balls), the ball [-t_l, t_l])] for each length with t_l > 0."""
    jacobian = np.asarray(ball_kernels.geometry_jacobian(), dtype=object).reshape(6, 6)
    widths = tolerance.widths
    return [(jacobian[:, l], arb(0, widths[f])) for l, f in enumerate(LENGTH_FIELDS) if widths[f] > 0]


def certain(balls, op):
    """Elementwise rigorous comparison of balls (True only if certain)."""
    return np.array([op(b) for b in balls], dtype=bool)


@dataclasses.dataclass(frozen=True)
class Arithmetic:
    """What the tests need of one arithmetic, balls or Intervals: the kernels over every built robot (k)
    and for the drawing (exact), exact points, the lengths' mean-value terms, the box's bounds and
    their squares as thresholds, and the certain comparisons."""

    k: object
    exact: object
    point: object  # float array -> exact points
    lengths: list  # [(dg/dl column, l - drawing)] or None
    bounds: tuple  # (lo, hi) of the joint box, each (3,)
    squares: tuple  # thresholds below lo^2 and above hi^2, each (3,)
    below: object  # (enclosures, threshold) -> certainly below, elementwise
    above: object


def _ball_arithmetic(robot, tolerance, lo, hi):
    k = BallKernels(robot.manipulator, tolerance)
    return Arithmetic(k, k if tolerance is None else BallKernels(robot.manipulator), _points,
                      None if tolerance is None else _length_terms(k, tolerance),
                      ([arb(float(v)) for v in lo], [arb(float(v)) for v in hi]),
                      ([arb(float(v)) ** 2 for v in lo], [arb(float(v)) ** 2 for v in hi]),  # exact squares
                      lambda b, t: certain(b, lambda v: v < t), lambda b, t: certain(b, lambda v: v > t))


def _interval_arithmetic(robot, tolerance, lo, hi, balls):
    k = IntervalKernels(robot.manipulator, tolerance)
    lengths = None if balls.lengths is None else [(Interval.enclosing(col), Interval.enclosing(off)) for col, off in balls.lengths]
    return Arithmetic(k, k if tolerance is None else IntervalKernels(robot.manipulator), Interval, lengths, (lo, hi),
                      (down(lo * lo), up(hi * hi)),  # below lo^2 and above hi^2
                      lambda b, t: (b.hi < t) & ~np.isnan(b.lo), lambda b, t: (b.lo > t) & ~np.isnan(b.hi))


class Subboxes:
    """The tests of one certificate's box c +/- h (robot, tolerance, contact hints): see the module."""

    def __init__(self, robot, c, h, tolerance=None, contacts=()):
        self.float_k = robot.kernels
        self.lo, self.hi = rounded(c, h, outwards=True)
        self.inner = rounded(c, h, outwards=False)
        # the pruning tests hold for every built robot; a witness is verified for the robot as given
        self.balls = _ball_arithmetic(robot, tolerance, self.lo, self.hi)
        self.intervals = _interval_arithmetic(robot, tolerance, self.lo, self.hi, self.balls)
        self.exact = self.balls.exact
        self.inner_sq = [[arb(float(v)) ** 2 for v in b] for b in self.inner]  # for a witness
        # config-space distances: rho1 in units of L, angles in rad
        self.units = np.array([robot.length_scale, 1.0, 1.0])
        self.aggregates = aggregates.Aggregates(self.exact, self.lo, self.hi, self.intervals.exact)
        for contact in contacts:
            self.aggregates.add(contact)

    def arithmetic(self, X):
        return self.intervals if isinstance(X[0], Interval) else self.balls

    def points(self, X, mids):
        """The sub-boxes' midpoints (n, 3 floats) as exact points in X's arithmetic: three arrays of arb
        or three Intervals, for the tests' mean-value forms."""
        return [self.arithmetic(X).point(mids[:, j]) for j in range(3)]

    def legs_outside(self, X, M):
        """Sub-boxes whose rho2 or rho3 enclosure misses the box (rigorously): the enclosure of rho^2, and
        where that does not prune, the mean-value form rho(m) + d rho/dz (X) (X - m), whose width
        shrinks quadratically with X's (with it a certificate at a vertex contact needs 3-8x fewer
        sub-boxes).  Under a tolerance the form is also in the lengths, rho(m; drawing) + d rho/dz (X)
        (X - m) + d rho/dg (X) dg/dl (l - drawing): the tolerance enters the naive enclosure with every
        occurrence of a length, the form once.  Where a ball holds rho = 0 its derivative is not finite
        and the form prunes nothing.  X: three object arrays of balls, or three Intervals; M: their
        midpoints (`points`)."""
        a = self.arithmetic(X)
        r = a.k.slice_leg_lengths_squared(*X)  # no square roots: valid enclosures near rho = 0
        out = np.zeros(len(X[0]), dtype=bool)
        for k, i in ((0, 1), (1, 2)):
            out |= a.below(r[:, k], a.squares[0][i]) | a.above(r[:, k], a.squares[1][i])
        rest = np.flatnonzero(~out)  # the form only where the naive enclosure did not prune: the same union, cheaper
        if len(rest):
            Xr, mr = [x[rest] for x in X], [m[rest] for m in M]
            offsets = [Xr[j] - mr[j] for j in range(3)]
            dz = a.k.slice_leg_lengths_jacobian(*Xr)
            dg = a.k.slice_leg_lengths_geometry_jacobian(*Xr) if a.lengths is not None else None
            drawing = a.exact.slice_leg_lengths(*mr)
            for k, i in ((0, 1), (1, 2)):
                b = drawing[:, k] + total([dz[:, k, j] * offsets[j] for j in range(3)])
                if dg is not None:
                    b = b + along_lengths(dg[:, k], a.lengths)
                out[rest] |= a.below(b, a.bounds[0][i]) | a.above(b, a.bounds[1][i])
        return out

    def legs_inside(self, X):
        """True when the ball box X certainly lies in the joint box (rho1, and the enclosures of rho2^2, rho3^2)."""
        (lo, hi), (lo_sq, hi_sq) = self.inner, self.inner_sq
        if not (X[0][0] >= lo[0] and X[0][0] <= hi[0]):
            return False
        legs = self.exact.slice_leg_lengths_squared(*X)[0]
        return all(legs[k] >= lo_sq[i] and legs[k] <= hi_sq[i] for k, i in ((0, 1), (1, 2)))

    def singular_free(self, X, M):
        """Sub-boxes where S certainly has no zero (naive enclosure and mean-value forms).  X: balls or
        Intervals; M: their midpoints (`points`)."""
        a = self.arithmetic(X)
        naive = a.k.slice_function(*X)
        grad = a.k.slice_function_gradient(*X)
        offsets = [X[j] - M[j] for j in range(3)]  # holds x - m for every x of the sub-box
        mv = a.k.slice_function(*M) + total([grad[:, j] * offsets[j] for j in range(3)])
        free = np.zeros(len(X[0]), dtype=bool)
        for s in (naive, mv):
            free |= a.above(s, 0) | a.below(s, 0)
        rest = np.flatnonzero(~free)
        if a.lengths is not None and len(rest):  # every built robot: the mean-value form in the lengths too
            dg = a.k.slice_function_geometry_gradient(*[x[rest] for x in X])
            s = (a.exact.slice_function(*[m[rest] for m in M]) + total([grad[rest, j] * offsets[j][rest] for j in range(3)])
                 + along_lengths(dg, a.lengths))
            free[rest] |= a.above(s, 0) | a.below(s, 0)
        return free

    def split_scores(self, mids, widths):
        """Split where the box is widest in joint space: |d(rho1, rho2, rho3)/dx_j| * width_j (mids and
        widths (n, 3) floats)."""
        J = np.abs(self.float_k.slice_leg_lengths_jacobian(*mids.T)).sum(axis=1)
        J[:, 0] += 1.0
        return J * widths

    def float_state(self, points):
        """S and 'leg lengths in the box' at float points (n, 3)."""
        r1, t1, a = points.T
        s = self.float_k.slice_function(r1, t1, a)
        legs = self.float_k.slice_leg_lengths(r1, t1, a)
        inside = (r1 >= self.lo[0]) & (r1 <= self.hi[0])
        for k, i in ((0, 1), (1, 2)):
            inside &= (legs[:, k] >= self.lo[i]) & (legs[:, k] <= self.hi[i])
        return s, inside

    def witness(self, p, q):
        """A verified singular configuration between float points p and q (S of opposite signs), or None."""
        s_p = self.float_state(p[None])[0][0]
        for _ in range(80):
            mid = 0.5 * (p + q)
            s_m = self.float_state(mid[None])[0][0]
            if s_m == 0:
                p = q = mid
                break
            if np.sign(s_m) == np.sign(s_p):
                p, s_p = mid, s_m
            else:
                q = mid
        # verify: certain opposite signs at the ends of a tiny segment whose enclosure is in the box
        d = (q - p) / self.units
        unit = d / np.max(np.abs(d)) if np.any(d) else np.array([0.0, 1.0, 0.0])
        a_end, b_end = p - 1e-9 * unit * self.units, q + 1e-9 * unit * self.units
        s_a, s_b = (self.exact.slice_function(*_points(e)).item() for e in (a_end, b_end))
        if not ((s_a > 0 and s_b < 0) or (s_a < 0 and s_b > 0)):
            return None
        if not self.legs_inside([balls([u], [v]) for u, v in zip(a_end, b_end)]):
            return None
        z = 0.5 * (p + q)
        legs = self.float_k.slice_leg_lengths(*z)
        return z, (float(z[0]), float(legs[0]), float(legs[1])), (a_end, b_end)
