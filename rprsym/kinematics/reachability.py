"""Proof that a joint vector has no assembly mode: the direct-kinematics polynomial has no real root.

The branch and bound of rprsym.cubes.optimum bounds the cube at an unreachable center by 0 (every
reachable center nearby is separated from it by the boundary of the reachable joint space, which
is singular); this module proves unreachability in ball arithmetic.
"""

from flint import arb

from .. import kernels
from ..model.balls import geometry_balls
from ..model.robot import Robot


def dk_matrix_balls(robot):
    """The direct-kinematics matrix (kernels.dk_fourier_matrix) as balls enclosing the exact one."""
    return kernels.dk_fourier_matrix(**geometry_balls(robot.manipulator))


def unreachable(robot, rho, pieces=64, depth=8):
    """True when it is proved that the joint vector rho has no assembly mode.

    The direct-kinematics polynomial P(alpha) (derivations/elimination.py) is enclosed in ball
    arithmetic on `pieces` arcs of [-pi, pi] by its mean-value form, arcs whose enclosure
    holds 0 being halved up to `depth` times: when every enclosure excludes 0, P has no real root,
    so no pose has these leg lengths.  False means not proved (rho may well be reachable).
    """
    robot = Robot.of(robot)
    M = robot.cached("dk matrix balls", None, lambda: dk_matrix_balls(robot))
    r2 = [arb(float(v)) * arb(float(v)) for v in rho]
    monomials = [r2[0] ** int(e[0]) * r2[1] ** int(e[1]) * r2[2] ** int(e[2]) for e in kernels.RHO_MONOMIALS]
    c = [sum((M[k, j] * monomials[j] for j in range(len(monomials))), arb(0)) for k in range(7)]

    def value(x, order=0):
        out = c[0] if order == 0 else arb(0)
        for k in (1, 2, 3):
            ck, sk = (x * k).cos(), (x * k).sin()
            if order == 0:
                out += c[2 * k - 1] * ck + c[2 * k] * sk
            else:
                out += k * (c[2 * k] * ck - c[2 * k - 1] * sk)
        return out

    pi = arb.pi()
    stack = [(-pi + 2 * pi * i / pieces, -pi + 2 * pi * (i + 1) / pieces, 0) for i in range(pieces)]
    while stack:
        a, b, level = stack.pop()
        mid, arc = (a + b) / 2, a.union(b)  # arc: a ball holding the whole arc [a, b]
        enclosure = value(mid) + value(arc, 1) * arb(0, ((b - a) / 2).upper())  # mean-value form
        if enclosure > 0 or enclosure < 0:
            continue
        if level >= depth:
            return False
        stack += [(a, mid, level + 1), (mid, b, level + 1)]
    return True
