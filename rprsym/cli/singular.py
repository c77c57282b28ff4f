"""`rprsym slice` and `rprsym surface`: a slice's singular curves, cusps and mode regions; the surface."""

import sys

from ..core import output, proof_files
from ..core.checks import require
from ..core.jsonable import plain
from ..core.markup import plural
from ..plotting import files, joint_space
from ..singular import surface
from ..singular.evidence import slice_proof
from ..singular.regions import mode_regions
from ..singular.tracer import trace_slice
from .proofs import written
from .tables import emit, in_unit, robot_of, table


def _completeness(s):
    """The completeness proof's summary: status, cells of the cover, undecided area (rad^2)."""
    c = s.completeness
    if c is None:
        return {"status": "undecided", "cells": 0, "undecided_area": None, "missed": []}
    return {"status": c.status, "cells": len(c.cells), "undecided_area": c.undecided_area, "missed": [list(m) for m in c.missed]}


def _said(c):
    if c["status"] == "complete":
        return f"proved complete (a ball-arithmetic cover of the torus, {plural(c['cells'], 'cell')})"
    area = "" if c["undecided_area"] is None else f", {c['undecided_area']:.3g} rad^2 of the torus left"
    return f"completeness undecided{area}: a branch may be missing"


def cmd_slice(args):
    robot = robot_of(args)
    if args.plot is not None:
        files.check_path(args.plot)
    if args.proof is not None:
        proof_files.check_path(args.proof)
    s = trace_slice(robot, args.rho1)
    if args.grid is not None:
        print("rprsym: warning: --grid is deprecated and ignored: the regions come from the traced curves", file=sys.stderr)
    regions = mode_regions(s)
    payload = {
        "rho1": s.rho1,
        "geometry": robot.manipulator.name,
        "branches": [b.points.tolist() for b in s.branches],
        "status": s.status,
        "completeness": _completeness(s),
        "cusps": [list(c.rho[1:]) for c in s.cusps],
        "cusps_proved": [c.box is not None for c in s.cusps],
        "turning_points": s.turning_points.tolist(),
        "regions": plain(regions.regions),
        "frame": list(regions.frame),
    }
    if args.plot is not None:
        files.save(joint_space.slice_figure(s, regions), args.plot)
    rows = [(i + 1, len(b.points), float(b.points[:, 0].min()), float(b.points[:, 0].max()), float(b.points[:, 1].min()),
             float(b.points[:, 1].max())) for i, b in enumerate(s.branches)]
    text = (
        f"slice rho1 = {s.rho1:g}: {plural(len(s.branches), 'branch', 'branches')}, {plural(len(s.cusps), 'cusp')}; "
        f"{_said(payload['completeness'])}\n"
        + table(["branch", "vertices", *(in_unit(robot, f"rho{i} {end}") for i in (2, 3) for end in ("min", "max"))], rows)
        + "\n\n"
        + table(["cusp", in_unit(robot, "rho2"), in_unit(robot, "rho3"), "|P|", "|P'|", "|P''|", "triple root"],
                [(i + 1, c.rho[1], c.rho[2], *c.triple_root, "proved" if c.box is not None else "undecided") for i, c in enumerate(s.cusps)])
        + "\n\n"
        + f"regions of the frame rho2 in [{regions.frame[0]:.6g}, {regions.frame[1]:.6g}], rho3 in [{regions.frame[2]:.6g}, "
        f"{regions.frame[3]:.6g}] (area {regions.area:.6g}; each region's mode count proved at its point, the farthest from its boundary)\n"
        + table(["region", "modes", "proved", in_unit(robot, "area", 2), "share", in_unit(robot, "rho2"), in_unit(robot, "rho3"),
                 in_unit(robot, "clearance")],
                [(i + 1, r.modes, "yes" if r.proved else "no", r.area, f"{r.area / regions.area:.2%}", *r.point, r.clearance)
                 for i, r in enumerate(regions.regions)])
    )
    rows = written(args, slice_proof(robot, s), s.status)
    if rows:
        payload["proof"] = rows[0][1]
        text += f"\n\nproof: {rows[0][1]}"
    emit(args, payload, text)
    return 0


def cmd_surface(args):
    robot = robot_of(args)
    require("skimage", *(["trimesh"] if args.mesh else []), purpose="rprsym surface")
    paths = {"mesh": surface.mesh_path, "points": surface.points_path, "plot": files.check_path,
             "explore": lambda path: output.file(path, {".html"}, "slice explorer")}
    for name, check in paths.items():
        if getattr(args, name) is not None:
            check(getattr(args, name))
    rho1_max = args.rho1_max if args.rho1_max is not None else surface.DEFAULT_RANGE * robot.length_scale
    surf = surface.build_surface(robot, (args.rho1_min, rho1_max), slices=args.slices, levels=args.levels, progress=not args.json)
    residual = float(surface.surface_residuals(surf).max()) if len(surf.vertices) else 0.0
    written = {}
    if args.mesh is not None:
        written["mesh"] = str(surf.save_mesh(args.mesh))
    if args.points is not None:
        written["points"] = str(surf.save_points(args.points))
    if args.plot is not None:
        written["plot"] = str(files.save(joint_space.surface_figure(surf), args.plot))
    if args.explore is not None:
        views = [(s.rho1, [b.points for b in s.branches], [c.rho[1:] for c in s.cusps], mode_regions(s)) for s in surf.slices]
        page = "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>slices</title></head><body>\n" + \
            joint_space.slice_explorer_html(views, robot.manipulator.unit, include_plotlyjs=True) + "\n</body></html>\n"
        written["explore"] = str(output.write_text(args.explore, page))
    payload = {
        "rho1_range": list(surf.rho1_range),
        "geometry": robot.manipulator.name,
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
    emit(args, payload, table(["quantity", "value"], rows))
    return 0
