"""The robot's geometry in ball arithmetic (python-flint's arb) and the kernels bound to it.

Rigorous computations (certificates, verified singular points, tracking, reachability) evaluate
the generated kernels on arb balls.  Their geometry must be the robot as given, not its float
image: B3 = (b3x, b3y) is computed here in arb from d1, d2, d3 by the law of cosines, so no float
rounding of beta or of its cosine enters a proof.
"""

from flint import arb

from .. import kernels


def geometry_balls(manipulator):
    """The kernels' geometry (a2x, a3x, a3y, d1, b3x, b3y) in arb: B3 from d1, d2, d3 by the law of
    cosines, b3x = (d1^2 + d3^2 - d2^2) / (2 d1), b3y = +sqrt(d3^2 - b3x^2) (B3 left of B1->B2)."""
    m = manipulator
    d1, d2, d3 = arb(m.d1), arb(m.d2), arb(m.d3)
    b3x = (d1 * d1 + d3 * d3 - d2 * d2) / (2 * d1)
    return {"a2x": arb(m.a2x), "a3x": arb(m.a3x), "a3y": arb(m.a3y), "d1": d1, "b3x": b3x, "b3y": (d3 * d3 - b3x * b3x).sqrt()}


class BallKernels:
    """The generated kernels bound to the exact geometry in balls: ``BallKernels(m).det_a(X, Y, A)``.

    Arguments may be floats, arb balls or object arrays of balls; the result encloses the exact
    value of the kernel for the robot as given, over every point of the argument balls.  With a
    `tolerance` (rprsym.model.tolerance.Tolerance), for every built robot of its box too.
    """

    def __init__(self, manipulator, tolerance=None):
        self.geometry = geometry_balls(manipulator) if tolerance is None else tolerance.balls(manipulator)

    def __getattr__(self, name):
        kernel = getattr(kernels, name)
        return lambda *args: kernel(*args, **self.geometry)
