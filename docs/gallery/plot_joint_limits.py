"""
Joint limits with a margin
==========================

From a start (250, 300, 200) mm, the max-min ascent moves the center of a cube of joint limits until
the cube cannot grow (a KKT point: several contacts with the surface balance), shrinks it by the
margin s of Eq. (9) and proves the result free of singularities. The figure shows the slice through
the cube's center with the cube's square section.
"""

import numpy as np
from matplotlib.patches import Rectangle

import rprsym
from rprsym.plotting.joint_space import slice_figure

robot = rprsym.Robot(rprsym.Manipulator(a2x=400, a3x=150, a3y=300, d1=100, d2=120, d3=90, unit="mm"))
cube = rprsym.optimize_cube(robot, (250, 300, 200), margin=5.0)
c, w = np.asarray(cube.center), np.asarray(cube.half_widths)
print(f"center {np.round(c, 3)} mm, distance {cube.distance.distance:.3f} mm, half-width {w[0]:.3f} mm")
print("certificate:", cube.certificate.status, "| optimality:", cube.optimality.status)
for i, (lo, hi) in enumerate(cube.joint_limits, 1):
    print(f"rho{i} in [{lo:.3f}, {hi:.3f}] mm")

curves = rprsym.trace_slice(robot, float(c[0]))
fig = slice_figure(curves, rprsym.mode_regions(curves))
ax = fig.axes[0]
ax.add_patch(Rectangle(c[1:] - w[1:], 2 * w[1], 2 * w[2], fill=False, ec="tab:blue", lw=2, label="joint limits (d - s)"))
d = cube.distance.distance
ax.add_patch(Rectangle(c[1:] - d, 2 * d, 2 * d, fill=False, ec="tab:blue", ls="--", lw=1, label="free cube (d)"))
ax.legend(loc="upper left")
