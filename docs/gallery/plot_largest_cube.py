"""
The certified largest cube over a range of centers
==================================================

Branch and bound over boxes of centers proves that no singularity-free cube centered in the range is
larger than its upper bound, and finds one within the gap of it. The range here is a small box around
a good center, so that the search takes seconds. The figure draws the proved cube (its half-width the
lower bound) in the singularity surface near it, and the slice through its contact with the surface:
the singular curves stay outside the cube's section and touch it at the contact.
"""

from types import SimpleNamespace

import rprsym
from rprsym.plotting.joint_space import cube_figure

robot = rprsym.Robot(rprsym.Manipulator(a2x=400, a3x=150, a3y=300, d1=100, d2=120, d3=90, unit="mm"))
bounds = [(225, 250), (215, 240), (180, 205)]
best = rprsym.largest_cube(robot, bounds=bounds, tolerance=0.05)
lower, upper = best.lower_bound, best.upper_bound
print(f"status {best.status}: the largest half-width is in [{lower:.4f}, {upper:.4f}] mm, gap {best.gap:.4f} mm")
print(f"at center {[round(x, 3) for x in best.center]} after {best.center_boxes} boxes of centers")

c1, w = best.center[0], best.distance.witness
surface = rprsym.build_surface(robot, rho1_range=(c1 - 2 * lower, c1 + 2 * lower), slices=8, levels=64, grid=64,
                               progress=False, workers=1)
cube = SimpleNamespace(center=best.center, half_widths=(lower,) * 3, distance=best.distance)
fig = cube_figure(surface, cube, contact_slice=rprsym.trace_slice(robot, float(w[0])))
