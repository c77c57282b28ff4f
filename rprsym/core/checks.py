"""Checks of user input, in one place: numbers, counts and vectors within the magnitudes the numerics
support, and the optional extras a command needs.

Every check raises a subclass of RprsymError naming the value (and, where a limit applies, the
limit), so the command line prints one line and exits 2, and the API raises an error that is
also a ValueError.  Magnitudes: a geometry's lengths are at most MAX_LENGTH and its length scale
L at least MIN_SCALE (the kernels multiply up to eight lengths and the direct kinematics' polynomial
sixteen, which must stay finite and normal in double precision); joint vectors, poses and centers lie within REACH x L of the base.
"""

import importlib.util
import math
import numbers
import os
import pathlib
import stat

import numpy as np

from .errors import InvalidValueError, MissingExtraError

# The direct kinematics' polynomial multiplies up to sixteen lengths: with L in [1e-15, 1e15] its
# coefficients stay normal doubles (at 2e-29 they underflowed, and a robot had 0 modes, silently)
MAX_LENGTH = 1e15
MIN_SCALE = 1e-15
REACH = 1e4  # joint vectors and positions: |v| <= REACH x L (the workspace spans a few L)
MAX_ANGLE = 1e6  # rad: larger angles lose every digit of their remainder modulo 2 pi


def number(value, name, error=InvalidValueError):
    """A finite real number as a float: int, float or a NumPy real; not a bool, a string or a complex."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Real):
        raise error(f"{name} must be a number, got {value!r}")
    try:
        out = float(value)
    except OverflowError:
        digits = str(abs(int(value)))  # only an int too large for a float lands here
        raise error(f"{name} = {digits[:3]}...{digits[-3:]} ({len(digits)} digits) is out of range (magnitudes up to {MAX_LENGTH:g})") from None
    if not math.isfinite(out):
        raise error(f"{name} = {value!r} is not finite")
    return out


def positive(value, name, error=InvalidValueError, low=None, high=None):
    """A finite number > 0, optionally within [low, high] (the limits named in the message)."""
    out = number(value, name, error)
    if out <= 0:
        raise error(f"{name} = {out!r} must be > 0")
    if low is not None and out < low:
        raise error(f"{name} = {out!r} is below the supported {low:.3g}")
    if high is not None and out > high:
        raise error(f"{name} = {out!r} is above the supported {high:.3g}")
    return out


def count(value, name, low=1, high=None, error=InvalidValueError):
    """An integer within [low, high]: int or NumPy integer, not a bool or a float."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Integral):
        raise error(f"{name} must be an integer, got {value!r}")
    out = int(value)
    if out < low:
        raise error(f"{name} = {out} must be >= {low}")
    if high is not None and out > high:
        raise error(f"{name} = {out} is above the limit {high}")
    return out


def vector(values, name, error=InvalidValueError, length=3):
    """A float array (..., length) of finite real numbers (no bools, strings, complex numbers); with
    length None, a 1-d array of any length."""
    if isinstance(values, (str, bytes, dict, set)) or values is None:
        raise error(f"{name} must be {length or 'some'} numbers, got {values!r}")
    try:
        raw = np.asarray(values)
    except (TypeError, ValueError):
        raise error(f"{name} must be {length} numbers, got {values!r}") from None
    if raw.dtype == bool or raw.dtype.kind not in "iuf":
        raise error(f"{name} must be {length} real numbers, got {values!r}")
    with np.errstate(over="ignore"):
        arr = raw.astype(float)
    if length is None and arr.ndim != 1:
        raise error(f"{name} must be a list of numbers, got shape {arr.shape}")
    if length is not None and arr.shape[-1:] != (length,):
        raise error(f"{name} must have a last axis of length {length}, got shape {arr.shape}")
    finite = np.isfinite(arr)
    if not finite.all():
        bad = arr[~finite.all(axis=-1)][0] if arr.ndim > 1 else arr
        raise error(f"{name} {bad.tolist()} is not finite")
    return arr


def within(arr, limit, name, error=InvalidValueError, what="magnitude"):
    """arr itself, unless some |entry| exceeds limit (the first offending row is named)."""
    big = np.abs(arr) > limit
    if big.any():
        bad = arr[big.any(axis=-1)][0] if arr.ndim > 1 else arr
        raise error(f"{name} {bad.tolist()} has a {what} above the supported {limit:.3g}")
    return arr


def read_regular_file(path, what, error, max_size):
    """The bytes of a regular file of at most max_size bytes; `error` naming the file (as `what`) for a
    path that is empty or not a path, missing, not a regular file (a FIFO or a device is refused
    before it is opened: reading it could block or never end), too large or unreadable."""
    if path is None or not isinstance(path, (str, os.PathLike)) or str(path) == "":
        raise error(f"{what} must be a path, got {path!r}")
    path = pathlib.Path(path)
    try:
        info = path.stat()
        if not stat.S_ISREG(info.st_mode):
            raise error(f"{what} {path} is not a regular file")
        if info.st_size > max_size:
            raise error(f"{what} {path} is {info.st_size} bytes: more than {max_size} is not a {what}")
        return path.read_bytes()
    except OSError as exc:
        raise error(f"cannot read {what} {path}: {exc.strerror or exc}") from None


# Optional dependencies: module -> (the package pip installs, the extra of rprsym that has it).
EXTRAS = {
    "skimage": ("scikit-image", "mesh"),
    "trimesh": ("trimesh", "mesh"),
    "jinja2": ("jinja2", "report"),
    "plotly": ("plotly", "report"),
    "latex2mathml": ("latex2mathml", "report"),
    "dask.distributed": ("dask[distributed]", "dask"),
    "sympy": ("sympy", "derive"),
}


def require(*modules, purpose):
    """MissingExtraError naming the extra to install unless every module is importable; call it before the work."""
    for module in modules:
        try:
            found = importlib.util.find_spec(module) is not None
        except (ImportError, ValueError):
            found = False
        if not found:
            package, extra = EXTRAS[module]
            raise MissingExtraError(f"{purpose} needs {package}: pip install 'rprsym[{extra}]'")
