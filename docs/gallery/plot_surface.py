"""
The singularity surface in the joint space
==========================================

The surface for rho1 in (0, 2.4 L] (L = 400 mm): traced slices stacked along rho1 and a marching-cubes
mesh of the slice function S = 0 (the paper's Fig. 4), at a coarse resolution so that it draws in a
few seconds.
"""

import rprsym
from rprsym.plotting.joint_space import surface_figure

robot = rprsym.Robot(rprsym.Manipulator(a2x=400, a3x=150, a3y=300, d1=100, d2=120, d3=90, unit="mm"))
surface = rprsym.build_surface(robot, slices=12, levels=40, grid=48, progress=False, workers=1)
print(f"{len(surface.slices)} traced slices, mesh of {len(surface.vertices)} vertices")

fig = surface_figure(surface)
