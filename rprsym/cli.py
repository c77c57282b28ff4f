"""Command-line interface: ``rprsym COMMAND ...`` (also ``python -m rprsym``).

Every command prints a readable table, or JSON with --json (angles in radians).
Usage errors and bad input print one line on stderr and exit with code 2; a failed
derivation check exits with code 1; Ctrl-C exits with 130 and SIGTERM with 143 (one line, the
finished part of a sweep kept); a closed output pipe (``rprsym dk ... | head``) exits with 141.
Every input is checked, and every output path, before the work starts.
"""

import argparse
import dataclasses
import json
import math
import os
import signal
import sys
import threading
import warnings

import numpy as np

from .checks import require
from .errors import RprsymError
from .geometry import Manipulator
from .jsonable import plain
from .kinematics import aspect, det_a, direct_kinematics, leg_lengths
from .markup import plural, to_text
from .model import Robot
from .version import __version__


class UsageError(RprsymError):
    """A command line that argparse rejects."""


class _Parser(argparse.ArgumentParser):
    def error(self, message):
        raise UsageError(message)


def _number(text):
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"not a finite number: {text!r}")
    return value


def table(headers, rows):
    """Plain-text table: numbers right-aligned (floats to 10 significant digits), text left-aligned."""
    cells = [[f"{v:.10g}" if isinstance(v, float) else str(v) for v in row] for row in rows]
    numeric = [bool(rows) and all(isinstance(r[i], (int, float)) for r in rows) for i in range(len(headers))]
    widths = [max([len(h)] + [len(r[i]) for r in cells]) for i, h in enumerate(headers)]

    def line(values):
        return "  ".join(v.rjust(w) if num else v.ljust(w) for v, w, num in zip(values, widths, numeric)).rstrip()

    return "\n".join([line(headers), line(["-" * w for w in widths])] + [line(r) for r in cells])


def _robot(args):
    """The robot of --geometry (default: the paper's; an empty path is an error, not the default)."""
    return Robot(Manipulator.from_toml(args.geometry) if args.geometry is not None else Manipulator.paper())


def _emit(args, payload, text):
    print(json.dumps(payload, indent=2, sort_keys=True) if args.json else text)


def cmd_derive(args):
    require("sympy", purpose="rprsym derive")
    from .derive import run

    results = {}
    for name, derivation in run().items():  # RprsymError without SymPy
        results[name] = derivation.checks
        if args.write:
            derivation.write()
    import sympy

    flat = {check: ok for checks in results.values() for check, ok in checks.items()}
    payload = {"checks": flat, "derivations": results, "sympy": sympy.__version__, "passed": all(flat.values())}
    rows = [(name, "PASS" if ok else "FAIL", to_text(check)) for name, checks in results.items() for check, ok in checks.items()]
    _emit(args, payload, table(["derivation", "result", "check"], rows))
    return 0 if payload["passed"] else 1


def cmd_ik(args):
    m = _robot(args)
    pose = [args.x, args.y, args.alpha]
    rho = leg_lengths(m, pose)
    det = float(det_a(m, pose))
    sign = int(aspect(m, pose))
    payload = {"pose": pose, "rho": rho.tolist(), "det_a": det, "aspect": sign, "geometry": m.manipulator.name}
    text = table(["rho1", "rho2", "rho3", "det A", "aspect"], [(*map(float, rho), det, f"{sign:+d}")])
    _emit(args, payload, text)
    return 0


def cmd_dk(args):
    m = _robot(args)
    rho = [args.rho1, args.rho2, args.rho3]
    modes = direct_kinematics(m, rho)
    solutions = [{"mode": i + 1, "x": s.x, "y": s.y, "alpha": s.alpha, "aspect": s.det_sign} for i, s in enumerate(modes)]
    payload = {"rho": rho, "solutions": solutions, "geometry": m.manipulator.name}
    rows = [(i + 1, s.x, s.y, s.alpha, math.degrees(s.alpha), f"{s.det_sign:+d}") for i, s in enumerate(modes)]
    text = f"{plural(len(modes), 'assembly mode')} at rho = {rho}\n" + table(
        ["#", "x", "y", "alpha [rad]", "alpha [deg]", "aspect"], rows
    )
    _emit(args, payload, text)
    return 0


def _positive_int(text):
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not an integer: {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be >= 1, got {value}")
    return value


def cmd_slice(args):
    from . import plots, slices

    m = _robot(args)
    if args.plot is not None:
        plots.check_path(args.plot)
    s = slices.trace(m, args.rho1)
    regions = slices.regions(s, resolution=args.resolution)
    payload = {
        "rho1": s.rho1,
        "geometry": m.manipulator.name,
        "branches": [b.points.tolist() for b in s.branches],
        "cusps": [list(c.rho[1:]) for c in s.cusps],
        "turning_points": s.turning_points.tolist(),
        "regions": regions.regions,
    }
    if args.plot is not None:
        plots.save(plots.slice_figure(s, regions), args.plot)
    rows = [(i + 1, len(b.points), float(b.points[:, 0].min()), float(b.points[:, 0].max()), float(b.points[:, 1].min()), float(b.points[:, 1].max())) for i, b in enumerate(s.branches)]
    text = (
        f"slice rho1 = {s.rho1:g}: {plural(len(s.branches), 'branch', 'branches')}, {plural(len(s.cusps), 'cusp')}\n"
        + table(["branch", "vertices", "rho2 min", "rho2 max", "rho3 min", "rho3 max"], rows)
        + "\n\n"
        + table(["cusp", "rho2", "rho3", "|P|", "|P'|", "|P''|"], [(i + 1, c.rho[1], c.rho[2], *c.triple_root) for i, c in enumerate(s.cusps)])
        + "\n\n"
        + table(["region", "modes", "area", "rho2", "rho3"], [(i + 1, r["modes"], r["area"], *r["point"]) for i, r in enumerate(regions.regions)])
    )
    _emit(args, payload, text)
    return 0


def cmd_surface(args):
    from . import plots, surface

    m = _robot(args)
    require("skimage", *(["trimesh"] if args.mesh else []), purpose="rprsym surface")
    paths = {"mesh": surface.mesh_path, "points": surface.points_path, "plot": plots.check_path}
    for name, check in paths.items():
        if getattr(args, name) is not None:
            check(getattr(args, name))
    rho1_max = args.rho1_max if args.rho1_max is not None else surface.DEFAULT_RANGE * m.length_scale
    surf = surface.build(m, (args.rho1_min, rho1_max), slices=args.slices, levels=args.levels, progress=not args.json)
    residual = float(surface.residuals(surf).max()) if len(surf.vertices) else 0.0
    written = {}
    if args.mesh is not None:
        written["mesh"] = str(surf.save_mesh(args.mesh))
    if args.points is not None:
        written["points"] = str(surf.save_points(args.points))
    if args.plot is not None:
        written["plot"] = str(plots.save(plots.surface_figure(surf), args.plot))
    payload = {
        "rho1_range": list(surf.rho1_range),
        "geometry": m.manipulator.name,
        "slices": len(surf.slices),
        "points": int(len(surf.points)),
        "cusps": [list(c.rho) for s in surf.slices for c in s.cusps],
        "vertices": int(len(surf.vertices)),
        "faces": int(len(surf.faces)),
        "max_vertex_residual": residual,
        "files": written,
    }
    rows = [
        ("rho1 range", f"({surf.rho1_range[0]:g}, {surf.rho1_range[1]:g}]"),
        ("traced slices", len(surf.slices)),
        ("slice points", payload["points"]),
        ("cusps", len(payload["cusps"])),
        ("mesh vertices", payload["vertices"]),
        ("mesh faces", payload["faces"]),
        ("max |S|/scale at vertices", f"{residual:.2e}"),
    ] + [(f"wrote {k}", v) for k, v in written.items()]
    _emit(args, payload, table(["quantity", "value"], rows))
    return 0


def _vector(v, digits=9):
    return str([round(float(x), digits) for x in v])


def cmd_distance(args):
    from . import distance

    m = _robot(args)
    d = distance.distance(m, [args.q1, args.q2, args.q3], method=args.method, resolution=args.resolution)
    rows = [("centre", _vector(d.center)), ("distance", d.distance), ("witness (rho)", _vector(d.witness)),
            ("witness pose (x, y, alpha)", _vector(d.pose)), ("contact", d.contact), ("method", d.method),
            (f"proof that d is exact to {distance.CERTIFY_GAP * m.length_scale:.3g}", d.status)]
    _emit(args, plain(d), table(["quantity", "value"], rows))
    return 0


def _joint_range(args):
    """--range: None (the default range), 2 numbers (every leg) or 6 (lo, hi per leg)."""
    if args.range is None:
        return None
    if len(args.range) == 2:
        return [tuple(args.range)] * 3
    if len(args.range) == 6:
        return [tuple(args.range[i:i + 2]) for i in (0, 2, 4)]
    raise UsageError(f"--range takes 2 numbers (every leg) or 6 (lo hi per leg), got {len(args.range)}")


def box_payload(b):
    """The JSON of a SafeBox: centre, distance, upper_bound, gap, status, contacts, half_widths,
    joint_limits, certificate, and what produced it."""
    o = b.optimality
    return {"start": list(b.start), "center": list(b.center), "distance": b.distance.distance, "upper_bound": o.upper_bound,
            "gap": o.gap, "status": o.status, "stop": o.detail, "boxes_searched": o.boxes, "weights": list(b.distance.weights),
            "contacts": [{"kind": k.kind, "witness": list(k.witness), "config": list(k.config), "multipliers": list(k.multipliers)}
                         for k in b.contacts],
            "half_widths": list(b.half_widths), "joint_limits": [list(lim) for lim in b.joint_limits], "margin": b.margin,
            "certificate": plain(b.certificate), "distance_status": b.distance.status, "optimizer": b.optimizer, "shape": b.shape}


# The options of `box` that only one optimizer reads: given to another, they would be silently ignored.
OPTIMIZER_OPTIONS = {"step": "hooke-jeeves", "reduction": "hooke-jeeves", "final_step": "hooke-jeeves", "method": "hooke-jeeves",
                     "tolerance": "global", "budget": "global", "inside": "global"}


def _optimizer_options(args):
    """The optimizer-specific options given (the others keep the API's defaults), checked against --optimizer."""
    given = {name: getattr(args, name) for name in OPTIMIZER_OPTIONS if getattr(args, name) is not None and getattr(args, name) is not False}
    for name in given:
        if args.optimizer != OPTIMIZER_OPTIONS[name]:
            raise UsageError(f"--{name.replace('_', '-')} applies to --optimizer {OPTIMIZER_OPTIONS[name]}, not {args.optimizer}")
    return given


def cmd_box(args):
    from . import boxes

    m = _robot(args)
    start = [args.q1, args.q2, args.q3]
    bounds = _joint_range(args)
    options = _optimizer_options(args)
    if args.shape == "cube":
        b = boxes.optimize_cube(m, start, optimizer=args.optimizer, margin=args.margin, bounds=bounds, **options)
    elif args.optimizer == "ascent":
        b = boxes.optimize_box(m, start, margin=args.margin, bounds=bounds)
    else:
        raise UsageError("--shape box takes --optimizer ascent (a box's shape is optimized locally)")
    o = b.optimality
    rows = [("start", _vector(b.start, 6)), ("optimized centre", _vector(b.center, 6)),
            ("exact distance d (before margin)", b.distance.distance),
            ("contacts", ", ".join(k.kind for k in b.contacts) or b.distance.contact)]
    if o.upper_bound is not None:
        rows += [("largest cube over the range", f"{o.status}: d <= {o.upper_bound:.6f}, gap {o.gap:.6f} ({o.boxes} boxes)")]
    else:
        rows += [("optimality", f"local ({o.detail})")]
    rows += [("margin s", b.margin), ("half-widths (d - s) w", _vector(b.half_widths, 6))]
    rows += [(f"rho{i + 1} limits", f"[{lo:.6f}, {hi:.6f}]") for i, (lo, hi) in enumerate(b.joint_limits)]
    rows += [("certificate", f"{b.certificate.status} ({b.certificate.boxes} sub-boxes)"),
             ("assembly modes in the box", str(b.certificate.modes) if b.certificate.modes is not None else "-")]
    _emit(args, box_payload(b), table(["quantity", "value"], rows))
    return 0


def cmd_certify(args):
    from . import certify

    m = _robot(args)
    c = certify.box(m, args.center, args.half_widths, max_boxes=args.budget)
    rows = [("status", c.status), ("sub-boxes examined", c.boxes),
            ("witness (rho)", _vector(c.witness) if c.witness else "-"),
            ("witness pose", _vector(c.witness_pose) if c.witness_pose else "-"),
            ("assembly modes", str(c.modes) if c.modes is not None else "-")]
    _emit(args, plain(c), table(["quantity", "value"], rows))
    return 0


def _motion_payload(motion):
    """The JSON of a tracked motion (rprsym path, and mode-change's `tracked`)."""
    c = motion.crossing
    return {"status": motion.status, "certified": motion.certified, "start_mode": motion.start_mode, "end_mode": motion.end_mode,
            "end_pose": list(motion.end_pose), "min_closeness": motion.min_closeness, "det_a_bound": motion.det_a_bound,
            "steps": motion.steps, "rejected_steps": motion.rejected, "reason": motion.reason,
            "crossing": None if c is None else {"s": c.s, "rho": list(c.rho), "pose": list(c.pose), "radius": list(c.radius),
                                                "aspects": list(c.aspects)},
            "samples": [{"s": x.s, "rho": list(x.rho), "pose": list(x.pose), "det_a": x.det_a, "aspect": x.aspect,
                         "closeness": x.closeness} for x in motion.samples]}


def _motion_rows(motion):
    c = motion.crossing
    return [("status", motion.status + (" (certified)" if motion.certified else "")),
            ("start mode", motion.start_mode), ("end mode", motion.end_mode if motion.end_mode else "-"),
            ("end pose (x, y, alpha)", _vector(motion.end_pose, 6)),
            ("min closeness sigma_min(N)", f"{motion.min_closeness:.6g}"),
            ("|det A| certified >=", f"{motion.det_a_bound:.6g}"),
            ("certified steps (rejected)", f"{motion.steps} ({motion.rejected})"),
            ("crossing s, rho", "-" if c is None else f"s = {c.s:.9g}, rho = {_vector(c.rho, 6)}"),
            ("crossing pose", "-" if c is None else _vector(c.pose, 6))] + ([("reason", motion.reason)] if motion.reason else [])


def _motion_outputs(args, robot, motion):
    """--plot and --animate of `path` and `mode-change` (paths checked by _check_motion_outputs)."""
    from . import motion_plots, plots, slices

    if args.plot is not None:
        s = slices.trace(robot, float(motion.waypoints[0][0]))
        plots.save(motion_plots.motion_figure(robot.manipulator, motion, s, slices.regions(s, resolution=120)), args.plot)
    if args.animate is not None:
        motion_plots.animation_gif(robot.manipulator, motion, args.animate)


def _check_motion_outputs(args):
    from . import motion_plots, plots

    if args.plot is not None:
        plots.check_path(args.plot)
    if args.animate is not None:
        motion_plots.check_gif(args.animate)


def cmd_path(args):
    from . import tracking, waypoints

    robot = _robot(args)
    _check_motion_outputs(args)
    w = waypoints.read_csv(args.waypoints)
    motion = tracking.track(robot, w, start_mode=args.start_mode, start_pose=args.start_pose)
    _motion_outputs(args, robot, motion)
    _emit(args, _motion_payload(motion), f"tracked motion along {len(w)} waypoints\n" + table(["quantity", "value"], _motion_rows(motion)))
    return 0


def cmd_mode_change(args):
    from . import planning

    robot = _robot(args)
    _check_motion_outputs(args)
    rho = [args.rho1, args.rho2, args.rho3]
    plan = planning.mode_change(robot, rho, args.from_mode, args.to_mode)
    payload = {"status": plan.status, "reason": plan.reason, "rho": rho, "from": plan.from_mode, "to": plan.to_mode,
               "aspects": list(plan.aspects), "loop": plan.loop, "loops_screened": plan.searched,
               "waypoints": None if plan.waypoints is None else plan.waypoints.tolist(),
               "tracked": None if plan.motion is None else _motion_payload(plan.motion)}
    rows = [("status", plan.status), ("reason", plan.reason), ("aspects (det A signs)", f"{plan.aspects[0]:+d}, {plan.aspects[1]:+d}"),
            ("loop", plan.loop or "-"), ("loops screened", plan.searched)]
    if plan.motion is not None:
        rows += _motion_rows(plan.motion)
        _motion_outputs(args, robot, plan.motion)
    _emit(args, payload, f"assembly-mode change {plan.from_mode} -> {plan.to_mode} at rho = {rho}\n" + table(["quantity", "value"], rows))
    return 0


def cmd_examples(args):
    from tqdm import tqdm

    from . import examples

    m = _robot(args)
    settings = examples.Settings.scaled(m)
    payload, text = {}, []
    for e in tqdm(examples.paper_examples(m), desc="examples", unit="example", disable=args.json):
        summary = examples.summary(e, examples.run(m, e, settings))
        payload[e.name] = summary
        rows = [[to_text(c) for c in row] for row in examples.comparison(summary, settings.resolution, settings.global_radius)]
        text.append(f"Example {e.name[2:]}: Q0 = {_vector(e.q0, 6)}\n" + table([to_text(c) for c in examples.COLUMNS], rows))
    _emit(args, payload, "\n\n".join(text))
    return 0


def cmd_reproduce(args):
    if args.q0 and len(args.q0) % 3:
        raise UsageError(f"--q0 takes 3 numbers per centre, got {len(args.q0)}")
    q0s = [args.q0[i:i + 3] for i in range(0, len(args.q0), 3)] if args.q0 else None
    require("jinja2", "plotly", "latex2mathml", "skimage", "trimesh", purpose="rprsym reproduce")
    from .report import check_directory, reproduce

    robot = _robot(args)
    check_directory(args.out)
    outcome = reproduce(robot, args.out, q0s, progress=not args.json, pdf=not args.no_pdf)
    res, t = outcome.results, outcome.timings
    rows = []
    for name, e in res["examples"].items():
        best = e[e["best"]] if e["best"] else None
        rows.append((name, _fmt_vec(e["q0"]), e["exact_at_q0"]["distance"], e.get("published_cube", {}).get("status", ""),
                     _fmt_vec(best["center"]) if best else "", best["half_width"] if best else math.nan,
                     best["certificate"]["status"] if best else "none"))
    files = list(outcome.files)
    payload = {"directory": str(outcome.directory), "files": files, "timings": t, "pdf": str(outcome.pdf) if outcome.pdf else None,
               "pdf_message": outcome.pdf_message, "examples": {r[0]: dict(zip(["q0", "exact_at_q0", "paper_cube", "center", "half_width", "certificate"], r[1:])) for r in rows}}
    text = (table(["example", "Q0", "d exact at Q0", "paper's cube", "best cube centre", "half-width", "certificate"], rows)
            + f"\n\nwrote {len(files)} files to {outcome.directory}/ (report.tex, {'report.pdf, ' if outcome.pdf else ''}index.html, results.json, timings.json, surface.ply, figures/)"
            + f"\nrun time {t['total']:.1f} s on {plural(t['cpus'], 'CPU')} without the LaTeX compile ({t['latex']})"
            + (f"\n{outcome.pdf_message}" if outcome.pdf_message else ""))
    _emit(args, payload, text)
    return 0


def _fmt_vec(v):
    return "(" + ", ".join(f"{x:.4f}" for x in v) + ")"


def cmd_workspace(args):
    from . import plots, workspace

    m = _robot(args)
    require("skimage", purpose="rprsym workspace")
    if args.plot is not None:
        plots.check_path(args.plot)
    im = workspace.image(m, args.center, args.half_widths, grid=args.grid)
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
        plots.save(plots.workspace_figure(im), args.plot)
    rows = [(i + 1, f"{c['aspect']:+d}", c["volume"], c["volume_error"], c["mesh_volume"],
             float(np.prod([hi - lo for lo, hi in c["regular_box"]])), c["regular_disc"]["radius"] or 0.0)
            for i, c in enumerate(comps)]
    constant = {True: "yes", False: "no", None: "unknown"}[im.aspects_constant]
    text = (f"box {im.box_status}; {plural(len(comps), 'component')}; one aspect each (proved by the certificate): {constant}\n"
            + table(["#", "aspect", "volume (MC)", "+-", "volume (mesh)", "regular box vol.", "disc radius"], rows))
    _emit(args, payload, text)
    return 0


def cmd_sweep(args):
    from . import design, plots

    params = dict(design.parse_param(p) for p in args.param)
    if len(params) != len(args.param):
        raise RprsymError("a parameter is given twice")
    base = _robot(args).manipulator
    settings = design.Settings(margin=args.margin_fraction)
    if args.tolerance_fraction is not None:
        settings = dataclasses.replace(settings, tolerance=args.tolerance_fraction)
    design.grid(params)  # its size is checked before the output folder and the work
    if args.out is not None:
        design.check_out_dir(args.out)
        if len(params) == 2:
            plots.check_path(f"{args.out}/sweep_map.png")
    rows = design.sweep(params, settings, backend=args.backend, out_dir=args.out, workers=args.workers,
                        scheduler=args.scheduler, progress=not args.json, base=base)
    if args.out is not None and len(params) == 2:
        x, y = list(params)
        plots.save(plots.sweep_map(rows, x, y, base), f"{args.out}/sweep_map.png")
    names = list(params)
    table_rows = [tuple(r[n] for n in names) + (r["status"], "" if r["half_width"] is None else r["half_width"],
                  r["seconds"], r["reason"][:60]) for r in rows]
    text = table(names + ["status", "half-width", "seconds", "reason"], table_rows)
    _emit(args, {"rows": rows, "parameters": params, "backend": args.backend}, text)
    return 0


def _motion_options(p):
    p.add_argument("--plot", metavar="FILE", help="the path on its slice, the robot, the closeness (.png, .pdf, .svg)")
    p.add_argument("--animate", metavar="FILE.gif", help="an animation of the motion")


def build_parser():
    parser = _Parser(prog="rprsym", description="Singularities of planar 3-RPR parallel manipulators.")
    parser.add_argument("--version", action="version", version=f"rprsym {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    output_format = _Parser(add_help=False)
    output_format.add_argument("--json", action="store_true", help="print JSON instead of a table")
    common = _Parser(add_help=False, parents=[output_format])
    common.add_argument("--geometry", metavar="FILE.toml", help="robot geometry (default: the paper's robot)")

    p = sub.add_parser("derive", parents=[output_format], help="run the SymPy derivations and print their checks")
    p.add_argument("--write", action="store_true", help="also regenerate rprsym/_generated (kernels and LaTeX fragments)")
    p.set_defaults(func=cmd_derive)

    p = sub.add_parser("ik", parents=[common], help="inverse kinematics of a pose (x, y, alpha [rad])")
    for name in ("x", "y", "alpha"):
        p.add_argument(name, type=_number)
    p.set_defaults(func=cmd_ik)

    p = sub.add_parser("dk", parents=[common], help="all assembly modes of a joint vector")
    for name in ("rho1", "rho2", "rho3"):
        p.add_argument(name, type=_number)
    p.set_defaults(func=cmd_dk)

    p = sub.add_parser("slice", parents=[common], help="singular curves, cusps and mode regions of a slice rho1 = const")
    p.add_argument("rho1", type=_number)
    p.add_argument("--plot", metavar="FILE", help="write the Fig. 3 equivalent (.png, .pdf, .svg)")
    p.add_argument("--resolution", type=_positive_int, default=200, help="grid for the mode regions (default 200)")
    p.set_defaults(func=cmd_slice)

    p = sub.add_parser("surface", parents=[common], help="the joint-space singularity surface for rho1 in (A, B]")
    p.add_argument("--rho1-min", type=_number, default=0.0)
    p.add_argument("--rho1-max", type=_number, help="default 2.4 L, L the robot's length scale (50 for the paper's robot)")
    p.add_argument("--slices", type=_positive_int, default=50, help="traced slices (default 50)")
    p.add_argument("--levels", type=_positive_int, default=100, help="rho1 levels of the mesh (default 100)")
    p.add_argument("--mesh", metavar="FILE", help="write the mesh (.ply, .stl, .obj)")
    p.add_argument("--points", metavar="FILE.npz", help="write the traced slice points")
    p.add_argument("--plot", metavar="FILE", help="write the Fig. 4 equivalent (.png, .pdf, .svg)")
    p.set_defaults(func=cmd_surface)

    p = sub.add_parser("distance", parents=[common], help="Chebyshev distance from a joint vector to the singularities")
    for name in ("q1", "q2", "q3"):
        p.add_argument(name, type=_number)
    p.add_argument("--method", choices=["exact", "sampled"], default="exact")
    p.add_argument("--resolution", type=_number, help="sampled surface spacing (default L / 40, L the robot's length scale)")
    p.set_defaults(func=cmd_distance)

    p = sub.add_parser("box", parents=[common], help="maximal singularity-free cube or box and its joint limits")
    for name in ("q1", "q2", "q3"):
        p.add_argument(name, type=_number)
    p.add_argument("--optimizer", choices=["ascent", "hooke-jeeves", "global"], default="ascent",
                   help="ascent: local max-min ascent (default); hooke-jeeves: the paper's; global: the certified largest cube")
    p.add_argument("--shape", choices=["cube", "box"], default="cube")
    p.add_argument("--range", type=_number, nargs="+", metavar="RHO",
                   help="joint range of the centre: LO HI for every leg, or LO1 HI1 LO2 HI2 LO3 HI3 (default [0.2 L, 2.5 L])")
    p.add_argument("--inside", action="store_true", help="global: the whole cube must lie inside the range")
    p.add_argument("--tolerance", type=_number, help="global: the gap to prove (default L / 10000)")
    p.add_argument("--budget", type=_positive_int, help="global: boxes of centres before 'undecided' (default 100000)")
    p.add_argument("--method", choices=["exact", "sampled"], help="distance for Hooke-Jeeves (default exact)")
    p.add_argument("--margin", type=_number, help="security value s of Eq. (9) (default L / 200, L the robot's length scale)")
    p.add_argument("--step", type=_number, help="Hooke-Jeeves initial step (default L / 20)")
    p.add_argument("--reduction", type=_number, help="Hooke-Jeeves step reduction factor (default 0.5)")
    p.add_argument("--final-step", type=_number, help="Hooke-Jeeves final step (default L / 20000)")
    p.set_defaults(func=cmd_box)

    p = sub.add_parser("workspace", parents=[common], help="DK images of a joint-space box: components, aspects, regular workspace")
    p.add_argument("--center", type=_number, nargs=3, required=True, metavar="Q")
    p.add_argument("--half-widths", type=_number, nargs=3, required=True, metavar="H")
    p.add_argument("--grid", type=_positive_int, default=128, help="voxels per axis (default 128)")
    p.add_argument("--plot", metavar="FILE", help="write the Fig. 6 / Fig. 9 equivalent")
    p.set_defaults(func=cmd_workspace)

    p = sub.add_parser("sweep", parents=[common], help="largest certified cube over a grid of link dimensions")
    p.add_argument("--param", action="append", required=True, metavar="NAME=START:STOP:COUNT",
                   help="a swept parameter (a2x, a3x, a3y, d1, d2, d3 or scale); repeat for a grid")
    p.add_argument("--backend", choices=["serial", "processes", "dask"], default="serial")
    p.add_argument("--scheduler", metavar="ADDRESS", help="dask scheduler address (default: a local cluster)")
    p.add_argument("--workers", type=_positive_int, default=2)
    p.add_argument("--margin-fraction", type=_number, default=0.005,
                   help="security value s of Eq. (9) as a fraction of each robot's length scale L (default 0.005)")
    p.add_argument("--tolerance-fraction", type=_number,
                   help="the gap each robot's certified search proves, a fraction of its L (default 0.001)")
    p.add_argument("--out", metavar="DIR", help="write sweep.csv, sweep.jsonl (resumable) and the map")
    p.set_defaults(func=cmd_sweep)

    p = sub.add_parser("examples", parents=[common], help="Examples 1 and 2 of Section V.B, paper vs computed (Q0 scaled to another robot)")
    p.set_defaults(func=cmd_examples)

    p = sub.add_parser("path", parents=[common], help="track an assembly mode along a joint path, every step certified")
    p.add_argument("waypoints", metavar="WAYPOINTS.csv", help="columns rho1, rho2, rho3, a waypoint a row (an optional header line)")
    start = p.add_mutually_exclusive_group(required=True)
    start.add_argument("--start-mode", type=_positive_int, metavar="K", help="the mode at the first waypoint, as rprsym dk numbers them")
    start.add_argument("--start-pose", type=_number, nargs=3, metavar=("X", "Y", "ALPHA"), help="the start pose instead")
    _motion_options(p)
    p.set_defaults(func=cmd_path)

    p = sub.add_parser("mode-change", parents=[common], help="a non-singular assembly-mode change: a closed joint path from K to L")
    for name in ("rho1", "rho2", "rho3"):
        p.add_argument(name, type=_number)
    p.add_argument("--from", dest="from_mode", type=_positive_int, required=True, metavar="K", help="mode at rho (rprsym dk numbering)")
    p.add_argument("--to", dest="to_mode", type=_positive_int, required=True, metavar="L")
    _motion_options(p)
    p.set_defaults(func=cmd_mode_change)

    p = sub.add_parser("reproduce", parents=[common], help="the whole paper: report.tex/pdf, offline index.html, results.json, figures")
    p.add_argument("--out", metavar="DIR", default="reports", help="output directory (default reports/)")
    p.add_argument("--q0", type=_number, nargs="+", metavar="Q", help="initial cube centres, 3 numbers each (default: the paper's, scaled)")
    p.add_argument("--no-pdf", action="store_true", help="do not compile report.pdf")
    p.set_defaults(func=cmd_reproduce)

    p = sub.add_parser("certify", parents=[common], help="prove a joint-space box singularity-free, or refute it")
    p.add_argument("--center", type=_number, nargs=3, required=True, metavar="Q")
    p.add_argument("--half-widths", type=_number, nargs=3, required=True, metavar="H")
    p.add_argument("--budget", type=_positive_int, default=400_000, help="sub-boxes before 'undecided'")
    p.set_defaults(func=cmd_certify)
    return parser


class Terminated(KeyboardInterrupt):
    """SIGTERM, raised in the main thread: handled as Ctrl-C is (process pools stopped, finished work kept)."""


def _terminate(signum, frame):
    raise Terminated


def main(argv=None):
    """Entry point; returns the exit code (0 ok, 1 failed check, 2 bad input, 130/143 interrupted, 141 closed pipe).

    Floating-point warnings are silenced: every input is range-checked first, so what remains
    are the expected ones of sampling far from the robot (a NaN sample that is then discarded).
    """
    in_main = threading.current_thread() is threading.main_thread()
    previous = signal.signal(signal.SIGTERM, _terminate) if in_main else None
    try:
        with warnings.catch_warnings(), np.errstate(all="ignore"):
            warnings.simplefilter("ignore", RuntimeWarning)
            args = build_parser().parse_args(argv)
            return args.func(args)
    except RprsymError as exc:
        print(f"rprsym: error: {exc}", file=sys.stderr)
        return 2
    except Terminated:
        print("rprsym: terminated", file=sys.stderr)
        return 143
    except KeyboardInterrupt:
        print("rprsym: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:
        # the reader went away (| head): nothing more to say; stop Python's flush at exit failing again
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 141
    finally:
        if in_main:
            signal.signal(signal.SIGTERM, previous)


if __name__ == "__main__":
    sys.exit(main())
