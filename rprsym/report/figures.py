"""The report's figures (PNG for the HTML, PDF for LaTeX) and its interactive 3-D view."""

import numpy as np

from .. import plots
from . import compute


def draw(p, raw, directory):
    """Draw every figure of plan `p` into `directory` as NAME.png and NAME.pdf; returns the names."""
    names = []

    def save(fig, name):
        plots.save(fig, directory / f"{name}.png", directory / f"{name}.pdf")
        names.append(name)

    s, regions, _ = raw[("slice",)]
    save(plots.slice_figure(s, regions), "slice")
    surf, _ = raw[("surface",)]
    save(plots.surface_figure(surf), "surface")
    for i, e in enumerate(p.examples):
        best = _best(raw, e.name)
        if best is None:
            continue
        save(plots.cube_figure(surf, best), f"cube_{e.name}")
        save(plots.cube_slices_figure(p.manipulator, best), f"cube_slices_{e.name}")
        image = raw[("workspace", e.name)][0]
        save(plots.workspace_figure(image), f"workspace_{e.name}")
        if i == 0:  # Fig. 7 shows the first example only
            save(plots.workspace_singularities_figure(p.manipulator, image), f"workspace_singularities_{e.name}")
    return names


def _best(raw, name):
    return compute.best_cube({k: raw[("example", name, k)] for k in ("hooke_jeeves_exact", "global")})


def _cube_lines(center, half):
    """The 12 edges of a cube as one polyline with None breaks, in plot axes (rho2, rho3, rho1)."""
    xs, ys, zs = [], [], []
    for edge in plots._cube_edges(center, half):
        for point in edge:
            xs.append(float(point[1]))
            ys.append(float(point[2]))
            zs.append(float(point[0]))
        xs.append(None)
        ys.append(None)
        zs.append(None)
    return xs, ys, zs


def interactive(p, raw):
    """HTML of a plotly 3-D view (JavaScript embedded): the surface mesh and each certified cube."""
    import plotly.graph_objects as go

    surf, _ = raw[("surface",)]
    v = surf.vertices.astype(np.float32)
    faces = surf.faces.astype(np.int32)
    data = [go.Mesh3d(x=v[:, 1], y=v[:, 2], z=v[:, 0], i=faces[:, 0], j=faces[:, 1], k=faces[:, 2], intensity=v[:, 0],
                      colorscale="Viridis", opacity=0.45, name="singularity surface", showscale=False, hoverinfo="skip")]
    for e, colour in zip(p.examples, ("crimson", "royalblue", "darkorange", "black")):
        best = _best(raw, e.name)
        if best is None:
            continue
        x, y, z = _cube_lines(best.center, best.half_widths)
        data.append(go.Scatter3d(x=x, y=y, z=z, mode="lines", line=dict(color=colour, width=5),
                                 name=f"{e.name}: cube, half-width {best.half_widths[0]:.3f}"))
        w = best.distance.witness
        data.append(go.Scatter3d(x=[w[1]], y=[w[2]], z=[w[0]], mode="markers", marker=dict(color=colour, size=5),
                                 name=f"{e.name}: closest singular point"))
    fig = go.Figure(data)
    fig.update_layout(scene=dict(xaxis_title="rho2", yaxis_title="rho3", zaxis_title="rho1", aspectmode="data"),
                      margin=dict(l=0, r=0, t=0, b=0), legend=dict(x=0, y=1))
    return fig.to_html(full_html=False, include_plotlyjs=True, div_id="surface3d", config={"displaylogo": False})
