"""rprsym: singularities of planar 3-RPR parallel manipulators (Zein, Wenger, Chablat).

The numeric code runs on kernels generated from the SymPy derivations in
derivations/ (rprsym/_generated); it never imports SymPy.
"""

from .errors import (
    GeometryFileError,
    InvalidGeometryError,
    InvalidJointVectorError,
    InvalidPoseError,
    RprsymError,
)
from . import trigpoly
from .geometry import Manipulator
from .kinematics import AssemblyMode, aspect, det_a, direct_kinematics, direct_kinematics_batch, leg_lengths

__version__ = "0.1.0"
__all__ = [
    "AssemblyMode",
    "GeometryFileError",
    "InvalidGeometryError",
    "InvalidJointVectorError",
    "InvalidPoseError",
    "Manipulator",
    "RprsymError",
    "aspect",
    "det_a",
    "direct_kinematics",
    "direct_kinematics_batch",
    "leg_lengths",
    "trigpoly",
]
