"""Proof that a traced slice is complete: no singular configuration of the slice escapes its branches.

The singular configurations of the slice rho1 = const are the zeros of S(theta1, alpha) on the torus
[-pi, pi)^2.  S is a trigonometric polynomial of degree 2 in each angle, S = T(theta1) M U(alpha)^T
(kernels.slice_fourier), evaluated here in ball arithmetic on the robot as given.  The proof is a cover
of the torus by cells, the leaves of a binary tree of bisections of [-pi', pi']^2 (pi' the float just
above pi, so the seam is covered), each leaf with one of two reasons:

- "excluded": S has no zero in the cell: its enclosure excludes 0 (directly, or by the mean-value
  form S(m) + grad S(cell) . (cell - m)), or S is monotone along an axis and of one certain sign
  on the edge where it is smallest (or largest);
- "strand": the zero set in the cell is one connected arc, and a vertex of the traced branches lies
  on it.  With sigma the certain sign of dS/dx on the cell (x = alpha or theta1, the other angle y),
  for each y at most one x is a zero, and it exists exactly for y in I = {sigma S(y, x0) <= 0} and
  {sigma S(y, x1) >= 0} (x0, x1 the cell's ends in x).  Each of those two sets is proved an interval
  on its edge (S of one certain sign there, or monotone along the edge, or convex or concave along it
  as needed), so I is an interval and the zeros form the graph of a continuous function on I: one
  arc.  The witness: sigma S(v -+ WITNESS e_x) of opposite certain signs at a traced vertex v puts
  the arc within WITNESS of v.

So every singular configuration of the slice lies on an arc that a traced vertex lies on: the traced
branches visit every piece of the singular set, down to the cells' size.  The chords are checked too:
consecutive vertices lie in the same or in touching cells, so no chord jumps across a region where S
has no zero.  A strand cell without a vertex gets one where a chord crosses it (the chord's point
there projected onto S = 0, inserted into the branch).  A cell that cannot be classified down to
MIN_CELL is "undecided" (S and its gradient vanish together nearby: a degenerate slice); an arc with
no vertex, or a chord that jumps, is "missed": the tracer left something out there, and
rprsym.singular.tracer samples that range of theta1 densely and traces again.
"""

import dataclasses

import numpy as np
from flint import arb

from ..core.angles import wrap
from ..core.bounds import interval
from ..kinematics import trigpoly
from ..model.balls import BallKernels

PI_UP = float(np.nextafter(np.pi, np.inf))  # the float just above pi: [-PI_UP, PI_UP] holds [-pi, pi]
# The cover's coordinates are (u, v) = (theta1, alpha) - OFFSET: its grid lines then miss the special
# angles (0, +-pi/2, +-pi) where a symmetric robot's curves may cross exactly at a cell's corner.
OFFSET = 0.123456789
START_DEPTH = 6  # the tree is split uniformly to this depth first (8 x 8 cells)
MAX_DEPTH = 44
MIN_CELL = 2 * np.pi / 2**22  # rad: no cell side below it
NEAR, NEAR_CELLS = 0.01, 4
JOIN_DEPTH = 6  # halvings of a chord whose ends lie in cells that do not touch
MAX_CELLS = 100_000  # nodes of the cover's tree before the rest is left undecided
WITNESS = 1e-7  # rad: a vertex is proved within this of its arc (its residual moves it ~1e-10 rad)
ZERO_MARGIN = 1e-9  # |S| at a cell's end, relative to its coefficients, that floats cannot flip
STATUSES = ("complete", "undecided")
UNTRACED = object()  # a strand's arc that holds a zero no traced chord comes near
REASONS = ("excluded", "strand", "undecided")


@dataclasses.dataclass(frozen=True)
class Cell:
    """A leaf of the cover: bounds (u0, u1, v0, v1) in rad, in the cover's coordinates (theta1, alpha)
    - OFFSET; the reason ("excluded", "strand" or "undecided"), for a strand the axis along which S is
    monotone ("alpha" or "theta1") and the witness (u, v) on its arc."""

    bounds: tuple
    reason: str
    axis: str = None
    witness: tuple = None


@dataclasses.dataclass(frozen=True)
class Completeness:
    """The proof that a slice is complete (rprsym.singular.completeness explains the cover).

    Attributes
    ----------
    status : str
        "complete" (proved) or "undecided".
    cells : tuple
        The cover's leaves in the tree's depth-first order.
    tree : str
        The cover, one token per node in depth-first order: "T"/"A" a split at the midpoint of
        theta1/alpha; "E"/"S"/"U" a leaf excluded/strand/undecided.
    undecided_area : float
        The area of the undecided cells, rad^2.
    missed : tuple
        (t0, t1) ranges of theta1 where an arc has no vertex or a chord jumps, rad.
    branches : tuple
        The traced branches' (theta1, alpha) vertices with the witnesses inserted, rad.
    """

    status: str
    cells: tuple
    tree: str
    undecided_area: float
    missed: tuple
    branches: tuple


def _sign(ball):
    return 1 if ball > 0 else -1 if ball < 0 else 0


class _Function:
    """S and its derivatives in balls over boxes of (theta1, alpha), a box a point, an edge or a cell.

    The harmonics T(theta1) and the products M U(alpha) of each interval and point (and derivative
    order) are kept: the cells of one row or column share them.  `value` encloses by the mean-value
    form around the box's center (the direct enclosure widens with the terms' sizes, not with S's
    slope, and S is small where it matters, near its zeros)."""

    def __init__(self, robot, rho1):
        m = np.asarray(BallKernels(robot.manipulator).slice_fourier(arb(float(rho1))), dtype=object)
        self.M = [list(row) for row in m]
        self.float_M = np.array([[float(x) for x in row] for row in self.M])  # for the float searches only
        self.thetas, self.alphas = {}, {}

    @staticmethod
    def _harmonics(x, order):
        """The order-th derivative of the harmonics (1, cos x, sin x, cos 2x, sin 2x) at the ball x."""
        c, s, c2, s2 = x.cos(), x.sin(), (2 * x).cos(), (2 * x).sin()
        return ([arb(1), c, s, c2, s2], [arb(0), -s, c, -2 * s2, 2 * c2], [arb(0), -c, -s, -4 * c2, -4 * s2],
                [arb(0), s, -c, 8 * s2, -8 * c2])[order]

    @staticmethod
    def _ball(lo, hi):
        return arb(lo) if lo == hi else interval(lo, hi)

    def theta(self, t0, t1, order):
        key = (t0, t1, order)
        if key not in self.thetas:
            self.thetas[key] = self._harmonics(self._ball(t0, t1) + OFFSET, order)
        return self.thetas[key]

    def alpha(self, a0, a1, order):
        key = (a0, a1, order)
        if key not in self.alphas:
            h = self._harmonics(self._ball(a0, a1) + OFFSET, order)
            self.alphas[key] = [row[0] * h[0] + row[1] * h[1] + row[2] * h[2] + row[3] * h[3] + row[4] * h[4] for row in self.M]
        return self.alphas[key]

    def direct(self, t0, t1, a0, a1, dt=0, da=0):
        """The direct enclosure of d^(dt + da) S / dtheta1^dt dalpha^da over the box."""
        t = self.thetas.get((t0, t1, dt)) or self.theta(t0, t1, dt)
        mu = self.alphas.get((a0, a1, da)) or self.alpha(a0, a1, da)
        return t[0] * mu[0] + t[1] * mu[1] + t[2] * mu[2] + t[3] * mu[3] + t[4] * mu[4]

    def value(self, t0, t1, a0, a1, dt=0, da=0):
        """The mean-value enclosure of the derivative over the box: its value at the box's center plus
        the next derivatives over the box times the offsets (the direct one where it is narrower)."""
        tm, am = 0.5 * (t0 + t1), 0.5 * (a0 + a1)
        out = self.direct(tm, tm, am, am, dt, da)
        if t1 > t0:
            out += self.direct(t0, t1, a0, a1, dt + 1, da) * (interval(t0, t1) - arb(tm))
        if a1 > a0:
            out += self.direct(t0, t1, a0, a1, dt, da + 1) * (interval(a0, a1) - arb(am))
        return out


def _certain(f, box, dt=0, da=0):
    """The certain sign of the derivative over the box (0: not certain): the direct enclosure first,
    the mean-value one only where it is needed."""
    return _sign(f.direct(*box, dt, da)) or _sign(f.value(*box, dt, da))


def _excluded(f, box):
    """S has a certain sign on the cell: by the direct enclosure, or by the second-order Taylor form
    around the center (value and gradient at the center, the Hessian over the cell)."""
    if _sign(f.direct(*box)):
        return True
    u0, u1, v0, v1 = box
    um, vm = 0.5 * (u0 + u1), 0.5 * (v0 + v1)
    du, dv = interval(u0, u1) - arb(um), interval(v0, v1) - arb(vm)
    center = (um, um, vm, vm)
    taylor = (f.direct(*center) + f.direct(*center, 1, 0) * du + f.direct(*center, 0, 1) * dv
              + (f.direct(*box, 2, 0) * du * du + 2 * f.direct(*box, 1, 1) * du * dv + f.direct(*box, 0, 2) * dv * dv) / 2)
    return bool(_sign(taylor))


def _edge_interval(f, edge, along, side):
    """True when {side * S >= 0} on the edge (a degenerate box, varying along `along`) is proved an
    interval: S of one certain sign on it, S monotone along it, or side * S concave along it."""
    dt, da = (1, 0) if along == "dt" else (0, 1)
    if _certain(f, edge) or _certain(f, edge, dt, da):
        return True
    return side * _sign(f.direct(*edge, 2 * dt, 2 * da)) == -1


def classify(f, u0, u1, v0, v1, crossed=False):
    """(reason, axis) of the cell: ("excluded", None), ("strand", "alpha" or "theta1") or (None, None).
    crossed: a traced vertex lies in the cell (S vanishes near it: its exclusion is not tried)."""
    box = (u0, u1, v0, v1)
    if not crossed and _excluded(f, box):
        return "excluded", None
    slopes = {"alpha": f.direct(*box, 0, 1), "theta1": f.direct(*box, 1, 0)}
    # the axis whose slope is farthest from 0 (relative to its enclosure's radius) first
    for axis in sorted(slopes, key=lambda a: -abs(float(slopes[a].mid())) / (float(slopes[a].rad()) + 1e-300)):
        sigma = _sign(slopes[axis])
        if not sigma:
            continue
        if axis == "alpha":
            low, high, along = (u0, u1, v0, v0), (u0, u1, v1, v1), "dt"
        else:
            low, high, along = (u0, u0, v0, v1), (u1, u1, v0, v1), "da"
        if sigma * _certain(f, low) == 1 or sigma * _certain(f, high) == -1:
            return "excluded", None  # sigma S increases across the cell from a positive edge, or up to a negative one
        if _edge_interval(f, low, along, -sigma) and _edge_interval(f, high, along, sigma):
            return "strand", axis
    return None, None


def witness_ok(f, cell_bounds, axis, vertex):
    """True when the cell's arc passes within WITNESS of the vertex: S of opposite certain signs at
    vertex -+ WITNESS along the monotone axis, both points in the cell."""
    t0, t1, a0, a1 = cell_bounds
    t, a = vertex
    if axis == "alpha":
        ends = [f.direct(t, t, x, x) for x in (max(a - WITNESS, a0), min(a + WITNESS, a1))]
    else:
        ends = [f.direct(x, x, a, a) for x in (max(t - WITNESS, t0), min(t + WITNESS, t1))]
    return _sign(ends[0]) * _sign(ends[1]) == -1


class _Branches:
    """The traced branches' vertices in the cover's coordinates, (theta1, alpha) - OFFSET wrapped to
    [-pi, pi), the strand cell of each, and the witnesses inserted into the branches: global vertex
    index i -> [(point, cell), ...] inserted after it."""

    def __init__(self, robot, slice_):
        self.robot, self.rho1 = robot, slice_.rho1
        curves = [wrap(np.asarray(b.configs, dtype=float) - OFFSET) for b in slice_.branches]
        self.lengths = [len(c) for c in curves]
        self.points = np.concatenate(curves) if curves else np.zeros((0, 2))
        self.cell = np.full(len(self.points), -1)
        self.inserted = {}
        firsts = np.cumsum([0] + self.lengths[:-1])
        nxt = np.concatenate([np.roll(np.arange(n), -1) + f for f, n in zip(firsts, self.lengths)]) if curves else np.zeros(0, int)
        self.end = self.points + wrap(self.points[nxt] - self.points)  # each chord to the next vertex, the short way round

    def near(self, bounds):
        """Global indices of the chords whose bounding box meets the cell grown by NEAR_CELLS times its
        size, at least NEAR rad (on the torus): a chord runs beside the curve (its tolerance is in joint
        space, where the map from the torus may compress), so the curve may pass in the cell while the
        chord does not."""
        u0, u1, v0, v1 = bounds
        grow = max(NEAR_CELLS * max(u1 - u0, v1 - v0), NEAR)
        u0, u1, v0, v1 = u0 - grow, u1 + grow, v0 - grow, v1 + grow
        lo, hi = np.minimum(self.points, self.end), np.maximum(self.points, self.end)
        hits = np.zeros(len(self.points), dtype=bool)
        for su in (0.0, 2 * np.pi, -2 * np.pi):
            for sv in (0.0, 2 * np.pi, -2 * np.pi):
                hits |= (lo[:, 0] + su <= u1) & (hi[:, 0] + su >= u0) & (lo[:, 1] + sv <= v1) & (hi[:, 1] + sv >= v0)
        return np.flatnonzero(hits)

    def insert(self, i, point, cell):
        self.inserted.setdefault(int(i), []).append((point, cell))

    def curves(self):
        """Each curve's vertices (n, 2) and their cells (n,), the witnesses inserted."""
        out, start = [], 0
        for n in self.lengths:
            pts, cells = [], []
            for i in range(start, start + n):
                pts.append(self.points[i])
                cells.append(self.cell[i])
                for point, cell in self.inserted.get(i, []):
                    pts.append(point)
                    cells.append(cell)
            out.append((np.array(pts).reshape(-1, 2), np.array(cells, dtype=int)))
            start += n
        return out


def float_zero(f, bounds, axis, samples=9):
    """A float zero (u, v) of S in the cell, on one of `samples` lines across the monotone axis: the
    roots of S on each line (a trigonometric polynomial of degree 2 in the other angle, with the
    floats of M) that fall in the cell, or None.

    S is monotone along the axis in a strand cell, so a line holds a zero in the cell only where S
    changes sign between the cell's ends: where it keeps one sign, far above rounding (ZERO_MARGIN
    of its coefficients), on every line, there is none, and the roots are not computed (most calls:
    the arc is empty, and the cell is split).
    """
    u0, u1, v0, v1 = bounds
    lines = np.linspace(u0, u1, samples) if axis == "alpha" else np.linspace(v0, v1, samples)
    h = np.stack([np.ones(samples), *[g(k * (lines + OFFSET)) for k in (1, 2) for g in (np.cos, np.sin)]], axis=1)
    coefficients = h @ f.float_M if axis == "alpha" else h @ f.float_M.T  # (samples, 5): the other angle's harmonics
    lo, hi = (v0, v1) if axis == "alpha" else (u0, u1)
    ends = trigpoly.evaluate(coefficients[:, None, :], np.array([lo, hi]) + OFFSET)
    if np.all(ends[:, 0] * ends[:, 1] > 0) and np.all(np.abs(ends) > ZERO_MARGIN * trigpoly.coefficient_scale(coefficients)[:, None]):
        return None
    row, x = trigpoly.real_roots_batch(coefficients)
    x = wrap(x - OFFSET)
    keep = np.flatnonzero((x >= lo) & (x <= hi))
    if not keep.size:
        return None
    k = keep[len(keep) // 2]
    return np.array([lines[row[k]], x[k]] if axis == "alpha" else [x[k], lines[row[k]]])


def prove(robot, slice_, max_cells=MAX_CELLS):
    """The Completeness of a traced slice (rprsym.singular.completeness's method); past `max_cells` nodes, undecided."""
    f = _Function(robot, slice_.rho1)
    branches = _Branches(robot, slice_)
    vertices = branches.points
    cells, tokens = [], []
    stack = [((-PI_UP, PI_UP, -PI_UP, PI_UP), 0, np.arange(len(vertices)))]
    while stack:
        bounds, depth, inside = stack.pop()
        u0, u1, v0, v1 = bounds
        small = max(u1 - u0, v1 - v0) <= MIN_CELL or depth >= MAX_DEPTH or len(tokens) >= max_cells
        reason, axis = (None, None) if depth < START_DEPTH else classify(f, *bounds, crossed=bool(len(inside)))
        witness = None
        if reason == "strand":
            witness = _witness(robot, slice_.rho1, f, branches, bounds, axis, inside, len(cells))
            if witness is None and not small:
                reason = None  # an arc without a zero seen: look closer (it may be empty)
        if reason is None and not small:
            split_u = (u1 - u0) >= (v1 - v0)
            tokens.append("T" if split_u else "A")
            j = 0 if split_u else 1
            lo, hi = (u0, u1) if split_u else (v0, v1)
            m = 0.5 * (lo + hi)
            halves = [(u0, m, v0, v1), (m, u1, v0, v1)] if split_u else [(u0, u1, v0, m), (u0, u1, m, v1)]
            keep = [inside[vertices[inside, j] <= m], inside[vertices[inside, j] >= m]]
            stack += [(halves[1], depth + 1, keep[1]), (halves[0], depth + 1, keep[0])]  # depth first, the first half first
            continue
        if reason == "strand":
            branches.cell[inside[branches.cell[inside] < 0]] = len(cells)
            cells.append(Cell(bounds, "strand", axis, None if witness is UNTRACED else witness))
            tokens.append("S")
        else:
            cells.append(Cell(bounds, reason or "undecided"))
            tokens.append("E" if reason == "excluded" else "U")
    return _conclude(robot, slice_.rho1, cells, "".join(tokens), branches)


def _witness(robot, rho1, f, branches, bounds, axis, inside, index):
    """The witness of a strand cell: a traced vertex on its arc, or a zero of the arc found in floats
    and inserted into the branch whose chord crosses the cell; UNTRACED for an arc with a zero that no
    chord crosses (the tracer missed it); None where no zero is seen (the arc may be empty)."""
    u0, u1, v0, v1 = bounds
    vertices = branches.points
    center = np.array([0.5 * (u0 + u1), 0.5 * (v0 + v1)])
    order = inside[np.argsort(np.hypot(*(vertices[inside] - center).T))]
    for j in order[:4]:
        if witness_ok(f, bounds, axis, vertices[j]):
            return tuple(map(float, vertices[j]))
    zero = float_zero(f, bounds, axis)
    if zero is None or not witness_ok(f, bounds, axis, zero):
        return None  # no zero seen: most likely an empty arc (splitting the cell shows it)
    chords = branches.near(bounds)
    if not chords.size:
        return UNTRACED
    # into the chord nearest the zero (its distance to the segment, the short way round on the torus)
    start = branches.points[chords]
    offset = wrap(zero - start)
    d = branches.end[chords] - start
    t = np.clip(np.sum(offset * d, axis=1) / np.maximum(np.sum(d * d, axis=1), 1e-300), 0.0, 1.0)
    branches.insert(chords[np.argmin(np.hypot(*(offset - t[:, None] * d).T))], zero, index)
    return tuple(map(float, zero))


def _touching(a, b):
    """Two cells' closed boxes meet on the torus (the seam joins -pi' and pi')."""
    for i in (0, 2):
        lo_a, hi_a, lo_b, hi_b = a[i], a[i + 1], b[i], b[i + 1]
        if not (lo_a <= hi_b and lo_b <= hi_a) and not (hi_a >= PI_UP and lo_b <= -PI_UP) and not (hi_b >= PI_UP and lo_a <= -PI_UP):
            return False
    return True


def _locate(cells, point):
    """The index of the strand cell holding the point (u, v), or -1."""
    for i, c in enumerate(cells):
        u0, u1, v0, v1 = c.bounds
        if c.reason == "strand" and u0 <= point[0] <= u1 and v0 <= point[1] <= v1:
            return i
    return -1


def _joined(robot, rho1, cells, p, q, cp, cq, depth=0):
    """The vertices to insert between p and q (cells cp, cq) so that consecutive vertices lie in the same
    or in touching strand cells: the chord's midpoint projected onto S = 0, recursively; None if a
    piece cannot be joined so (the chord jumps)."""
    if cp >= 0 and cq >= 0 and (cp == cq or _touching(cells[cp].bounds, cells[cq].bounds)):
        return []
    if depth >= JOIN_DEPTH or cp < 0 or cq < 0:
        return None
    mid = p + 0.5 * wrap(q - p)
    th, al = robot.project(rho1, mid[0] + OFFSET, mid[1] + OFFSET)
    m = wrap(np.array([float(th), float(al)]) - OFFSET)
    cm = _locate(cells, m)
    left = _joined(robot, rho1, cells, p, m, cp, cm, depth + 1)
    right = _joined(robot, rho1, cells, m, q, cm, cq, depth + 1) if left is not None else None
    return None if right is None else left + [(m, cm)] + right


def _conclude(robot, rho1, cells, tree, branches):
    """The status, from the strand cells without a witness, the chords that jump and the undecided area;
    the missed ranges of theta1 (lo, hi), lo in [-pi, pi) and hi >= lo (it may pass pi) and the branches
    (with their witnesses and the points that join their chords), back in (theta1, alpha)."""
    missed = [(c.bounds[0], c.bounds[1]) for c in cells if c.reason == "strand" and c.witness is None]
    curves = []
    for points, where in branches.curves():
        n, out = len(points), []
        for i in range(n):
            j = (i + 1) % n
            out.append(points[i])
            joins = _joined(robot, rho1, cells, points[i], points[j], where[i], where[j])
            if joins is None:
                step = float(wrap(points[j, 0] - points[i, 0]))
                lo = float(points[i, 0]) + min(step, 0.0)
                missed.append((lo, lo + abs(step)))
            else:
                out += [m for m, _ in joins]
        curves.append(np.array(out).reshape(-1, 2))
    area = float(sum((c.bounds[1] - c.bounds[0]) * (c.bounds[3] - c.bounds[2]) for c in cells if c.reason == "undecided"))
    status = "complete" if not missed and area == 0.0 else "undecided"
    missed = tuple((float(wrap(lo + OFFSET)), float(wrap(lo + OFFSET)) + (hi - lo)) for lo, hi in missed)
    return Completeness(status, tuple(cells), tree, area, missed, tuple(wrap(c + OFFSET) for c in curves))
