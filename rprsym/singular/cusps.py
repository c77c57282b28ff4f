"""Cusps of a slice: three assembly modes coalesce, a triple root of the direct-kinematics polynomial.

They are where the image velocity J T (T the tangent of the curve on the torus, J = d(rho2, rho3)/
d(theta1, alpha)) vanishes and reverses: sign changes of J T . J T_previous along the traced
curve, located by the Illinois method on the projected segment; each is then proved a triple root by
a Krawczyk test (rprsym.kinematics.verified.cusp_box).
"""

import dataclasses

import numpy as np

from ..core.angles import wrap
from ..kinematics import trigpoly
from ..kinematics.verified import cusp_box

# A sign flip of the image velocity within this distance (relative to the robot) of
# rho2 = 0 or rho3 = 0 is the fold of rho_i = |u_i| through u_i = 0, not a cusp.
AXIS_GAP = 1e-3


@dataclasses.dataclass(frozen=True)
class Cusp:
    """A cusp of a slice: its joint vector, configuration and the direct kinematics' triple root.

    Attributes
    ----------
    rho : tuple
        (rho1, rho2, rho3), length unit.
    theta1, alpha : float
        The configuration, rad.
    pose : tuple
        (x, y, alpha) of B1, length unit and rad.
    triple_root : tuple
        ``|P|``, ``|P'|``, ``|P''|`` at alpha over the direct-kinematics coefficient scale (dimensionless).
    box : CuspBox or None
        The rprsym.kinematics.verified.CuspBox in which a triple root is proved to lie; None: not proved.
    """

    rho: tuple
    theta1: float
    alpha: float
    pose: tuple
    triple_root: tuple
    box: object = None


def image_velocity(f, theta1, alpha):
    """J T: the image in (rho2, rho3) of the curve tangent T = (-S_alpha, S_theta)."""
    _, st, sa = f.gradient(theta1, alpha)
    J = f.k.slice_leg_lengths_jacobian(f.rho1, theta1, alpha)[..., 1:]
    T = np.stack([-sa, st], axis=-1)
    return np.einsum("...ij,...j->...i", J, T)


def find_cusps(f, curve):
    """Cusps on a closed curve: sign changes of J T against its neighbour's, located by Illinois.

    Returns an (k, 2) array of (theta1, alpha).
    """
    w = image_velocity(f, curve[:, 0], curve[:, 1])
    nxt = np.roll(np.arange(len(curve)), -1)
    flips = np.flatnonzero(np.sum(w * w[nxt], axis=1) < 0)
    # The fold of rho_i = |u_i| where the curve passes through u_i = 0 also reverses the
    # image: there rho_i at an end of the segment is within the segment's image length.
    ends_a, ends_b = f.image(*curve[flips].T), f.image(*curve[nxt[flips]].T)
    reach = np.hypot(*(ends_b - ends_a).T) + AXIS_GAP * f.robot.length_scale
    flips = flips[np.minimum(ends_a, ends_b).min(axis=1) > reach]
    if not len(flips):
        return np.zeros((0, 2))
    p, w0 = curve[flips], w[flips]
    delta = wrap(curve[nxt[flips]] - p)

    def point(s):
        return f.project(p[:, 0] + s * delta[:, 0], p[:, 1] + s * delta[:, 1])

    def g(s):
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.nan_to_num(np.sum(image_velocity(f, *point(s)) * w0, axis=1))

    lo, hi = np.zeros(len(p)), np.ones(len(p))
    g_lo, g_hi = g(lo), g(hi)
    s, side = lo, np.zeros(len(p))
    for _ in range(60):
        previous = s
        s = hi - g_hi * (hi - lo) / np.where(g_hi == g_lo, 1.0, g_hi - g_lo)
        g_s = g(s)
        left = np.sign(g_s) == np.sign(g_lo)  # s replaces lo
        # Illinois: when the same end is replaced twice running, halve the other end's value
        g_hi = np.where(left, np.where(side == 1, g_hi / 2, g_hi), g_s)
        g_lo = np.where(left, g_s, np.where(side == -1, g_lo / 2, g_lo))
        lo, hi = np.where(left, s, lo), np.where(left, hi, s)
        side = np.where(left, 1, -1)
        if np.all((hi - lo <= 1e-10) | (g_s == 0) | (np.abs(s - previous) <= 1e-10)):
            break
    return np.column_stack(point(s))


def cusp_record(f, theta1, alpha):
    config = np.array([f.rho1, theta1, alpha])
    rho = tuple(map(float, f.robot.joints_of(config)))
    coeffs = f.robot.dk_coefficients(np.array(rho))
    scale = trigpoly.coefficient_scale(coeffs)
    pose = tuple(map(float, f.robot.pose_of(config)))
    residual = tuple(float(abs(trigpoly.evaluate(coeffs, pose[2], k)) / scale) for k in range(3))
    return Cusp(rho, float(wrap(theta1)), pose[2], pose, residual, cusp_box(f.robot, f.rho1, pose[2], rho[1], rho[2]))
