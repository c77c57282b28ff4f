"""The computations behind `rprsym reproduce`, as independent tasks run on a process pool.

Every task is a pure function of its arguments evaluated with one thread (rprsym.threads.single),
so its result does not depend on which process ran it or in which order (a threaded BLAS
rounds small products differently with the thread count).  The paper's settings (the slice
rho1 = 17, the surface over rho1 in (0, 50], Examples 1 and 2 with Q0 = (35, 25, 45) and
(30, 50, 35), margin s = 0.1, the sampled surface's resolution 1) are lengths for the paper's
robot; for another robot they are scaled by the ratio of the robots' length scales
(rprsym.examples.length_ratio), which is exactly 1 for the paper's.  The tasks receive the
Robot pickled (its geometry only); each worker process rebuilds its caches.
"""

import concurrent.futures
import dataclasses
import time

from .. import boxes, examples, slices, surface, threads, workspace
from ..kinematics import direct_kinematics
from ..model import Robot
from ..paper import PAPER

SURFACE_LEVELS = 200  # marching-cubes rho1 levels over (0, 50]: 0.25 apart
SURFACE_GRID = 128  # angle samples per turn for the mesh
OVERLAY_SLICES = 10  # traced slices drawn on the Fig. 4 equivalent
REGION_RESOLUTION = 200  # DK mode-count grid of the Fig. 3 equivalent
BOX_FINAL_STEP = 1e-2  # Hooke-Jeeves final step in log(shape) of the maximal box: 1% in each half-width ratio


@dataclasses.dataclass(frozen=True)
class Plan:
    """What `reproduce` computes for one robot (lengths already scaled to it)."""

    robot: Robot
    paper: bool  # the paper's robot: the report compares with the paper
    slice_rho1: float
    surface_range: tuple
    examples: tuple  # of rprsym.examples.Example
    settings: examples.Settings

    @property
    def record(self):
        """The plan's numbers, for results.json."""
        return {
            "slice_rho1": self.slice_rho1, "surface_range": list(self.surface_range), "surface_levels": SURFACE_LEVELS,
            "surface_grid": SURFACE_GRID, "overlay_slices": OVERLAY_SLICES, "region_resolution": REGION_RESOLUTION,
            "margin": self.settings.margin, "paper_resolution": self.settings.resolution, "box_final_step": BOX_FINAL_STEP,
            "global_radius": self.settings.global_radius, "workspace_grid": workspace.GRID,
            "length_scale": examples.length_ratio(self.robot), "examples": {e.name: list(e.q0) for e in self.examples},
        }


def plan(robot, q0s=None):
    """The report's plan for `robot` (Robot or Manipulator); `q0s` overrides the examples' initial centres."""
    robot = Robot.of(robot)
    k = examples.length_ratio(robot)
    return Plan(robot, examples.is_paper_robot(robot), k * PAPER["fig3.rho1"], (0.0, k * PAPER["fig4.rho1_range"][1]),
                examples.paper_examples(robot, q0s), examples.Settings.scaled(robot))


# --- tasks (module level: they are pickled to the workers) -------------------------------------

def slice_task(robot, rho1):
    s = slices.trace(robot, rho1)
    return s, slices.regions(s, REGION_RESOLUTION), slices.residuals(s)


def surface_task(robot, rho1_range):
    surf = surface.build(robot, rho1_range, slices=OVERLAY_SLICES, levels=SURFACE_LEVELS, grid=SURFACE_GRID, progress=False, workers=1)
    return surf, surface.residuals(surf)


def example_task(robot, example, step, settings):
    return examples.run_step(robot, example, step, settings)


def workspace_task(robot, center, half_widths):
    image = workspace.image(robot, center, half_widths)
    checks = [workspace.verify_regular(robot, center, half_widths, c) for c in image.components]
    return image, checks, direct_kinematics(robot, center)


def box_task(robot, center, margin):
    """The maximal box (unequal half-widths) at a cube's centre: Section V's boxes beyond cubes."""
    return boxes.optimize_box(robot, center, margin=margin, final_step=BOX_FINAL_STEP)


def _timed(fn, *args):
    start = time.perf_counter()
    out = threads.call_single(fn, *args)
    return out, time.perf_counter() - start


def example_results(raw, name):
    """{step: StepResult} of example `name` among the raw task results (the steps finished so far)."""
    return {key[2]: value for key, value in raw.items() if key[0] == "example" and key[1] == name}


def best_cube(raw, name):
    """The best certified cube of example `name` (rprsym.examples.best_cube), or None."""
    return examples.best_cube(example_results(raw, name))


def run(p, workers=None, progress=True, on_result=None):
    """Run every task of plan `p`; returns (results by task key, seconds by task key, wall seconds).

    Keys: ("slice",), ("surface",), ("example", name, step), ("workspace", name), ("box", name).
    The workspace and box tasks start when their example's cubes are known.  Longest tasks are
    submitted first so the pool stays busy; `workers` processes (rprsym.threads.count()).
    """
    from tqdm import tqdm

    r, s = p.robot, p.settings
    jobs = [(("example", e.name, "global"), example_task, (r, e, "global", s)) for e in p.examples]
    jobs += [(("example", e.name, step), example_task, (r, e, step, s))
             for e in p.examples for step in examples.steps(e) if step != "global"]
    jobs += [(("surface",), surface_task, (r, p.surface_range)), (("slice",), slice_task, (r, p.slice_rho1))]
    total = len(jobs) + 2 * len(p.examples)
    results, seconds = {}, {}
    start = time.perf_counter()
    with concurrent.futures.ProcessPoolExecutor(threads.count(workers)) as pool, \
            tqdm(total=total, desc="reproduce", unit="task", disable=not progress) as bar:
        pending = {pool.submit(_timed, fn, *args): key for key, fn, args in jobs}
        while pending:
            done, _ = concurrent.futures.wait(pending, return_when=concurrent.futures.FIRST_COMPLETED)
            for future in done:
                key = pending.pop(future)
                results[key], seconds[key] = future.result()
                bar.set_postfix_str(" ".join(map(str, key)))
                bar.update()
                if key[0] == "example" and _after_cubes(p, key[1], results, pool, pending):
                    bar.update(2)
                if on_result is not None:
                    on_result(results)
    return results, seconds, time.perf_counter() - start


def _after_cubes(p, name, results, pool, pending):
    """Submit the workspace and box tasks of example `name` once both of its cube searches are
    done, at the best cube; True when the example has no certified cube (nothing to submit)."""
    rows = {step: results.get(("example", name, step)) for step in ("hooke_jeeves_exact", "global")}
    if None in rows.values() or ("workspace", name) in pending.values() or ("workspace", name) in results:
        return False
    best = examples.best_cube(rows)
    if best is None:
        results[("workspace", name)] = results[("box", name)] = None
        return True
    pending[pool.submit(_timed, workspace_task, p.robot, best.center, best.half_widths)] = ("workspace", name)
    pending[pool.submit(_timed, box_task, p.robot, best.center, p.settings.margin)] = ("box", name)
    return False
