"""Every exception rprsym raises, in one hierarchy.

`RprsymError` is the base class: the command line turns any of them into one line on stderr and
exit code 2.  Errors about a value are also `ValueError` (a bad number, file or setting names
the value in its message); the few that are not about a value say what else they are.
"""


class RprsymError(Exception):
    """Base class of every error rprsym raises on bad input or an impossible request."""


# --- values and files ---------------------------------------------------------------------------

class InvalidValueError(RprsymError, ValueError):
    """A number, count or vector that is not what the call needs (the message names it)."""


class InvalidThreadsError(RprsymError, ValueError):
    """A thread count that is not a positive integer."""


class InvalidOutputError(RprsymError, ValueError):
    """An output path that cannot be written (the message names it and why)."""


class MissingExtraError(RprsymError, ImportError):
    """An optional dependency that is not installed (the message names the extra to install)."""


class UsageError(RprsymError, ValueError):
    """A command line that argparse rejects, or options that do not go together."""


# --- the robot and its coordinates --------------------------------------------------------------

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


# --- singular sets, distances, cubes ------------------------------------------------------------

class InvalidSliceError(RprsymError, ValueError):
    """A slice request with a bad value (rho1 not finite or not positive, a bad region grid)."""


class InvalidSurfaceError(RprsymError, ValueError):
    """A bad surface request: empty or inverted range, no slices, a grid beyond the memory limits."""


class InvalidBoxError(RprsymError, ValueError):
    """A joint-space box with a bad center or half-widths, or a bad certificate budget."""


class InvalidCubeError(RprsymError, ValueError):
    """Bad input to a distance, cube or box search: a center, shape weights, margin, optimizer."""


class InvalidSearchError(RprsymError, ValueError):
    """Search settings that cannot work: a pattern search's steps, a tolerance, a budget."""


# --- motions --------------------------------------------------------------------------------------

class InvalidPathError(RprsymError, ValueError):
    """A joint path or start configuration that cannot be tracked (the message names it)."""


class WaypointFileError(RprsymError, ValueError):
    """A waypoint file that cannot be read or is malformed (the message names the file and the line)."""


class InvalidPlanError(RprsymError, ValueError):
    """A planning request that cannot be posed (the message names the value)."""


# --- design studies and the report ----------------------------------------------------------------

class InvalidSweepError(RprsymError, ValueError):
    """A bad parameter specification, sweep request or sweep journal (the message names it)."""


class SweepStoppedError(RprsymError, RuntimeError):
    """A sweep stopped by a failed worker; its finished rows are in the journal."""


class LatexError(RprsymError, RuntimeError):
    """pdflatex failed on report.tex (the message gives its first error)."""


class DerivationError(RprsymError, RuntimeError):
    """The derivations cannot run: SymPy or the derivations/ folder of the source checkout is missing."""


class InvalidProofError(RprsymError, ValueError):
    """A file that is not an rprsym-proof/1 proof (unreadable, not JSON, missing or malformed fields)."""
