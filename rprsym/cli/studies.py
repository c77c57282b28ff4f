"""`rprsym workspace`, `sweep`, `reproduce` and `derive`: the workspace side, design sweeps, the whole
report, and the derivations' checks."""

import numpy as np

from ..core.checks import require
from ..core.errors import UsageError
from ..core.markup import plural, to_text
from ..design import grid as design_grid
from ..design.journal import check_out_dir
from ..design.rows import Settings
from ..design.sweep import sweep
from ..plotting import files, joint_space
from ..plotting import workspace as workspace_plots
from ..workspace.images import workspace_image
from .tables import emit, parenthesized, robot_of, table, tolerance_of


def cmd_workspace(args):
    robot = robot_of(args)
    require("skimage", purpose="rprsym workspace")
    if args.plot is not None:
        files.check_path(args.plot)
    im = workspace_image(robot, [args.rho1, args.rho2, args.rho3], args.half_widths, grid=args.grid)
    comps = []
    for c in im.components:
        comps.append({
            "aspect": c.aspect, "volume": c.volume, "volume_error": c.volume_error, "mesh_volume": c.mesh_volume,
            "bbox": [list(b) for b in c.bbox], "regular_box": [list(b) for b in c.regular_box],
            "regular_disc": {"center": list(c.regular_disc["center"]) if c.regular_disc["center"] else None,
                             "radius": c.regular_disc["radius"],
                             "alpha_range": list(c.regular_disc["alpha_range"]) if c.regular_disc["alpha_range"] else None},
        })
    payload = {"center": list(im.center), "half_widths": list(im.half_widths), "components": comps,
               "aspects_constant": im.aspects_constant, "box_status": im.box_status}
    if args.plot is not None:
        files.save(workspace_plots.workspace_figure(im), args.plot)
    rows = [(i + 1, f"{c['aspect']:+d}", c["volume"], c["volume_error"], c["mesh_volume"],
             float(np.prod([hi - lo for lo, hi in c["regular_box"]])), c["regular_disc"]["radius"] or 0.0)
            for i, c in enumerate(comps)]
    constant = {True: "yes", False: "no", None: "unknown"}[im.aspects_constant]
    text = (f"box {im.box_status}; {plural(len(comps), 'component')}; one aspect each (proved by the certificate): {constant}\n"
            + table(["#", "aspect", "volume (MC)", "+-", "volume (mesh)", "regular box vol.", "disc radius"], rows))
    emit(args, payload, text)
    return 0


def cmd_sweep(args):
    params = dict(design_grid.parse_param(p) for p in args.param)
    if len(params) != len(args.param):
        raise UsageError("a parameter is given twice")
    robot = robot_of(args)
    base = robot.manipulator
    given = {"margin": args.margin_fraction, "tolerance": args.tolerance_fraction, "spacing": args.spacing_fraction,
             "max_center_boxes": args.max_center_boxes, "joint_range": tuple(args.range_fraction) if args.range_fraction else None,
             "geometry_tolerance": tolerance_of(args, robot)}
    settings = Settings(**{k: v for k, v in given.items() if v is not None})
    design_grid.grid(params)  # its size is checked before the output folder and the work
    if args.out is not None:
        check_out_dir(args.out)
        if len(params) == 2:
            files.check_path(f"{args.out}/sweep_map.png")
    rows = sweep(params, settings, backend=args.backend, out_dir=args.out, workers=args.workers, scheduler=args.scheduler,
                 progress=not args.json, base=base)
    if args.out is not None and len(params) == 2:
        x, y = list(params)
        files.save(joint_space.sweep_map(rows, x, y, base), f"{args.out}/sweep_map.png")
    names = list(params)
    robust = settings.geometry_tolerance is not None
    columns = ["half_width"] + (["robust_half_width"] if robust else [])
    table_rows = [tuple(r[n] for n in names) + (r["status"], *("" if r[c] is None else r[c] for c in columns), r["seconds"], r["reason"][:60])
                  for r in rows]
    text = table(names + ["status", "half-width"] + (["robust half-width"] if robust else []) + ["seconds", "reason"], table_rows)
    emit(args, {"rows": rows, "parameters": params, "backend": args.backend}, text)
    return 0


def cmd_reproduce(args):
    if args.q0 and len(args.q0) % 3:
        raise UsageError(f"--q0 takes 3 numbers per center, got {len(args.q0)}")
    q0s = [args.q0[i:i + 3] for i in range(0, len(args.q0), 3)] if args.q0 else None
    require("jinja2", "plotly", "latex2mathml", "skimage", "trimesh", purpose="rprsym reproduce")
    from ..report import check_directory, reproduce

    robot = robot_of(args)
    check_directory(args.out)
    outcome = reproduce(robot, args.out, q0s, progress=not args.json, pdf=not args.no_pdf, draft=args.draft)
    res, t = outcome.results, outcome.timings
    rows = []
    for name, e in res["examples"].items():
        best = e[e["best"]] if e["best"] else None
        rows.append((name, parenthesized(e["q0"]), e["exact_at_q0"]["distance"], e.get("published_cube", {}).get("status", ""),
                     parenthesized(best["center"]) if best else "", best["half_width"] if best else None,
                     best["certificate"]["status"] if best else "none"))
    files_written = list(outcome.files)
    payload = {"directory": str(outcome.directory), "files": files_written, "timings": t, "pdf": str(outcome.pdf) if outcome.pdf else None,
               "pdf_message": outcome.pdf_message,
               "examples": {r[0]: dict(zip(["q0", "exact_at_q0", "paper_cube", "center", "half_width", "certificate"], r[1:])) for r in rows}}
    shown = [tuple("-" if v is None else v for v in r) for r in rows]
    text = (table(["example", "Q0", "d exact at Q0", "paper's cube", "best cube center", "half-width", "certificate"], shown)
            + f"\n\nwrote {len(files_written)} files to {outcome.directory}/ (report.tex, {'report.pdf, ' if outcome.pdf else ''}index.html, "
            "results.json, timings.json, surface.ply, figures/, proofs/)"
            + (f"\nproofs: {sum(r['verdict'] == 'verified' for r in outcome.results['proofs'])} of {len(outcome.results['proofs'])} "
               "verified by the independent checker (rprsym check)")
            + f"\nrun time {t['total']:.1f} s on {plural(t['cpus'], 'CPU')} without the LaTeX compile ({t['latex']}); tasks "
            f"{t['task cpu seconds']:.1f} CPU s in all, critical path {t['critical path']['seconds']:.1f} s ({' -> '.join(t['critical path']['tasks'])})"
            + (f"\n{outcome.pdf_message}" if outcome.pdf_message else ""))
    emit(args, payload, text)
    return 0


def cmd_derive(args):
    require("sympy", purpose="rprsym derive")
    from .derive import run

    results = {}
    for name, derivation in run().items():
        results[name] = derivation.checks
        if args.write:
            derivation.write()
    import sympy

    flat = {check: ok for checks in results.values() for check, ok in checks.items()}
    payload = {"checks": flat, "derivations": results, "sympy": sympy.__version__, "passed": all(flat.values())}
    rows = [(name, "PASS" if ok else "FAIL", to_text(check)) for name, checks in results.items() for check, ok in checks.items()]
    emit(args, payload, table(["derivation", "result", "check"], rows))
    return 0 if payload["passed"] else 1
