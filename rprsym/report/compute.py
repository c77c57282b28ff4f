"""The computations behind `rprsym reproduce`, as independent tasks run on a process pool.

Every task is a pure function of its arguments evaluated with BLAS pinned to one thread,
so its result does not depend on which process ran it or in which order (a threaded BLAS
rounds small products differently with the thread count).  The paper's settings (the slice
rho1 = 17, the surface over rho1 in (0, 50], Examples 1 and 2 with Q0 = (35, 25, 45) and
(30, 50, 35), margin s = 0.1, the sampled surface's resolution 1) are lengths for the paper's
robot; for another robot they are scaled by the ratio of the robots' sizes
(`Manipulator.scale`), which is exactly 1 for the paper's.
"""

import concurrent.futures
import dataclasses
import os
import time


from .. import boxes, slices, surface, workspace
from ..geometry import Manipulator
from ..kinematics import direct_kinematics
from ..paper import PAPER

SURFACE_LEVELS = 200  # marching-cubes rho1 levels over (0, 50]: 0.25 apart
SURFACE_GRID = 128  # angle samples per turn for the mesh
OVERLAY_SLICES = 10  # traced slices drawn on the Fig. 4 equivalent
REGION_RESOLUTION = 200  # DK mode-count grid of the Fig. 3 equivalent
BOX_FINAL_STEP = 1e-2  # Hooke-Jeeves final step in log(shape) of the maximal box: 1% in each half-width ratio


@dataclasses.dataclass(frozen=True)
class Example:
    """One cube search of Section V.B: its id, Q0 and, for the paper's robot, the paper's optimum."""

    name: str
    q0: tuple
    published: tuple = None  # (centre, d_min) as printed, or None


@dataclasses.dataclass(frozen=True)
class Plan:
    """What `reproduce` computes for one robot (lengths already scaled to it)."""

    manipulator: Manipulator
    paper: bool  # the paper's robot: the report compares with the paper
    slice_rho1: float
    surface_range: tuple
    examples: tuple
    margin: float
    paper_resolution: float
    global_radius: float

    @property
    def settings(self):
        """The plan's numbers, for results.json."""
        return {
            "slice_rho1": self.slice_rho1, "surface_range": list(self.surface_range), "surface_levels": SURFACE_LEVELS,
            "surface_grid": SURFACE_GRID, "overlay_slices": OVERLAY_SLICES, "region_resolution": REGION_RESOLUTION,
            "margin": self.margin, "paper_resolution": self.paper_resolution, "box_final_step": BOX_FINAL_STEP, "global_radius": self.global_radius,
            "workspace_grid": workspace.GRID, "length_scale": self.manipulator.scale / Manipulator.paper().scale,
            "examples": {e.name: list(e.q0) for e in self.examples},
        }


def is_paper_robot(manipulator):
    """True when the geometry is the paper's (the name does not matter)."""
    return dataclasses.replace(manipulator, name="paper") == Manipulator.paper()


def plan(manipulator, q0s=None):
    """The report's plan for `manipulator`; `q0s` overrides the examples' initial centres."""
    k = manipulator.scale / Manipulator.paper().scale
    paper = is_paper_robot(manipulator)
    names = ("ex1", "ex2")
    if q0s is None:
        q0s = [tuple(k * v for v in PAPER[f"{n}.Q0"]) for n in names]
    examples = []
    for i, q0 in enumerate(q0s):
        name = names[i] if i < len(names) else f"ex{i + 1}"
        published = None
        if paper and i < len(names) and tuple(q0) == PAPER[f"{name}.Q0"]:
            published = (PAPER[f"{name}.center_optimized"], PAPER[f"{name}.dmin_optimized"])
        q0 = tuple(map(float, boxes.check_center(q0)))
        if not direct_kinematics(manipulator, q0):
            raise boxes.InvalidCubeError(f"Q0 = {list(q0)} has no assembly mode (the robot cannot reach it): choose initial centres with --q0")
        examples.append(Example(name, q0, published))
    return Plan(manipulator, paper, k * PAPER["fig3.rho1"], (0.0, k * PAPER["fig4.rho1_range"][1]), tuple(examples),
                k * PAPER["ex1.margin"], k * 1.0, k * 10.0)


# --- tasks (module level: they are pickled to the workers) -------------------------------------

def slice_task(m, rho1):
    s = slices.trace(m, rho1)
    return s, slices.regions(s, REGION_RESOLUTION), slices.residuals(s)


def surface_task(m, rho1_range):
    surf = surface.build(m, rho1_range, slices=OVERLAY_SLICES, levels=SURFACE_LEVELS, grid=SURFACE_GRID, progress=False, workers=1)
    return surf, surface.residuals(surf)


def example_task(m, example, step, margin, resolution, radius):
    return boxes.example_step(m, example.q0, step, example.published, margin, resolution, radius)


def workspace_task(m, center, half_widths):
    image = workspace.image(m, center, half_widths)
    checks = [workspace.verify_regular(m, center, half_widths, c) for c in image.components]
    return image, checks, direct_kinematics(m, center)


def box_task(m, center, margin):
    """The maximal box (unequal half-widths) at a cube's centre: Section V's boxes beyond cubes."""
    return boxes.optimize_box(m, center, margin=margin, final_step=BOX_FINAL_STEP)


def _timed(fn, *args):
    from threadpoolctl import threadpool_limits

    start = time.perf_counter()
    with threadpool_limits(limits=1, user_api="blas"):
        out = fn(*args)
    return out, time.perf_counter() - start


def best_cube(rows):
    """The largest certified cube of an example: the exact Hooke-Jeeves one unless the global
    search certified a strictly larger one (None when neither is certified)."""
    cubes = [rows[k] for k in ("hooke_jeeves_exact", "global") if rows[k].certified]
    return max(cubes, key=lambda b: b.half_widths[0]) if cubes else None


def run(p, workers=None, progress=True, on_result=None):
    """Run every task of plan `p`; returns (results by task key, seconds by task key, wall seconds).

    Keys: ("slice",), ("surface",), ("example", name, step), ("workspace", name), ("box", name).
    The workspace and box tasks start when their example's cubes are known.  Longest tasks are
    submitted first so the pool stays busy.
    """
    from tqdm import tqdm

    m = p.manipulator
    jobs = [(("example", e.name, "global"), example_task, (m, e, "global", p.margin, p.paper_resolution, p.global_radius)) for e in p.examples]
    jobs += [(("example", e.name, s), example_task, (m, e, s, p.margin, p.paper_resolution, p.global_radius))
             for e in p.examples for s in boxes.example_steps(e.published) if s != "global"]
    jobs += [(("surface",), surface_task, (m, p.surface_range)), (("slice",), slice_task, (m, p.slice_rho1))]
    total = len(jobs) + 2 * len(p.examples)
    results, seconds = {}, {}
    start = time.perf_counter()
    with concurrent.futures.ProcessPoolExecutor(workers or os.cpu_count() or 1) as pool, \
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
    rows = {s: results.get(("example", name, s)) for s in ("hooke_jeeves_exact", "global")}
    if None in rows.values() or ("workspace", name) in pending.values() or ("workspace", name) in results:
        return False
    best = best_cube(rows)
    if best is None:
        results[("workspace", name)] = results[("box", name)] = None
        return True
    pending[pool.submit(_timed, workspace_task, p.manipulator, best.center, best.half_widths)] = ("workspace", name)
    pending[pool.submit(_timed, box_task, p.manipulator, best.center, p.margin)] = ("box", name)
    return False
