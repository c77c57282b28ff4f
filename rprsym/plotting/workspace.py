"""Workspace figures (Figs. 6, 7, 9): the direct-kinematics images of a joint-space box and the
workspace singularities around them; each draws what it is given."""

import numpy as np
from matplotlib.figure import Figure


def workspace_figure(image, elev=25, azim=-60):
    """Fig. 6 / Fig. 9: the DK images of a joint box (boundary meshes, black) and their
    projections onto the (x, y) plane (gray), drawn below them."""
    fig = Figure(figsize=(7.2, 6.4))
    ax = fig.add_subplot(projection="3d")
    floor = min(c.bbox[2][0] for c in image.components) - 0.5 if image.components else -np.pi
    for comp in image.components:
        v, f = comp.mesh
        ax.plot_trisurf(v[:, 0], v[:, 1], f, v[:, 2], color="0.15", linewidth=0, alpha=0.55, antialiased=False, rasterized=True)
        s = comp.samples[:: max(1, len(comp.samples) // 4000)]
        ax.scatter(s[:, 0], s[:, 1], np.full(len(s), floor), s=1, c="0.6", depthshade=False, rasterized=True)
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    ax.set_zlabel(r"$\alpha$ [rad]")
    ax.view_init(elev=elev, azim=azim)
    center = ", ".join(f"{v:.3f}" for v in image.center)
    ax.set_title(f"DK images of the cube centered at ({center}), half-width {image.half_widths[0]:.3f}")
    return fig


def workspace_singularities_figure(image, singularities):
    """Fig. 7: the workspace singularity surface det(A) = 0 (`singularities`: vertices (n, 3) of
    (x, y, alpha) and faces, rprsym.workspace.singularities.singularity_mesh), coloured by alpha (a colour bar),
    with the components of a box image in black and dark gray (one per aspect: no colour that
    could be read on the alpha scale)."""
    verts, faces = singularities
    fig = Figure(figsize=(7.6, 6.4))
    ax = fig.add_subplot(projection="3d")
    sheet = ax.plot_trisurf(verts[:, 0], verts[:, 1], faces, verts[:, 2], cmap="plasma", linewidth=0, alpha=0.18, antialiased=False,
                            rasterized=True)
    shades = {1: "0.05", -1: "0.45"}
    for comp in image.components:
        v, f = comp.mesh
        ax.plot_trisurf(v[:, 0], v[:, 1], f, v[:, 2], color=shades.get(comp.aspect, "k"), linewidth=0, alpha=0.9,
                        antialiased=False, rasterized=True)
    sheet.set_alpha(1.0)  # the colour bar shows the scale at full strength; the sheets stay translucent
    bar = fig.colorbar(sheet, ax=ax, fraction=0.03, pad=0.08, shrink=0.7)
    sheet.set_alpha(0.18)
    bar.set_label(r"$\alpha$ [rad] of det A = 0")
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    ax.set_zlabel(r"$\alpha$ [rad]")
    ax.set_title("Workspace singularities (det A = 0, coloured by alpha) and the\ntwo components (black: det A > 0, gray: det A < 0)",
                 fontsize=10)
    return fig
