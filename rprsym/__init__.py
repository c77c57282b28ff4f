"""rprsym: singularities of planar 3-RPR parallel manipulators (Zein, Wenger, Chablat).

The numeric code runs on kernels generated from the SymPy derivations in derivations/
(rprsym.kernels); it never imports SymPy.  `Robot` binds them to one geometry and keeps its
caches; every function taking a robot also accepts a `Manipulator`.

The package is a house of layers, one folder each, every import going down (docs/architecture.md):
core, model, kinematics, singular, distance, cubes, then workspace, motion and design, plotting,
and the report and the command line on top.  This module exports the entry points; each is loaded
when first used (`Manipulator` and `Robot` too), so ``import rprsym`` stays light and
``import rprsym.proofs.checker`` loads nothing of the model or the search.  The documentation site
(docs/, ``python -m sphinx -b html docs docs/_build/html``) is the guide and the reference.
"""

import importlib

from .core.errors import (
    GeometryFileError,
    InvalidBoxError,
    InvalidCubeError,
    InvalidGeometryError,
    InvalidJointVectorError,
    InvalidLengthError,
    InvalidPathError,
    InvalidPoseError,
    InvalidRangeError,
    RprsymError,
)
from .version import __version__ as __version__

# name -> the module that defines it (imported on first access)
ENTRY_POINTS = {
    "Manipulator": "model.geometry",
    "Robot": "model.robot",
    "AssemblyMode": "kinematics.direct",
    "direct_kinematics": "kinematics.direct",
    "direct_kinematics_batch": "kinematics.direct",
    "leg_lengths": "kinematics.inverse",
    "det_a": "kinematics.inverse",
    "aspect": "kinematics.inverse",
    "trace_slice": "singular.tracer",
    "mode_regions": "singular.regions",
    "build_surface": "singular.surface",
    "sampled_distance": "distance.sampled",
    "exact_distance": "distance.exact",
    "certify_box": "distance.certificates",
    "check": "proofs.checker",
    "ascend": "cubes.ascent",
    "largest_cube": "cubes.optimum",
    "optimize_cube": "cubes.boxes",
    "optimize_box": "cubes.boxes",
    "workspace_image": "workspace.images",
    "track": "motion.tracking",
    "mode_change": "motion.mode_change",
    "point_to_point": "motion.point_to_point",
    "sweep": "design.sweep",
}
LAYERS = ("core", "model", "kinematics", "singular", "distance", "cubes", "workspace", "motion", "design", "plotting", "report", "cli")


def __getattr__(name):
    if name in ENTRY_POINTS:
        return getattr(importlib.import_module(f".{ENTRY_POINTS[name]}", __name__), name)
    if name in LAYERS or name == "kernels":
        return importlib.import_module(f".{name}", __name__)
    raise AttributeError(f"module 'rprsym' has no attribute {name!r}")


def __dir__():
    return sorted(set(globals()) | set(ENTRY_POINTS) | set(LAYERS) | {"kernels"})


__all__ = [
    "GeometryFileError",
    "InvalidBoxError",
    "InvalidCubeError",
    "InvalidGeometryError",
    "InvalidJointVectorError",
    "InvalidLengthError",
    "InvalidPathError",
    "InvalidPoseError",
    "InvalidRangeError",
    "RprsymError",
    *sorted(ENTRY_POINTS),
]
