"""Every number the paper prints, as ID'd records with exactly the digits it prints.

Zein, Wenger, Chablat, "Singularity Surfaces and Maximal Singularity-Free Boxes in the
Joint Space of Planar 3-RPR Parallel Manipulators".  Tests and the comparison tables
read these; no computation does (nothing is tuned towards them).
"""

PAPER = {
    # Section IV: the robot of refs [14, 18, 21]
    "robot.A2x": 15.91,
    "robot.A3x": 0.0,
    "robot.A3y": 10.0,
    "robot.d1": 17.04,
    "robot.d2": 16.54,
    "robot.d3": 20.84,
    "fig3.rho1": 17.0,
    "fig4.rho1_range": (0.0, 50.0),
    # Section V.B, Example 1
    "ex1.Q0": (35.0, 25.0, 45.0),
    "ex1.dmin_at_Q0": 5.3,
    "ex1.edge_at_Q0": 10.6,
    "ex1.dmin_optimized": 7.175,
    "ex1.center_optimized": (41.625, 24.875, 44.125),
    "ex1.margin": 0.1,
    "ex1.dmin_after_margin": 7.075,
    # Section V.B, Example 2
    "ex2.Q0": (30.0, 50.0, 35.0),
    "ex2.dmin_at_Q0": 4.0,
    "ex2.edge_at_Q0": 8.0,
    "ex2.dmin_optimized": 5.794,
    "ex2.center_optimized": (38.125, 50.0, 33.0),
    "ex2.margin": 0.1,
    "ex2.dmin_after_margin": 5.694,
}
