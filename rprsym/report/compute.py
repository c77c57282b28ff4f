"""The computations behind `rprsym reproduce`, as independent tasks run on a process pool.

Every task is a pure function of its arguments evaluated with one thread (rprsym.core.threads.single),
so its result does not depend on which process ran it or in which order (a threaded BLAS
rounds small products differently with the thread count).  The paper's settings (the slice
rho1 = 17, the surface over rho1 in (0, 50], Examples 1 and 2 with Q0 = (35, 25, 45) and
(30, 50, 35), margin s = 0.1, the sampled surface's resolution 1) are lengths for the paper's
robot; for another robot they are scaled by the ratio of the robots' length scales
(rprsym.cubes.examples.length_ratio), which is exactly 1 for the paper's.  The tasks receive the
Robot pickled (its geometry only); each worker process rebuilds its caches.
"""

import concurrent.futures
import dataclasses
import time

import numpy as np

from ..core import threads
from ..cubes import boxes, examples, optimum
from ..distance import index
from ..kinematics.direct import direct_kinematics, direct_kinematics_batch
from ..model.paper import PAPER
from ..model.robot import Robot
from ..motion import mode_change
from ..singular import surface
from ..singular.regions import mode_regions
from ..singular.tracer import slice_residuals, trace_slice
from ..workspace import images, regular

OVERLAY_SLICES = 10  # traced slices drawn on the Fig. 4 equivalent
INDEX_REACH = 1.0  # the surface index covers rho1 up to the searched ranges' top + this x L
# The progress bar's weight of each task: its share of a run's work (seconds on one core of the
# development machine, rounded), so the bar moves with the work done rather than the tasks counted
# (the longest tasks are submitted first and finish late).
WEIGHTS = {"tolerance": 30, "motion": 24, "landscape": 10, "optimum": 10, "global": 8, "box": 7, "workspace": 4, "hooke_jeeves_exact": 4,
           "surface": 3, "explorer": 4}
DEFAULT_WEIGHT = 1
AFTER_CUBES = ("workspace", "box", "landscape", "tolerance")  # the tasks of an example that start at its best cube


@dataclasses.dataclass(frozen=True)
class Detail:
    """How finely the report computes: FULL is the paper's reproduction; DRAFT runs every task of
    it at coarse settings in a fraction of the time, to check the pipeline (its numbers are
    proved all the same, only less tight, and the report says it is a draft)."""

    name: str
    tolerance: float  # the gap the certified searches prove, a fraction of L
    surface_levels: int  # marching-cubes rho1 levels over the surface's range
    surface_grid: int  # angle samples per turn for the mesh
    landscape: int  # samples per axis of the map of d through each example's optimum
    motion_levels: tuple  # the slices the mode-change search tries (rprsym.motion.mode_change.LEVELS)
    final_step: float  # Hooke-Jeeves's final step on the exact distance, a fraction of L
    workspace_grid: int  # voxels per axis of the cubes' DK images
    figure_dpi: int  # the PNG figures' resolution (the PDF ones are vector graphics)
    tolerances: tuple = (1e-4, 1e-3, 1e-2)  # the geometry tolerances of the margin curve, fractions of L
    cover_steps: int = 6  # bisections of the tolerance the examples' cubes are proved to tolerate
    explorer_slices: int = 24  # the slices of the HTML report's slice explorer


FULL = Detail("full", optimum.TOLERANCE, 200, 128, 33, mode_change.LEVELS, boxes.FINAL_STEP, images.GRID, 150)
DRAFT = Detail("draft", 1e-2, 40, 48, 9, (0.0,), 1e-2, 48, 60, (1e-3,), 2, 6)
DETAILS = {d.name: d for d in (FULL, DRAFT)}


@dataclasses.dataclass(frozen=True)
class Plan:
    """What `reproduce` computes for one robot (lengths already scaled to it)."""

    robot: Robot
    paper: bool  # the paper's robot: the report compares with the paper
    slice_rho1: float
    surface_range: tuple
    examples: tuple  # of rprsym.cubes.examples.Example
    settings: examples.Settings
    joint_range: tuple  # the robot-wide search for the largest cube: ((lo, hi),) * 3
    detail: Detail = FULL

    @property
    def record(self):
        """The plan's numbers, for results.json."""
        return {
            "detail": self.detail.name, "slice_rho1": self.slice_rho1, "surface_range": list(self.surface_range),
            "surface_levels": self.detail.surface_levels, "surface_grid": self.detail.surface_grid,
            "overlay_slices": OVERLAY_SLICES,
            "margin": self.settings.margin, "paper_resolution": self.settings.resolution,
            "global_radius": self.settings.global_radius, "workspace_grid": self.detail.workspace_grid,
            "final_step": self.settings.final_step, "joint_range": [list(b) for b in self.joint_range],
            "tolerance": self.settings.tolerance, "landscape": self.detail.landscape, "motion_levels": list(self.detail.motion_levels),
            "length_scale": examples.length_ratio(self.robot), "examples": {e.name: list(e.q0) for e in self.examples},
            "tolerances": list(self.detail.tolerances),
        }


def plan(robot, q0s=None, detail=FULL):
    """The report's plan for `robot` (Robot or Manipulator); `q0s` overrides the examples' initial
    centers; `detail` is FULL or DRAFT."""
    robot = Robot.of(robot)
    k = examples.length_ratio(robot)
    return Plan(robot, examples.is_paper_robot(robot), k * PAPER["fig3.rho1"], (0.0, k * PAPER["fig4.rho1_range"][1]),
                examples.paper_examples(robot, q0s), examples.Settings.scaled(robot, detail.tolerance, detail.final_step),
                tuple(map(tuple, robot.joint_range())), detail)


def index_range(p):
    """The rho1 range the surface index must cover for every search of plan p."""
    tops = [b[0][1] for b in [p.joint_range]] + [examples.search_range(p.robot, e, p.settings)[0][1] for e in p.examples]
    return (0.0, max(tops) + INDEX_REACH * p.robot.length_scale)


# --- tasks (module level: they are pickled to the workers) -------------------------------------

def slice_task(robot, rho1, detail):
    s = trace_slice(robot, rho1)
    return s, mode_regions(s), slice_residuals(s)


def explorer_task(robot, rho1_range, count):
    """The slice explorer's slices: `count` levels of rho1 across the range, each traced, with its regions:
    [(rho1, branches' points, cusps' (rho2, rho3), Regions)]."""
    lo, hi = rho1_range
    out = []
    for rho1 in lo + (np.arange(count) + 0.5) * (hi - lo) / count:
        s = trace_slice(robot, float(rho1))
        out.append((s.rho1, [b.points for b in s.branches], [c.rho[1:] for c in s.cusps], mode_regions(s)))
    return out


def surface_task(robot, rho1_range, detail):
    surf = surface.build_surface(robot, rho1_range, slices=OVERLAY_SLICES, levels=detail.surface_levels,
                                 grid=detail.surface_grid, progress=False, workers=1)
    return surf, surface.surface_residuals(surf)


def example_task(robot, example, step, settings):
    return examples.run_step(robot, example, step, settings, proof=True)


def workspace_task(robot, center, half_widths, grid):
    image = images.workspace_image(robot, center, half_widths, grid=grid)
    checks = [regular.verify_regular(robot, center, half_widths, c) for c in image.components]
    return image, checks, direct_kinematics(robot, center)


def box_task(robot, center, margin, bounds):
    """The maximal box (unequal half-widths) from a cube's center: Section V's boxes beyond cubes (local)."""
    return boxes.optimize_box(robot, center, margin=margin, bounds=bounds, proof=True)


def optimum_task(robot, start, bounds, margin, tolerance):
    """The certified largest cube over the robot's joint range (start: where the first ascent starts)."""
    return boxes.optimize_cube(robot, start, "global", margin=margin, bounds=bounds, tolerance=tolerance, proof=True)


def tolerance_task(robot, center, half_width, margin, deltas, steps, nominal=None):
    """What the margin s protects at a cube's center (rprsym.distance.robust): the margin curve s(delta)
    for every length +- delta of `deltas`, and the largest such delta (up to the largest of them) for
    which the cube of `half_width` (d - s) is proved free for every built robot.  `nominal`: the exact
    Distance at the center, with its proof, that the example's cube search certified (not again here).
    Returns (the summary for results.json, the proofs: {"curve": [(row, "lower" or "upper", proof)],
    "covered": [proof]})."""
    from ..distance import robust

    covering, bounds = [], []
    covered = robust.covered_tolerance(robot, center, half_width, max(deltas), steps, proofs=covering)
    summary = {"center": list(map(float, center)), "half_width": float(half_width), "margin": float(margin),
               "curve": robust.margin_curve(robot, center, deltas, proofs=bounds, nominal=nominal), "covered": list(covered)}
    return summary, {"curve": bounds, "covered": covering}


def landscape_task(robot, center, direction, bounds, samples):
    """The distance d on the plane through `center` spanned by `direction` (the ridge's) and the
    perpendicular direction within the (rho1, rho2) plane: (s, t, d) grids of samples x samples/2 points,
    s and t in length units from the center, d 0 where there is no assembly mode."""
    import numpy as np

    from ..distance.exact import exact_distance

    u = np.asarray(direction, dtype=float) / np.linalg.norm(direction)
    v = np.cross(u, [0.0, 0.0, 1.0])
    v /= np.linalg.norm(v)
    span = 0.5 * float(np.max(np.array(bounds)[:, 1] - np.array(bounds)[:, 0]))
    s = np.linspace(-span, span, samples)
    t = np.linspace(-span / 2, span / 2, (samples + 1) // 2)
    S, T = np.meshgrid(s, t, indexing="ij")
    points = np.asarray(center) + S[..., None] * u + T[..., None] * v
    d, modes = np.zeros(S.shape), np.zeros(S.shape, dtype=int)
    positive = np.all(points > 0, axis=-1)
    modes[positive] = direct_kinematics_batch(robot, points[positive], threads=1).count  # one batch: ~2 ms a call saved per point
    for i, j in zip(*np.nonzero(modes)):
        d[i, j] = exact_distance(robot, points[i, j], certify=False).distance
    return S, T, d, u, v


def motion_task(robot, rho1, levels):
    """Non-singular assembly-mode changes in the slice rho1: at a joint vector of its region with the
    most assembly modes (the largest such region's representative point), every pair of modes
    (rprsym.motion.mode_change)."""
    regions = mode_regions(trace_slice(robot, rho1))
    most = max(r.modes for r in regions.regions)
    region = max((r for r in regions.regions if r.modes == most), key=lambda r: r.area)
    q = (rho1, *region.point)
    return q, direct_kinematics(robot, q), mode_change.connections(robot, q, levels=levels)


def showcase(pairs):
    """The mode change the report draws: the first pair found by one loop around a cusp of the slice itself."""
    single = [m for m in pairs if m.status == "found" and m.strategy == "cusp loop"]
    return single[0] if single else next((m for m in pairs if m.status == "found"), None)


def _timed(fn, *args):
    """fn(*args) on one thread: (its result, wall seconds, CPU seconds of this process)."""
    start, cpu = time.perf_counter(), time.process_time()
    out = threads.call_single(fn, *args)
    return out, time.perf_counter() - start, time.process_time() - cpu


def example_results(raw, name):
    """{step: StepResult} of example `name` among the raw task results (the steps finished so far)."""
    return {key[2]: value for key, value in raw.items() if key[0] == "example" and key[1] == name}


def best_cube(raw, name):
    """The best certified cube of example `name` (rprsym.cubes.examples.best_cube), or None."""
    return examples.best_cube(example_results(raw, name))


def run(p, workers=None, progress=True, on_result=None):
    """Run every task of plan `p`; returns (results by task key, wall seconds by task key, CPU seconds by
    task key, wall seconds of the whole).

    Keys: ("optimum",), ("slice",), ("surface",), ("explorer",), ("motion",), ("example", name, step), ("workspace", name),
    ("box", name), ("landscape", name), ("tolerance", name); the wall seconds also hold ("index",), the
    surface index built first, on every core, which the whole's include.  A task's wall seconds count the
    time it waited for a core (this process draws the figures meanwhile); its CPU seconds do not.  The tasks of AFTER_CUBES start
    when their example's cubes are known.  Longest tasks are submitted first so the pool stays busy;
    `workers` processes (rprsym.core.threads.count()).
    """
    from tqdm import tqdm

    r, s = p.robot.share(), p.settings
    # the surface index first, in this process (on the pool's cores): the workers fork from it
    start = time.perf_counter()
    index.build(r, index_range(p), workers=workers, progress=progress)
    seconds, cpu = {("index",): time.perf_counter() - start}, {}
    start_all = p.examples[0].q0 if all(lo <= v <= hi for v, (lo, hi) in zip(p.examples[0].q0, p.joint_range)) else None
    jobs = [(("optimum",), optimum_task, (r, start_all, p.joint_range, s.margin, s.tolerance))]
    jobs += [(("example", e.name, "global"), example_task, (r, e, "global", s)) for e in p.examples]
    jobs += [(("example", e.name, step), example_task, (r, e, step, s))
             for e in p.examples for step in examples.steps(e) if step != "global"]
    jobs += [(("surface",), surface_task, (r, p.surface_range, p.detail)), (("motion",), motion_task, (r, p.slice_rho1, p.detail.motion_levels)),
             (("slice",), slice_task, (r, p.slice_rho1, p.detail)),
             (("explorer",), explorer_task, (r, p.surface_range, p.detail.explorer_slices))]
    after = [(kind, e.name) for kind in AFTER_CUBES for e in p.examples]
    total = sum(weight(key) for key, _, _ in jobs) + sum(weight(k) for k in after)
    results = {}
    with threads.pool(threads.count(workers)) as pool, \
            tqdm(total=total, desc="reproduce", unit="work", disable=not progress,
                 bar_format="{l_bar}{bar}| {percentage:3.0f}% [{elapsed}<{remaining}{postfix}]") as bar:
        pending = {pool.submit(_timed, fn, *args): key for key, fn, args in jobs}
        while pending:
            done, _ = concurrent.futures.wait(pending, return_when=concurrent.futures.FIRST_COMPLETED)
            for future in done:
                key = pending.pop(future)
                results[key], seconds[key], cpu[key] = future.result()
                bar.set_postfix_str(" ".join(map(str, key)))
                bar.update(weight(key))
                if key[0] == "example" and _after_cubes(p, key[1], results, pool, pending):
                    bar.update(sum(weight((kind, key[1])) for kind in AFTER_CUBES))
                if on_result is not None:
                    on_result(results)
    return results, seconds, cpu, time.perf_counter() - start


def critical_path(p, seconds):
    """The longest chain of tasks that wait for one another: the index, then one task that needs nothing
    else, or an example's slowest cube search followed by its slowest task of AFTER_CUBES.  `seconds`:
    each task's (the index's wall seconds and the tasks' CPU seconds of `run`: what each takes on a core
    of its own).  Returns (its task keys, its seconds): with a core for every task, `run` takes that long."""
    chains = [[key] for key in seconds if key[0] in ("optimum", "slice", "surface", "motion")
              or (key[0] == "example" and key[2] not in examples.CUBES)]
    for e in p.examples:
        cubes = [key for key in seconds if key[:2] == ("example", e.name) and key[2] in examples.CUBES]
        after = [(kind, e.name) for kind in AFTER_CUBES if (kind, e.name) in seconds]
        if cubes:
            chains.append([max(cubes, key=seconds.get)] + ([max(after, key=seconds.get)] if after else []))
    longest = max(chains, key=lambda chain: sum(seconds[k] for k in chain), default=[])
    path = [("index",)] + longest
    return path, sum(seconds[k] for k in path)


def weight(key):
    """The progress bar's weight of a task key (WEIGHTS by the key's kind, or its example step)."""
    return WEIGHTS.get(key[2] if key[0] == "example" else key[0], DEFAULT_WEIGHT)


def _after_cubes(p, name, results, pool, pending):
    """Submit the workspace, box and landscape tasks of example `name` once all of its cube
    searches are done, at the best cube; True when the example has no certified cube."""
    rows = {step: results.get(("example", name, step)) for step in examples.CUBES}
    if None in rows.values() or ("workspace", name) in pending.values() or ("workspace", name) in results:
        return False
    best = examples.best_cube(rows)
    if best is None:
        for kind in AFTER_CUBES:
            results[(kind, name)] = None
        return True
    example = next(e for e in p.examples if e.name == name)
    bounds = examples.search_range(p.robot, example, p.settings)
    path = rows["ascent"].cube.optimality.path
    direction = [b - a for a, b in zip(path[0][0], path[-1][0])] if len(path) > 1 else [1.0, 1.0, 1.0]
    pending[pool.submit(_timed, workspace_task, p.robot, best.center, best.half_widths, p.detail.workspace_grid)] = ("workspace", name)
    pending[pool.submit(_timed, box_task, p.robot, best.center, p.settings.margin, bounds)] = ("box", name)
    pending[pool.submit(_timed, landscape_task, p.robot, best.center, direction, bounds, p.detail.landscape)] = ("landscape", name)
    deltas = [f * p.robot.length_scale for f in p.detail.tolerances]
    pending[pool.submit(_timed, tolerance_task, p.robot, best.center, best.half_widths[0], p.settings.margin, deltas,
                         p.detail.cover_steps, best.distance)] = ("tolerance", name)
    return False
