"""results.json: every number of the report, collected from the raw task results.

The report's text and tables are built from this dictionary alone, so a number that is in
the report is in results.json.  Nothing here depends on the clock: wall times go to
timings.json (see `rprsym.report.reproduce`).
"""

import dataclasses
import importlib.metadata
import json
import pathlib
import platform

import numpy as np

from .. import __version__, boxes
from ..paper import PAPER
from . import compute

GENERATED = pathlib.Path(__file__).resolve().parent.parent / "_generated"
DERIVATIONS = ("concurrence", "velocity_model", "elimination", "workspace_conic")
PACKAGES = ("numpy", "scipy", "matplotlib", "python-flint", "scikit-image", "trimesh", "jinja2", "plotly", "latex2mathml", "tqdm", "threadpoolctl")


def plain(value):
    """JSON-able copy: dataclasses to dicts, NumPy to Python numbers and lists."""
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        return {f.name: plain(getattr(value, f.name)) for f in dataclasses.fields(value)}
    if isinstance(value, dict):
        return {str(k): plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [plain(v) for v in value]
    if isinstance(value, np.ndarray):
        return plain(value.tolist())
    if isinstance(value, np.generic):
        return value.item()
    return value


def dumps(data):
    """The canonical text of a results dictionary: sorted keys, repr floats, final newline."""
    return json.dumps(data, indent=1, sort_keys=True, allow_nan=False) + "\n"


def _robot(m):
    return {"name": m.name, "a2x": m.a2x, "a3x": m.a3x, "a3y": m.a3y, "d1": m.d1, "d2": m.d2, "d3": m.d3,
            "beta": m.beta, "b3": list(m.b3), "scale": m.scale}


def _slice(raw):
    s, regions, residuals = raw
    return {
        "rho1": s.rho1,
        "branches": len(s.branches),
        "vertices": int(sum(len(b.points) for b in s.branches)),
        "turning_points": len(s.turning_points),
        "max_residual": float(residuals.max()) if len(residuals) else 0.0,
        "cusps": [plain(c) for c in s.cusps],
        "regions": sorted((plain(r) for r in regions.regions), key=lambda r: (-r["area"], r["modes"])),
        "region_resolution": len(regions.rho2),
    }


def _surface(raw):
    surf, residuals = raw
    return {"rho1_range": list(surf.rho1_range), "vertices": len(surf.vertices), "faces": len(surf.faces),
            "max_residual": float(residuals.max()), "traced_slices": len(surf.slices)}


def _cube(b):
    cert = b.certificate
    return {"start": list(b.start), "center": list(b.center), "distance": plain(b.distance), "half_width": b.half_widths[0],
            "margin": b.margin, "joint_limits": plain(b.joint_limits), "certificate": plain(cert), "optimizer": b.optimizer}


def _box(b):
    """A maximal box: its shape weights (product 1), weighted distance, half-widths after the margin."""
    if b is None:
        return None
    return {"center": list(b.center), "weights": list(b.distance.weights), "distance": plain(b.distance),
            "half_widths": list(b.half_widths), "volume": float(np.prod(2 * np.array(b.half_widths))), "margin": b.margin,
            "joint_limits": plain(b.joint_limits), "certificate": plain(b.certificate)}


def _example(example, raw):
    step = {s: raw[("example", example.name, s)] for s in boxes.example_steps(example.published)}
    hj, hj_exact = step["hooke_jeeves_sampled"]
    out = {
        "q0": list(example.q0),
        "sampled_at_q0": plain(step["sampled_at_q0"]),
        "exact_at_q0": plain(step["exact_at_q0"]),
        "hooke_jeeves_sampled": {"center": list(hj.x), "value": hj.value, "evaluations": hj.evaluations, "final_step": hj.step,
                                 "exact": plain(hj_exact)},
        "hooke_jeeves_exact": _cube(step["hooke_jeeves_exact"]),
        "global": _cube(step["global"]),
    }
    best = compute.best_cube({k: step[k] for k in ("hooke_jeeves_exact", "global")})
    out["best"] = None if best is None else "hooke_jeeves_exact" if best is step["hooke_jeeves_exact"] else "global"
    if example.published is not None:
        n = example.name
        out["paper"] = {k: plain(PAPER[f"{n}.{k}"]) for k in ("Q0", "dmin_at_Q0", "edge_at_Q0", "dmin_optimized", "center_optimized", "margin", "dmin_after_margin")}
        out["published_cube"] = plain(step["published_cube"])
        out["exact_at_published_center"] = plain(step["exact_at_published_center"])
    return out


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


def derivation_checks():
    """The exact checks of every derivation, as recorded when its kernels were generated."""
    return {name: json.loads((GENERATED / "tex" / f"{name}.json").read_text())["checks"] for name in DERIVATIONS}


def versions():
    """Versions of Python, rprsym, the libraries used and the SymPy that generated the kernels."""
    out = {"python": platform.python_version(), "rprsym": __version__}
    for name in PACKAGES:
        try:
            out[name] = importlib.metadata.version(name)
        except importlib.metadata.PackageNotFoundError:
            out[name] = None
    header = (GENERATED / "pose.py").read_text().splitlines()[:6]
    out["sympy (kernel generation)"] = next((line.split("SymPy ")[1].split(";")[0] for line in header if "SymPy " in line), None)
    return out


def collect(p, raw, tex_engine):
    """The results dictionary of plan `p` from the raw task results (see compute.run)."""
    return {
        "robot": _robot(p.manipulator),
        "paper_robot": p.paper,
        "settings": p.settings,
        "derivations": derivation_checks(),
        "slice": _slice(raw[("slice",)]),
        "surface": _surface(raw[("surface",)]),
        "examples": {e.name: _example(e, raw) for e in p.examples},
        "workspace": {e.name: _workspace(raw[("workspace", e.name)]) for e in p.examples},
        "boxes": {e.name: _box(raw[("box", e.name)]) for e in p.examples},
        "versions": {**versions(), "tex": tex_engine},
    }
