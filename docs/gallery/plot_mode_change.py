"""
A non-singular assembly-mode change, animated
=============================================

At rho = (250, 406.312345, 131.873129) mm the robot has four assembly modes; modes 1 and 3 share an
aspect (det A < 0). ``mode_change`` finds a closed joint path that takes mode 1 to mode 3 without
meeting a singularity, and the tracker certifies it step by step (a Krawczyk test per step). The
animation shows the platform along it, coloured by its aspect, which never changes.
"""

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.animation import FuncAnimation

import rprsym
from rprsym.plotting.motion import draw_robot, frames

robot = rprsym.Robot(rprsym.Manipulator(a2x=400, a3x=150, a3y=300, d1=100, d2=120, d3=90, unit="mm"))
change = rprsym.mode_change(robot, (250, 406.312345, 131.873129), 1, 3)
motion = change.motion
print(change.status, "by", change.strategy, "|", change.loop)
print(f"tracked: {motion.status}, mode {motion.start_mode} -> {motion.end_mode}, {motion.steps} certified steps, "
      f"|det A| >= {motion.det_a_bound:.4g} all along")

poses = np.array([sample.pose for sample in motion.samples])
shown = frames(motion, 40)
fig, ax = plt.subplots(figsize=(5, 4.6))


def draw(i):
    ax.clear()
    sample = motion.samples[shown[i]]
    ax.plot(poses[: shown[i] + 1, 0], poses[: shown[i] + 1, 1], "-", color="0.5", lw=0.8)
    draw_robot(ax, robot.manipulator, sample.pose, "#7570b3" if sample.aspect < 0 else "#1b9e77")
    ax.set_xlim(-60, 520)
    ax.set_ylim(-60, 420)
    ax.set_aspect("equal")
    ax.set_title(f"s = {sample.s:.2f}, aspect {sample.aspect:+d}, closeness {sample.closeness:.3f}", fontsize=9)


draw(0)
animation = FuncAnimation(fig, draw, frames=len(shown), interval=80)
