"""
The margin a manufacturing tolerance needs
==========================================

A built robot differs from its drawing: with every length within +- delta, the distance of a joint
vector to the singularities of *some* built robot, d_delta, is smaller than the drawing's d. The margin
the tolerance uses, s(delta) = d - d_delta, is bounded here by two proved numbers for two tolerances,
beside its first-order prediction from the contact's KKT multipliers.
"""

import rprsym
from rprsym.distance.robust import margin_curve
from rprsym.plotting.joint_space import margin_figure

robot = rprsym.Robot(rprsym.Manipulator(a2x=400, a3x=150, a3y=300, d1=100, d2=120, d3=90, unit="mm"))
center = (236.685, 227.31, 191.165)
rows = margin_curve(robot, center, deltas=[0.04, 0.4])
for row in rows:
    print(f"delta = {row['delta']:g} mm: s in [{row['lower']:.4f}, {row['upper']:.4f}] mm, "
          f"first order {row['first_order']:.4f} mm ({row['status']})")

fig = margin_figure({"at the cube's center": rows})
