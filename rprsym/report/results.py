"""results.json: every number of the report, collected from the raw task results.

The report's text and tables are built from this dictionary alone, so a number that is in
the report is in results.json.  Nothing here depends on the clock: wall times go to
timings.json (see `rprsym.report.reproduce`).
"""

import importlib.metadata
import platform

import numpy as np

from .. import kernels
from ..core.jsonable import plain
from ..cubes import examples
from ..version import __version__
from . import compute

PACKAGES = ("numpy", "scipy", "matplotlib", "python-flint", "scikit-image", "trimesh", "jinja2", "plotly", "latex2mathml", "tqdm", "threadpoolctl")


def _robot(robot):
    m = robot.manipulator
    return {"name": m.name, "a2x": m.a2x, "a3x": m.a3x, "a3y": m.a3y, "d1": m.d1, "d2": m.d2, "d3": m.d3,
            "beta": m.beta, "b3": list(m.b3), "scale": robot.length_scale}


def _slice(raw):
    s, regions, residuals = raw
    return {
        "rho1": s.rho1,
        "status": s.status,  # "complete": proved by the ball-arithmetic cover of the torus
        "cover_cells": len(s.completeness.cells) if s.completeness is not None else 0,
        "branches": len(s.branches),
        "vertices": int(sum(len(b.points) for b in s.branches)),
        "turning_points": len(s.turning_points),
        "max_residual": float(residuals.max()) if len(residuals) else 0.0,
        "cusps": [plain(c) for c in s.cusps],
        "regions": [plain(r) for r in regions.regions],  # largest first
        "region_frame": list(regions.frame),
    }


def _surface(raw):
    surf, residuals = raw
    return {"rho1_range": list(surf.rho1_range), "vertices": len(surf.vertices), "faces": len(surf.faces),
            "max_residual": float(residuals.max()), "traced_slices": len(surf.slices)}


def _box(b):
    """A maximal box: its shape weights (product 1), weighted distance, half-widths after the margin."""
    if b is None:
        return None
    return {"center": list(b.center), "weights": list(b.distance.weights), "distance": plain(b.distance),
            "half_widths": list(b.half_widths), "volume": float(np.prod(2 * np.array(b.half_widths))), "margin": b.margin,
            "joint_limits": plain(b.joint_limits), "certificate": plain(b.certificate), "optimality": plain(b.optimality)}


def _optimum(b):
    """The certified largest cube over the joint range."""
    return {"center": list(b.center), "distance": plain(b.distance), "half_width": b.half_widths[0], "margin": b.margin,
            "joint_limits": plain(b.joint_limits), "certificate": plain(b.certificate), "optimality": plain(b.optimality),
            "contacts": [{"kind": k.kind, "witness": list(k.witness), "multipliers": list(k.multipliers)} for k in b.contacts]}


def _landscape(raw):
    if raw is None:
        return None
    S, T, d, u, v = raw
    return {"direction": list(u), "perpendicular": list(v), "max": float(d.max()), "samples": int(d.size)}


def _workspace(raw):
    if raw is None:
        return None
    image, checks, modes = raw
    comps = []
    for c, (box_ok, disc_ok) in zip(image.components, checks):
        comps.append({"aspect": c.aspect, "volume": c.volume, "volume_error": c.volume_error, "mesh_volume": c.mesh_volume,
                      "bbox": plain(c.bbox), "regular_box": plain(c.regular_box), "regular_box_volume": float(np.prod([hi - lo for lo, hi in c.regular_box])),
                      "regular_disc": plain(c.regular_disc), "regular_box_verified": box_ok, "regular_disc_verified": disc_ok})
    return {"center": list(image.center), "half_widths": list(image.half_widths), "box_status": image.box_status,
            "aspects_constant": image.aspects_constant, "components": comps,
            "modes_at_center": [{"x": md.x, "y": md.y, "alpha": md.alpha, "aspect": md.det_sign} for md in modes]}


def _motion(raw, levels):
    """The mode changes at the chosen joint vector: every pair, and the one the report draws."""
    q, modes, pairs = raw
    def pair(m):
        t = m.motion
        return {"from": m.from_mode, "to": m.to_mode, "aspects": list(m.aspects), "status": m.status, "loop": m.loop,
                "steps": t.steps if t else None, "min_closeness": t.min_closeness if t else None,
                "det_a_bound": t.det_a_bound if t else None, "waypoints": len(m.waypoints) if m.waypoints is not None else None}
    shown = compute.showcase(pairs)
    return {"rho": list(q), "pairs": [pair(m) for m in pairs], "levels": list(levels),
            "modes": [{"x": m.x, "y": m.y, "alpha": m.alpha, "aspect": m.det_sign} for m in modes],
            "showcase": None if shown is None else {**pair(shown), "start_pose": list(shown.motion.samples[0].pose),
                                                   "end_pose": list(shown.motion.end_pose)}}


def versions():
    """Versions of Python, rprsym, the libraries used and the SymPy that generated the kernels."""
    out = {"python": platform.python_version(), "rprsym": __version__}
    for name in PACKAGES:
        try:
            out[name] = importlib.metadata.version(name)
        except importlib.metadata.PackageNotFoundError:
            out[name] = None
    out["sympy (kernel generation)"] = kernels.sympy_version()
    return out


def collect(p, raw, tex_engine):
    """The results dictionary of plan `p` from the raw task results (see compute.run)."""
    return {
        "robot": _robot(p.robot),
        "paper_robot": p.paper,
        "settings": p.record,
        "derivations": kernels.derivation_checks(),
        "slice": _slice(raw[("slice",)]),
        "surface": _surface(raw[("surface",)]),
        "examples": {e.name: examples.summary(e, compute.example_results(raw, e.name)) for e in p.examples},
        "workspace": {e.name: _workspace(raw[("workspace", e.name)]) for e in p.examples},
        "boxes": {e.name: _box(raw[("box", e.name)]) for e in p.examples},
        "landscape": {e.name: _landscape(raw[("landscape", e.name)]) for e in p.examples},
        "tolerance": {e.name: raw[("tolerance", e.name)][0] if raw.get(("tolerance", e.name)) is not None else None for e in p.examples},
        "optimum": _optimum(raw[("optimum",)]),
        "motion": _motion(raw[("motion",)], p.detail.motion_levels),
        "versions": {**versions(), "tex": tex_engine},
    }
