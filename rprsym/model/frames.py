"""A robot given in its designer's own frame: the base's points in world coordinates, the platform's in
the platform's own coordinates, and the transforms of poses between that frame and rprsym's.

rprsym's frame has its origin at A1 and its x-axis through A2; its pose (x, y, alpha) is B1's position
and the angle of B1 -> B2, and B3 lies to the left of B1 -> B2.  A designer's pose (X, Y, Theta) is
their platform frame's origin and angle in their world frame.  `Frame.of(A1, A2, A3, B1, B2, B3)`
finds the rprsym robot of those points and the transforms: a rotation and a translation of the world,
a rigid offset of the platform, and, when B3 lies to the right of B1 -> B2 (a platform given
clockwise), a reflection of the world across rprsym's x-axis, which leaves every leg length, and so
the whole joint space, unchanged (a reflected pose is (x, -y, -alpha)).
"""

import dataclasses
import math

import numpy as np

from ..core.checks import vector
from ..core.errors import InvalidGeometryError


@dataclasses.dataclass(frozen=True)
class Frame:
    """The transforms between a designer's frame and rprsym's (see the module).

    Attributes
    ----------
    origin : (2,)
        A1 in the world frame.
    angle : float
        The angle of A1 -> A2 from the world's x-axis, rad.
    mirrored : bool
        True when the world is reflected across rprsym's x-axis (the platform was given clockwise).
    offset : (2,)
        B1 in the platform's frame.
    heading : float
        The angle of B1 -> B2 from the platform frame's x-axis, rad.
    lengths : dict
        a2x, a3x, a3y, d1, d2, d3 of the rprsym robot (length unit).
    """

    origin: tuple
    angle: float
    mirrored: bool
    offset: tuple
    heading: float
    lengths: dict

    @classmethod
    def of(cls, A1, A2, A3, B1, B2, B3):
        """The frame of six points (each (x, y), length unit): A1, A2, A3 in the world frame, B1, B2, B3 in
        the platform's; InvalidGeometryError naming the value when a point is not two finite numbers or
        A1 = A2 or B1 = B2."""
        a = [vector(p, f"A{i}", InvalidGeometryError, length=2) for i, p in enumerate((A1, A2, A3), 1)]
        b = [vector(p, f"B{i}", InvalidGeometryError, length=2) for i, p in enumerate((B1, B2, B3), 1)]
        u = a[1] - a[0]
        if not np.any(u):
            raise InvalidGeometryError(f"A1 = A2 = {a[0].tolist()}: the base's x-axis (A1 -> A2) is undefined")
        e = b[1] - b[0]
        if not np.any(e):
            raise InvalidGeometryError(f"B1 = B2 = {b[0].tolist()}: the platform's side B1 -> B2 is undefined")
        angle, heading = math.atan2(u[1], u[0]), math.atan2(e[1], e[0])
        mirrored = bool(e[0] * (b[2] - b[0])[1] - e[1] * (b[2] - b[0])[0] < 0)
        frame = cls(tuple(map(float, a[0])), angle, mirrored, tuple(map(float, b[0])), heading, {})
        a3 = frame._world_to_robot(a[2][None])[0]
        lengths = {"a2x": float(np.hypot(*u)), "a3x": float(a3[0]), "a3y": float(a3[1]), "d1": float(np.hypot(*e)),
                   "d2": float(np.hypot(*(b[2] - b[1]))), "d3": float(np.hypot(*(b[2] - b[0])))}
        return dataclasses.replace(frame, lengths=lengths)

    def _world_to_robot(self, points):
        """(n, 2) world points in rprsym's frame."""
        c, s = math.cos(self.angle), math.sin(self.angle)
        d = np.asarray(points, dtype=float) - self.origin
        out = np.column_stack([c * d[:, 0] + s * d[:, 1], -s * d[:, 0] + c * d[:, 1]])
        return out * [1.0, -1.0] if self.mirrored else out

    def _robot_to_world(self, points):
        p = np.asarray(points, dtype=float) * ([1.0, -1.0] if self.mirrored else [1.0, 1.0])
        c, s = math.cos(self.angle), math.sin(self.angle)
        return np.column_stack([c * p[:, 0] - s * p[:, 1], s * p[:, 0] + c * p[:, 1]]) + self.origin

    def to_robot(self, poses):
        """rprsym poses (x, y, alpha) ((..., 3)) of designer poses (X, Y, Theta) ((..., 3))."""
        p = np.asarray(poses, dtype=float)
        flat = p.reshape(-1, 3)
        c, s = np.cos(flat[:, 2]), np.sin(flat[:, 2])
        ox, oy = self.offset
        b1 = flat[:, :2] + np.column_stack([c * ox - s * oy, s * ox + c * oy])  # B1 in the world
        world_alpha = flat[:, 2] + self.heading  # the angle of B1 -> B2 in the world
        alpha = world_alpha - self.angle
        alpha = -alpha if self.mirrored else alpha
        return np.column_stack([self._world_to_robot(b1), alpha]).reshape(p.shape)

    def from_robot(self, poses):
        """Designer poses (X, Y, Theta) ((..., 3)) of rprsym poses (x, y, alpha) ((..., 3))."""
        p = np.asarray(poses, dtype=float)
        flat = p.reshape(-1, 3)
        b1 = self._robot_to_world(flat[:, :2])
        world_alpha = (-flat[:, 2] if self.mirrored else flat[:, 2]) + self.angle
        theta = world_alpha - self.heading
        c, s = np.cos(theta), np.sin(theta)
        ox, oy = self.offset
        origin = b1 - np.column_stack([c * ox - s * oy, s * ox + c * oy])
        return np.column_stack([origin, theta]).reshape(p.shape)
