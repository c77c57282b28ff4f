"""Workspace images of joint boxes: volumes two ways, IK membership, aspects, regular box and disc, the conic."""

import json

import numpy as np
import pytest

from rprsym import InvalidBoxError, Manipulator, det_a, leg_lengths
from rprsym.cli.main import main
from rprsym.workspace import regular
from rprsym.workspace.images import workspace_image
from rprsym.workspace.singularities import singularity_conic

from conftest import PAPER_ROBOT

M = Manipulator.paper()
CENTRE, HALF = (41.8457, 25.0, 44.3438), (6.955, 6.955, 6.955)  # Example 1's exact Hooke-Jeeves cube


@pytest.fixture(scope="module")
def image():
    return workspace_image(M, CENTRE, HALF)


@pytest.mark.slow
def test_two_components_one_per_aspect(image):
    assert image.box_status == "certified"
    assert len(image.components) == 2 and image.aspects_constant
    assert {c.aspect for c in image.components} == {1, -1}


@pytest.mark.slow
def test_volumes_agree_by_two_methods(image):
    """Monte Carlo (2e5 samples) against the divergence theorem on the boundary mesh.

    The mesh (marching cubes at 128 voxels per axis) loses a thin skin: at 64/128/192
    voxels it gave 379/392/395 against 397 +- 6 here, so the test allows 3 standard
    errors plus 2.5%."""
    for c in image.components:
        assert abs(c.volume - c.mesh_volume) <= 3 * c.volume_error + 0.025 * c.volume


def test_sampled_image_poses_map_into_the_box_with_one_aspect(image):
    lo, hi = np.array(CENTRE) - HALF, np.array(CENTRE) + HALF
    for c in image.components:
        rho = leg_lengths(M, c.samples)
        assert np.all((rho >= lo - 1e-12) & (rho <= hi + 1e-12))
        assert np.all(np.sign(det_a(M, c.samples)) == c.aspect)


def test_regular_box_and_disc_lie_inside_their_component(image):
    for c in image.components:
        box_ok, disc_ok = regular.verify_regular(M, CENTRE, HALF, c, samples=20000)
        assert box_ok == 1.0 and disc_ok == 1.0
        assert regular.regular_volume(c) > 0 and c.regular_disc["radius"] > 0


def test_mesh_vertices_are_on_the_image_of_the_box_faces(image):
    """Boundary vertices have max_i |rho_i - c_i| / h_i = 1 to the marching-cubes interpolation error."""
    for c in image.components:
        v = c.mesh[0]
        g = np.max(np.abs(leg_lengths(M, v) - CENTRE) / HALF, axis=1) - 1
        assert np.median(np.abs(g)) <= 2e-2


def test_singularity_conic_matches_det_a():
    rng = np.random.default_rng(0)
    for alpha in rng.uniform(-np.pi, np.pi, 5):
        c = singularity_conic(M, alpha)
        xy = rng.uniform(-40, 40, (50, 2))
        x, y = xy.T
        conic = c[0] * x * x + c[1] * x * y + c[2] * y * y + c[3] * x + c[4] * y + c[5]
        np.testing.assert_allclose(conic, det_a(M, np.column_stack([xy, np.full(50, alpha)])), rtol=1e-9, atol=1e-6)


@pytest.mark.slow
def test_workspace_cli(capsys, tmp_path):
    code = main(["workspace", *map(str, CENTRE), "--half-widths", *map(str, HALF), "--grid", "64", "--json", "--plot", str(tmp_path / "w.png")])
    data = json.loads(capsys.readouterr().out)
    assert code == 0 and len(data["components"]) == 2
    c = data["components"][0]
    assert {"aspect", "volume", "bbox", "regular_box", "regular_disc"} <= set(c)
    assert set(c["regular_disc"]) == {"center", "radius", "alpha_range"}
    assert (tmp_path / "w.png").stat().st_size > 10_000


@pytest.mark.parametrize("half", [(1.0, 0.0, 1.0), (1.0, float("nan"), 1.0)])
def test_bad_box_is_rejected(capsys, half):
    assert main(["workspace", "35", "25", "45", "--half-widths", *map(str, half)]) == 2
    assert "rprsym: error:" in capsys.readouterr().err


def test_a_box_with_singularities_is_not_merged_into_branches():
    m = Manipulator(10.0, 4.0, 8.0, 6.0, 5.0, 7.0)
    im = workspace_image(m, (9.0, 8.0, 7.5), (0.3, 0.3, 0.3), grid=48, samples=2000)
    assert im.box_status == "refuted"


def test_a_grid_too_coarse_for_the_image_is_an_error_not_a_traceback():
    """16 voxels per axis over the image of a 0.5-cube: no voxel centre falls in it (an argmin of an
    empty sequence, a traceback, before)."""
    with pytest.raises(InvalidBoxError, match="finer grid"):
        workspace_image(PAPER_ROBOT, (20, 20, 20), (0.5, 0.5, 0.5), grid=16)
