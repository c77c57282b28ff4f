"""The comparison table of an example (Section V.B): the paper's numbers beside rprsym's, as markup
(rprsym.core.markup) for the report and for `rprsym examples` alike, built from an example's
summary (rprsym.cubes.examples.summary) alone."""

from ..core.markup import printed, vector


def _distance_row(label, d):
    return (label, vector(d["center"]), f"{d['distance']:.6f}", d["contact"], "" if d["method"] == "sampled" else d["status"], "")


def _cube_row(label, cube):
    c, o = cube["certificate"], cube["optimality"]
    largest = "" if o["upper_bound"] is None else f"{o['status']}: $d \\le {o['upper_bound']:.6f}$ (gap {o['gap']:.6f})"
    kinds = sorted(k["kind"] for k in cube["contacts"])
    contact = f"{len(kinds)} {kinds[0]}" if kinds and len(set(kinds)) == 1 else ", ".join(kinds) or cube["distance"]["contact"]
    return (label, vector(cube["center"]), f"{cube['distance']['distance']:.6f}", contact, f"{c['status']} ({c['subboxes']} boxes)", largest)


# the last: what is proved of the largest cube centered in the searched range
COLUMNS = ("method", "center", "$d$", "contact", "cube's certificate", "largest in the range")


def comparison(example, resolution, radius):
    """The comparison table of one example, from its summary: rows of COLUMNS, text in the
    report's markup (rprsym.core.markup); `resolution` is the sampled surface's spacing, `radius` the
    half-width of the searches' range around Q0."""
    paper = example.get("paper")
    rows = []
    if paper:
        rows.append(("paper, at $Q_0$", printed(paper["Q0"]), printed(paper["dmin_at_Q0"]), "", "", ""))
    rows.append(_distance_row(f"sampled surface (res.~{resolution:g}), at $Q_0$", example["sampled_at_q0"]))
    rows.append(_distance_row("exact, at $Q_0$", example["exact_at_q0"]))
    if paper:
        rows.append(("paper, optimized", printed(paper["center_optimized"]), printed(paper["dmin_optimized"]), "", "", ""))
        rows.append(_distance_row("exact, at the paper's center", example["exact_at_published_center"]))
        rows.append((f"paper's cube, half-width {printed(paper['dmin_after_margin'])}", printed(paper["center_optimized"]), "", "",
                     f"\\textbf{{{example['published_cube']['status']}}}", ""))
    hj = example["hooke_jeeves_sampled"]
    rows.append(("Hooke-Jeeves, sampled (its value)", vector(hj["center"]), f"{hj['value']:.6f}", "", "", ""))
    rows.append(_distance_row("\\quad exact distance there", hj["exact"]))
    rows.append(_cube_row("Hooke-Jeeves, exact", example["hooke_jeeves_exact"]))
    rows.append(_cube_row("max-min ascent from $Q_0$", example["ascent"]))
    rows.append(_cube_row(f"certified global, center in $Q_0 \\pm {radius:g}$", example["global"]))
    return rows
