"""`rprsym reproduce`: the paper regenerated as report.tex/report.pdf and an offline index.html.

Writes into the output directory: results.json (every number of the report, sorted keys, to the
digits rprsym.report.digits writes: the same on every machine),
report.tex (from a jinja2 template), report.pdf (when a TeX engine is present), index.html
(MathML, plotly embedded: no network fetch), figures/*.png and *.pdf, surface.ply (the
singularity-surface mesh), proofs/*.json.gz (the proof of every certified claim, checked by the
independent checker: rprsym.report.proofs) and timings.json (wall-clock times and the proof files'
sizes; the only output that changes from run to run).  Data flow: compute (tasks on a process pool) -> results (JSON) ->
document (blocks) -> render (templates).
"""

import dataclasses
import json
import os
import pathlib
import time

from ..core import output
from ..core.jsonable import dumps
from ..distance import kkt_newton
from ..model.robot import Robot
from . import compute, digits, document, figures, proofs, render, results

FILES = ("results.json", "report.tex", "report.pdf", "index.html", "timings.json", "surface.ply")


@dataclasses.dataclass(frozen=True)
class Outcome:
    """What `reproduce` wrote: the directory, the files it wrote there (relative paths, sorted), the
    results dictionary, the timings and the PDF (None when it was not built; `pdf_message` then says why)."""

    directory: pathlib.Path
    files: tuple
    results: dict
    timings: dict
    pdf: pathlib.Path
    pdf_message: str


def check_directory(out):
    """The report directory and every file it will hold, checked before the work (InvalidOutputError)."""
    out = output.directory(out, "report folder")
    for name in FILES:
        output.file(out / name, what="report file")
    output.directory(out / "figures", "figure folder")
    output.directory(out / proofs.FOLDER, "proof folder")
    return out


def reproduce(robot=None, out="reports", q0s=None, workers=None, progress=True, pdf=True, draft=False):
    """Run every computation of the report for `robot` (Robot or Manipulator; default the paper's) and write it to `out`.

    q0s : optional initial centers of the cube searches (default: the paper's Q0 of Examples
    1 and 2, scaled to the robot's size).  workers : processes of the pool (rprsym.core.threads.count()).
    pdf : compile report.pdf when a TeX engine is present.  draft : every task at coarse settings
    (rprsym.report.compute.DRAFT), to check the pipeline quickly; the report says it is a draft.  Every file is written atomically
    (a failed or interrupted run leaves the earlier files whole); a report.pdf of an earlier run
    that this run does not rebuild is removed, so it cannot be mistaken for this run's.  The local
    contacts are SLSQP's unless RPRSYM_CONTACTS chooses (rprsym.distance.kkt_newton.slsqp_unless_chosen),
    so that results.json is the same, digit for digit, with the fast extra installed or not.
    """
    with kkt_newton.slsqp_unless_chosen():
        return _reproduce(robot, out, q0s, workers, progress, pdf, draft)


def _reproduce(robot, out, q0s, workers, progress, pdf, draft):
    """reproduce's work (see there)."""
    start = time.perf_counter()
    robot = Robot.of(robot) if robot is not None else Robot.paper()
    p = compute.plan(robot, q0s, compute.DRAFT if draft else compute.FULL)
    out = check_directory(out)
    out.mkdir(parents=True, exist_ok=True)
    drawer = figures.Drawer(p, out / "figures")
    raw, task_seconds, task_cpu, compute_wall = compute.run(p, workers, progress, on_result=drawer)
    path, path_seconds = compute.critical_path(p, {**task_cpu, ("index",): task_seconds[("index",)]})
    t = time.perf_counter()
    raw[("surface",)][0].save_mesh(out / "surface.ply")
    engine = render.tex_engine()
    proof_rows, check_seconds, proof_bytes = proofs.write(p, raw, out / proofs.FOLDER, workers)
    res = digits.written({**results.collect(p, raw, engine), "figures": sorted(drawer.names), "proofs": proof_rows})
    title = document.title(res)
    blocks = document.blocks(res)
    output.write_text(out / "results.json", dumps(res))
    output.write_text(out / "report.tex", render.latex(title, res, blocks))
    interactive = figures.interactive(p, raw)
    write_wall = time.perf_counter() - t
    pdf_path, message, latex_wall = None, None, None
    if pdf and engine:
        t = time.perf_counter()
        pdf_path = render.compile_pdf(out)
        latex_wall = time.perf_counter() - t
    else:
        message = render.TEX_HINT if pdf else "report.pdf not built (not asked for)"
        if (out / "report.pdf").exists():
            (out / "report.pdf").unlink()
            message += "; removed the report.pdf of an earlier run"
    timings = {
        "total": time.perf_counter() - start - (latex_wall or 0.0), "compute": compute_wall, "figures": sum(drawer.times.values()), "write": write_wall,
        "latex": f"{latex_wall:.1f} s" if latex_wall is not None else "not run", "cpus": os.cpu_count(),
        "tasks": sorted(((" ".join(k), v) for k, v in task_seconds.items()), key=lambda kv: -kv[1]),
        "task cpu": {" ".join(k): v for k, v in task_cpu.items()}, "task cpu seconds": sum(task_cpu.values()),
        "critical path": {"tasks": [" ".join(k) for k in path], "seconds": path_seconds},
        "proof checks": check_seconds, "proof bytes": proof_bytes, "figure times": drawer.times,
    }
    output.write_text(out / "index.html", render.html(title, res, blocks, interactive, timings, pdf_path is not None))
    output.write_text(out / "timings.json", json.dumps(timings, indent=1, sort_keys=True) + "\n")
    written = [name for name in FILES if name != "report.pdf" or pdf_path is not None]
    written += [f"figures/{name}.{suffix}" for name in drawer.names for suffix in ("png", "pdf")]
    written += [row["file"] for row in proof_rows if row["file"]]
    return Outcome(out, tuple(sorted(written)), res, timings, pdf_path, message)
