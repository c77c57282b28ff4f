"""Exceptions raised by rprsym.  The CLI turns any RprsymError into a one-line message and exit code 2."""


class RprsymError(Exception):
    """Base class of every error rprsym raises on bad input."""


class InvalidGeometryError(RprsymError, ValueError):
    """A manipulator geometry that is not a valid 3-RPR robot (the message names the value)."""


class GeometryFileError(RprsymError, ValueError):
    """A geometry TOML file that cannot be read: missing, malformed, or with missing or unknown keys."""


class InvalidPoseError(RprsymError, ValueError):
    """A platform pose (x, y, alpha) that is not finite or has the wrong shape."""


class InvalidJointVectorError(RprsymError, ValueError):
    """A joint vector (rho1, rho2, rho3) that is not finite, not positive, or has the wrong shape."""


class InvalidLengthError(RprsymError, ValueError):
    """A length setting (resolution, step, margin, ...) that is not a finite number > 0."""


class InvalidRangeError(RprsymError, ValueError):
    """A joint range (actuator strokes) that is not 3 finite pairs 0 < lo < hi."""
