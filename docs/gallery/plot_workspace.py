"""
The workspace image of a box of joint limits
============================================

The direct-kinematics image of a singularity-free joint box, resolved on a voxel grid of poses
(x, y, alpha): one component per assembly mode the box holds, each in one aspect (the sign of det A),
with its volume (the paper's Figs. 6, 7 and 9).
"""

import rprsym
from rprsym.plotting.workspace import workspace_figure

robot = rprsym.Robot(rprsym.Manipulator(a2x=400, a3x=150, a3y=300, d1=100, d2=120, d3=90, unit="mm"))
image = rprsym.workspace_image(robot, (236.685, 227.31, 191.165), (58.69, 58.69, 58.69), grid=48, samples=20000)
print("the joint box:", image.box_status, "| components:", len(image.components))
for k, component in enumerate(image.components, 1):
    print(f"component {k}: aspect {component.aspect:+d}, volume {component.volume:.4g} mm^2 rad")

fig = workspace_figure(image)
