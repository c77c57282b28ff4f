"""The per-robot model: one geometry bound to the generated kernels, its coordinates and its caches.

A `Robot` is what every numeric module works on.  It holds

- the geometry (a `Manipulator`) and its length scale L (`length_scale`): every default
  length in rprsym is a fraction of L, so a robot given in metres behaves exactly as the
  same robot in millimetres;
- the kernels of rprsym.kernels with this geometry bound (`robot.kernels.det_a(x, y,
  alpha)`), which broadcast, accept python-flint balls and, like the kernels, do not
  check their input (the functions of rprsym.kinematics do);
- what every module needs from the slice function S(rho1, theta1, alpha) of Section IV:
  its scale and the projection of configurations onto S = 0;
- the conversions between a configuration (rho1, theta1, alpha), a pose (x, y, alpha)
  and a joint vector (rho1, rho2, rho3);
- caches of what is costly and asked for again (the direct-kinematics Fourier matrix,
  traced slices, sampled surfaces): state of the object, not of a module.  Every cached
  array is read-only, so no caller can change what a later caller gets; `clear()`
  empties them.

Two robots are equal when their geometries are (the name is a label and is ignored).  A pickled
robot (sent to a process pool or a Dask worker) carries its geometry only; unpickling it gives the
robot with the caches of the robot of that geometry this process already holds, if any (`share`), so
the tasks a pool sends to one worker reuse what it has computed, and a worker forked after `share`
starts with the parent's caches; its name is its own.  That set is bounded (SHARED robots) and, like every cache here, holds read-only arrays.
"""

import collections
import dataclasses
import functools
import types

import numpy as np

from .. import kernels
from ..core.angles import wrap
from ..core.checks import MAX_ANGLE, REACH, number, vector, within
from ..core.errors import InvalidGeometryError, InvalidJointVectorError, InvalidLengthError, InvalidPoseError, InvalidRangeError
from .geometry import LENGTH_FIELDS, Manipulator

# Newton steps of the projection onto S = 0 end when they are this small (rad): S is then
# at rounding level relative to |grad S|.
PROJECTION_STEP = 1e-13
PROJECTION_STEPS = 30  # most points converge in 3-4; slowly converging ones (a near-critical midpoint) need more
# The default joint range (actuator strokes) of the searches for the largest cube: every leg
# length in [0.2 L, 2.5 L].
JOINT_RANGE = (0.2, 2.5)
# Centers of distances and of cube searches lie within SEARCH_REACH x L: the workspace spans a few
# L, and beyond that the surface index would have to be built for minutes.
SEARCH_REACH = 20.0
# theta1 samples over which the coefficient scale of S(rho1, ., .) is taken.
SCALE_SAMPLES = 64
SCALE_BLOCK = 4096
SHARED = 8  # robots this process keeps for unpickling
KERNEL_NAMES = tuple(name for name in kernels.__all__ if callable(getattr(kernels, name)) and name not in
                     ("derivation_checks", "latex_fragments", "sympy_version"))


_PLAIN = (float, int, str, type(None))  # nothing in them to freeze: not visited (a slice's proof holds ~1e4)


def freeze(value):
    """Make every ndarray reachable from `value` (tuples, lists, dicts, dataclasses) read-only; returns value."""
    if isinstance(value, np.ndarray):
        value.setflags(write=False)
    elif isinstance(value, (tuple, list)):
        for item in value:
            if not isinstance(item, _PLAIN):
                freeze(item)
    elif isinstance(value, dict):
        for item in value.values():
            if not isinstance(item, _PLAIN):
                freeze(item)
    elif dataclasses.is_dataclass(value) and not isinstance(value, type):
        for field in dataclasses.fields(value):
            freeze(getattr(value, field.name))
    return value


class Robot:
    """A planar 3-RPR manipulator bound to the generated kernels, with the caches of what is costly and
    asked for again (rprsym.model.robot: traced slices, the surface index, sampled surfaces; bounded,
    read-only, emptied by `clear`).  Every function taking a robot also takes a Manipulator; pass one
    Robot to a series of calls to reuse its caches.

    Parameters
    ----------
    manipulator : Manipulator
        The validated geometry.

    Attributes
    ----------
    manipulator : Manipulator
    kernels : namespace
        Every kernel of rprsym.kernels with this geometry bound:
        ``robot.kernels.NAME(*args) == rprsym.kernels.NAME(*args, **manipulator.kernel_geometry)``.
    length_scale : float
        L, the largest base or platform dimension (length unit): every default length is a fraction of it.

    Examples
    --------
    >>> from rprsym import Manipulator, Robot
    >>> robot = Robot(Manipulator.paper())        # or Robot.paper()
    >>> robot.length_scale
    20.84
    >>> robot == Robot(Manipulator.paper())       # robots are equal when their geometries are
    True
    """

    def __init__(self, manipulator):
        if not isinstance(manipulator, Manipulator):
            raise InvalidGeometryError(f"a Robot is built from a Manipulator, got {type(manipulator).__name__}")
        self.manipulator = manipulator
        geometry = manipulator.kernel_geometry
        self.kernels = types.SimpleNamespace(**{n: functools.partial(getattr(kernels, n), **geometry) for n in KERNEL_NAMES})
        self.length_scale = manipulator.scale
        self._caches = {}

    @classmethod
    def of(cls, robot):
        """`robot` itself if it is a Robot, a new Robot of it if it is a Manipulator."""
        if isinstance(robot, cls):
            return robot
        if isinstance(robot, Manipulator):
            return cls(robot)
        raise InvalidGeometryError(f"expected a Robot or a Manipulator, got {type(robot).__name__}")

    @classmethod
    def paper(cls):
        """The robot of Zein, Wenger and Chablat (rprsym.Manipulator.paper)."""
        return cls(Manipulator.paper())

    def _key(self):
        return tuple(getattr(self.manipulator, f) for f in LENGTH_FIELDS)

    def __eq__(self, other):
        return isinstance(other, Robot) and self._key() == other._key()

    def __hash__(self):
        return hash(self._key())

    def __reduce__(self):
        return (_unpickled, (self.manipulator,))

    def share(self):
        """Make this the robot that unpickling its geometry gives in this process (and in workers
        forked after this call): a process pool's tasks then reuse its caches.  Returns self."""
        _shared[self._key()] = self
        _shared.move_to_end(self._key())
        while len(_shared) > SHARED:
            _shared.popitem(last=False)
        return self

    @classmethod
    def shared(cls, manipulator):
        """A robot of `manipulator` (its name kept) with the caches of the robot of that geometry this
        process shares, or a new robot, then shared: what unpickling gives, and what the command line
        uses, so that commands run in one process (the tests, a notebook) build a surface index once."""
        key = tuple(getattr(manipulator, f) for f in LENGTH_FIELDS)
        known = _shared.get(key)
        if known is None:
            return cls(manipulator).share()
        robot = cls(manipulator)
        robot._caches = known.share()._caches  # the same caches: what the parent computed before forking
        return robot

    def __repr__(self):
        return f"Robot({self.manipulator!r})"

    def length(self, value, fraction, name, low=None, high=None):
        """A length setting: `value` (length unit) if given, else `fraction` x L.

        Raises InvalidLengthError, naming `name`, unless the result is a finite number > 0 within
        [low, high] x L where given (the supported range, named in the message).
        """
        L = self.length_scale
        if value is None:
            return fraction * L
        v = number(value, name, InvalidLengthError)
        if v <= 0:
            raise InvalidLengthError(f"{name} = {value!r} must be a finite length > 0")
        if low is not None and v < low * L:
            raise InvalidLengthError(f"{name} = {v!r} is below the supported {low:g} L = {low * L:.4g}")
        if high is not None and v > high * L:
            raise InvalidLengthError(f"{name} = {v!r} is above the supported {high:g} L = {high * L:.4g}")
        return v

    def joint_range(self, bounds=None):
        """A joint range as a (3, 2) float array [[lo_i, hi_i]] (length unit): `bounds` checked, or
        by default JOINT_RANGE x L for every leg.

        Raises InvalidRangeError naming the value unless 3 finite pairs with 0 < lo < hi <= SEARCH_REACH x L.
        """
        if bounds is None:
            return np.array([[JOINT_RANGE[0] * self.length_scale, JOINT_RANGE[1] * self.length_scale]] * 3)
        b = vector(bounds, "joint range", InvalidRangeError, length=2)
        if b.shape != (3, 2):
            raise InvalidRangeError(f"joint range must be 3 finite pairs (lo, hi), got {np.asarray(bounds).tolist()}")
        within(b, SEARCH_REACH * self.length_scale, "joint range", InvalidRangeError)
        if np.any(b[:, 0] <= 0):
            raise InvalidRangeError(f"joint range {b.tolist()} reaches a leg length <= 0")
        if np.any(b[:, 1] <= b[:, 0]):
            raise InvalidRangeError(f"joint range {b.tolist()} is empty or inverted (each pair must have lo < hi)")
        return b

    # --- caches ------------------------------------------------------------------------------

    def cached(self, kind, key, compute, limit=1024):
        """The value of compute() for (kind, key), computed once and kept read-only.

        At most `limit` values of one kind are kept (the least recently used go first).
        Two threads asking at once may both compute; one result is kept.
        """
        store = self._caches.setdefault(kind, collections.OrderedDict())
        try:
            value = store[key]
        except KeyError:
            value = store.setdefault(key, freeze(compute()))
            while len(store) > limit:
                store.popitem(last=False)
            return value
        store.move_to_end(key)
        return value

    def is_cached(self, kind, key):
        """True when the value of (kind, key) is kept."""
        return key in self._caches.get(kind, ())

    def clear(self):
        """Forget every cached value."""
        self._caches.clear()

    @property
    def balls(self):
        """The kernels bound to the exact geometry in ball arithmetic (rprsym.model.balls.BallKernels):
        what every proof evaluates, on the robot as given."""
        from .balls import BallKernels

        return self.cached("balls", None, lambda: BallKernels(self.manipulator))

    # --- direct kinematics data --------------------------------------------------------------

    @property
    def fourier_matrix(self):
        """The 7 x 10 matrix of the direct-kinematics polynomial (kernels.dk_fourier_matrix), read-only."""
        return self.cached("fourier_matrix", None, self.kernels.dk_fourier_matrix)

    def dk_coefficients(self, rho):
        """Fourier coefficients (..., 7) = (a0, a1, b1, a2, b2, a3, b3) of P(alpha) at joint vectors (..., 3)."""
        r2 = np.asarray(rho, dtype=float) ** 2
        monomials = np.prod(r2[..., None, :] ** kernels.RHO_MONOMIALS, axis=-1)
        # einsum, not @: BLAS may split a matrix product by its thread count, which would make
        # results depend on the process (pool workers run with one BLAS thread)
        return np.einsum("...j,kj->...k", monomials, self.fourier_matrix)

    # --- the slice function S(rho1, theta1, alpha) -------------------------------------------

    def slice_scale(self, rho1):
        """The coefficient scale of S(rho1, ., .): max over theta1 of sum |alpha-Fourier coefficients|.

        The scale of relative residuals |S| / scale (length unit^3); rho1 an array or a scalar.
        """
        r = np.asarray(rho1, dtype=float)
        flat = r.reshape(-1)
        theta = np.linspace(-np.pi, np.pi, SCALE_SAMPLES, endpoint=False)
        out = np.empty(flat.shape)
        for i in range(0, flat.size, SCALE_BLOCK):
            c = self.kernels.slice_alpha_fourier(flat[i : i + SCALE_BLOCK, None], theta[None, :])
            out[i : i + SCALE_BLOCK] = np.max(np.sum(np.abs(c), axis=-1), axis=-1)
        return out.reshape(r.shape) if r.ndim else float(out[0])

    def project(self, rho1, theta1, alpha, steps=PROJECTION_STEPS):
        """Configurations moved onto S = 0 at fixed rho1, by Newton steps along grad_(theta1, alpha) S.

        Each point stops when its step is below PROJECTION_STEP rad or after `steps` steps
        (a point near a critical point of S may not converge: callers check residuals).

        Returns
        -------
        theta1, alpha : ndarrays of the broadcast shape (rad)
        """
        r, t, a = (np.array(v, dtype=float) for v in np.broadcast_arrays(rho1, theta1, alpha))
        shape = t.shape
        r, t, a = r.reshape(-1), t.reshape(-1), a.reshape(-1)
        active = np.arange(t.size)
        for _ in range(steps):
            if not active.size:
                break
            ra, ta, aa = r[active], t[active], a[active]
            s = self.kernels.slice_function(ra, ta, aa)
            g = self.kernels.slice_function_gradient(ra, ta, aa)
            g2 = g[:, 1] ** 2 + g[:, 2] ** 2
            step = np.where(g2 > 0, s / np.where(g2 > 0, g2, 1.0), 0.0)
            dt, da = step * g[:, 1], step * g[:, 2]
            t[active], a[active] = ta - dt, aa - da
            active = active[np.hypot(dt, da) > PROJECTION_STEP]
        return t.reshape(shape), a.reshape(shape)

    # --- coordinates -------------------------------------------------------------------------

    def pose_of(self, config):
        """Poses (..., 3) = (x, y, alpha), alpha in [-pi, pi), of configurations (..., 3) = (rho1, theta1, alpha)."""
        c = np.asarray(config, dtype=float)
        return np.stack([c[..., 0] * np.cos(c[..., 1]), c[..., 0] * np.sin(c[..., 1]), wrap(c[..., 2])], axis=-1)

    def config_of(self, pose):
        """Configurations (..., 3) = (rho1, theta1, alpha), angles in [-pi, pi), of poses (..., 3)."""
        p = np.asarray(pose, dtype=float)
        return np.stack([np.hypot(p[..., 0], p[..., 1]), np.arctan2(p[..., 1], p[..., 0]), wrap(p[..., 2])], axis=-1)

    def joints_of(self, config):
        """Joint vectors (..., 3) = (rho1, rho2, rho3) of configurations (..., 3), by Eq. (6)."""
        c = np.asarray(config, dtype=float)
        legs = self.kernels.slice_leg_lengths(c[..., 0], c[..., 1], c[..., 2])
        return np.concatenate([c[..., :1], legs], axis=-1)


_shared = collections.OrderedDict()


def _unpickled(manipulator):
    return Robot.shared(manipulator)


def check_poses(poses, robot=None):
    """Poses as a float array (..., 3); InvalidPoseError unless real, finite, of the right shape and,
    given the robot, positions within REACH x L and angles within MAX_ANGLE rad."""
    arr = vector(poses, "pose (x, y, alpha)", InvalidPoseError)
    if robot is not None:
        within(arr[..., :2], REACH * robot.length_scale, "pose position (x, y)", InvalidPoseError)
        within(arr[..., 2:], MAX_ANGLE, "pose angle alpha", InvalidPoseError, "size (rad)")
    return arr


def check_joint_vectors(rho, robot=None):
    """Joint vectors as a float array (..., 3); InvalidJointVectorError unless real, finite, > 0 and,
    given the robot, within REACH x L."""
    arr = vector(rho, "joint vector (rho1, rho2, rho3)", InvalidJointVectorError)
    bad = np.any(arr <= 0, axis=-1)
    if np.any(bad):
        raise InvalidJointVectorError(f"joint vector {arr[bad][0].tolist() if arr.ndim > 1 else arr.tolist()} has a leg length <= 0")
    if robot is not None:
        within(arr, REACH * robot.length_scale, "joint vector", InvalidJointVectorError)
    return arr
