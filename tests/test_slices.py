"""Slices: vertices on the curve, traced points are DK double roots, completeness against brute force,
cusps are DK triple roots, mode regions; and the surface mesh."""

import dataclasses
import json

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial import cKDTree

from rprsym import Manipulator, Robot, det_a, direct_kinematics, direct_kinematics_batch, leg_lengths
from rprsym.cli.main import main
from rprsym.core.angles import wrap
from rprsym.core.errors import InvalidOutputError, InvalidSliceError, InvalidSurfaceError
from rprsym.kinematics import trigpoly
from rprsym.singular import completeness, surface, tracer
from rprsym.singular.regions import mode_regions
from rprsym.singular.sampling import grid_sample
from rprsym.singular.tracer import slice_residuals, trace_slice

from conftest import PAPER_ROBOT, any_proportions, scaled


@pytest.fixture(scope="module")
def paper_slice():
    return trace_slice(Manipulator.paper(), 17.0)


def densified(s, step=2e-3):
    out = []
    for b in s.branches:
        p = np.vstack([b.points, b.points[:1]])
        for a, c in zip(p[:-1], p[1:]):
            k = max(1, int(np.hypot(*(c - a)) / step))
            out.append(a + np.linspace(0, 1, k, endpoint=False)[:, None] * (c - a))
    return np.concatenate(out)


def assert_complete(m, rho1, s):
    """Every brute-force singular point within 5e-4 L of a traced branch; no traced vertex far from one.

    The brute-force points are 2 pi / 1200 apart in (theta1, alpha), their sign changes linearly
    interpolated: up to ~0.015 L apart in (rho2, rho3), so 'far' is 0.025 L (L the robot's length
    scale: 0.0104 and 0.52 for the paper's robot).
    """
    L = Robot(m).length_scale
    brute = grid_sample(m, rho1)
    assert len(brute) > 0 and s.branches
    assert cKDTree(densified(s)).query(brute)[0].max() <= 5e-4 * L
    assert cKDTree(brute).query(s.points)[0].max() <= 0.025 * L
    # and every vertex is on S = 0 (the tracer's own check, on random robots too)
    assert slice_residuals(s).max() <= tracer.RESIDUAL_RTOL


def test_every_vertex_is_on_the_curve(paper_slice):
    assert slice_residuals(paper_slice).max() <= tracer.RESIDUAL_RTOL


def test_chords_are_within_tolerance(paper_slice):
    """Midpoints of every chord, projected onto the curve, lie within CHORD_RTOL x L of the chord."""
    robot = Robot(paper_slice.manipulator)
    for b in paper_slice.branches:
        c = b.configs
        nxt = np.roll(c, -1, axis=0)
        mid = c + wrap(nxt - c) / 2
        mt, ma = robot.project(paper_slice.rho1, mid[:, 0], mid[:, 1])
        r = robot.kernels.slice_leg_lengths(paper_slice.rho1, mt, ma)
        p, q = b.points, np.roll(b.points, -1, axis=0)
        chord = q - p
        t = np.clip(np.sum((r - p) * chord, axis=1) / np.maximum(np.sum(chord**2, axis=1), 1e-300), 0, 1)
        assert np.max(np.hypot(*(r - p - t[:, None] * chord).T)) <= tracer.CHORD_RTOL * robot.length_scale * 1.01


def test_traced_points_are_dk_double_roots(paper_slice):
    """At a traced joint vector two assembly modes coalesce: P and P' vanish at the pose's alpha."""
    m = paper_slice.manipulator
    b = paper_slice.branches[0]
    pick = np.linspace(0, len(b.points) - 1, 60).astype(int)
    pick = pick[np.min(b.points[pick], axis=1) > 0.5]  # away from rho_i = 0, where the DK degenerates
    rho = np.column_stack([np.full(len(pick), paper_slice.rho1), b.points[pick]])
    coeffs = Robot(m).dk_coefficients(rho)
    alpha = wrap(b.configs[pick, 1])
    scale = trigpoly.coefficient_scale(coeffs)
    assert np.max(np.abs(trigpoly.evaluate(coeffs, alpha)) / scale) <= 1e-10
    assert np.max(np.abs(trigpoly.evaluate(coeffs, alpha, 1)) / scale) <= 1e-8
    # and the DK itself finds that pose
    batch = direct_kinematics_batch(m, rho)
    for i in range(len(rho)):
        found = batch.poses[i, : batch.count[i], 2]
        assert np.min(np.abs(wrap(found - alpha[i]))) <= 1e-5


def test_paper_slice_is_complete(paper_slice):
    assert_complete(Manipulator.paper(), 17.0, paper_slice)


@pytest.mark.slow
@settings(max_examples=12)
@given(any_proportions(), st.floats(0.05, 1.5))
def test_random_slices_are_complete(m, fraction):
    rho1 = fraction * m.scale
    assert_complete(m, rho1, trace_slice(m, rho1))


@settings(max_examples=6, deadline=None)
@given(any_proportions(), st.floats(0.1, 1.5), st.sampled_from([1e-3, 1.0, 1e3]))
def test_trace_branches_are_the_sweeps_branches(m, fraction, unit):
    """trace_branches (the index's and the sampled surface's tracing, without cusps) gives the
    unproved sweep's branches to the bit, whether it runs first or after trace_slice(prove=False)."""
    m = scaled(m, unit)
    rho1 = fraction * m.scale
    first = tracer.trace_branches(Robot(m), rho1)
    robot = Robot(m)
    swept = trace_slice(robot, rho1, prove=False)
    assert len(first) == len(swept.branches)
    for a, b in zip(first, swept.branches):
        assert np.array_equal(a.configs, b.configs) and np.array_equal(a.points, b.points)
    assert tracer.trace_branches(robot, rho1) is swept.branches  # the kept slice's, not traced again
    assert not first or not first[0].configs.flags.writeable


def test_a_platform_much_larger_than_the_base():
    """Once a known limitation (the sweep returned 3 small pieces of a curve spanning rho2 in [31, 46],
    rho3 in [7, 69]): the completeness proof names the theta1 ranges the sweep missed, the tracer traces
    them again, and the slice is proved complete and matches the brute-force sample."""
    m = Manipulator(a2x=3.0, a3x=0.0, a3y=5.0, d1=4.5, d2=22.079191886210946, d3=26.0, name="large platform")
    rho1 = 1.46875 * m.scale
    s = trace_slice(m, rho1)
    assert s.status == "complete"
    assert_complete(m, rho1, s)


def test_paper_slice_is_proved_complete(paper_slice):
    proof = paper_slice.completeness
    assert proof.status == "complete" and not proof.missed and proof.undecided_area == 0
    assert {c.reason for c in proof.cells} == {"excluded", "strand"}
    # the tree's tokens: one per node, its leaves in the order of the cells
    assert [t for t in proof.tree if t in "ESU"] == [{"excluded": "E", "strand": "S"}[c.reason] for c in proof.cells]
    assert proof.tree.count("T") + proof.tree.count("A") == len(proof.cells) - 1


def test_a_slice_missing_a_piece_is_not_proved(paper_slice):
    """Tampering: the proof of a slice with a fifth of a branch cut out (its chord jumps across the
    gap) or with a branch left out must fail and name where."""
    b = paper_slice.branches[0]
    n = len(b.configs)
    for start in (0, n // 3, 2 * n // 3):
        keep = np.r_[0:start, start + n // 5:n]
        cut = dataclasses.replace(b, configs=b.configs[keep], points=b.points[keep])
        tampered = dataclasses.replace(paper_slice, branches=(cut, *paper_slice.branches[1:]))
        proof = completeness.prove(Robot(paper_slice.manipulator), tampered)
        assert proof.status == "undecided" and proof.missed
    proof = completeness.prove(Robot(paper_slice.manipulator), dataclasses.replace(paper_slice, branches=paper_slice.branches[1:]))
    assert proof.status == "undecided"


def test_a_branch_moved_off_the_curve_is_not_proved(paper_slice):
    """Tampering: a branch shifted by 0.3 rad in alpha (its vertices and chords no longer meet the arcs;
    a small shift is repaired, not rejected: the prover inserts the zeros it finds where a chord
    crosses a strand cell)."""
    b = paper_slice.branches[0]
    moved = dataclasses.replace(b, configs=b.configs + [0.0, 0.3])
    tampered = dataclasses.replace(paper_slice, branches=(moved, *paper_slice.branches[1:]))
    proof = completeness.prove(Robot(paper_slice.manipulator), tampered)
    assert proof.status == "undecided" and proof.missed


def test_cusps_are_triple_roots(paper_slice):
    assert len(paper_slice.cusps) >= 4
    for c in paper_slice.cusps:
        assert max(c.triple_root) <= 1e-10
        # a cusp is on the curve and the DK at its joint vector has the pose with alpha
        assert c.rho[0] == paper_slice.rho1
        np.testing.assert_allclose(leg_lengths(paper_slice.manipulator, c.pose), c.rho, rtol=1e-9)


def test_cusp_detector_rejects_an_ordinary_point(paper_slice):
    """At a generic traced vertex P'' is far from zero: the triple-root check can fail."""
    m = paper_slice.manipulator
    b = paper_slice.branches[0]
    i = len(b.points) // 3
    rho = np.array([paper_slice.rho1, *b.points[i]])
    coeffs = Robot(m).dk_coefficients(rho)
    assert abs(trigpoly.evaluate(coeffs, b.configs[i, 1], 2)) / trigpoly.coefficient_scale(coeffs) > 1e-6


def test_regions_have_even_mode_counts_and_include_six(paper_slice):
    r = mode_regions(paper_slice)
    counts = {x.modes for x in r.regions}
    assert counts <= {0, 2, 4, 6} and {0, 2, 4, 6} <= counts
    # a region's point has that many modes, by the DK directly, and the count is proved there
    for x in r.regions:
        q = [paper_slice.rho1, *x.point]
        assert len(direct_kinematics(paper_slice.manipulator, q)) == x.modes and x.proved


def test_tracer_benchmark_geometry_has_turning_points(paper_slice):
    assert len(paper_slice.turning_points) >= 1
    robot = Robot(paper_slice.manipulator)
    rho1, (t, a) = paper_slice.rho1, paper_slice.turning_points.T
    s = robot.kernels.slice_function(rho1, t, a)
    sa = robot.kernels.slice_function_gradient(rho1, t, a)[:, 2]
    scale = robot.slice_scale(rho1)
    assert np.max(np.abs(s)) / scale <= 1e-10 and np.max(np.abs(sa)) / scale <= 1e-8


@pytest.mark.parametrize("trace", [trace_slice, tracer.trace_branches])
@pytest.mark.parametrize("rho1", [0.0, -3.0, float("nan"), float("inf"), "17", 1e9])
def test_bad_rho1_is_rejected(trace, rho1):
    with pytest.raises(InvalidSliceError, match="rho1"):
        trace(Manipulator.paper(), rho1)


@pytest.mark.slow
def test_surface_mesh_vertices_are_on_the_surface(tmp_path):
    m = Manipulator.paper()
    surf = surface.build_surface(m, (0.0, 50.0), slices=5, levels=40, grid=96, progress=False)
    assert len(surf.faces) > 1000
    assert surface.surface_residuals(surf).max() <= tracer.RESIDUAL_RTOL
    # mesh vertices are singular joint vectors: det A = 0 at their configuration
    r, t, a = surf.configs[::97].T
    pose = np.column_stack([r * np.cos(t), r * np.sin(t), a])
    det = det_a(m, pose)
    rho = leg_lengths(m, pose)
    assert np.max(np.abs(det) / (8 * rho.prod(axis=1) * m.scale)) <= 1e-9
    for suffix in (".ply", ".stl", ".obj"):
        path = surf.save_mesh(tmp_path / f"s{suffix}")
        assert path.stat().st_size > 1000
    import trimesh

    back = trimesh.load(tmp_path / "s.ply", process=False)
    assert len(back.faces) == len(surf.faces)
    npz = np.load(surf.save_points(tmp_path / "p.npz"))
    assert npz["points"].shape[1] == 3 and len(npz["rho1"]) == 5


@pytest.mark.parametrize(
    "kwargs, message",
    [({"rho1_range": (10.0, 5.0)}, "non-empty"), ({"rho1_range": (3.0, 3.0)}, "non-empty"), ({"slices": 0}, "must be >= 1")],
)
def test_bad_surface_requests_are_rejected(kwargs, message):
    with pytest.raises(InvalidSurfaceError, match=message):
        surface.build_surface(Manipulator.paper(), **{"progress": False, **kwargs})


def test_unknown_mesh_suffix_is_rejected():
    with pytest.raises(InvalidOutputError, match=r"unknown format '\.dxf' for surface\.dxf: use \.obj, \.ply, \.stl"):
        surface.mesh_path("surface.dxf")


def test_slice_cli_json_and_plot(capsys, tmp_path):
    code = main(["slice", "17", "--json", "--plot", str(tmp_path / "f3.png")])
    data = json.loads(capsys.readouterr().out)
    assert code == 0 and data["rho1"] == 17.0
    assert len(data["cusps"]) >= 4 and all(len(p) == 2 for p in data["cusps"])
    assert all(len(v) == 2 for b in data["branches"] for v in b)
    assert {"modes", "area", "point", "clearance", "proved", "bounded"} == set(data["regions"][0])
    lo2, hi2, lo3, hi3 = data["frame"]
    assert sum(r["area"] for r in data["regions"]) == pytest.approx((hi2 - lo2) * (hi3 - lo3), rel=1e-12)
    assert (tmp_path / "f3.png").stat().st_size > 10_000


def test_the_deprecated_grid_option_is_accepted_and_said_so(capsys):
    assert main(["slice", "17", "--grid", "60"]) == 0
    assert "--grid is deprecated and ignored" in capsys.readouterr().err


@pytest.mark.parametrize(
    "argv, message",
    [
        (["slice", "0"], "rho1 = 0.0 must be finite and > 0"),
        (["slice", "17", "--plot", "x.jpg"], "unknown format '.jpg' for x.jpg"),
        (["surface", "--rho1-min", "9", "--rho1-max", "2"], "non-empty"),
        (["surface", "--slices", "0"], "must be >= 1"),
        (["surface", "--mesh", "out.dxf"], "unknown format '.dxf' for out.dxf"),
    ],
)
def test_slice_and_surface_cli_errors(capsys, argv, message):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and message in err


@settings(max_examples=30, deadline=None)
@given(rho1=st.floats(2.0, 60.0), seed=st.integers(0, 2**16))
def test_root_counts_are_the_number_of_roots(rho1, seed):
    from rprsym.singular.function import SliceFunction

    f = SliceFunction(PAPER_ROBOT, rho1)
    theta = np.random.default_rng(seed).uniform(-np.pi, np.pi, 64)
    assert f.root_counts(theta).tolist() == [len(r) for r in f.roots(theta)]
