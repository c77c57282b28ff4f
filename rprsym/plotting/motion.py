"""Figures and animations of motions (rprsym.motion.tracking): what they are given, drawn; nothing computed.

- `motion_figure`: the joint path over a slice's singular curves, cusps and mode regions (Fig. 3
  style; a path off the slice plane is drawn projected onto (rho2, rho3)), the robot at the start,
  the end and the crossing, and the closeness to singularity along the path.
- `motion_surface_figure`: the joint path in 3-D over the singularity surface's mesh.
- `animation_gif`: the robot moving (matplotlib's PillowWriter); `motion_html`: the same frames as an
  interactive plotly figure (a slider and a play button) for the HTML report.
Figures are pyplot-free (matplotlib.figure.Figure) and saved with rprsym.plotting.files.save.
"""

import numpy as np
from matplotlib.figure import Figure

from ..core import output
from .files import draw_regions, joint_axes

FRAMES = 60  # frames of an animation
GIF_SUFFIXES = {".gif"}
STATUS_COLOURS = {"regular": "#1f78b4", "singular": "crimson", "undecided": "#ff7f00"}


def platform(manipulator, pose):
    """(base (3, 2), platform (3, 2)): A1, A2, A3 and B1, B2, B3 of a pose (x, y, alpha)."""
    g = manipulator.kernel_geometry
    x, y, a = pose
    c, s = np.cos(a), np.sin(a)
    base = np.array([[0.0, 0.0], [g["a2x"], 0.0], [g["a3x"], g["a3y"]]])
    local = np.array([[0.0, 0.0], [g["d1"], 0.0], [g["b3x"], g["b3y"]]])
    return base, np.array([x, y]) + local @ np.array([[c, s], [-s, c]])


def draw_robot(ax, manipulator, pose, colour="k", label=None, alpha=1.0):
    """Base triangle (gray), legs (thin) and platform (filled) of one pose on a 2-D axis."""
    base, plat = platform(manipulator, pose)
    ax.fill(*base.T, color="#bdbdbd", alpha=0.5 * alpha, lw=0)
    for a, b in zip(base, plat):
        ax.plot([a[0], b[0]], [a[1], b[1]], "-", color=colour, lw=0.8, alpha=alpha)
    ax.fill(*plat.T, color=colour, alpha=0.35 * alpha, lw=1.0, label=label)
    ax.plot(*np.vstack([plat, plat[:1]]).T, "-", color=colour, lw=1.0, alpha=alpha)


def _path_on_slice(ax, slice_, regions, motion):
    if regions is not None:
        draw_regions(ax, regions)
    for b in slice_.branches:
        ax.plot(*np.vstack([b.points, b.points[:1]]).T, "k-", lw=0.8)
    if slice_.cusps:
        c = np.array([cusp.rho[1:] for cusp in slice_.cusps])
        ax.plot(c[:, 0], c[:, 1], "o", ms=5, mfc="none", mec="crimson", mew=1.3, label="cusps")
    rho = np.array([s.rho for s in motion.samples])
    ax.plot(rho[:, 1], rho[:, 2], "-", color=STATUS_COLOURS[motion.status], lw=1.6, label="joint path (tracked)")
    w = motion.waypoints
    if len(w) > 2 and len(w) < 40:
        ax.plot(w[:, 1], w[:, 2], ".", color="0.2", ms=3)
    ax.plot(*w[0, 1:], "s", color="k", ms=6, label="start")
    if motion.crossing is not None:
        ax.plot(*motion.crossing.rho[1:], "X", color="crimson", ms=9, label="singular crossing")
    off = np.max(np.abs(w[:, 0] - slice_.rho1))
    where = "" if off == 0 else f"\n(projected: rho1 off it by up to {off:.3g})"
    ax.set_title(rf"Joint path on the slice $\rho_1 = {slice_.rho1:g}$" + where, fontsize=9)
    ax.set_xlabel(r"$\rho_2$")
    ax.set_ylabel(r"$\rho_3$")
    pad = 0.15 * np.ptp(rho[:, 1:], axis=0).max() + 1e-9
    lo, hi = rho[:, 1:].min(axis=0) - pad, rho[:, 1:].max(axis=0) + pad
    ax.set_xlim(max(lo[0], 0), hi[0])
    ax.set_ylim(max(lo[1], 0), hi[1])
    ax.set_aspect("equal")
    ax.legend(loc="best", fontsize=7)


def _robots(ax, manipulator, motion):
    draw_robot(ax, manipulator, motion.samples[0].pose, "#1b9e77", f"start (mode {motion.start_mode})")
    end = "crossing" if motion.crossing is not None else f"end (mode {motion.end_mode})" if motion.end_mode else "stopped"
    pose = motion.crossing.pose if motion.crossing is not None else motion.end_pose
    draw_robot(ax, manipulator, pose, "crimson" if motion.crossing is not None else "#7570b3", end)
    xy = np.array([s.pose[:2] for s in motion.samples])
    ax.plot(xy[:, 0], xy[:, 1], "-", color="0.4", lw=0.8, label="B1's path")
    ax.set_aspect("equal")
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    ax.set_title("The robot: start and " + end.split(" (")[0], fontsize=9)
    ax.legend(loc="best", fontsize=7)


def _closeness(ax, motion):
    s = np.array([x.s for x in motion.samples])
    c = np.array([x.closeness for x in motion.samples])
    ax.plot(s, c, "-", color=STATUS_COLOURS[motion.status], lw=1.2)
    ax.set_xlabel("path parameter s")
    ax.set_ylabel(r"$\sigma_{\min}(N)$")
    ax.set_ylim(bottom=0)
    ax.set_xlim(0, 1)
    if motion.crossing is not None:
        ax.axvline(motion.crossing.s, color="crimson", lw=0.8, ls="--")
    ax.set_title(f"Closeness to singularity (min {motion.min_closeness:.3g})", fontsize=9)


def motion_figure(manipulator, motion, slice_, regions=None):
    """The path on a slice, the robot at start and end (or crossing), the closeness along the path."""
    fig = Figure(figsize=(11.0, 4.2))
    axes = fig.subplots(1, 3, gridspec_kw={"width_ratios": [1.1, 1.1, 1.0]})
    _path_on_slice(axes[0], slice_, regions, motion)
    _robots(axes[1], manipulator, motion)
    _closeness(axes[2], motion)
    fig.suptitle(f"Tracked motion: {motion.status}" + (f", mode {motion.start_mode} -> {motion.end_mode}" if motion.end_mode else ""),
                 fontsize=10)
    fig.tight_layout()
    return fig


def motion_surface_figure(surface, motion, elev=22, azim=-125):
    """The joint path in 3-D over the singularity surface near it (rho1 vertical, as Fig. 4)."""
    fig = Figure(figsize=(6.4, 6.0))
    ax = fig.add_subplot(projection="3d")
    rho = np.array([s.rho for s in motion.samples])
    lo, hi = rho.min(axis=0), rho.max(axis=0)
    pad = 0.3 * (hi - lo).max() + 1.0
    v, f = surface.vertices, surface.faces
    centers = v[f].mean(axis=1)
    near = np.all((centers >= lo - pad) & (centers <= hi + pad), axis=1)
    if np.any(near):
        ax.plot_trisurf(v[:, 1], v[:, 2], f[near], v[:, 0], color="#7aa6c2", linewidth=0, antialiased=False, alpha=0.25, rasterized=True)
    ax.plot(rho[:, 1], rho[:, 2], rho[:, 0], "-", color=STATUS_COLOURS[motion.status], lw=2.0, label="joint path")
    ax.plot([rho[0, 1]], [rho[0, 2]], [rho[0, 0]], "s", color="k", ms=5, label="start")
    if motion.crossing is not None:
        c = motion.crossing.rho
        ax.plot([c[1]], [c[2]], [c[0]], "X", color="crimson", ms=8, label="singular crossing")
    ax.set_xlim(lo[1] - pad, hi[1] + pad)
    ax.set_ylim(lo[2] - pad, hi[2] + pad)
    ax.set_zlim(lo[0] - pad, hi[0] + pad)
    joint_axes(ax)
    ax.view_init(elev=elev, azim=azim)
    ax.legend(loc="upper left", fontsize=8)
    ax.set_title("Joint path over the singularity surface", fontsize=10)
    return fig


def frames(motion, n=FRAMES):
    """Sample indices of the animation's frames, evenly spaced in s."""
    s = np.array([x.s for x in motion.samples])
    return np.unique(np.searchsorted(s, np.linspace(0, s[-1], n)).clip(0, len(s) - 1))


def check_gif(path):
    """An animation path: a writable .gif (checked before the work)."""
    return output.file(path, GIF_SUFFIXES, "animation")


def animation_gif(manipulator, motion, path, fps=12):
    """Write the motion as a GIF (PillowWriter), atomically; returns the path."""
    from matplotlib.animation import FuncAnimation, PillowWriter

    path = check_gif(path)
    poses = np.array([x.pose for x in motion.samples])
    fig = Figure(figsize=(4.8, 4.4))
    ax = fig.add_subplot()
    base, _ = platform(manipulator, poses[0])
    pts = np.vstack([base] + [platform(manipulator, p)[1] for p in poses[frames(motion)]])
    pad = 0.08 * np.ptp(pts, axis=0).max()
    idx = frames(motion)

    def draw(i):
        ax.clear()
        k = idx[i]
        sample = motion.samples[k]
        ax.plot(poses[: k + 1, 0], poses[: k + 1, 1], "-", color="0.5", lw=0.8)
        draw_robot(ax, manipulator, sample.pose, "#1b9e77" if sample.aspect > 0 else "#7570b3")
        ax.set_xlim(pts[:, 0].min() - pad, pts[:, 0].max() + pad)
        ax.set_ylim(pts[:, 1].min() - pad, pts[:, 1].max() + pad)
        ax.set_aspect("equal")
        ax.set_title(f"s = {sample.s:.3f}   aspect {sample.aspect:+d}   closeness {sample.closeness:.3f}", fontsize=9)

    anim = FuncAnimation(fig, draw, frames=len(idx))
    with output.atomic(path) as tmp:
        anim.save(tmp, writer=PillowWriter(fps=fps))
    return path


def motion_html(manipulator, motion, div_id="motion"):
    """An interactive plotly animation of the motion (a div; plotly.js is included by the caller)."""
    import plotly.graph_objects as go

    idx = frames(motion)
    poses = np.array([x.pose for x in motion.samples])

    def traces(k):
        base, plat = platform(manipulator, motion.samples[k].pose)
        legs_x = sum(([a[0], b[0], None] for a, b in zip(base, plat)), [])
        legs_y = sum(([a[1], b[1], None] for a, b in zip(base, plat)), [])
        return [go.Scatter(x=list(base[:, 0]) + [base[0, 0]], y=list(base[:, 1]) + [base[0, 1]], fill="toself", mode="lines",
                           line={"color": "#969696"}, name="base"),
                go.Scatter(x=legs_x, y=legs_y, mode="lines", line={"color": "black", "width": 1}, name="legs"),
                go.Scatter(x=list(plat[:, 0]) + [plat[0, 0]], y=list(plat[:, 1]) + [plat[0, 1]], fill="toself", mode="lines",
                           line={"color": "#1b9e77"}, name="platform"),
                go.Scatter(x=poses[: k + 1, 0], y=poses[: k + 1, 1], mode="lines", line={"color": "#737373", "width": 1}, name="B1")]

    frames_ = [go.Frame(data=traces(k), name=str(i)) for i, k in enumerate(idx)]
    steps = [{"args": [[str(i)], {"frame": {"duration": 0, "redraw": True}, "mode": "immediate"}], "label": f"{motion.samples[k].s:.2f}",
              "method": "animate"} for i, k in enumerate(idx)]
    pts = np.vstack([platform(manipulator, motion.samples[k].pose)[1] for k in idx] + [platform(manipulator, poses[0])[0]])
    pad = 0.08 * np.ptp(pts, axis=0).max()
    fig = go.Figure(data=traces(idx[0]), frames=frames_)
    fig.update_layout(
        xaxis={"range": [pts[:, 0].min() - pad, pts[:, 0].max() + pad], "title": "x"},
        yaxis={"range": [pts[:, 1].min() - pad, pts[:, 1].max() + pad], "title": "y", "scaleanchor": "x"},
        width=560, height=520, margin={"l": 50, "r": 20, "t": 30, "b": 40}, showlegend=False,
        updatemenus=[{"type": "buttons", "buttons": [{"label": "play", "method": "animate",
                                                       "args": [None, {"frame": {"duration": 60, "redraw": True}, "fromcurrent": True}]}]}],
        sliders=[{"steps": steps, "active": 0, "currentvalue": {"prefix": "s = "}}])
    return fig.to_html(full_html=False, include_plotlyjs=False, div_id=div_id)
