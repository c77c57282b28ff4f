"""Benchmarks: ratios measured in one run, on this machine, against baselines timed alongside.

1. Kernel: det(A) in pose coordinates on 1e6 poses, three ways: the generated NumPy
   kernel (CSE), a naive sympy.lambdify of the expanded determinant without CSE, and
   a compiled loop (numba) of the same CSE'd expression.
2. Direct kinematics: joint vectors per second over 1e5 random reachable joint
   vectors (IK of random poses), against numpy.roots on the classical tan(alpha/2)
   sextic, one joint vector at a time (the textbook approach); with numba installed, the
   compiled back-end (backend="numba") on the same batch, as a ratio to the NumPy one.

3. Slice tracer (rho1 = 17, paper robot) against brute-force sampling of S on a
   (theta1, alpha) grid with linear interpolation of sign changes.  Accuracy is the
   largest distance from the curve (the tracer's densified polyline) to the nearest
   point of the brute-force set; the brute-force time at the tracer's accuracy
   (CHORD_TOLERANCE) is extrapolated from the measured grid (time ~ n^2, distance ~ 1/n).
4. Surface: 500 traced slices over (0, 50], and the 500-level marching-cubes mesh.
5. Distance: exact (certified) vs the paper's sampled Eq. (7) on the same centers,
   and the certification time of a ~7-unit cube with a margin of 0.1%.
6. Sweep: how its cost grows: 1, 2 and 4 geometries on Dask with 1 and 2 local workers (and 4 on 2 processes).
7. Optimum: the surface index's build, the exact distance seeded from it (median, cold and
   warm, certified or not), the max-min ascent, and the certified largest cube over the
   default joint range at three tolerances (how the cost grows as the tolerance shrinks).
9. Tracking: the certified tracker (Krawczyk steps in ball arithmetic) along a loop around a
   cusp of the slice rho1 = 17, against the uncertified nearest-root continuation of the direct
   kinematics on the same path (its default spacing, L/500), both timed in this run: joint-space
   path length per second and steps per second; and the mode-change planner (one pair, and every
   pair of the 6-mode joint vector).
11. Modes: a mode change on a robot in mm that nobody tuned for (against the certified tracking of the path it
   finds) and the mode graph of the paper's 6-mode joint vector (every pair answered).
10. Tolerance: a certificate free for every robot built within +-delta (rprsym.distance.robust) against
   the nominal certificate of the same box (Example 1's cube, h = 6.8), and the robust distance against
   the exact one at (20, 20, 20), both timed in this run (delta = 1e-4 L and 1e-3 L).
8. Scales: the paper's robot given in three units (every length x 1e-3, 1, 1e3): the same
   slice, distances, certificate and cube cost the same at every scale (ratios to x 1), and
   give the same results up to the factor.

12. Intervals: the free-box certificate's tests on the same sub-boxes in balls and in intervals on
   float arrays (time per sub-box, verdicts that agree), whole certificates both ways, and a proof's
   search in balls against its batches in intervals with each leaf confirmed in balls.
13. Contacts: the local contacts from the surface index's seeds by Newton on the KKT system (compiled,
   SLSQP where it falls back) against SLSQP alone, on the same seeds (time per seed, how many Newton
   solved, the same contacts), and the warm uncertified exact distance both ways.

Every timing starts from a new Robot (cold caches) unless it says "warm".

Run: ``python benchmarks/run.py [--json] [--only NAME ...]`` (needs the bench extra:
pip install -e '.[bench]').
"""

import argparse
import json
import os
import pathlib
import platform
import sys
import time

import numpy as np
import sympy as sp

ROOT = pathlib.Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "derivations"))

import _model  # noqa: E402
import velocity_model  # noqa: E402

from rprsym import Manipulator, Robot, direct_kinematics_batch, kernels, leg_lengths  # noqa: E402
from rprsym.core.evaluate import evaluate  # noqa: E402
from rprsym.kinematics import compiled as kinematics_compiled  # noqa: E402
from rprsym.kinematics import trigpoly  # noqa: E402


def best_of(f, repeat=5):
    """Best wall time of `repeat` calls (s): the least disturbed by the other load on the machine."""
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        f()
        times.append(time.perf_counter() - t)
    return min(times)


def kernel_benchmark(n=1_000_000):
    import numba

    m = Manipulator.paper()
    g = m.kernel_geometry
    rng = np.random.default_rng(0)
    x, y, a = rng.uniform(-20, 30, n), rng.uniform(-20, 30, n), rng.uniform(-np.pi, np.pi, n)
    args = (_model.x, _model.y, _model.alpha) + _model.GEOMETRY
    F = velocity_model.constraints()
    det_expanded = sp.expand(F.jacobian([_model.alpha, _model.x, _model.y]).det(method="berkowitz"))
    naive = sp.lambdify(args, det_expanded, "numpy", cse=False)
    det_compact = -8 * _model.eq4(*zip(*[(u[0], u[1]) for u in _model.leg_vectors(_model.x, _model.y, _model.alpha)]))
    scalar = numba.njit(sp.lambdify(args, det_compact, "math", cse=True))

    @numba.njit
    def loop(x, y, a, a2x, a3x, a3y, d1, b3x, b3y):
        out = np.empty(x.shape[0])
        for i in range(x.shape[0]):
            out[i] = scalar(x[i], y[i], a[i], a2x, a3x, a3y, d1, b3x, b3y)
        return out

    ref = kernels.det_a(x, y, a, **g)
    for f in (naive, loop):  # also compiles numba
        np.testing.assert_allclose(f(x, y, a, *g.values()), ref, rtol=1e-9, atol=1e-9 * np.abs(ref).max())
    bound = Robot(m).kernels.det_a
    t_whole = best_of(lambda: kernels.det_a(x, y, a, **g))
    t_block = best_of(lambda: evaluate(bound, x, y, a, threads=1))
    t_threads = best_of(lambda: evaluate(bound, x, y, a))
    t_naive = best_of(lambda: naive(x, y, a, *g.values()))
    t_loop = best_of(lambda: loop(x, y, a, *g.values()))
    return {
        "points": n,
        "naive_ops": int(sp.count_ops(det_expanded)),
        "generated_whole_array_s": t_whole,
        "generated_blocked_1_thread_s": t_block,
        "generated_blocked_threads_s": t_threads,
        "naive_lambdify_s": t_naive,
        "numba_loop_1_thread_s": t_loop,
        "naive_over_generated_blocked": t_naive / t_block,
        "generated_whole_over_numba": t_whole / t_loop,
        "generated_blocked_1_thread_over_numba": t_block / t_loop,
        "generated_blocked_threads_over_numba": t_threads / t_loop,
    }


def dk_benchmark(n=100_000, n_baseline=2_000):
    m = Manipulator.paper()
    rng = np.random.default_rng(1)
    poses = np.column_stack([rng.uniform(-20, 30, n), rng.uniform(-20, 30, n), rng.uniform(-np.pi, np.pi, n)])
    rho = leg_lengths(m, poses)
    direct_kinematics_batch(m, rho[:1000])  # warm-up
    t_batch = best_of(lambda: direct_kinematics_batch(m, rho), repeat=3)
    t_serial = best_of(lambda: direct_kinematics_batch(m, rho, threads=1), repeat=3)

    def baseline():
        # roots of the tan(alpha/2) sextic, then B1 = (X/D, Y/D): no polish, no alpha = pi handling
        coeffs = Robot(m).dk_coefficients(rho[:n_baseline])
        for c in trigpoly.half_angle_polynomial(coeffs):
            t = np.roots(c[::-1])
            t[np.abs(t.imag) < 1e-9 * (1 + abs(t))].real

    t_base = best_of(baseline, repeat=3) * n / n_baseline
    compiled = {}
    if kinematics_compiled.available():  # the extra rprsym[fast]: the same modes, one compiled loop
        t0 = time.perf_counter()
        direct_kinematics_batch(m, rho[:10], backend="numba")  # compiles, or loads numba's cache
        compiled["numba_first_call_s"] = time.perf_counter() - t0
        t_numba = best_of(lambda: direct_kinematics_batch(m, rho, backend="numba"), repeat=3)
        t_numba_serial = best_of(lambda: direct_kinematics_batch(m, rho, threads=1, backend="numba"), repeat=3)
        compiled.update({
            "numba_joint_vectors_per_s": n / t_numba,
            "numba_joint_vectors_per_s_one_thread": n / t_numba_serial,
            "numba_over_numpy": t_batch / t_numba,
            "numba_over_numpy_one_thread": t_serial / t_numba_serial,
        })
        compiled.update({f"numba_per_s_batch_{k}": k / best_of(lambda k=k: direct_kinematics_batch(m, rho[:k], threads=1, backend="numba"), repeat=3)
                         for k in (10, 100, 1_000)})
    # how the cost grows with the batch: joint vectors per second at each size, one thread and all
    growth = {f"per_s_batch_{k}": k / best_of(lambda k=k: direct_kinematics_batch(m, rho[:k], threads=1), repeat=3)
              for k in (10, 100, 1_000, 10_000, n)}
    return {
        "joint_vectors": n,
        "batch_s": t_batch,
        "joint_vectors_per_s": n / t_batch,
        "joint_vectors_per_s_one_thread": n / t_serial,
        "numpy_roots_loop_per_s": n / t_base,
        "speedup_over_numpy_roots": t_base / t_batch,
        **growth,
        **compiled,
    }


def slice_benchmark(n_grid=1200):
    from scipy.spatial import cKDTree

    from rprsym.singular import tracer
    from rprsym.singular.sampling import grid_sample
    from rprsym.singular.tracer import trace_slice

    m = Manipulator.paper()
    traced = trace_slice(m, 17.0)
    t_trace = best_of(lambda: trace_slice(Robot(m), 17.0), repeat=10)

    def brute():
        return grid_sample(m, 17.0, n_grid)

    t_brute = best_of(brute, repeat=3)
    curve = []
    for b in traced.branches:
        p = np.vstack([b.points, b.points[:1]])
        for a, c in zip(p[:-1], p[1:]):
            k = max(1, int(np.hypot(*(c - a)) / 1e-3))
            curve.append(a + np.linspace(0, 1, k, endpoint=False)[:, None] * (c - a))
    brute_error = float(cKDTree(brute()).query(np.concatenate(curve))[0].max())
    # the index's tracing: the unproved sweep with its cusps, against trace_branches (none), same levels
    levels = [float(r) for r in np.linspace(8.0, 30.0, 32)]
    t_swept = best_of(lambda: [trace_slice(Robot(m), r, prove=False) for r in levels], repeat=3)
    t_branches = best_of(lambda: [tracer.trace_branches(Robot(m), r) for r in levels], repeat=3)
    tolerance = tracer.CHORD_RTOL * Robot(m).length_scale
    scale = brute_error / tolerance
    return {
        "trace_s": t_trace,
        "trace_vertices": int(len(traced.points)),
        "brute_grid": n_grid,
        "brute_s": t_brute,
        "brute_distance_to_curve": brute_error,
        "tracer_distance_bound": tolerance,
        "brute_s_at_tracer_accuracy": t_brute * scale**2,
        "speedup_at_equal_accuracy": t_brute * scale**2 / t_trace,
        "unproved_sweep_per_slice_s": t_swept / len(levels),
        "branches_only_per_slice_s": t_branches / len(levels),
        "branches_only_over_sweep": t_branches / t_swept,
    }


def surface_benchmark(n=500):
    from rprsym.singular import surface
    from rprsym.singular.tracer import trace_slice

    m = Manipulator.paper()
    levels = surface.slice_levels((0.0, 50.0), n)
    t0 = time.perf_counter()
    robot = Robot(m)
    for r in levels:
        trace_slice(robot, r)
    t_slices = time.perf_counter() - t0
    t_parallel = best_of(lambda: surface.trace_levels(Robot(m), levels, workers=2), repeat=1)
    t_mesh = best_of(lambda: surface.mesh_surface(m, (0.0, 50.0), levels=n), repeat=1)
    return {"slices": n, "traced_slices_s": t_slices, "per_slice_s": t_slices / n, "traced_slices_2_processes_s": t_parallel,
            "mesh_levels": n, "mesh_s": t_mesh}


def distance_benchmark():
    """Exact distance vs the paper-style sampled distance on the same centers.

    The sampled distance is an upper bound whose error shrinks with the resolution;
    at each resolution its error against the certified exact value is reported, and
    the time the sampled method would need for the exact method's accuracy
    (CERTIFY_GAP x L) is extrapolated from the finest resolution measured (error ~ h,
    time ~ 1/h^2: slices and points per slice both scale with 1/h).  Every timing is cold
    (a new Robot); "warm" repeats on the robot that has its slices cached.
    """
    from rprsym.distance import exact
    from rprsym.distance.certificates import certify_box
    from rprsym.distance.exact import exact_distance
    from rprsym.distance.sampled import sampled_distance

    m = Manipulator.paper()
    centers = [(35.0, 25.0, 45.0), (30.0, 50.0, 35.0), (41.8457, 25.0, 44.3438)]
    out = {}
    for c in centers:
        t_exact = best_of(lambda: exact_distance(Robot(m), c), repeat=1)
        t_local = best_of(lambda: exact_distance(Robot(m), c, certify=False), repeat=1)
        warm = Robot(m)
        d = exact_distance(warm, c)
        t_warm = best_of(lambda: exact_distance(warm, c, certify=False), repeat=3)
        row = {"exact": d.distance, "exact_certified_s": t_exact, "exact_uncertified_s": t_local, "exact_uncertified_warm_s": t_warm}
        for h in (1.0, 0.25, 0.1):
            t = best_of(lambda: sampled_distance(Robot(m), c, resolution=h), repeat=1)
            err = sampled_distance(warm, c, resolution=h).distance - d.distance
            row[f"sampled_{h}_s"] = t
            row[f"sampled_{h}_error"] = err
        row["sampled_s_at_exact_accuracy"] = row["sampled_0.1_s"] * (row["sampled_0.1_error"] / (exact.CERTIFY_GAP * m.scale)) ** 2
        row["speedup_at_equal_accuracy"] = row["sampled_s_at_exact_accuracy"] / t_exact
        t_cert = best_of(lambda: certify_box(Robot(m), c, [d.distance * (1 - 1e-3)] * 3), repeat=1)
        row["certify_0.1%_margin_s"] = t_cert
        out[str(c)] = row
    return out


def sweep_benchmark():
    """How a design sweep's cost grows: 1, 2 and 4 geometries (d1 in 15..19) on Dask with 1 and 2
    local workers, and the 4 on 2 local processes; every row the same on every back-end."""
    from rprsym.design.sweep import sweep

    d1 = list(np.linspace(15.0, 19.0, 4))
    out, tables = {}, {}
    for workers in (1, 2):
        for n in (1, 2, 4):
            t0 = time.perf_counter()
            rows = sweep({"d1": d1[:n]}, backend="dask", workers=workers, progress=False)
            out[f"dask_{workers}_workers_{n}_geometries_s"] = time.perf_counter() - t0
            tables[(workers, n)] = [{k: v for k, v in r.items() if k != "seconds"} for r in rows]
    t0 = time.perf_counter()
    rows = sweep({"d1": d1}, backend="processes", workers=2, progress=False)
    out["processes_2_workers_4_geometries_s"] = time.perf_counter() - t0
    tables["processes"] = [{k: v for k, v in r.items() if k != "seconds"} for r in rows]
    per = [float(r["seconds"]) for r in rows]
    out.update(per_geometry_s_min=min(per), per_geometry_s_max=max(per),
               speedup_2_workers_4_geometries=out["dask_1_workers_4_geometries_s"] / out["dask_2_workers_4_geometries_s"],
               same_rows_every_backend=all(t == tables[(1, 4)][: len(t)] for t in tables.values()))
    return out


def optimum_benchmark():
    from rprsym.cubes import ascent, optimum
    from rprsym.distance import index
    from rprsym.distance.exact import exact_distance

    m = Manipulator.paper()
    L = m.scale
    out = {}
    robot = Robot(m)
    t0 = time.perf_counter()
    points = index.build(robot, (0.0, 3.5 * L), workers=2)
    out["index_build_2_processes_s"] = time.perf_counter() - t0
    out["index_points"] = points
    rng = np.random.default_rng(0)
    centers = [np.array(c) for c in [(35, 25, 45), (30, 50, 35)]] + list(rng.uniform(15, 45, (30, 3)))
    times = []
    for c in centers:
        t0 = time.perf_counter()
        exact_distance(robot, c, certify=False)
        times.append(time.perf_counter() - t0)
    out["exact_uncertified_median_ms"] = 1e3 * float(np.median(times))
    times = []
    for c in centers[:12]:
        t0 = time.perf_counter()
        exact_distance(robot, c)
        times.append(time.perf_counter() - t0)
    out["exact_certified_median_s"] = float(np.median(times))
    t0 = time.perf_counter()
    exact_distance(Robot(m), centers[0], certify=False)
    out["exact_uncertified_cold_s (builds its tiles)"] = time.perf_counter() - t0
    for name, q0 in (("ex1", (35, 25, 45)), ("ex2", (30, 50, 35))):
        t0 = time.perf_counter()
        a = ascent.ascend(robot, q0, certify=False)
        out[f"ascent_{name}_s"] = time.perf_counter() - t0
        out[f"ascent_{name}_iterations"] = a.iterations
    for fraction in (1e-4, 5e-5, 2.5e-5):
        t0 = time.perf_counter()
        o = optimum.largest_cube(robot, (35, 25, 45), tolerance=fraction * L)
        out[f"largest_cube_tol_{fraction:g}L_s"] = time.perf_counter() - t0
        out[f"largest_cube_tol_{fraction:g}L_boxes"] = o.center_boxes
        out[f"largest_cube_tol_{fraction:g}L_gap"] = o.gap
    return out


def scales_benchmark():
    """The paper's robot in three units: costs as ratios to the robot in its own unit, and the
    largest relative difference of the results divided by the scale."""
    from rprsym.cubes import boxes
    from rprsym.distance.certificates import certify_box
    from rprsym.distance.exact import exact_distance
    from rprsym.distance.sampled import sampled_distance
    from rprsym.model.geometry import LENGTH_FIELDS
    from rprsym.singular.tracer import trace_slice

    paper = Manipulator.paper()
    q0, cube = np.array([30.0, 50.0, 35.0]), (np.array([38.125, 50.0, 33.0]), 5.694)

    def run(k):
        m = Manipulator(**{f: getattr(paper, f) * k for f in LENGTH_FIELDS})
        times, values = {}, {}
        t = time.perf_counter()
        values["slice points"] = trace_slice(Robot(m), 17.0 * k).points / k
        times["slice"] = time.perf_counter() - t
        t = time.perf_counter()
        values["sampled distance"] = sampled_distance(Robot(m), k * q0).distance / k
        times["sampled distance"] = time.perf_counter() - t
        t = time.perf_counter()
        values["exact distance"] = exact_distance(Robot(m), k * q0).distance / k
        times["exact distance (certified)"] = time.perf_counter() - t
        t = time.perf_counter()
        c = certify_box(Robot(m), k * cube[0], [k * cube[1]] * 3)
        values["certificate witness"] = np.array(c.witness) / k
        times["certificate"] = time.perf_counter() - t
        t = time.perf_counter()
        b = boxes.optimize_cube(Robot(m), k * q0, step=k, final_step=k * 1e-2)
        values["cube center"] = np.array(b.center) / k
        times["Hooke-Jeeves cube"] = time.perf_counter() - t
        return times, values

    base_times, base_values = run(1.0)
    out = {"x1 seconds": base_times}
    for k in (1e-3, 1e3):
        times, values = run(k)
        out[f"x{k:g} cost ratio"] = {name: times[name] / base_times[name] for name in times}
        # relative to the value, or to L for the slice's vertices (some have a leg length near 0)
        unit = {name: np.abs(base_values[name]) for name in values}
        unit["slice points"] = np.full_like(unit["slice points"], paper.scale)
        out[f"x{k:g} max relative difference"] = {name: float(np.max(np.abs(values[name] - base_values[name]) / unit[name]))
                                                  for name in values}
    return out


def reproduce_benchmark():
    """`rprsym reproduce` (without LaTeX) on one worker process vs all cores, and its stages."""
    import tempfile

    from rprsym.report import reproduce

    out = {}
    for workers in (1, None):
        with tempfile.TemporaryDirectory() as tmp:
            t = reproduce(out=tmp, workers=workers, progress=False, pdf=False).timings
        out["1_worker" if workers == 1 else "all_cores"] = {k: t[k] for k in ("total", "compute", "figures", "write")}
    out["speedup_all_cores"] = out["1_worker"]["total"] / out["all_cores"]["total"]
    return out


def tracking_benchmark():
    """Certified tracking vs the uncertified continuation on one loop; the planner's time."""
    from rprsym.motion import continuation, mode_change, tracking

    robot = Robot.paper()
    q = np.array([17.0, 16.2, 16.6])
    loop = mode_change.circle(17.0, (15.96297361832481, 26.596306885952036), q, 1.0, -1)
    length = float(np.linalg.norm(np.diff(loop, axis=0), axis=1).sum())
    t = time.perf_counter()
    motion = tracking.track(robot, loop, start_mode=2)
    certified = time.perf_counter() - t
    t = time.perf_counter()
    follow = continuation.follow(robot, loop, motion.samples[0].pose)
    fine = time.perf_counter() - t
    assert motion.end_mode == follow.end_mode
    t = time.perf_counter()
    mode_change.mode_change(Robot.paper(), q, 2, 3)
    one = time.perf_counter() - t
    t = time.perf_counter()
    pairs = mode_change.connections(Robot.paper(), q)
    every = time.perf_counter() - t
    return {
        "path_length": length, "certified_steps": motion.steps, "rejected_steps": motion.rejected,
        "certified_seconds": certified, "certified_length_per_second": length / certified,
        "certified_steps_per_second": (motion.steps + motion.rejected) / certified,
        "continuation_samples": len(follow.s), "continuation_seconds": fine,
        "continuation_length_per_second": length / fine, "certified_over_continuation_time": certified / fine,
        "plan_one_pair_seconds": one, "plan_all_15_pairs_seconds": every, "pairs_found": sum(p.status == "found" for p in pairs),
    }


def modes_benchmark():
    """Mode changes on a robot nobody tuned for (the issue-33 robot in mm, where the cusp loops do not
    reach) and the mode graph of the paper's 6-mode joint vector, against the certified tracking of one
    of the changes found alone (the certificate's share of the planner's time)."""
    from rprsym.motion import mode_change, tracking
    from rprsym.motion.graph import mode_graph

    mm = Manipulator(a2x=400, a3x=150, a3y=300, d1=100, d2=120, d3=90, unit="mm")
    rho = (250, 406.312345, 131.873129)
    t = time.perf_counter()
    change = mode_change.mode_change(Robot(mm), rho, 1, 3)
    one = time.perf_counter() - t
    t = time.perf_counter()
    tracking.track(Robot(mm), change.waypoints, start_mode=1)
    tracked = time.perf_counter() - t
    t = time.perf_counter()
    graph = mode_graph(Robot.paper(), (17.0, 16.2, 16.6))
    six = time.perf_counter() - t
    return {"mm_robot_1_to_3_seconds": one, "mm_robot_strategy": change.strategy, "mm_robot_certified_tracking_seconds": tracked,
            "planner_over_tracking": one / tracked, "paper_mode_graph_seconds": six, "paper_mode_graph": graph.summary}


def tolerance_benchmark():
    from rprsym.cubes.optimum import largest_cube
    from rprsym.cubes.robust import robust_cube
    from rprsym.distance.certificates import certify_box
    from rprsym.distance.exact import exact_distance
    from rprsym.distance.robust import certify_robust, robust_distance
    from rprsym.model.tolerance import Tolerance

    robot = Robot(Manipulator.paper())
    L = robot.length_scale
    c, h, q = (41.6655, 24.8045, 44.1449), [6.8] * 3, (20.0, 20.0, 20.0)
    certify_box(robot, c, h)  # warm: the robot's balls
    nominal = best_of(lambda: certify_box(robot, c, h), repeat=3)
    exact = best_of(lambda: exact_distance(robot, q), repeat=3)
    out = {"nominal_certificate_s": nominal, "exact_distance_s": exact}
    for fraction in (1e-4, 1e-3):
        t = Tolerance.uniform(fraction * L)
        robust = best_of(lambda t=t: certify_robust(robot, c, h, t), repeat=3)
        out[f"robust_certificate_{fraction:g}L_s"] = robust
        out[f"robust_certificate_{fraction:g}L_ratio"] = robust / nominal
        t0 = time.perf_counter()
        d = robust_distance(robot, q, t)
        out[f"robust_distance_{fraction:g}L_s"] = time.perf_counter() - t0
        out[f"robust_distance_{fraction:g}L_ratio"] = out[f"robust_distance_{fraction:g}L_s"] / exact
        out[f"robust_distance_{fraction:g}L_bounds"] = f"[{d.lower:.6f}, {d.upper:.6f}] ({d.status})"
    # the largest cube over the default range: the drawing's branch and bound (its surface index warm)
    # against the robust one (both robots' branch and bounds, the witness robot's index cold, and the
    # robust distances at both best centers)
    largest_cube(robot)
    t0 = time.perf_counter()
    o = largest_cube(robot)
    out["largest_cube_s"] = time.perf_counter() - t0
    t0 = time.perf_counter()
    b = robust_cube(robot, None, Tolerance.uniform(1e-4 * L), "global")
    out["robust_largest_cube_1e-04L_s"] = time.perf_counter() - t0
    out["robust_largest_cube_1e-04L_ratio"] = out["robust_largest_cube_1e-04L_s"] / out["largest_cube_s"]
    out["largest_cube_bounds"] = f"[{o.lower_bound:.6f}, {o.upper_bound:.6f}] ({o.status})"
    out["robust_largest_cube_1e-04L_bounds"] = f"[{b.lower_bound:.6f}, {b.upper_bound:.6f}] ({b.status})"
    return out


def _verdict(legs, free, kkt):
    """A sub-box's verdict as the certificate takes it: 1 legs outside, 2 S without a zero, 3 KKT, 0 kept."""
    return np.where(legs, 1, np.where(free, 2, np.where(kkt, 3, 0)))


def intervals_benchmark(sizes=(128, 512, 2304)):
    """The free-box certificate's tests (legs outside, S without a zero, KKT aggregates) on the same
    sub-boxes in balls (arb, one at a time), in intervals on float arrays (NumPy, the batch at once)
    and in intervals compiled (numba, one sub-box at a time: rprsym.distance.compiled_subboxes): time
    per sub-box, the ratios, and how often the verdicts agree (balls against intervals: each is a
    proof, where they differ one enclosure was the tighter; NumPy against compiled: always); then
    whole certificates the three ways, in one run; then the kernels' interval widths against arb's."""
    import os

    from rprsym.distance import certificates as C
    from rprsym.distance import compiled_subboxes, subboxes
    from rprsym.distance.contacts import nearby_contacts

    robot = Robot(Manipulator.paper())
    c, h = np.array([41.665504, 24.804549, 44.144863]), np.full(3, 6.95)
    problem = subboxes.Subboxes(robot, c, h, None, nearby_contacts(robot, c))
    rng = np.random.default_rng(0)
    out = {}
    compiled_subboxes.prune(problem, np.array([c - h]), np.array([c + h]), np.array([c]))  # compile (or load) first
    for n in sizes:
        lo = np.column_stack([rng.uniform(c[0] - h[0], c[0] + h[0], n), rng.uniform(-np.pi, np.pi, n), rng.uniform(-np.pi, np.pi, n)])
        hi = lo + np.column_stack([rng.uniform(0, 0.05, n) * robot.length_scale, rng.uniform(0, 0.05, n), rng.uniform(0, 0.05, n)])
        mids = 0.5 * (lo + hi)
        verdicts, seconds = {}, {}
        os.environ["RPRSYM_INTERVALS"] = "numpy"
        for name, batch in (("balls", subboxes.balls), ("intervals", subboxes.intervals)):
            def run():
                X = [batch(lo[:, j], hi[:, j]) for j in range(3)]
                M = problem.points(X, mids)
                with np.errstate(invalid="ignore", over="ignore", divide="ignore"):
                    verdicts[name] = _verdict(problem.legs_outside(X, M), problem.singular_free(X, M), problem.aggregates.positive(X, M))
            seconds[name] = best_of(run, repeat=3)
        del os.environ["RPRSYM_INTERVALS"]

        def run():
            verdicts["compiled"] = compiled_subboxes.prune(problem, lo, hi, mids)
        seconds["compiled"] = best_of(run, repeat=3)
        for name in ("balls", "intervals", "compiled"):
            out[f"{n}_subboxes_{name}_us_each"] = 1e6 * seconds[name] / n
        out[f"{n}_subboxes_speedup_intervals_numpy_over_balls"] = seconds["balls"] / seconds["intervals"]
        out[f"{n}_subboxes_speedup_compiled_over_balls"] = seconds["balls"] / seconds["compiled"]
        out[f"{n}_subboxes_verdicts_agree_balls_vs_intervals"] = float(np.mean(verdicts["balls"] == verdicts["intervals"]))
        out[f"{n}_subboxes_verdicts_equal_numpy_vs_compiled"] = bool(np.array_equal(verdicts["intervals"], verdicts["compiled"]))
    for name, box in (("vertex contact, Example 1's cube", (c, h)), ("(20, 20, 20) +- 1.11 (d = 1.1126)", ((20.0, 20.0, 20.0), np.full(3, 1.11)))):
        hints = nearby_contacts(robot, box[0])
        for path, batch, env in (("balls", 10**9, "numpy"), ("intervals NumPy", C.INTERVAL_BATCH, "numpy"),
                                 ("intervals compiled", C.INTERVAL_BATCH, "")):
            os.environ["RPRSYM_INTERVALS"] = env
            t = best_of(lambda: C.certify_box(robot, *box, contacts=hints, interval_batch=batch), repeat=3)
            r = C.certify_box(robot, *box, contacts=hints, interval_batch=batch)
            out[f"certify {name}: {path} s"] = t
            out[f"certify {name}: {path} status, subboxes"] = [r.status, r.subboxes]
        del os.environ["RPRSYM_INTERVALS"]
    # a proof's search: in balls, or its batches in intervals with every leaf confirmed in balls (the
    # same proof where the verdicts agree), under a tolerance too; and the checker's cost of the proof
    from rprsym.model.tolerance import Tolerance
    from rprsym.proofs.checker import check_proof

    for name, box, options in (("Example 1's cube", (c, h), {}), ("(20, 20, 20) +- 1, every length +- 1e-3 L", ((20.0, 20.0, 20.0), np.ones(3)),
                                                                  {"tolerance": Tolerance.uniform(1e-3 * robot.length_scale)})):
        proofs = {}
        for path, batch in (("balls", 10**9), ("intervals, leaves confirmed in balls", C.INTERVAL_BATCH)):
            out[f"proof search {name}: {path} s"] = best_of(
                lambda: proofs.__setitem__(path, C.certify_box(robot, *box, proof=True, interval_batch=batch, **options)), repeat=3)
        out[f"proof search {name}: same cover both ways"] = proofs["balls"].proof == proofs["intervals, leaves confirmed in balls"].proof
        if not options:
            out[f"proof search {name}: rprsym check s"] = best_of(lambda: check_proof(proofs["balls"].proof), repeat=3)
    out["interval width / arb width, median over boxes (1e-3 L, 1e-2 rad)"] = _width_ratios(robot, rng)
    return out


def _width_ratios(robot, rng, n=200):
    """Per certificate kernel, the median over n random boxes of (interval width) / (arb ball width) of
    its outputs: above 1 where float intervals are the looser (their one-ulp widening and the hull of
    four products per multiplication), below where arb's radius propagation is."""
    from flint import arb

    from rprsym import kernels
    from rprsym.core.intervals import Interval
    from rprsym.model.balls import geometry_balls

    m = robot.manipulator
    balls = geometry_balls(m)
    geometry = {k: Interval.enclosing(v) for k, v in balls.items()}
    L = robot.length_scale
    lo = np.column_stack([rng.uniform(0.5, 2.5, n) * L, rng.uniform(-np.pi, np.pi, n), rng.uniform(-np.pi, np.pi, n)])
    hi = lo + np.array([1e-3 * L, 1e-2, 1e-2])
    X = [Interval(lo[:, j], hi[:, j]) for j in range(3)]
    B = [np.array([arb(0.5 * (a + b), 0.5 * (b - a)) for a, b in zip(lo[:, j], hi[:, j])], dtype=object) for j in range(3)]
    out = {}
    for name in kernels.interval_twins():
        kernel = getattr(kernels, name)
        iv = kernel(*X, **geometry)
        ball = np.asarray(kernel(*B, **balls), dtype=object)
        widths = np.vectorize(lambda b: 2 * float(arb(b).rad()))(ball)  # a constant output is an int
        with np.errstate(invalid="ignore", divide="ignore"):  # a constant output: 0 / 0
            ratio = (iv.hi - iv.lo) / widths
        out[name] = float(np.median(ratio[np.isfinite(ratio)]))
    return out


def contacts_benchmark(n=40, agreement=2000):
    """local_contact with Newton (rprsym.distance.kkt_newton) against SLSQP alone on the same seeds.

    On the paper's robot and on a robot in mm nobody tuned for, at n random centers: every seed that
    nearby_contacts refines, both ways (newton=True falls back to SLSQP where Newton does not reach a
    strict local minimum); the warm uncertified exact distance at the same centers both ways; and at
    `agreement` other random centers, how often that distance differs between the two.
    """
    from unittest import mock

    from rprsym.core.errors import InvalidCubeError
    from rprsym.distance import contacts, index, kkt_newton
    from rprsym.distance.exact import exact_distance

    if not kkt_newton.enabled():
        return {"skipped": "numba is not installed (pip install 'rprsym[fast]')"}
    robots = {"paper": Robot(Manipulator.paper()),
              "mm": Robot(Manipulator(a2x=412.0, a3x=96.0, a3y=301.0, d1=358.0, d2=287.0, d3=402.0, name="mm"))}
    out = {}
    for name, robot in robots.items():
        rng = np.random.default_rng(0)
        L, w = robot.length_scale, np.ones(3)
        centers = rng.uniform(0.9, 2.6, (n, 3)) * L
        spacing = index.check_spacing(robot, None)
        cases = []
        for c in centers:
            upper, point, _ = index.nearest(robot, c, spacing, w)
            if np.isfinite(upper[0]):
                cases += [(c, s) for s in contacts.seeds(robot, c, w, spacing, float(np.max(np.abs(point[0] - c))))]
        kkt_newton.newton_contact(robot, centers[0], w, cases[0][1])  # load the compiled code
        solved = sum(kkt_newton.newton_contact(robot, c, w, s) is not None for c, s in cases)
        t_newton = best_of(lambda: [contacts.local_contact(robot, c, s, w, newton=True) for c, s in cases], repeat=3)
        t_slsqp = best_of(lambda: [contacts.local_contact(robot, c, s, w, newton=False) for c, s in cases], repeat=3)
        same = sum(contacts.same_contact(contacts.local_contact(robot, c, s, w, newton=True),
                                         contacts.local_contact(robot, c, s, w, newton=False), L) for c, s in cases)
        reachable = [c for c in centers if np.isfinite(index.nearest(robot, c, spacing, w)[0][0])]
        for c in reachable:
            exact_distance(robot, c, certify=False)
        times = {}
        for label, on in (("newton", True), ("slsqp", False)):
            with mock.patch.dict(os.environ, {"RPRSYM_CONTACTS": "newton" if on else "slsqp"}):
                times[label] = [best_of(lambda: exact_distance(robot, c, certify=False), repeat=3) for c in reachable]
        agree = rng.uniform(0.9, 2.6, (agreement, 3)) * L  # how often the distance itself differs
        differ = 0
        for c in agree:
            try:
                with mock.patch.dict(os.environ, {"RPRSYM_CONTACTS": "newton"}):
                    a = exact_distance(robot, c, certify=False).distance
                with mock.patch.dict(os.environ, {"RPRSYM_CONTACTS": "slsqp"}):
                    b = exact_distance(robot, c, certify=False).distance
            except InvalidCubeError:  # out of this robot's reach
                continue
            differ += abs(a - b) > 1e-9 * L
        out[name] = {"seeds": len(cases), "solved by Newton": solved, "same contact as SLSQP alone": same,
                     f"centers of {agreement} whose uncertified distance differs from SLSQP's alone by > 1e-9 L": differ,
                     "per seed, Newton (with its fallbacks) ms": 1e3 * t_newton / len(cases),
                     "per seed, SLSQP alone ms": 1e3 * t_slsqp / len(cases), "speed-up": t_slsqp / t_newton,
                     "exact distance uncertified warm median, Newton ms": 1e3 * float(np.median(times["newton"])),
                     "exact distance uncertified warm median, SLSQP alone ms": 1e3 * float(np.median(times["slsqp"]))}
    return out


BENCHMARKS = {
    "contacts": contacts_benchmark,
    "intervals": intervals_benchmark,
    "modes": modes_benchmark,
    "tolerance": tolerance_benchmark,
    "tracking": tracking_benchmark,
    "kernel_det_a": kernel_benchmark,
    "direct_kinematics": dk_benchmark,
    "slice": slice_benchmark,
    "surface": surface_benchmark,
    "distance": distance_benchmark,
    "sweep": sweep_benchmark,
    "optimum": optimum_benchmark,
    "scales": scales_benchmark,
    "reproduce": reproduce_benchmark,
}


def machine():
    """What the figures were measured on: the docs' performance page states it."""
    import flint

    return {
        "date": time.strftime("%Y-%m-%d"),
        "platform": platform.platform(),
        "processor": platform.processor() or platform.machine(),
        "cores": os.cpu_count(),
        "python": platform.python_version(),
        "numpy": np.__version__,
        "python-flint": flint.__version__,
    }


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", action="store_true")
    parser.add_argument("--only", nargs="+", choices=sorted(BENCHMARKS), help="run only these")
    args = parser.parse_args()
    results = {name: BENCHMARKS[name]() for name in (args.only or BENCHMARKS)}
    if args.json:
        results = {"machine": machine(), **results}
        print(json.dumps(results, indent=2))
        return
    def show(values, indent):
        for key, value in values.items():
            if isinstance(value, dict):
                print(f"{indent}{key}")
                show(value, indent + "  ")
            else:
                print(f"{indent}{key:40s} {value:.4g}" if isinstance(value, float) else f"{indent}{key:40s} {value}")

    for name, values in results.items():
        print(name)
        show(values, "  ")


if __name__ == "__main__":
    main()
