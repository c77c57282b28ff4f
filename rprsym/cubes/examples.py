"""The examples of Section V.B, every way: the paper's procedure and rprsym's, side by side.

An example starts from an initial center Q0 (the paper's Example 1: Q0 = (35, 25, 45),
Example 2: (30, 50, 35)).  Its steps are independent computations, so they can run in
parallel (`rprsym reproduce` runs them on a process pool):

- "sampled_at_q0": the paper's Eq. (7), the distance to a surface sampled every
  `resolution`;
- "exact_at_q0": the exact distance, certified;
- "hooke_jeeves_sampled": the paper's optimization, Hooke-Jeeves on the sampled distance
  (steps from `resolution` down to `resolution` / 8: the paper's optimized centers lie on the
  lattice of 1/8 around its Q0), with the exact distance at its center;
- "hooke_jeeves_exact": Hooke-Jeeves on the exact distance (the same initial step, a final
  step of rprsym.cubes.boxes.FINAL_STEP x L), its cube certified;
- "ascent": the max-min ascent from Q0 (rprsym.cubes.ascent) within Q0 +- `global_radius`, to a KKT
  point;
- "global": the certified largest cube centered in Q0 +- `global_radius` (rprsym.cubes.optimum), with
  its proved upper bound and gap;
- for the paper's robot only, "published_cube": the paper's cube (half-width d_min - s)
  certified or refuted, and "exact_at_published_center": the exact distance at its center.

`summary` turns the results into plain data (what results.json holds); rprsym.cubes.comparison
builds the comparison table from it, for the report and for `rprsym examples` alike.
"""

import dataclasses


from ..core.errors import InvalidCubeError
from ..core.jsonable import plain
from ..distance.certificates import certify_box
from ..distance.chebyshev import check_center
from ..distance.exact import exact_distance
from ..distance.sampled import sampled_distance
from ..kinematics.direct import direct_kinematics
from ..model.paper import PAPER
from ..model.robot import Robot
from . import boxes
from .optimum import TOLERANCE
from .pattern_search import hooke_jeeves

NAMES = ("ex1", "ex2")
STEPS = ("sampled_at_q0", "exact_at_q0", "hooke_jeeves_sampled", "hooke_jeeves_exact", "ascent", "global", "published_cube",
         "exact_at_published_center")
CUBES = ("hooke_jeeves_exact", "ascent", "global")
LOWER_BOUND = 0.05  # the global search keeps every leg length above this fraction of L


@dataclasses.dataclass(frozen=True)
class Example:
    """One cube search: its id, Q0 and, for the paper's robot at the paper's Q0, the paper's optimum."""

    name: str
    q0: tuple
    published: tuple = None  # (center, d_min) as printed, or None


@dataclasses.dataclass(frozen=True)
class Settings:
    """The examples' lengths (length unit): the paper's margin s, the spacing of the paper-style
    sampled surface, the half-width of the global search's range around Q0, the gap the global
    search proves, and the final step of Hooke-Jeeves on the exact distance."""

    margin: float
    resolution: float
    global_radius: float
    tolerance: float
    final_step: float

    @classmethod
    def scaled(cls, robot, tolerance=TOLERANCE, final_step=boxes.FINAL_STEP):
        """The paper's settings (s = 0.1, spacing 1, and a search radius of 10, in its unit), scaled to `robot`
        by length_ratio(robot) (exactly 1 for the paper's robot); `tolerance` and `final_step` are fractions of L."""
        k, L = length_ratio(robot), Robot.of(robot).length_scale
        return cls(k * PAPER["ex1.margin"], k * 1.0, k * 10.0, tolerance * L, final_step * L)


@dataclasses.dataclass(frozen=True)
class StepResult:
    """The result of one step: `center` where it measures, and what the step computes.

    distance : Distance at `center` (None for "published_cube"); cube : the optimized
    SafeBox (CUBES); certificate : the certificate of the step's
    cube (the paper's cube for "published_cube"); search : the PatternSearch of
    "hooke_jeeves_sampled" (its value is the sampled distance).
    """

    step: str
    center: tuple
    distance: object = None
    cube: object = None
    certificate: object = None
    search: object = None


def length_ratio(robot):
    """L of `robot` over L of the paper's robot: the factor that scales the paper's lengths to it."""
    return Robot.of(robot).length_scale / Robot.paper().length_scale


def is_paper_robot(robot):
    """True when the geometry is the paper's (the name does not matter)."""
    return Robot.of(robot) == Robot.paper()


def paper_examples(robot, q0s=None):
    """Examples 1 and 2 for `robot`: the paper's Q0 scaled by length_ratio(robot), or `q0s`.

    An example carries the paper's published cube when the robot and Q0 are the paper's.
    InvalidCubeError when a Q0 is not a valid center or has no assembly mode.
    """
    robot = Robot.of(robot)
    k, paper = length_ratio(robot), is_paper_robot(robot)
    if q0s is None:
        q0s = [tuple(k * v for v in PAPER[f"{n}.Q0"]) for n in NAMES]
    out = []
    for i, q0 in enumerate(q0s):
        name = NAMES[i] if i < len(NAMES) else f"ex{i + 1}"
        q0 = tuple(map(float, check_center(q0, robot)))
        published = None
        if paper and i < len(NAMES) and q0 == PAPER[f"{name}.Q0"]:
            published = (PAPER[f"{name}.center_optimized"], PAPER[f"{name}.dmin_optimized"])
        if not direct_kinematics(robot, q0):
            raise InvalidCubeError(f"Q0 = {list(q0)} has no assembly mode (the robot cannot reach it): choose initial centers with --q0")
        out.append(Example(name, q0, published))
    return tuple(out)


def steps(example):
    """The steps of an example: the last two need the paper's published cube."""
    return STEPS if example.published is not None else STEPS[:6]


def search_range(robot, example, settings):
    """The joint range of the example's ascent and certified search: Q0 +- global_radius, every leg
    above LOWER_BOUND x L."""
    floor = LOWER_BOUND * Robot.of(robot).length_scale
    return [(max(v - settings.global_radius, floor), v + settings.global_radius) for v in example.q0]


def run_step(robot, example, step, settings, proof=False):
    """One step of an example (see the module rprsym.cubes.examples): a StepResult; with `proof`, every proved
    distance, certificate and largest cube carries its proof (rprsym-proof/1)."""
    robot = Robot.of(robot)
    q0 = example.q0
    if step == "sampled_at_q0":
        return StepResult(step, q0, distance=sampled_distance(robot, q0, resolution=settings.resolution))
    if step == "exact_at_q0":
        return StepResult(step, q0, distance=exact_distance(robot, q0, proof=proof))
    if step == "hooke_jeeves_sampled":
        f = boxes.objective(robot, "sampled", settings.resolution)
        hj = hooke_jeeves(f, q0, step=settings.resolution, reduction=0.5, final_step=settings.resolution / 8,
                          min_gain=boxes.MIN_GAIN * robot.length_scale)
        center = tuple(map(float, hj.x))
        return StepResult(step, center, distance=exact_distance(robot, center, proof=proof), search=hj)
    if step in CUBES:
        if step == "hooke_jeeves_exact":
            # the paper's procedure with the exact distance: the same initial step, a finer final one
            cube = boxes.optimize_cube(robot, q0, "hooke-jeeves", "exact", margin=settings.margin, step=settings.resolution,
                                       final_step=settings.final_step, proof=proof)
        else:
            options = {"tolerance": settings.tolerance} if step == "global" else {}
            cube = boxes.optimize_cube(robot, q0, step, margin=settings.margin, bounds=search_range(robot, example, settings), proof=proof,
                                       **options)
        return StepResult(step, cube.center, distance=cube.distance, cube=cube, certificate=cube.certificate)
    if step in ("published_cube", "exact_at_published_center") and example.published is not None:
        center, d_min = example.published
        if step == "published_cube":
            return StepResult(step, center, certificate=certify_box(robot, center, [d_min - settings.margin] * 3, proof=proof))
        return StepResult(step, center, distance=exact_distance(robot, center, proof=proof))
    raise InvalidCubeError(f"unknown example step {step!r} (or no published cube given): use one of {', '.join(STEPS)}")


def run(robot, example, settings):
    """Every step of an example: {step: StepResult}."""
    robot = Robot.of(robot)
    return {step: run_step(robot, example, step, settings) for step in steps(example)}


def best_cube(results):
    """The largest certified cube of an example's results, the first of CUBES among equals (None
    when no cube is certified)."""
    cubes = [results[k].cube for k in CUBES if k in results and results[k].certificate.status == "certified"]
    return max(cubes, key=lambda b: b.half_widths[0]) if cubes else None


def _cube(b):
    return {"start": list(b.start), "center": list(b.center), "distance": plain(b.distance), "half_width": b.half_widths[0],
            "margin": b.margin, "joint_limits": plain(b.joint_limits), "certificate": plain(b.certificate), "optimizer": b.optimizer,
            "optimality": plain(b.optimality), "contacts": [{"kind": k.kind, "witness": list(k.witness), "multipliers": list(k.multipliers)}
                                                            for k in b.contacts]}


def summary(example, results):
    """Plain data of an example's results (what results.json holds for it)."""
    hj = results["hooke_jeeves_sampled"]
    out = {
        "q0": list(example.q0),
        "sampled_at_q0": plain(results["sampled_at_q0"].distance),
        "exact_at_q0": plain(results["exact_at_q0"].distance),
        "hooke_jeeves_sampled": {"center": list(hj.center), "value": hj.search.value, "evaluations": hj.search.evaluations,
                                 "final_step": hj.search.step, "exact": plain(hj.distance)},
        **{k: _cube(results[k].cube) for k in CUBES},
    }
    best = best_cube(results)
    out["best"] = next((k for k in CUBES if best is results[k].cube), None)
    if example.published is not None:
        n = example.name
        out["paper"] = {k: plain(PAPER[f"{n}.{k}"]) for k in ("Q0", "dmin_at_Q0", "edge_at_Q0", "dmin_optimized", "center_optimized",
                                                              "margin", "dmin_after_margin")}
        out["published_cube"] = plain(results["published_cube"].certificate)
        out["exact_at_published_center"] = plain(results["exact_at_published_center"].distance)
    return out
