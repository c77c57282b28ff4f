"""Figures of assembly modes: two modes that no motion joins, a joint vector's mode graph beside its
poses, and a robot's mode map.  They draw what they are given (rprsym.motion.mode_change.ModeChange,
rprsym.motion.graph.ModeGraph, rprsym.motion.mode_map.ModeMap)."""

import numpy as np
from matplotlib.figure import Figure

from .files import MODE_COLOURS, joint_axes
from .motion import draw_robot, platform

ASPECT_COLOURS = {1: "#1f78b4", -1: "#e6550d", 0: "0.5"}  # det A > 0, < 0, not proved
POSE_COLOURS = ["#1b9e77", "#d95f02", "#7570b3", "#e7298a", "#66a61e", "#e6ab02"]


def modes_figure(manipulator, change, poses):
    """A mode change without a motion (impossible or undecided): the robot at the two modes' poses,
    each coloured by its aspect (the sign of det A), and the answer in the title."""
    fig = Figure(figsize=(5.6, 5.0))
    ax = fig.add_subplot()
    for mode, pose, aspect in zip((change.from_mode, change.to_mode), poses, change.aspects):
        colour = ASPECT_COLOURS.get(aspect, ASPECT_COLOURS[0])
        sign = {1: "det A > 0", -1: "det A < 0"}.get(aspect, "aspect not proved")
        draw_robot(ax, manipulator, pose, colour, f"mode {mode} ({sign})")
    ax.set_aspect("equal")
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    ax.legend(loc="best", fontsize=8)
    why = {"impossible": "different aspects: every motion between them\ncrosses a singularity (proved)",
           "undecided": "no certified motion found (not a proof that none exists)"}.get(change.status, change.status)
    ax.set_title(f"Modes {change.from_mode} and {change.to_mode} at rho = {tuple(round(float(r), 6) for r in change.rho)}:\n{why}",
                 fontsize=9)
    fig.tight_layout()
    return fig


def mode_graph_figure(manipulator, graph, unit=""):
    """The modes of graph.rho as nodes (coloured by aspect) joined where a mode change was found (solid)
    or not decided (dotted); pairs of different aspects are impossible and left out.  Beside it, the
    robot at each mode's pose."""
    fig = Figure(figsize=(11.0, 5.0))
    left, right = fig.add_subplot(1, 2, 1), fig.add_subplot(1, 2, 2)
    xy = _layout([m.det_sign for m in graph.modes])
    for c in graph.changes:
        a, b = xy[c.from_mode - 1], xy[c.to_mode - 1]
        if c.status == "found":
            left.plot(*np.array([a, b]).T, "-", color="#238b45", lw=2.2, zorder=1)
            mid = 0.5 * (a + b)
            left.text(*mid, c.strategy, fontsize=7, ha="center", va="center", color="#00441b",
                      bbox={"boxstyle": "round,pad=0.15", "fc": "white", "ec": "none", "alpha": 0.8})
        elif c.status == "undecided":
            left.plot(*np.array([a, b]).T, ":", color="0.4", lw=1.4, zorder=1)
    for k, m in enumerate(graph.modes):
        left.scatter(*xy[k], s=600, color=ASPECT_COLOURS.get(m.det_sign, "0.5"), zorder=2, edgecolors="k")
        left.text(*xy[k], str(k + 1), ha="center", va="center", color="white", fontsize=13, fontweight="bold", zorder=3)
    left.plot([], [], "-", color="#238b45", lw=2.2, label="mode change found (certified)")
    left.plot([], [], ":", color="0.4", lw=1.4, label="undecided")
    for sign, name in ((1, "det A > 0"), (-1, "det A < 0")):
        left.scatter([], [], s=80, color=ASPECT_COLOURS[sign], edgecolors="k", label=f"aspect {name}")
    left.legend(loc="lower center", bbox_to_anchor=(0.5, -0.22), ncol=2, fontsize=8, frameon=False)
    left.set_xlim(-1.45, 1.45)
    left.set_ylim(-0.85, 0.85)
    left.set_aspect("equal")
    left.axis("off")
    s = graph.summary
    left.set_title(f"Modes of rho = ({', '.join(f'{v:.6g}' for v in graph.rho)}){' ' + unit if unit else ''}\n"
                   f"{s['found']} changes found, {s['impossible']} impossible, {s['undecided']} undecided", fontsize=10)
    for k, m in enumerate(graph.modes):
        colour = POSE_COLOURS[k % len(POSE_COLOURS)]
        draw_robot(right, manipulator, m.pose, colour=colour, label=f"mode {k + 1}")
        _, plat = platform(manipulator, m.pose)
        right.text(*plat.mean(axis=0), str(k + 1), ha="center", va="center", fontsize=9, fontweight="bold", color=colour)
    right.set_aspect("equal")
    right.set_xlabel(f"x{' [' + unit + ']' if unit else ''}")
    right.set_ylabel(f"y{' [' + unit + ']' if unit else ''}")
    right.set_title("The robot at each mode's pose", fontsize=10)
    right.legend(fontsize=7, loc="best")
    fig.subplots_adjust(left=0.02, right=0.98, bottom=0.16, top=0.88, wspace=0.1)
    return fig


def _layout(signs):
    """(n, 2) node positions: each aspect's modes on a circle of its own (det A > 0 left, < 0 right), so
    that the edges of one aspect, the only ones drawn, cross no node and each other as little as can be."""
    xy = np.zeros((len(signs), 2))
    for side, sign in ((-1.0, 1), (1.0, -1), (0.0, 0)):
        members = [k for k, s in enumerate(signs) if s == sign]
        n = len(members)
        for j, k in enumerate(members):
            a = np.pi / 2 + 2 * np.pi * j / max(n, 1)
            xy[k] = (side * 0.75 + (0.45 * np.cos(a) if n > 1 else 0.0), 0.45 * np.sin(a) if n > 1 else 0.0)
    return xy


def mode_map_figure(mode_map, unit=""):
    """Every spot of the map (a region's representative joint vector) in the joint space, coloured by its
    number of modes, the mode change found marked."""
    fig = Figure(figsize=(7.0, 6.0))
    ax = fig.add_subplot(projection="3d")
    spots = [s for s in mode_map.spots if s.modes > 0]
    for modes in sorted({s.modes for s in spots}):
        rho = np.array([s.rho for s in spots if s.modes == modes])
        colour = MODE_COLOURS[min(modes // 2, len(MODE_COLOURS) - 1)]
        ax.scatter(rho[:, 1], rho[:, 2], rho[:, 0], s=30, color=colour, edgecolors="k", linewidths=0.5, label=f"{modes} modes")
    if mode_map.change is not None:
        r = mode_map.change.rho
        ax.scatter([r[1]], [r[2]], [r[0]], s=160, marker="*", color="#238b45", edgecolors="k", label="mode change found")
    joint_axes(ax)
    if unit:
        ax.set_xlabel(rf"$\rho_2$ [{unit}]")
        ax.set_ylabel(rf"$\rho_3$ [{unit}]")
        ax.set_zlabel(rf"$\rho_1$ [{unit}]")
    ax.legend(loc="upper left", fontsize=8)
    ax.set_title(f"Where the modes are ({len(mode_map.slices)} slices, the most: {mode_map.most})", fontsize=10)
    return fig
