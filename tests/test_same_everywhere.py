"""The same results on every machine: numbers written at the digits they carry, ties broken by where.

A float's last bits depend on the machine (BLAS kernels, NumPy's vector sin and cos); a second machine
is simulated here by moving the inputs' last bits and the BLAS thread count.  Issue 35 item 6: a fresh
clone's results.json differed from the committed one in 908 lines (floats in their last digits, and
Example 1's maximal box's witness flipped to another contact of the same distance).
"""

import dataclasses
import math

import numpy as np
from hypothesis import given
from hypothesis import strategies as st
from threadpoolctl import threadpool_limits

import rprsym
from rprsym.core.jsonable import plain
from rprsym.distance.contacts import TIE, nearest_first
from rprsym.report import digits
from rprsym.workspace.regular import largest_box, largest_disc

finite = st.floats(min_value=-1e12, max_value=1e12, allow_nan=False).filter(lambda x: abs(x) > 1e-12)


@given(finite)
def test_rounding_keeps_each_bound_on_its_side_and_writes_eight_digits(x):
    down, up, near = (digits.rounded(x, direction=d) for d in (-1, 1, 0))
    assert down <= x <= up and down <= near <= up
    for r in (down, up, near):
        assert len(repr(r).split("e")[0].replace("-", "").replace(".", "").strip("0")) <= digits.SIGNIFICANT
        assert abs(r - x) <= 10.0 ** (math.floor(math.log10(abs(x))) - digits.SIGNIFICANT + 2)


@given(st.lists(st.floats(min_value=1.0, max_value=1e3), min_size=3, max_size=3),
       st.lists(st.floats(min_value=1e-3, max_value=1e2), min_size=3, max_size=3),
       st.lists(st.floats(min_value=0.25, max_value=4.0), min_size=3, max_size=3))
def test_a_written_box_lies_inside_the_proved_one_and_its_bounds_weaken(center, half, weights):
    """Its center moves to the nearest 8-digit numbers: the half-widths shrink and a distance's
    lower bound falls and upper bound rises by that move, so every written claim is still proved."""
    lower = min(h / w for h, w in zip(half, weights))
    record = {"center": center, "half_widths": half, "weights": weights, "lower": lower, "upper": 2 * lower,
              "joint_limits": [[c - h, c + h] for c, h in zip(center, half)]}
    out = digits.written({"box": record})["box"]
    c, h, w = (np.array(out[k]) for k in ("center", "half_widths", "weights"))
    assert np.all(c - h >= np.array(center) - np.array(half)) and np.all(c + h <= np.array(center) + np.array(half))
    # d(c') >= d(c) - max |c' - c| / w: the written lower bound is below that
    move = np.max(np.abs(c - center) / w)
    assert out["lower"] <= lower - move and out["upper"] >= 2 * lower + move
    for (lo, hi), (plo, phi) in zip(out["joint_limits"], record["joint_limits"]):
        assert plo <= lo <= hi <= phi


def test_residuals_are_written_as_the_power_of_ten_above_them():
    """A float root's residual is noise below 1e-14 (one ulp-moved geometry gave 0.0 against 3.7e-17)."""
    assert [digits.residual(r) for r in (0.0, 3.7e-17, 4.2e-15, 2e-14)] == [1e-14, 1e-14, 1e-14, 1e-13]
    written = digits.written({"slice": {"max_residual": 1.9e-15, "cusps": [{"triple_root": [0.0, 3e-16]}]}})
    assert written["slice"] == {"max_residual": 1e-14, "cusps": [{"triple_root": [1e-14, 1e-14]}]}


def test_the_inputs_are_written_as_given():
    res = {"robot": {"d1": 17.040000000000003}, "settings": {"margin": 0.10000000000000002}, "x": 17.040000000000003}
    assert digits.written(res) == {"robot": {"d1": 17.040000000000003}, "settings": {"margin": 0.10000000000000002}, "x": 17.04}


@dataclasses.dataclass
class _Contact:
    distance: float
    witness: tuple


def test_equally_near_contacts_lead_in_the_same_order_whatever_their_last_digits():
    """Two contacts of one distance (a maximal box's, by construction) swap with the optimizer's last
    digits when sorted by distance; ordered by witness, the same one leads."""
    c, L = np.array([45.0, 28.4, 47.7]), 20.84
    a, b = (37.0, 22.3, 55.3), (52.0, 22.5, 40.1)
    for da, db in ((7.224553829, 7.224553814), (7.224553814, 7.224553829)):
        first = nearest_first([_Contact(da, a), _Contact(db, b), _Contact(7.3, (1.0, 1.0, 1.0))], c, L)
        assert first[0].witness == a and first[-1].distance == 7.3
    # a contact nearer by more than TIE x L leads whatever its witness
    assert nearest_first([_Contact(7.0, a), _Contact(7.0 - 2 * TIE * L, b)], c, L)[0].witness == b


def _two_equal_boxes():
    """A component holding two boxes of 12 voxel-edges each (2 x 2 x 3 and 3 x 2 x 2 edges)."""
    cells = np.zeros((12, 12, 12), dtype=bool)
    cells[1:4, 1:4, 1:5] = True
    cells[6:10, 6:9, 6:9] = True
    return cells


def test_the_regular_box_does_not_depend_on_the_grid_steps_last_bits():
    """Equal boxes in voxels used to be compared by their physical volumes, whose last bits the
    steps decide: one ulp of the geometry picked another box (Example 1's workspace, at stop 38)."""
    cells = _two_equal_boxes()
    base = [np.linspace(-1.0, 1.0, 12), np.linspace(-1.0, 1.0, 12), np.linspace(-np.pi, np.pi, 12, endpoint=False)]
    found = set()
    for k in range(-8, 9):
        axes = [ax * (1 + k * 2.0**-52) for ax in base]
        box = largest_box(cells, axes)
        found.add(tuple(int(np.argmin(np.abs(ax - lo))) for ax, (lo, _) in zip(axes, box)))
        largest_disc(cells, axes)  # compared in voxels as well
    assert len(found) == 1


def _ulp(m):
    up = {k: math.nextafter(getattr(m, k), math.inf) if getattr(m, k) else 0.0 for k in ("a2x", "a3x", "a3y", "d1", "d2", "d3")}
    return rprsym.Manipulator(**up)


def test_a_distance_is_written_the_same_after_an_ulp_of_geometry_and_another_blas_thread_count():
    """Example 1's maximal box of the committed results, where two contacts share the distance."""
    center = (44.99999698535144, 28.429391969620266, 47.653414341194576)
    weights = (1.1153913431889573, 0.8422504237338411, 1.0644652600508966)
    seen = []
    for m, blas in ((rprsym.Manipulator.paper(), 1), (_ulp(rprsym.Manipulator.paper()), 2)):
        with threadpool_limits(limits=blas, user_api="blas"):
            d = rprsym.exact_distance(m, center, weights=weights)
        assert d.status == "certified"
        seen.append(digits.written({"distance": plain(d)}))
    assert seen[0] == seen[1]


def test_the_ascent_takes_a_start_or_a_step_on_a_face_of_the_range():
    """x = c / L and back moved 45 to 45.00000000000001 at the paper's L = 20.84: a start on the face
    rho3 = 45 was said to leave the range, and a trial step to that face was refused, by that last bit
    alone (one ulp of the geometry then led Example 1's maximal box to another local optimum)."""
    from rprsym.cubes.ascent import ascend

    robot = rprsym.Robot.paper()
    assert (45.0 / robot.length_scale) * robot.length_scale > 45.0  # the round trip this is about
    a = ascend(robot, (41.7, 24.8, 45.0), bounds=[(25.0, 45.0), (15.0, 35.0), (35.0, 45.0)], certify=False)
    assert a.center[2] <= 45.0 and a.objective > 0
