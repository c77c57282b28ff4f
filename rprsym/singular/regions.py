"""The regions of a slice: the plane (rho2, rho3) divided by the slice's singular curves, each region with
its number of real assembly modes (0, 2, 4 or 6).

The regions come from the traced curves themselves, not from a grid: the closed polylines of the
branches and the frame's rectangle are noded into a planar arrangement and its faces formed
(shapely's `unary_union` and `polygonize`); faces with the same mode count that share an edge are one
region (a curve between them is a zero of S where a leg length vanishes, not a fold: crossing a fold
changes the count by two).  Each region's area is its polygon's (shoelace over the polylines' vertices),
so the areas add up to the frame's; its representative point is the point of the region farthest from
its boundary (`polylabel`), where the mode count is proved in ball arithmetic
(rprsym.kinematics.verified.verified_modes: every mode in a Krawczyk box, the boxes disjoint, as many
as the proved real roots of the direct-kinematics polynomial).  The count is constant on a region, so
it is the region's count wherever the traced curves are the slice's (the completeness proof says they
are, to the chord tolerance L/20000; `clearance`, the point's distance to the boundary, says how far
inside it is).
"""

import dataclasses
import warnings

import numpy as np
from shapely.geometry import LineString, Point, Polygon, box
from shapely.ops import polygonize, polylabel, unary_union

from ..core.checks import vector
from ..core.errors import InvalidSliceError
from ..kinematics.verified import verified_modes
from .tracer import CHORD_RTOL

FRAME_PAD = 0.1  # the frame: the branches' bounding box grown by this fraction of its size (clipped at 0)
PROOF_TRIES = 6  # other points of a region where its count is proved when the proof fails at its inmost point


@dataclasses.dataclass(frozen=True)
class Region:
    """One region of a slice.

    modes : int
        The number of real assembly modes of its joint vectors.
    area : float
        Its area in (rho2, rho3), length unit^2 (within the frame).
    point : (rho2, rho3)
        Its representative point: the farthest from its boundary, length unit.
    clearance : float
        The point's distance to the region's boundary (the curves or the frame), length unit.
    proved : bool
        True when the mode count at the point is proved in ball arithmetic.
    bounded : bool
        False for a region that reaches the frame (it goes on outside it).
    rings : tuple of (k, 2) arrays
        Its boundary: the outer ring, then its holes.
    """

    modes: int
    area: float
    point: tuple
    clearance: float
    proved: bool
    bounded: bool
    rings: tuple = dataclasses.field(repr=False, metadata={"plain": False})


@dataclasses.dataclass(frozen=True)
class Regions:
    """The regions of a slice within a frame of (rho2, rho3), largest first.

    Attributes
    ----------
    rho1 : float
        The slice, length unit.
    frame : tuple
        (rho2 lo, rho2 hi, rho3 lo, rho3 hi), length unit.
    regions : tuple of Region
        Largest first; their areas add up to the frame's.
    area : float
        The frame's area, length unit^2 (a property).
    """

    rho1: float
    frame: tuple
    regions: tuple

    @property
    def area(self):
        return (self.frame[1] - self.frame[0]) * (self.frame[3] - self.frame[2])

    def at(self, rho2, rho3):
        """The region holding the point (rho2, rho3), or None (on a boundary or outside the frame)."""
        p = Point(float(rho2), float(rho3))
        return next((r for r in self.regions if Polygon(r.rings[0], r.rings[1:]).contains(p)), None)


def mode_regions(slice_, grid=None, extent=None, frame=None):
    """The regions of a slice by their number of real assembly modes (0, 2, 4, 6); see the module.

    Parameters
    ----------
    slice_ : Slice
        A traced slice (rprsym.singular.tracer.trace_slice).
    grid : None
        Deprecated and ignored: the regions are no longer labelled on a grid.
    extent : (rho2_max, rho3_max), optional
        The frame's upper corner, length unit (its lower corner is (0, 0)); default the branches'
        bounding box grown by 10 % of its size, clipped at 0.
    frame : (rho2_min, rho2_max, rho3_min, rho3_max), optional
        The whole frame instead (joint limits, say), length unit.

    Returns
    -------
    Regions

    Examples
    --------
    >>> from rprsym import Robot, trace_slice, mode_regions
    >>> r = mode_regions(trace_slice(Robot.paper(), 17.0))
    >>> sorted({x.modes for x in r.regions})
    [0, 2, 4, 6]
    """
    if grid is not None:
        warnings.warn("mode_regions(grid=...) is deprecated and ignored: the regions come from the traced curves",
                      DeprecationWarning, stacklevel=2)
    frame = _frame(slice_, extent) if frame is None else _given_frame(frame)
    faces = _resolved(_faces(slice_, frame), CHORD_RTOL * slice_.manipulator.scale, frame)
    counts = [_count(slice_, _inmost(f, frame)[0])[0] for f in faces]
    regions = []
    for modes in sorted(set(counts)):
        regions += [_region(slice_, p, frame) for p in _merged([f for f, c in zip(faces, counts) if c == modes])]
    return Regions(float(slice_.rho1), frame, tuple(sorted(regions, key=lambda r: (-r.area, r.modes))))


def _frame(slice_, extent):
    """(lo2, hi2, lo3, hi3): the rectangle the regions fill."""
    pts = slice_.points if len(slice_.points) else np.zeros((1, 2)) + slice_.manipulator.scale
    if extent is not None:
        extent = vector(extent, "region extent (rho2_max, rho3_max)", InvalidSliceError, length=2)
        if np.any(extent <= 0):
            raise InvalidSliceError(f"region extent {extent.tolist()} must be > 0")
        return (0.0, float(extent[0]), 0.0, float(extent[1]))
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    pad = FRAME_PAD * max(float(np.max(hi - lo)), slice_.manipulator.scale * 1e-3)
    return (max(0.0, lo[0] - pad), hi[0] + pad, max(0.0, lo[1] - pad), hi[1] + pad)


def _given_frame(frame):
    f = vector(frame, "region frame (rho2_min, rho2_max, rho3_min, rho3_max)", InvalidSliceError, length=4)
    if not (0 <= f[0] < f[1] and 0 <= f[2] < f[3]):
        raise InvalidSliceError(f"region frame {f.tolist()} must have 0 <= min < max on both axes")
    return tuple(map(float, f))


def _faces(slice_, frame):
    """The faces of the arrangement of the branches' closed polylines and the frame, clipped to the frame."""
    rect = box(frame[0], frame[2], frame[1], frame[3])
    lines = [LineString(np.vstack([b.points, b.points[:1]])) for b in slice_.branches if len(b.points) >= 2]
    noded = unary_union([rect.exterior] + [line.intersection(rect) for line in lines])
    return [f for f in polygonize(noded) if f.area > 0 and rect.contains(f.representative_point())]


def _inmost(polygon, frame):
    """The polygon's point farthest from its boundary (polylabel, to 1e-6 of the frame) and that distance."""
    point = polylabel(polygon, tolerance=1e-6 * max(frame[1] - frame[0], frame[3] - frame[2]))
    return point, float(polygon.boundary.distance(point))


def _resolved(faces, resolution, frame):
    """The faces, each one thinner than `resolution` (its inmost point that close to its boundary: a
    sliver between two polylines that approximate nearly touching curves, below what the trace
    resolves) joined to the neighbour it shares the longest boundary with."""
    thin = [_inmost(f, frame)[1] < resolution for f in faces]
    kept = [f for f, t in zip(faces, thin) if not t]
    for f in (f for f, t in zip(faces, thin) if t):
        shared = [f.boundary.intersection(k.boundary).length for k in kept]
        if shared and max(shared) > 0:
            k = int(np.argmax(shared))
            kept[k] = unary_union([kept[k], f])
        else:
            kept.append(f)
    return kept


def _count(slice_, point):
    """(modes, proved) at the joint vector (rho1, point)."""
    modes, boxes = verified_modes(slice_.manipulator, (slice_.rho1, point.x, point.y))
    return len(modes), boxes is not None


def _merged(faces):
    """The faces of one count that share an edge, joined: one polygon per region."""
    union = unary_union(faces)
    return list(getattr(union, "geoms", [union]))


def _region(slice_, polygon, frame):
    """The Region of one polygon: its count proved at its inmost point, or where the proof fails there (a
    point where the direct-kinematics polynomial has a double root that is no mode: a symmetric robot's
    axis of symmetry) at one of a few points around it, within half its clearance."""
    point, clearance = _inmost(polygon, frame)
    modes, proved = _count(slice_, point)
    for angle in np.arange(PROOF_TRIES) * (2 * np.pi / PROOF_TRIES) + 0.3:
        if proved:
            break
        other = Point(point.x + 0.5 * clearance * np.cos(angle), point.y + 0.5 * clearance * np.sin(angle))
        count, proved = _count(slice_, other)
        proved = proved and count == modes
    minx, miny, maxx, maxy = polygon.bounds
    bounded = minx > frame[0] and miny > frame[2] and maxx < frame[1] and maxy < frame[3]
    rings = (np.asarray(polygon.exterior.coords),) + tuple(np.asarray(h.coords) for h in polygon.interiors)
    return Region(modes, float(polygon.area), (float(point.x), float(point.y)), clearance, proved, bool(bounded), rings)
