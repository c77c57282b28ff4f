"""The robot's geometry in ball arithmetic (python-flint's arb) and the kernels bound to it, in
balls or in intervals on float arrays (rprsym.core.intervals, the searches' batches).

Rigorous computations (certificates, verified singular points, tracking, reachability) evaluate
the generated kernels on arb balls.  Their geometry must be the robot as given, not its float
image: B3 = (b3x, b3y) is computed here in arb from d1, d2, d3 by the law of cosines, so no float
rounding of beta or of its cosine enters a proof.
"""

from flint import arb

from .. import kernels
from ..core import compiled_intervals
from ..core.intervals import Interval, check_arithmetic
from . import compiled_kernels


def geometry_balls(manipulator, widths=None):
    """The kernels' geometry (a2x, a3x, a3y, d1, b3x, b3y) in arb: each length the exact float, or with
    `widths` ({length: half-width}) the ball of its interval; B3 from d1, d2, d3 by the law of cosines,
    b3x = (d1^2 + d3^2 - d2^2) / (2 d1), b3y = +sqrt(d3^2 - b3x^2) (B3 left of B1->B2)."""
    v = {f: arb(getattr(manipulator, f), (widths or {}).get(f, 0)) for f in ("a2x", "a3x", "a3y", "d1", "d2", "d3")}
    b3x = (v["d1"] * v["d1"] + v["d3"] * v["d3"] - v["d2"] * v["d2"]) / (2 * v["d1"])
    return {"a2x": v["a2x"], "a3x": v["a3x"], "a3y": v["a3y"], "d1": v["d1"], "b3x": b3x, "b3y": (v["d3"] * v["d3"] - b3x * b3x).sqrt()}


class BallKernels:
    """The generated kernels bound to the exact geometry in balls: ``BallKernels(m).det_a(X, Y, A)``.

    Arguments may be floats, arb balls or object arrays of balls; the result encloses the exact
    value of the kernel for the robot as given, over every point of the argument balls.  With a
    `tolerance` (rprsym.model.tolerance.Tolerance), for every built robot of its box too.
    """

    def __init__(self, manipulator, tolerance=None):
        self.geometry = geometry_balls(manipulator, None if tolerance is None else tolerance.widths)

    def __getattr__(self, name):
        kernel = getattr(kernels, name)
        return lambda *args: kernel(*args, **self.geometry)


class IntervalKernels:
    """The generated kernels bound to the same geometry as intervals on float arrays
    (rprsym.core.intervals): ``IntervalKernels(m).slice_function(R1, T1, A)`` with Interval arguments
    gives an Interval enclosing the kernel over them, for the robot as given or, with a `tolerance`,
    for every built robot of its box (each geometry ball widened to floats outward).  Where numba is
    installed, a kernel with an interval twin runs compiled (rprsym.model.compiled_kernels), with the
    same bounds.
    """

    def __init__(self, manipulator, tolerance=None):
        check_arithmetic()  # ArithmeticModeError where this process's floats would not enclose
        balls = geometry_balls(manipulator, None if tolerance is None else tolerance.widths)
        self.geometry = {k: Interval.enclosing(v) for k, v in balls.items()}
        self.compiled = compiled_intervals.enabled()

    def __getattr__(self, name):
        if self.compiled and compiled_kernels.has_twin(name):  # the same bounds, compiled
            return lambda *args: compiled_kernels.evaluate(name, args, self.geometry)
        kernel = getattr(kernels, name)
        return lambda *args: kernel(*args, **self.geometry)
