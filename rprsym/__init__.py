"""rprsym: singularities of planar 3-RPR parallel manipulators (Zein, Wenger, Chablat).

The numeric code runs on kernels generated from the SymPy derivations in derivations/
(rprsym.kernels); it never imports SymPy.  `Robot` binds them to one geometry and keeps
its caches; every function taking a robot also accepts a `Manipulator`.
"""

from . import kernels, trigpoly
from .errors import (
    GeometryFileError,
    InvalidGeometryError,
    InvalidJointVectorError,
    InvalidLengthError,
    InvalidPoseError,
    InvalidRangeError,
    RprsymError,
)
from .geometry import Manipulator
from .kinematics import AssemblyMode, aspect, det_a, direct_kinematics, direct_kinematics_batch, leg_lengths
from .model import Robot
from .version import __version__ as __version__

__all__ = [
    "AssemblyMode",
    "GeometryFileError",
    "InvalidGeometryError",
    "InvalidJointVectorError",
    "InvalidLengthError",
    "InvalidPoseError",
    "InvalidRangeError",
    "Manipulator",
    "Robot",
    "RprsymError",
    "aspect",
    "det_a",
    "direct_kinematics",
    "direct_kinematics_batch",
    "kernels",
    "leg_lengths",
    "trigpoly",
]
