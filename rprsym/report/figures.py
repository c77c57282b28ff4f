"""The report's figures (PNG for the HTML, PDF for LaTeX) and its interactive 3-D view."""

import time

import numpy as np

from ..cubes import examples
from ..plotting import files, joint_space
from ..plotting import motion as motion_plots
from ..plotting import workspace as workspace_plots
from ..singular.tracer import trace_slice
from ..workspace.singularities import singularity_mesh
from .compute import best_cube, showcase


def _cube_slices(robot, box):
    """The slices at the bottom, middle and top rho1 of a box, traced."""
    c, h = box.center[0], box.half_widths[0]
    return [trace_slice(robot, rho1) for rho1 in (c - h, c, c + h)]


def _singularities(robot, image):
    """The workspace singularity surface over the (x, y) range of a box image's grid."""
    x, y, _ = image.grid
    return singularity_mesh(robot, ((x[0], x[-1]), (y[0], y[-1])))


def specs(p):
    """Every figure of plan `p`: name -> (the task keys it needs, a function of the raw results
    returning the matplotlib figure).  What a figure shows beyond the task results (the slices
    through a cube, the workspace singularity surface) is computed here, then drawn by rprsym.plots."""
    r = p.robot
    out = {
        "slice": ([("slice",)], lambda raw: joint_space.slice_figure(*raw[("slice",)][:2])),
        "surface": ([("surface",)], lambda raw: joint_space.surface_figure(raw[("surface",)][0])),
        "motion": ([("slice",), ("motion",)], lambda raw: _motion_figure(r, raw)),
        "motion_surface": ([("surface",), ("motion",)], lambda raw: _motion_surface(raw)),
    }
    names = [e.name for e in p.examples]
    out["margin"] = ([("tolerance", n) for n in names], lambda raw: _margin(raw, names, p.settings.margin))
    for i, e in enumerate(p.examples):
        n = e.name
        cubes = [("example", n, step) for step in examples.CUBES] + [("workspace", n)]
        out[f"cube_{n}"] = ([("surface",), *cubes], lambda raw, n=n: joint_space.cube_figure(
            raw[("surface",)][0], best_cube(raw, n), trace_slice(r, best_cube(raw, n).distance.witness[0])))
        out[f"cube_slices_{n}"] = (cubes, lambda raw, n=n: joint_space.cube_slices_figure(_cube_slices(r, best_cube(raw, n)), best_cube(raw, n)))
        out[f"workspace_{n}"] = (cubes, lambda raw, n=n: workspace_plots.workspace_figure(raw[("workspace", n)][0]))
        out[f"landscape_{n}"] = ([("landscape", n), ("example", n, "ascent")], lambda raw, n=n, e=e: joint_space.landscape_figure(
            raw[("landscape", n)], best_cube(raw, n).center, examples.search_range(r, e, p.settings),
            raw[("example", n, "ascent")].cube.optimality.path))
        if i == 0:  # Fig. 7 shows the first example only
            out[f"workspace_singularities_{n}"] = (cubes, lambda raw, n=n: workspace_plots.workspace_singularities_figure(
                raw[("workspace", n)][0], _singularities(r, raw[("workspace", n)][0])))
    return out


def _margin(raw, names, margin):
    curves = {n: raw[("tolerance", n)][0]["curve"] for n in names if raw[("tolerance", n)] is not None}
    return joint_space.margin_figure(curves, margin) if curves else None


def _shown(raw):
    shown = showcase(raw[("motion",)][2])
    return None if shown is None else shown.motion


def _motion_figure(robot, raw):
    motion = _shown(raw)
    return None if motion is None else motion_plots.motion_figure(robot.manipulator, motion, *raw[("slice",)][:2])


def _motion_surface(raw):
    motion = _shown(raw)
    return None if motion is None else motion_plots.motion_surface_figure(raw[("surface",)][0], motion)


class Drawer:
    """Draws each figure into `directory` (NAME.png and NAME.pdf) as soon as its inputs are there,
    so drawing overlaps the computations still running; a figure whose example has no certified
    cube (workspace result None) is skipped."""

    def __init__(self, p, directory):
        self.pending = specs(p)
        self.directory = directory
        self.dpi = p.detail.figure_dpi
        self.names = []
        self.times = {}  # name -> seconds to draw and save it

    def __call__(self, raw):
        for name, (needs, make) in list(self.pending.items()):
            if not all(k in raw for k in needs):
                continue
            del self.pending[name]
            if any(raw[k] is None for k in needs):
                continue
            start = time.perf_counter()
            fig = make(raw)
            if fig is None:  # nothing to draw (no mode change found)
                continue
            files.save(fig, self.directory / f"{name}.png", self.directory / f"{name}.pdf", dpi=self.dpi)
            self.times[name] = time.perf_counter() - start
            self.names.append(name)


def _cube_lines(center, half):
    """The 12 edges of a cube as one polyline with None breaks, in plot axes (rho2, rho3, rho1)."""
    xs, ys, zs = [], [], []
    for edge in files.cube_edges(center, half):
        for point in edge:
            xs.append(float(point[1]))
            ys.append(float(point[2]))
            zs.append(float(point[0]))
        xs.append(None)
        ys.append(None)
        zs.append(None)
    return xs, ys, zs


def _axis(title, values):
    hi = float(np.max(values))
    step = float(10 ** np.floor(np.log10(hi / 2))) if hi > 0 else 1.0
    step *= 5 if hi / step > 20 else 2 if hi / step > 8 else 1
    ticks = [float(round(t, 10)) for t in np.arange(step, hi + step / 2, step)]
    return {"title": {"text": title}, "tickvals": ticks, "range": [min(0.0, float(np.min(values))), hi]}


def interactive(p, raw):
    """{name: HTML} of the interactive views (plotly.js is embedded once, in the page's head: render.html):
    "surface3d", a plotly 3-D view of the
    surface mesh and each certified cube; "slices", the slice explorer (a slider over rho1, each slice's
    regions by mode count, its curves and cusps); "motion", the animated mode change (when one was found)."""
    out = {"surface3d": _surface3d(p, raw), "slices": joint_space.slice_explorer_html(raw[("explorer",)], p.robot.manipulator.unit)}
    motion = _shown(raw)
    if motion is not None:
        out["motion"] = motion_plots.motion_html(p.robot.manipulator, motion)
    return out


def _surface3d(p, raw):
    import plotly.graph_objects as go

    surf, _ = raw[("surface",)]
    v = surf.vertices.astype(np.float32)
    faces = surf.faces.astype(np.int32)
    data = [go.Mesh3d(x=v[:, 1], y=v[:, 2], z=v[:, 0], i=faces[:, 0], j=faces[:, 1], k=faces[:, 2], intensity=v[:, 0],
                      colorscale="Viridis", opacity=0.45, name="singularity surface", showscale=False, hoverinfo="skip")]
    for e, colour in zip(p.examples, ("crimson", "royalblue", "darkorange", "black")):
        best = best_cube(raw, e.name)
        if best is None:
            continue
        x, y, z = _cube_lines(best.center, best.half_widths)
        data.append(go.Scatter3d(x=x, y=y, z=z, mode="lines", line=dict(color=colour, width=5),
                                 name=f"{e.name}: cube, half-width {best.half_widths[0]:.3f}"))
        w = best.distance.witness
        data.append(go.Scatter3d(x=[w[1]], y=[w[2]], z=[w[0]], mode="markers", marker=dict(color=colour, size=5),
                                 name=f"{e.name}: closest singular point"))
    fig = go.Figure(data)
    # Unicode symbols for the axes (plotly's 3-D titles take no LaTeX); ticks from the first positive
    # multiple of the step, so the three axes' "0" labels do not pile up at the origin.
    axes = {name: _axis(title, values) for name, title, values in (("xaxis", "ρ₂", v[:, 1]), ("yaxis", "ρ₃", v[:, 2]),
                                                                   ("zaxis", "ρ₁", v[:, 0]))}
    fig.update_layout(scene=dict(**axes, aspectmode="data"), margin=dict(l=10, r=10, t=10, b=40), legend=dict(x=0, y=1))
    return fig.to_html(full_html=False, include_plotlyjs=False, div_id="surface3d", config={"displaylogo": False})
