"""Joint-space figures (Figs. 3, 4, 5, 8 and the report's own): each draws what it is given (traced
slices, meshes, cubes, a sweep's rows) and computes nothing."""

import numpy as np
from matplotlib.figure import Figure
from matplotlib.patches import Rectangle
from matplotlib.ticker import MaxNLocator

from .files import MODE_COLOURS, closed_polyline, cube_edges, draw_regions, joint_axes


def slice_figure(slice_, regions=None):
    """Fig. 3: singular curves of a slice in (rho2, rho3), cusps marked, regions shaded by mode count."""
    fig = Figure(figsize=(6.4, 6.0))
    ax = fig.add_subplot()
    if regions is not None:
        draw_regions(ax, regions, fontsize=10)
    for branch in slice_.branches:
        closed = closed_polyline(branch.points)
        ax.plot(closed[:, 0], closed[:, 1], "k-", lw=0.9)
    if slice_.cusps:
        c = np.array([cusp.rho[1:] for cusp in slice_.cusps])
        ax.plot(c[:, 0], c[:, 1], "o", ms=5, mfc="none", mec="crimson", mew=1.4, label=f"cusps ({len(c)})")
        ax.legend(loc="upper left")
    ax.set_xlabel(r"$\rho_2$")
    ax.set_ylabel(r"$\rho_3$")
    ax.set_title(rf"Singular curves of the slice $\rho_1 = {slice_.rho1:g}$")
    ax.set_aspect("equal")
    ax.set_xlim(left=0)
    ax.set_ylim(bottom=0)
    return fig


def surface_figure(surface, elev=22, azim=-125):
    """Fig. 4: the joint-space singularity surface (its mesh) and its traced slices, rho1 vertical."""
    fig = Figure(figsize=(7.0, 6.4))
    ax = fig.add_subplot(projection="3d")
    v, f = surface.vertices, surface.faces
    # Translucent, so the cuspidal inner sheets show through the outer (reach) sheet.
    ax.plot_trisurf(v[:, 1], v[:, 2], f, v[:, 0], cmap="viridis", linewidth=0, antialiased=False, alpha=0.3, rasterized=True)
    for s in surface.slices:
        for b in s.branches:
            closed = closed_polyline(b.points)
            ax.plot(closed[:, 0], closed[:, 1], np.full(len(closed), s.rho1), "k-", lw=0.9)
    joint_axes(ax)
    ax.view_init(elev=elev, azim=azim)
    lo, hi = surface.rho1_range
    ax.set_title(rf"Joint-space singularity surface, $\rho_1 \in ({lo:g}, {hi:g}]$")
    return fig


def cube_figure(surface, box, contact_slice=None, elev=22, azim=-125, window=2.0):
    """Fig. 5 / Fig. 8: the singularity surface near a cube, the cube and its contact point; with
    `contact_slice` (the slice traced at the contact's rho1), a second panel shows that slice: the
    cube's square section, the singular curves outside it and the contact on its boundary, so the
    clearance the 3-D projection hides is plain."""
    fig = Figure(figsize=(12.4, 5.8) if contact_slice is not None else (7.0, 6.4))
    ax = fig.add_subplot(1, 2 if contact_slice is not None else 1, 1, projection="3d")
    ax.computed_zorder = False  # draw in the order given: the cube and the contact over the surface
    c, h = np.asarray(box.center), np.asarray(box.half_widths)
    lo, hi = c - window * h, c + window * h
    v, f = surface.vertices, surface.faces
    near = np.all((v[f].mean(axis=1) >= lo) & (v[f].mean(axis=1) <= hi), axis=1)
    if np.any(near):
        ax.plot_trisurf(v[:, 1], v[:, 2], f[near], v[:, 0], color="#7aa6c2", linewidth=0, antialiased=False, alpha=0.22,
                        rasterized=True, zorder=1)
    for e in cube_edges(c, h):
        ax.plot(e[:, 1], e[:, 2], e[:, 0], "k-", lw=1.4, zorder=3)
    w = box.distance.witness
    ax.plot([w[1]], [w[2]], [w[0]], "o", color="crimson", mec="white", mew=1.2, ms=9, zorder=4,
            label=f"closest singular point ({box.distance.contact} contact)")
    ax.set_xlim(lo[1], hi[1])
    ax.set_ylim(lo[2], hi[2])
    ax.set_zlim(lo[0], hi[0])
    joint_axes(ax)
    ax.view_init(elev=elev, azim=azim)
    ax.legend(loc="upper left", fontsize=8)
    center = ", ".join(f"{x:.3f}" for x in c)
    ax.set_title(f"Singularity-free cube\ncenter ({center}), half-width {h[0]:.3f}", fontsize=10)
    if contact_slice is not None:
        _contact_panel(fig.add_subplot(1, 2, 2), contact_slice, c, h, w, window)
    return fig


def _contact_panel(ax, s, c, h, w, window):
    """The slice through the contact point: the cube's section (a square) and the curves outside it."""
    for b in s.branches:
        p = closed_polyline(b.points)
        ax.plot(p[:, 0], p[:, 1], "k-", lw=0.9)
    ax.add_patch(Rectangle((c[1] - h[1], c[2] - h[2]), 2 * h[1], 2 * h[2], fc="#fde0dd", ec="crimson", lw=1.5, alpha=0.8,
                           label="the cube's section"))
    ax.plot([w[1]], [w[2]], "o", color="crimson", mec="white", mew=1.2, ms=9, label="contact")
    ax.set_xlim(c[1] - window * h[1], c[1] + window * h[1])
    ax.set_ylim(c[2] - window * h[2], c[2] + window * h[2])
    ax.set_aspect("equal")
    ax.set_xlabel(r"$\rho_2$")
    ax.set_ylabel(r"$\rho_3$")
    ax.legend(loc="upper right", fontsize=8)
    ax.set_title(rf"The slice through the contact, $\rho_1 = {s.rho1:.3f}$:" + "\nthe singular curves stay outside the cube's section",
                 fontsize=10)


def cube_slices_figure(slices, box, window=1.6):
    """Slices through a box (traced at its bottom, middle and top rho1): singular curves and the box's section."""
    c, h = np.asarray(box.center), np.asarray(box.half_widths)
    fig = Figure(figsize=(13.5, 4.6))
    axes = fig.subplots(1, len(slices), sharey=True)
    for ax, s in zip(np.atleast_1d(axes), slices):
        for b in s.branches:
            p = closed_polyline(b.points)
            ax.plot(p[:, 0], p[:, 1], "k-", lw=0.9)
        ax.add_patch(Rectangle((c[1] - h[1], c[2] - h[2]), 2 * h[1], 2 * h[2], fill=False, ec="crimson", lw=1.5))
        ax.set_xlim(c[1] - window * 2 * h[1], c[1] + window * 2 * h[1])
        ax.set_ylim(c[2] - window * 2 * h[2], c[2] + window * 2 * h[2])
        ax.set_aspect("equal")
        ax.xaxis.set_major_locator(MaxNLocator(5))  # the panels are narrow: fewer labels, none overlapping
        ax.yaxis.set_major_locator(MaxNLocator(5))
        ax.set_title(rf"$\rho_1 = {s.rho1:.3f}$")
        ax.set_xlabel(r"$\rho_2$")
    np.atleast_1d(axes)[0].set_ylabel(r"$\rho_3$")
    fig.suptitle("Slices through the box (red): no singular curve enters it")
    return fig


def sweep_map(rows, x, y, base, value="half_width"):
    """A design sweep's objective over two swept parameters, the base robot (a Manipulator) marked.

    Lengths are labelled with the base's unit (its ``unit``, when it has one).
    """
    xs = sorted({float(r[x]) for r in rows})
    ys = sorted({float(r[y]) for r in rows})
    Z = np.full((len(ys), len(xs)), np.nan)
    for r in rows:
        if r["status"] == "certified":
            Z[ys.index(float(r[y])), xs.index(float(r[x]))] = float(r[value])
    fig = Figure(figsize=(6.4, 5.2))
    ax = fig.add_subplot()
    dx = (xs[1] - xs[0]) / 2 if len(xs) > 1 else 0.5
    dy = (ys[1] - ys[0]) / 2 if len(ys) > 1 else 0.5
    im = ax.imshow(Z, origin="lower", extent=(xs[0] - dx, xs[-1] + dx, ys[0] - dy, ys[-1] + dy), aspect="auto", cmap="viridis")
    unit = f" [{base.unit}]" if base.unit else ""  # every swept length is in the base's unit
    fig.colorbar(im, ax=ax, label=f"certified cube half-width{unit}" if value == "half_width" else value)

    def at_base(name):  # `scale` multiplies every length of the base: 1 there
        return 1.0 if name == "scale" else getattr(base, name)

    ax.plot([at_base(x)], [at_base(y)], "r*", ms=14, label="the base robot")
    ax.set_xlabel(x if x == "scale" else x + unit)
    ax.set_ylabel(y if y == "scale" else y + unit)
    ax.legend(loc="upper left")
    ax.set_title("Largest certified singularity-free cube over the sweep")
    return fig


def landscape_figure(landscape, center, bounds, path=()):
    """The distance d on a plane through a center (rprsym.report's landscape: grids S, T in length
    units along directions u, v, and d), the searched range's section and an ascent path projected."""
    S, T, d, u, v = landscape
    c = np.asarray(center, dtype=float)
    fig = Figure(figsize=(7.4, 4.6))
    ax = fig.add_subplot()
    shown = np.where(d > 0, d, np.nan)
    im = ax.pcolormesh(S, T, shown, shading="nearest", cmap="viridis", rasterized=True)
    fig.colorbar(im, ax=ax, label="distance $d$ to the singularity surface")
    levels = np.linspace(np.nanmin(shown), np.nanmax(shown), 12) if np.isfinite(shown).any() else []
    if len(levels):
        ax.contour(S, T, np.nan_to_num(shown, nan=0.0), levels=levels[1:], colors="white", linewidths=0.4)
    # the range's section: the points of the plane inside the box of bounds, on a fine grid
    b = np.asarray(bounds, dtype=float)
    fs, ft = np.meshgrid(np.linspace(S.min(), S.max(), 400), np.linspace(T.min(), T.max(), 200), indexing="ij")
    points = c + fs[..., None] * np.asarray(u) + ft[..., None] * np.asarray(v)
    inside = np.all((points >= b[:, 0]) & (points <= b[:, 1]), axis=-1).astype(float)
    ax.contourf(fs, ft, inside, levels=[-0.5, 0.5], colors=["white"], alpha=0.35)
    ax.contour(fs, ft, inside, levels=[0.5], colors="crimson", linewidths=1.2)
    if len(path):
        p = np.array([step[0] for step in path]) - c
        ax.plot(p @ np.asarray(u), p @ np.asarray(v), ".-", color="darkorange", lw=1.2, ms=4, label="ascent from Q0 (projected)")
        ax.legend(loc="lower left")
    ax.plot([0], [0], "r*", ms=10)
    ax.set_xlabel("along the ascent's direction (length unit)")
    ax.set_ylabel("across it (length unit)")
    ax.set_title("$d$ on a plane through the best center (red: the searched range; outside it, veiled)")
    return fig


def margin_figure(curves, margin=None):
    """The margin a tolerance needs, s(delta) = d - d_delta at each example's best center: the proved
    bounds (a bar from lower to upper; an open marker where only the lower one is proved) and the
    first-order prediction, against delta (both in length units, log-log); `margin`, the paper's s, as a
    line.  curves: {name: rows of rprsym.distance.robust.margin_curve}."""
    fig = Figure(figsize=(7.0, 4.2))
    ax = fig.add_subplot()
    for k, (name, rows) in enumerate(curves.items()):
        color = f"C{k}"
        delta = np.array([r["delta"] for r in rows]) * (1 + 0.06 * k)  # examples side by side
        first = np.array([r["first_order"] for r in rows])
        ax.plot(delta, first, "--x", color=color, lw=1, ms=5, label=f"{name}: first-order prediction")
        for x, r in zip(delta, rows):
            if r["lower"] is not None and r["upper"] is not None:
                ax.plot([x, x], [max(r["lower"], 1e-12), r["upper"]], "-", color=color, lw=3, solid_capstyle="butt")
            elif r["lower"] is not None:
                ax.plot([x], [max(r["lower"], 1e-12)], "^", mfc="none", color=color)
        ax.plot([], [], "-", color=color, lw=3, label=f"{name}: proved bounds of s")
    if margin is not None:
        ax.axhline(margin, color="gray", lw=1, ls=":", label=f"the paper's margin s = {margin:g}")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("tolerance $\\delta$ on every length (length unit)")
    ax.set_ylabel("margin $s = d - d_\\delta$ (length unit)")
    ax.set_title("Margin needed by a manufacturing tolerance, at the best centers")
    ax.legend(fontsize=8)
    ax.grid(True, which="both", alpha=0.3)
    return fig


def slice_explorer_html(slices, unit="", div_id="slices", include_plotlyjs=False):
    """An interactive plotly view of a robot's slices (a div): a slider over rho1, each slice's regions
    filled by their mode count (the grey levels of the static figures), its singular curves and cusps.

    slices : [(rho1, branches' points [(n, 2)], cusps [(rho2, rho3)], Regions)] (rprsym.singular.regions),
    in rho1 order.  Regions are painted largest outline first: in a planar subdivision, a region inside
    another's hole has the smaller outline, so the painting shows the holes.
    """
    import plotly.graph_objects as go
    from shapely.geometry import LineString, Polygon

    traces, owner = [], []
    start = max(range(len(slices)), key=lambda k: (len(slices[k][3].regions), -k)) if slices else 0  # the richest slice first
    for k, (rho1, branches, cusps, regions) in enumerate(slices):
        tol = 2e-4 * max(regions.frame[1] - regions.frame[0], regions.frame[3] - regions.frame[2])
        for r in sorted(regions.regions, key=lambda r: -Polygon(r.rings[0]).area):
            ring = np.asarray(Polygon(r.rings[0]).simplify(tol).exterior.coords)
            traces.append(go.Scatter(x=ring[:, 0], y=ring[:, 1], fill="toself", mode="lines", line={"width": 0},
                                     fillcolor=MODE_COLOURS[min(r.modes // 2, len(MODE_COLOURS) - 1)], hoverinfo="text",
                                     text=f"{r.modes} modes, area {r.area:.4g}", showlegend=False, visible=k == start))
            owner.append(k)
        for b in branches:
            line = np.asarray(LineString(np.vstack([b, b[:1]])).simplify(tol).coords)
            traces.append(go.Scatter(x=line[:, 0], y=line[:, 1], mode="lines", line={"color": "black", "width": 1},
                                     hoverinfo="skip", showlegend=False, visible=k == start))
            owner.append(k)
        if cusps:
            c = np.asarray(cusps)
            traces.append(go.Scatter(x=c[:, 0], y=c[:, 1], mode="markers", marker={"color": "crimson", "size": 8, "symbol": "circle-open",
                                     "line": {"width": 2}}, name="cusps", hoverinfo="x+y", showlegend=False, visible=k == start))
            owner.append(k)
    unit_text = f" [{unit}]" if unit else ""
    steps = [{"method": "update", "label": f"{rho1:.4g}", "args": [{"visible": [o == k for o in owner]},
              {"title": f"ρ₁ = {rho1:.6g}{unit_text}: {len(branches)} curve{'s' if len(branches) != 1 else ''}, {len(cusps)} cusps"}]}
             for k, (rho1, branches, cusps, _) in enumerate(slices)]
    fig = go.Figure(traces)
    frames = [reg.frame for *_, reg in slices]
    hi2 = max((f[1] for f in frames), default=1.0)
    hi3 = max((f[3] for f in frames), default=1.0)
    fig.update_layout(
        xaxis={"range": [0, hi2], "title": "ρ₂" + unit_text}, yaxis={"range": [0, hi3], "title": "ρ₃" + unit_text, "scaleanchor": "x"},
        width=620, height=660, margin={"l": 50, "r": 20, "t": 70, "b": 40}, plot_bgcolor="white",
        title={"text": steps[start]["args"][1]["title"] if steps else "", "y": 0.97}, sliders=[{"steps": steps, "active": start,
                                                                                      "currentvalue": {"prefix": "ρ₁ = "}}],
        annotations=[{"text": "regions: white 0, light grey 2, grey 4, dark grey 6 modes; red circles: cusps", "showarrow": False,
                      "xref": "paper", "yref": "paper", "x": 0, "y": 1.06, "xanchor": "left", "font": {"size": 11}}])
    return fig.to_html(full_html=False, include_plotlyjs=include_plotlyjs, div_id=div_id, config={"displaylogo": False})
