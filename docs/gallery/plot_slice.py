"""
A slice, its cusps and its assembly-mode regions
=================================================

The slice rho1 = 250 mm of the singularity surface: the singular curves in the (rho2, rho3) plane,
traced and proved complete, their cusps (triple roots, each proved by a Krawczyk test) and the regions
between them shaded by their number of assembly modes, each count proved at the region's innermost
point.
"""

import rprsym
from rprsym.plotting.joint_space import slice_figure

robot = rprsym.Robot(rprsym.Manipulator(a2x=400, a3x=150, a3y=300, d1=100, d2=120, d3=90, unit="mm"))
curves = rprsym.trace_slice(robot, 250.0)
regions = rprsym.mode_regions(curves)
print(f"{curves.status}: {len(curves.branches)} branch(es), {len(curves.cusps)} cusps")
for region in regions.regions:
    print(f"{region.modes} modes, area {region.area:.0f} mm^2, proved: {region.proved}")

fig = slice_figure(curves, regions)
