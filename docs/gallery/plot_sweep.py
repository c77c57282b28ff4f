"""
A small design sweep
====================

The certified largest singularity-free cube of each robot of a 2 x 3 grid of platform sides d1 and d3,
over each robot's own joint range [0.3 L, L]^3 (L is each robot's length scale, here 400 mm), at a
coarse tolerance (L/10) and with a coarse surface index, so that the six searches take seconds. Each row
carries its proved lower and upper bounds; the map marks the base robot.
"""

import rprsym
from rprsym.design.rows import Settings
from rprsym.plotting.joint_space import sweep_map

base = rprsym.Manipulator(a2x=400, a3x=150, a3y=300, d1=100, d2=120, d3=90, unit="mm")
settings = Settings(tolerance=0.1, spacing=1 / 12, joint_range=(0.3, 1.0))
rows = rprsym.sweep({"d1": [100.0, 120.0], "d3": [70.0, 90.0, 110.0]}, settings, base=base, progress=False)
for row in rows:
    print(f"d1 = {row['d1']:5.1f}, d3 = {row['d3']:5.1f}: {row['status']}, half-width {row['half_width']:.2f} mm")

fig = sweep_map(rows, "d1", "d3", base)
