"""Figure files: paths checked before the work, figures saved reproducibly and atomically.

Figures are matplotlib `Figure` objects built without pyplot, so no backend is selected and no
global state is touched: importing rprsym.plotting changes nothing, and figures can be drawn in
any thread or process.  `save` writes them without dates in PDF or SVG metadata, so the same
data give the same bytes.
"""

import matplotlib
import numpy as np

from ..core import output

FORMATS = {".png", ".pdf", ".svg"}
# Number of assembly modes -> shade (the paper's figures are gray scale).
MODE_COLOURS = ["#ffffff", "#d9d9d9", "#a6a6a6", "#6e6e6e"]


def check_path(path):
    """The figure path, checked before the work: a writable .png, .pdf or .svg file (else RprsymError)."""
    return output.file(path, FORMATS, "figure")


def save(fig, *paths, dpi=150):
    """Save `fig` to each path (.png, .pdf or .svg; `dpi` for the PNG) atomically, without time stamps;
    returns the first path."""
    paths = [check_path(p) for p in paths]
    bbox = tight_bbox(fig)
    for path in paths:
        suffix = path.suffix.lower()
        metadata = {"CreationDate": None} if suffix == ".pdf" else {"Date": None} if suffix == ".svg" else {}
        # TrueType (42), not Type 3, fonts in PDF figures: their text stays searchable in report.pdf
        with output.atomic(path) as tmp, matplotlib.rc_context({"pdf.fonttype": 42}):
            fig.savefig(tmp, dpi=dpi, metadata=metadata, bbox_inches=bbox, format=suffix[1:])
    return paths[0]


def tight_bbox(fig):
    """The figure's tight bounding box (inches), padded as savefig pads "tight": found once for every
    format, because savefig's "tight" lays a 3-D figure out again for each file (the projection of a
    mesh's 2.6e5 triangles: 1.3 s of the 3.6 s that the surface's PNG took)."""
    fig.draw_without_rendering()
    pad = matplotlib.rcParams["savefig.pad_inches"]
    return fig.get_tightbbox().padded(pad)


def cube_edges(center, half):
    """The 12 edges of the box center +/- half, each a (2, 3) array of its end points."""
    c, h = np.asarray(center), np.asarray(half)
    corners = np.array([[i, j, k] for i in (-1, 1) for j in (-1, 1) for k in (-1, 1)], dtype=float)
    pts = c + corners * h
    return [pts[[a, b]] for a in range(8) for b in range(a + 1, 8) if np.sum(corners[a] != corners[b]) == 1]


def closed_polyline(points):
    return np.vstack([points, points[:1]])


def draw_regions(ax, regions, fontsize=8):
    """A slice's regions (rprsym.singular.regions.Regions) filled by their mode count (grey levels of
    MODE_COLOURS: 0, 2, 4, 6 modes), with a colour bar."""
    from matplotlib.cm import ScalarMappable
    from matplotlib.colors import BoundaryNorm, ListedColormap
    from matplotlib.patches import PathPatch
    from matplotlib.path import Path

    cmap = ListedColormap(MODE_COLOURS)
    norm = BoundaryNorm([-1, 1, 3, 5, 7], cmap.N)
    for r in regions.regions:
        path = Path.make_compound_path(*(Path(ring, closed=True) for ring in r.rings))
        ax.add_patch(PathPatch(path, facecolor=cmap(norm(r.modes)), edgecolor="none", zorder=0))
    bar = ax.figure.colorbar(ScalarMappable(norm=norm, cmap=cmap), ax=ax, ticks=[0, 2, 4, 6], fraction=0.046, pad=0.04)
    bar.set_label("real assembly modes", fontsize=fontsize)


def joint_axes(ax):
    """rho2, rho3 horizontal and rho1 vertical, as the paper's Figs. 4, 5 and 8."""
    ax.set_xlabel(r"$\rho_2$")
    ax.set_ylabel(r"$\rho_3$")
    ax.zaxis.set_rotate_label(False)
    ax.set_zlabel(r"$\rho_1$")
