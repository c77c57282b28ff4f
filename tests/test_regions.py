"""The regions of a slice from its traced curves (rprsym.singular.regions), on robots nobody tuned for.

Checked against independent computations: the areas add up to the frame's (the faces tile it), each
region's mode count is proved at its point and agrees with the direct kinematics at random points of
the region, and the share of each mode count agrees with a brute-force grid of direct kinematics to
the grid's resolution.
"""

import numpy as np
import pytest
from conftest import PAPER_ROBOT, any_proportions, scaled
from hypothesis import given, settings

from rprsym import Robot, trace_slice
from rprsym.kinematics.direct import direct_kinematics_batch
from rprsym.singular.regions import mode_regions


def grid_shares(slice_, frame, n=160):
    """{modes: share of the frame} from the direct kinematics on an n x n grid of cell centers."""
    lo2, hi2, lo3, hi3 = frame
    u = (np.arange(n) + 0.5) / n
    R2, R3 = np.meshgrid(lo2 + u * (hi2 - lo2), lo3 + u * (hi3 - lo3), indexing="ij")
    q = np.column_stack([np.full(R2.size, slice_.rho1), R2.ravel(), R3.ravel()])
    counts = direct_kinematics_batch(slice_.manipulator, q).count
    return {int(k): float(np.mean(counts == k)) for k in np.unique(counts)}


def check_regions(slice_):
    r = mode_regions(slice_)
    assert sum(x.area for x in r.regions) == pytest.approx(r.area, rel=1e-9)
    assert all(x.modes in (0, 2, 4, 6) and x.proved and x.clearance > 0 for x in r.regions)
    assert sum(not x.bounded for x in r.regions) >= 1  # something reaches the frame
    shares = {}
    for x in r.regions:
        shares[x.modes] = shares.get(x.modes, 0.0) + x.area / r.area
    brute = grid_shares(slice_, r.frame)
    # the grid's share of a count is off by at most the cells the curves cross: a few per cent
    for k in set(shares) | set(brute):
        if k % 2 == 0:
            assert abs(shares.get(k, 0.0) - brute.get(k, 0.0)) < 0.03, (k, shares, brute)
    rng = np.random.default_rng(0)
    for x in r.regions[:6]:  # points of the region (its ring's inside, by rejection) have its count
        from shapely.geometry import Point, Polygon

        poly = Polygon(x.rings[0], x.rings[1:])
        minx, miny, maxx, maxy = poly.bounds
        pts = [p for p in zip(rng.uniform(minx, maxx, 400), rng.uniform(miny, maxy, 400))
               if poly.buffer(-max(x.clearance * 0.2, 1e-9)).contains(Point(*p))][:10]
        if pts:
            q = np.column_stack([np.full(len(pts), slice_.rho1), np.array(pts)])
            assert set(direct_kinematics_batch(slice_.manipulator, q).count.tolist()) == {x.modes}
    return r


def test_the_paper_slice_has_one_six_mode_region_and_its_areas_add_up():
    r = check_regions(trace_slice(PAPER_ROBOT, 17.0))
    assert [x.modes for x in r.regions].count(6) == 1
    assert sorted({x.modes for x in r.regions}) == [0, 2, 4, 6]


def test_a_robot_in_millimetres_has_no_sliver_regions():
    """The issue's robot (slice rho1 = 250 mm): 19 grid regions, 14 of them single cells, before; now five,
    the two nearly touching polylines near a leg's zero merged into their neighbour."""
    from rprsym import Manipulator

    s = trace_slice(Robot(Manipulator(a2x=400, a3x=150, a3y=300, d1=100, d2=120, d3=90)), 250.0)
    r = check_regions(s)
    assert len(r.regions) == 5 and min(x.clearance for x in r.regions) > 10


@settings(max_examples=6)
@given(any_proportions())
def test_random_robots_regions_tile_the_frame_and_match_the_direct_kinematics(m):
    robot = Robot(m)
    s = trace_slice(robot, 0.9 * robot.length_scale)
    check_regions(s)


@pytest.mark.parametrize("k", [1e-3, 1e3])
def test_regions_scale_with_the_unit(k):
    a = mode_regions(trace_slice(PAPER_ROBOT, 17.0))
    b = mode_regions(trace_slice(Robot(scaled(PAPER_ROBOT.manipulator, k)), 17.0 * k))
    assert [x.modes for x in a.regions] == [x.modes for x in b.regions]
    assert np.allclose([x.area * k * k for x in a.regions], [x.area for x in b.regions], rtol=1e-6)
    assert np.allclose(np.array([x.point for x in a.regions]) * k, [x.point for x in b.regions], rtol=1e-5)
