"""`rprsym reproduce`: the paper regenerated as report.tex/report.pdf and an offline index.html.

Writes into the output directory: results.json (every number of the report, sorted keys),
report.tex (from a jinja2 template), report.pdf (when a TeX engine is present), index.html
(MathML, plotly embedded: no network fetch), figures/*.png and *.pdf, surface.ply (the
singularity-surface mesh) and timings.json (wall-clock times; the only output that changes
from run to run).  Data flow: compute (tasks on a process pool) -> results (JSON) ->
document (blocks) -> render (templates).
"""

import dataclasses
import json
import os
import pathlib
import time

from ..errors import RprsymError
from ..jsonable import dumps
from ..model import Robot
from . import compute, document, figures, render, results


class ReportError(RprsymError, ValueError):
    """The report cannot be written where asked."""


@dataclasses.dataclass(frozen=True)
class Outcome:
    """What `reproduce` wrote: the directory, the results dictionary, the timings and the PDF
    (None when no TeX engine was found; `pdf_message` then says how to get one)."""

    directory: pathlib.Path
    results: dict
    timings: dict
    pdf: pathlib.Path
    pdf_message: str


def reproduce(robot=None, out="reports", q0s=None, workers=None, progress=True, pdf=True):
    """Run every computation of the report for `robot` (Robot or Manipulator; default the paper's) and write it to `out`.

    q0s : optional initial centres of the cube searches (default: the paper's Q0 of Examples
    1 and 2, scaled to the robot's size).  workers : processes of the pool (rprsym.threads.count()).
    pdf : compile report.pdf when a TeX engine is present.
    """
    start = time.perf_counter()
    robot = Robot.of(robot) if robot is not None else Robot.paper()
    out = pathlib.Path(out)
    p = compute.plan(robot, q0s)
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise ReportError(f"cannot write the report to {out}: {exc.strerror}") from None
    drawer = figures.Drawer(p, out / "figures")
    raw, task_seconds, compute_wall = compute.run(p, workers, progress, on_result=drawer)
    t = time.perf_counter()
    raw[("surface",)][0].save_mesh(out / "surface.ply")
    engine = render.tex_engine()
    res = {**results.collect(p, raw, engine), "figures": sorted(drawer.names)}
    title = document.title(res)
    blocks = document.blocks(res)
    (out / "results.json").write_text(dumps(res))
    (out / "report.tex").write_text(render.latex(title, res, blocks))
    interactive = figures.interactive(p, raw)
    write_wall = time.perf_counter() - t
    pdf_path, message, latex_wall = None, None, None
    if pdf and engine:
        t = time.perf_counter()
        pdf_path = render.compile_pdf(out)
        latex_wall = time.perf_counter() - t
    elif pdf:
        message = render.TEX_HINT
    timings = {
        "total": time.perf_counter() - start - (latex_wall or 0.0), "compute": compute_wall, "figures": drawer.seconds, "write": write_wall,
        "latex": f"{latex_wall:.1f} s" if latex_wall is not None else "not run", "cpus": os.cpu_count(),
        "tasks": sorted(((" ".join(k), v) for k, v in task_seconds.items()), key=lambda kv: -kv[1]),
    }
    (out / "index.html").write_text(render.html(title, res, blocks, interactive, timings, pdf_path is not None))
    (out / "timings.json").write_text(json.dumps(timings, indent=1, sort_keys=True) + "\n")
    return Outcome(out, res, timings, pdf_path, message)
