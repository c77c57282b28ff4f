"""The report's content: a list of blocks built from results.json alone.

Both templates (report.tex.j2, index.html.j2) render the same blocks, so the PDF and the
HTML say the same thing.  Block kinds: section, para, derivation (a fragment written by
derivations/), table, figure, interactive (HTML only: the 3-D view), timings.  Text is in the
markup of `rprsym.core.markup`.  Comparisons with the paper appear only for the paper's robot.
"""

from .. import kernels
from ..core.markup import escape_tex, listed, plural, printed, scientific
from ..core.markup import number as numeral
from ..core.markup import vector as vec
from ..cubes import comparison
from .digits import SIGNIFICANT

FIGURE_OF = {"slice": 3, "surface": 4, "cube_ex1": 5, "workspace_ex1": 6, "workspace_singularities_ex1": 7, "cube_ex2": 8, "workspace_ex2": 9}
STEP_NAMES = {"hooke_jeeves_exact": "Hooke-Jeeves on the exact distance", "ascent": "max-min ascent", "global": "certified global search"}


def f(x, digits=6):
    return f"{x:.{digits}f}"


def table(caption, columns, rows, align=None):
    return {"kind": "table", "caption": caption, "columns": columns, "rows": [[str(c) for c in r] for r in rows],
            "align": align or "l" + "r" * (len(columns) - 1)}


def figure(name, caption, results):
    number = FIGURE_OF.get(name) if results["paper_robot"] else None
    prefix = f"Fig.~{number} equivalent. " if number else ""
    return {"kind": "figure", "name": name, "caption": prefix + caption}


def para(text):
    return {"kind": "para", "text": text}


def section(title):
    return {"kind": "section", "title": title}


def title(results):
    r = results["robot"]
    draft = "Draft (coarse settings): " if results["settings"]["detail"] == "draft" else ""
    if results["paper_robot"]:
        return draft + "Zein, Wenger, Chablat reproduced: singularity surfaces and maximal singularity-free boxes of a planar 3-RPR manipulator"
    return draft + f"Singularity surface and maximal singularity-free cubes of the 3-RPR manipulator ``{escape_tex(r['name'])}''"


def blocks(results):
    """Every block of the report, in order."""
    out = _robot(results) + _derivations(results) + _slice(results) + _surface(results)
    for name in results["examples"]:
        out += _example(results, name)
    out += _landscape(results) + _optimum(results) + _boxes(results) + _tolerance(results) + _workspace(results) + _motions(results)
    out += _proofs(results)
    out += _reproducibility(results)
    return out


def _robot(results):
    r = results["robot"]
    out = [section("The robot")]
    intro = (f"Base $A_1 = (0, 0)$, $A_2 = ({r['a2x']:g}, 0)$, $A_3 = ({r['a3x']:g}, {r['a3y']:g})$; platform sides "
             f"$d_1 = {r['d1']:g}$, $d_2 = {r['d2']:g}$, $d_3 = {r['d3']:g}$ (arbitrary length unit), so the platform angle at "
             f"$B_1$ is $\\beta = {f(r['beta'])}$ rad. ")
    if results["paper_robot"]:
        intro += ("This is the robot of the paper (Section IV). Every number below was computed by rprsym from the "
                  "derivations up; the paper's printed values appear only in the comparison columns, never as input.")
    else:
        intro += (f"The paper's settings (slice, surface range, initial centers, margin) are lengths for its robot; "
                  f"here they are scaled by the ratio of the robots' sizes, {f(results['settings']['length_scale'], 4)}.")
    out.append(para(intro))
    return out


def _derivations(results):
    out = [section("Singularity equations"),
           para("Each equation below is printed by \\texttt{sympy.latex} from the derivation script that also generated "
                "the numeric kernels (\\texttt{derivations/*.py}); every identity is proved by exact algebra "
                "(canonical polynomials in the sines and cosines).")]
    for name in kernels.DERIVATIONS:
        out.append({"kind": "derivation", "name": name})
    rows = [(f"\\texttt{{{escape_tex(name)}.py}}", check, "proved" if ok else "FAILED")  # checks are markup (math in $...$)
            for name, checks in results["derivations"].items() for check, ok in checks.items()]
    out.append(table("Exact checks of the derivations.", ["script", "check", "result"], rows, "lp{0.62\\linewidth}l"))
    return out


def _slice(results):
    s = results["slice"]
    out = [section(f"The slice $\\rho_1 = {s['rho1']:g}$")]
    text = (f"The tracer finds {plural(s['branches'], 'closed singular curve')} with {plural(len(s['cusps']), 'cusp')} and "
            f"{plural(s['turning_points'], 'turning point')} of $\\theta_1$; its {s['vertices']} vertices satisfy paper Eq.~(4) to "
            f"$|S|/\\text{{scale}} \\le {scientific(s['max_residual'])}$. "
            + (f"The slice is proved complete: a cover of its torus $(\\theta_1, \\alpha)$ by {s['cover_cells']} cells, each "
               "excluded by ball arithmetic ($S \\ne 0$) or crossed by one monotone arc of a traced branch, leaves no singular "
               "configuration outside the curves drawn. " if s["status"] == "complete" else
               "Its completeness is undecided: the ball-arithmetic cover of its torus did not close, and a curve may be missing. ")
            + "Regions are shaded by their number of real assembly modes: each is a face of the planar arrangement of the "
            "traced curves (faces of one count sharing an edge joined), its area that of its polygon, its count proved in "
            "ball arithmetic at its point farthest from its boundary. ")
    if results["paper_robot"]:
        text += "The paper's Fig.~3 shows the same slice: a curve with cusps bounding regions of 2, 4 and 6 modes; it prints no numbers for it."
    out += [para(text), figure("slice", f"Singular curves of the slice $\\rho_1 = {s['rho1']:g}$, cusps circled.", results)]
    rows = [(i + 1, f(c["rho"][1], 4), f(c["rho"][2], 4), f(c["theta1"], 5), f(c["alpha"], 5), f"${scientific(max(c['triple_root']))}$",
             "proved" if c.get("box") else "undecided") for i, c in enumerate(s["cusps"])]
    out.append(table("Cusps of the slice: each is a triple root of the direct-kinematics polynomial "
                     "(largest of $|P|, |P'|, |P''|$ relative to the coefficients), proved where a Krawczyk test "
                     "encloses a unique triple root in a small box.",
                     ["cusp", "$\\rho_2$", "$\\rho_3$", "$\\theta_1$ [rad]", "$\\alpha$ [rad]", "triple root", "proof"], rows))
    rows = [(r["modes"], f(r["area"], 2), vec(r["point"], 3), f(r["clearance"], 3), "proved" if r["proved"] else "not proved")
            for r in s["regions"]]
    lo2, hi2, lo3, hi3 = s["region_frame"]
    out.append(table(f"Assembly-mode regions of the slice within the frame $\\rho_2 \\in [{lo2:.4g}, {hi2:.4g}]$, "
                     f"$\\rho_3 \\in [{lo3:.4g}, {hi3:.4g}]$ (areas in length unit$^2$, adding up to the frame's; the point "
                     "farthest from each region's boundary, its clearance, and its mode count's proof).",
                     ["modes", "area", "point $(\\rho_2, \\rho_3)$", "clearance", "count"], rows))
    out.append({"kind": "interactive", "name": "slices",
                "note": "The slice explorer: drag the slider to move through the slices $\\rho_1$ of the surface's range; each slice's "
                        "regions are shaded by their number of assembly modes (white 0 to dark grey 6), its singular curves drawn, "
                        "its cusps circled (plotly, embedded; no network).",
                "tex_note": "The HTML report (\\texttt{index.html}) has a slice explorer: a slider over $\\rho_1$ showing each slice's "
                            "regions, curves and cusps."})
    return out


def _surface(results):
    s = results["surface"]
    lo, hi = s["rho1_range"]
    text = (f"The surface over $\\rho_1 \\in ({lo:g}, {hi:g}]$ is meshed by marching cubes on the slice function "
            f"$S(\\rho_1, \\theta_1, \\alpha)$ ({results['settings']['surface_levels']} levels of $\\rho_1$, "
            f"{results['settings']['surface_grid']} samples per turn of each angle) and every vertex is projected back onto "
            f"$S = 0$: {s['vertices']} vertices, {s['faces']} triangles, largest residual ${scientific(s['max_residual'])}$. "
            f"The black curves are {s['traced_slices']} traced slices. ")
    if results["paper_robot"]:
        text += "The paper meshed sampled slices in a CAD program (its Fig.~4); this mesh comes from the equation itself."
    return [section("The singularity surface"), para(text),
            figure("surface", f"Joint-space singularity surface for $\\rho_1 \\in ({lo:g}, {hi:g}]$.", results),
            {"kind": "interactive", "name": "surface3d",
             "note": "Drag to rotate, scroll to zoom: the singularity surface and the certified cubes (plotly, embedded; no network).",
             "tex_note": "The HTML report (\\texttt{index.html}) shows this surface and the cubes in an interactive 3-D view."}]


def _example(results, name):
    e = results["examples"][name]
    number = name[2:]
    out = [section(f"Example {number}: $Q_0 = {printed(e['q0'])}$")]
    rows = comparison.comparison(e, results["settings"]["paper_resolution"], results["settings"]["global_radius"])
    out.append(table(f"Example {number}: distances $d$ from each center to the singularity surface (Chebyshev, paper Eq.~(7)) and "
                     "the certificates of the cubes.", list(comparison.COLUMNS), rows, "lllll>{\\raggedright\\arraybackslash}p{0.16\\linewidth}"))
    out.append(para(_example_explanation(results, name)))
    best = e["best"]
    if best is not None:
        cube = e[best]
        out.append(figure(f"cube_{name}", f"The cube of the {STEP_NAMES[best]} (half-width {f(cube['half_width'], 4)} after the "
                                         f"margin $s = {numeral(cube['margin'], True)}$) and the surface near it; red: the closest singular point.", results))
        out.append(figure(f"cube_slices_{name}", "Slices through the top, middle and bottom of that cube: no singular curve enters its section.", results))
        rows = [(f"$\\rho_{i + 1}$", f(lo, 4), f(hi, 4)) for i, (lo, hi) in enumerate(cube["joint_limits"])]
        out.append(table(f"Joint limits, paper Eq.~(9), of Example {number}'s certified cube.", ["leg", "min", "max"], rows))
    return out


def _example_explanation(results, name):
    e = results["examples"][name]
    paper = e.get("paper")
    exact, sampled = e["exact_at_q0"], e["sampled_at_q0"]
    text = (f"At $Q_0$ the exact distance is {f(exact['distance'])} (a {exact['contact']} contact), the sampled one "
            f"{f(sampled['distance'])}: a sampled distance is an upper bound, since the true closest point lies between samples. ")
    if paper:
        cube = e["published_cube"]
        gap = paper["dmin_optimized"] - e["exact_at_published_center"]["distance"]
        text += (f"The paper's {printed(paper['dmin_at_Q0'])} is {f(paper['dmin_at_Q0'] - exact['distance'], 3)} above the exact value. "
                 f"At the paper's optimized center the exact distance is {f(e['exact_at_published_center']['distance'])}, "
                 f"{f(gap, 3)} below the printed {printed(paper['dmin_optimized'])}")
        if gap > paper["margin"]:
            text += f", more than the margin $s = {printed(paper['margin'])}$"
        if cube["status"] == "refuted":
            text += (f"; so the paper's cube is {cube['status']}: the certifier exhibits a singular joint vector "
                     f"{vec(cube['witness'], 3)} inside it, verified in ball arithmetic. ")
        else:
            text += f"; the paper's cube is {cube['status']} by the certifier. "
    hj = e["hooke_jeeves_sampled"]
    text += (f"Hooke-Jeeves on the sampled distance (steps 1 to {numeral(hj['final_step'])}, {hj['evaluations']} evaluations) stops at "
             f"{vec(hj['center'])}, whose exact distance is {f(hj['exact']['distance'])}. ")
    hje, asc, glob = e["hooke_jeeves_exact"], e["ascent"], e["global"]
    radius = results["settings"]["global_radius"]
    text += (f"On the exact distance Hooke-Jeeves reaches {f(hje['distance']['distance'])} and stops where no axis step of its "
             "final size improves: at the optimum of a max-min several contacts balance and the distance grows only along the "
             f"ridge where they stay balanced. The max-min ascent follows that ridge to a KKT point, {f(asc['distance']['distance'])} "
             f"at {vec(asc['center'])} ({len(asc['contacts'])} active contacts). ")
    o = glob["optimality"]
    if o["status"] == "certified":
        text += (f"Branch and bound over the centers in $Q_0 \\pm {radius:g}$ proves it the largest there: no cube centered in that "
                 f"range is larger than {f(o['upper_bound'])} (gap {f(o['gap'])}, {o['center_boxes']} boxes). ")
    else:
        text += (f"Branch and bound over the centers in $Q_0 \\pm {radius:g}$ ran out of its budget ({o['center_boxes']} boxes): the "
                 f"largest cube there lies between {f(glob['distance']['distance'])} and {f(o['upper_bound'])}. ")
    on_face = [i for i, (lo, hi) in enumerate(o["bounds"])
               if min(abs(glob["center"][i] - lo), abs(glob["center"][i] - hi)) <= 1e-9 * (hi - lo)]
    if on_face:
        text += ("Its center lies on the face " + ", ".join(f"$\\rho_{i + 1} = {glob['center'][i]:g}$" for i in on_face)
                 + " of that range: the ridge climbs on out of it, so the answer depends on the joint range allowed.")
    return text


def _boxes(results):
    rows = []
    for name, b in results["boxes"].items():
        if b is None:
            continue
        cube = results["examples"][name][results["examples"][name]["best"]]
        cube_volume = (2 * cube["half_width"]) ** 3
        rows.append((name[2:], vec(b["center"]), vec(b["half_widths"], 3), f(b["volume"], 1), f(cube_volume, 1),
                     f"{100 * (b['volume'] / cube_volume - 1):+.1f}\\%", f"{b['certificate']['status']} ({b['certificate']['subboxes']} boxes)"))
    if not rows:
        return []
    text = ("Beyond cubes: a box of shape $w$ ($w_1 w_2 w_3 = 1$) centered at $c$ is free up to the weighted Chebyshev distance "
            "$t(c, w) = \\min_{Q_s} \\max_i |Q_{s,i} - c_i| / w_i$, so its volume is $8 t^3$. The max-min ascent over the center and "
            "$(\\log w_1, \\log w_2)$, started at the best cube, climbs it until no step gains (a local result: no global claim); "
            "then the half-widths are $(t - s) w_i$ and the box is certified.")
    return [section("Maximal boxes"), para(text),
            table("Maximal boxes (unequal half-widths) from the best cubes, compared with the cubes.",
                  ["example", "center", "half-widths", "volume", "cube volume", "gain", "certificate"], rows, "llrrrrl")]


def _bound(x, digits=5):
    return "-" if x is None else f(x, digits)


def _tolerance(results):
    data = {n: t for n, t in results["tolerance"].items() if t is not None}
    if not data:
        return []
    text = ("The paper subtracts a security value $s$ from every cube without saying what it protects against. A built robot "
            "differs from its drawing: with every length ($a_{2x}, a_{3x}, a_{3y}, d_1, d_2, d_3$) made within $\\pm\\delta$, every "
            "robot of that box is a built robot, and $d_\\delta(c)$, the distance from $c$ to the singularity surface of any of them, "
            "is what a cube can use. The margin the tolerance needs is $s(\\delta) = d(c) - d_\\delta(c)$. Its bounds below are "
            "proved: $d_\\delta \\le$ the distance to a verified singular point of a built witness robot (the first-order worst corner of the box), "
            "$d_\\delta \\ge$ the largest cube certified free for every built robot at once (ball arithmetic over the whole "
            "tolerance box). The first-order prediction is the envelope theorem's: each contact's distance "
            "moves with the lengths by its KKT multipliers times $\\partial S/\\partial g$ (Eq.~(R8)), so "
            "over the box it drops by $\\sum_i |\\partial t/\\partial g_i|\\,\\delta$; the prediction is the largest drop of the "
            "nearest contacts, and its corner is the witness robot. "
            "A joint sensor error $\\varepsilon$ on every leg length adds to it: the measured joint vector is within $\\varepsilon$ "
            "(Chebyshev) of the true one, so the cube needs $s \\ge \\varepsilon$ for the sensors alone, and $s \\ge s(\\delta) + "
            "\\varepsilon$ for both.")
    rows = []
    for name, t in data.items():
        for r in t["curve"]:
            rows.append((name[2:], numeral(r["delta"]), f"[{_bound(r['d_delta'][0])}, {_bound(r['d_delta'][1])}]",
                         f"[{_bound(r['lower'])}, {_bound(r['upper'])}]", f(r["first_order"], 5), r["status"]))
    out = [section("Manufacturing tolerances: what the margin protects"), para(text),
           table("The margin $s(\\delta)$ at each example's best center: $d_\\delta$ and $s$ proved (lower, upper; - where not "
                 "proved), the first-order prediction.", ["example", "$\\delta$", "$d_\\delta$", "$s$ proved", "first order", "status"],
                 rows, "lrlllr"),
           figure("margin", "The margin a manufacturing tolerance needs: the proved bounds of $s(\\delta)$ (bars) against the "
                  "first-order prediction (dashed), at each example's best center.", results)]
    limits = [(name[2:], numeral(r["delta"]), f(r["d_delta"][0], 5),
               *(f"[{f(c - r['d_delta'][0], 4)}, {f(c + r['d_delta'][0], 4)}]" for c in t["center"]))
              for name, t in data.items() for r in t["curve"] if r["d_delta"][0] > 0]
    if limits:
        out.append(table("Robust joint limits, Eq. (9) without a margin: the cube $c \\pm h_\\delta$ at each example's best center, "
                         "$h_\\delta$ the proved lower bound of $d_\\delta$, is free of singularities for every robot built within "
                         "$\\pm\\delta$ (a joint sensor error $\\varepsilon$ still needs $h_\\delta - \\varepsilon$).",
                         ["example", "$\\delta$", "$h_\\delta$", "$\\rho_1$", "$\\rho_2$", "$\\rho_3$"], limits, "lrrlll"))
    for name, t in data.items():
        lo, hi = t["covered"]
        beyond = f", and not proved at $\\pm{numeral(hi, True)}$" if hi is not None else ""
        out.append(para(f"Example {name[2:]}: the cube of half-width $d - s = {f(t['half_width'])}$ (margin $s = {numeral(t['margin'], True)}$) "
                        f"is proved free for every robot built within $\\pm{numeral(lo, True)}$ on every length{beyond} "
                        "(bisection on $\\delta$, each step a certificate over the whole tolerance box)."))
    return out


def _landscape(results):
    shown = [n for n, v in results.get("landscape", {}).items() if v is not None]
    if not shown:
        return []
    out = [section("The landscape of the distance")]
    for name in shown:
        v = results["landscape"][name]
        out.append(para(f"Example {name[2:]}: the distance $d$ on the plane through the best cube's center spanned by the direction "
                        f"of the ascent ({vec(v['direction'], 3)}) and a perpendicular direction in the $(\\rho_1, \\rho_2)$ plane; "
                        f"the rectangle is the searched range $Q_0 \\pm {results['settings']['global_radius']:g}$ cut by the plane, "
                        f"the line the ascent's path, projected. The largest value sampled is {f(v['max'])}."))
        out.append(figure(f"landscape_{name}", f"Example {name[2:]}: $d$ on a plane through the ridge of the max-min (white: no assembly mode).", results))
    return out


def _optimum(results):
    o = results["optimum"]
    (lo, hi) = results["settings"]["joint_range"][0]
    opt = o["optimality"]
    text = (f"Over the whole joint range $[{lo:.4g}, {hi:.4g}]^3$ ($[0.2 L, 2.5 L]^3$, $L = {results['robot']['scale']:g}$ the robot's "
            "length scale; a designer's actuator strokes) the search for the largest cube is a branch and bound on the cube's "
            "center: the distance $d(c)$ to the singularity surface is 1-Lipschitz in the Chebyshev norm, so no center of a box "
            "of centers $c \\pm r$ holds a cube larger than $U(c) + r$, $U$ any proved upper bound of $d(c)$ (the distance to a "
            "singular point verified in ball arithmetic, or 0 where $c$ provably has no assembly mode). Where that falls short, "
            "the contacts of the box are followed over all of it (a parametric Krawczyk test each) and weighed so that their "
            "slopes cancel: a first-order bound, which sets aside the boxes along the flat ridges around the optimum. The lower "
            "bound is a certified cube at the best center found by the max-min ascent. ")
    if opt["status"] == "certified":
        text += (f"The largest cube is centered at {vec(o['center'])} with $d = {f(o['distance']['distance'])}$, and none is larger "
                 f"than {f(opt['upper_bound'])}: proved to within {f(opt['gap'])} ({opt['center_boxes']} boxes of centers).")
    else:
        text += (f"The budget ran out after {opt['center_boxes']} boxes: the largest cube has $d$ between {f(o['distance']['distance'])} "
                 f"(center {vec(o['center'])}) and {f(opt['upper_bound'])}.")
    rows = [(f"$\\rho_{i + 1}$", f(lo_i, 4), f(hi_i, 4)) for i, (lo_i, hi_i) in enumerate(o["joint_limits"])]
    return [section("The largest cube over the joint range"), para(text),
            table(f"Joint limits, paper Eq.~(9), of the largest cube (margin $s = {numeral(o['margin'], True)}$).", ["leg", "min", "max"], rows)]


def _workspace(results):
    out = [section("The workspace side")]
    text = ("The direct-kinematics image of each certified cube is resolved on a voxel grid over $(x, y, \\alpha)$ "
            f"({results['settings']['workspace_grid']}$^3$), its components labelled with $\\alpha$ periodic; volumes by Monte "
            "Carlo (with one standard error) and by the boundary mesh; inside each component, the largest axis-aligned "
            "box and $\\alpha$-cylinder found (a lower bound), checked by sampling. ")
    if results["paper_robot"]:
        refuted = [n[2:] for n, e in results["examples"].items() if e.get("published_cube", {}).get("status") == "refuted"]
        text += "The paper shows the images of its cubes (Figs.~6, 7, 9): two separate components, one per aspect, of irregular shape. "
        if refuted:
            text += (f"Its cube{'s' if len(refuted) > 1 else ''} of Example{'s' if len(refuted) > 1 else ''} {listed(refuted)} "
                     f"{'are' if len(refuted) > 1 else 'is'} refuted above, so the images are those of the certified cubes.")
    out.append(para(text))
    for name, w in results["workspace"].items():
        if w is None:
            continue
        n = name[2:]
        out.append(figure(f"workspace_{name}", f"Example {n}: images of the cube by the direct kinematics (black) and their projections onto the $(x, y)$ plane (gray).", results))
        if f"workspace_singularities_{name}" in results.get("figures", []):
            out.append(figure(f"workspace_singularities_{name}", "The components with the workspace singularities $\\det \\mathbf{A} = 0$ (coloured by $\\alpha$).", results))
        rows = [(i + 1, f"{c['aspect']:+d}", f"{f(c['volume'], 1)} $\\pm$ {f(c['volume_error'], 1)}", f(c["mesh_volume"], 1),
                 f(c["regular_box_volume"], 2), f"{100 * c['regular_box_verified']:.1f}\\%",
                 f(c["regular_disc"]["radius"] or 0.0, 3), f"{100 * c['regular_disc_verified']:.1f}\\%")
                for i, c in enumerate(w["components"])]
        out.append(table(f"Example {n}: components of the image of the cube centered at {vec(w['center'])} ({w['box_status']}); "
                         "volumes in length unit$^2$ rad; regular box and disc (radius) with the fraction of sampled poses "
                         "that map into the cube with the component's aspect.",
                         ["component", "aspect", "volume (MC)", "volume (mesh)", "regular box", "checked", "disc radius", "checked"], rows))
        rows = [(i + 1, f(md["x"], 4), f(md["y"], 4), f(md["alpha"], 5), f"{md['aspect']:+d}") for i, md in enumerate(w["modes_at_center"])]
        out.append(table(f"Example {n}: the assembly modes at the cube's center (one per component).", ["mode", "$x$", "$y$", "$\\alpha$ [rad]", "aspect"], rows))
    return out


def _motions(results):
    m = results["motion"]
    q = vec(m["rho"], 4)
    out = [section("Non-singular assembly-mode changes")]
    text = ("A cusp point of the singularity surface lets the robot change its assembly mode without a singularity: a joint "
            "path around it crosses both fold curves of the cusp, where two other modes merge, while the tracked configuration "
            "stays regular (Section I; McAree and Daniel 1999). Each motion below is certified by ball arithmetic: on every "
            "step, a Krawczyk test on the loop-closure equations over the step's joint segment proves that exactly one pose "
            "of a box closes the loop (no jump to another branch) and that $\\det \\mathbf{A} \\ne 0$ on the box. "
            f"The joint vector $q = {q}$ lies in the slice's region with the most assembly modes ({len(m['modes'])}). "
            "Modes of different aspects cannot be connected: $\\det \\mathbf{A}$ would vanish on the way, and the signs are the proof.")
    out.append(para(text))
    rows = [(i + 1, f(md["x"], 4), f(md["y"], 4), f(md["alpha"], 5), f"{md['aspect']:+d}") for i, md in enumerate(m["modes"])]
    out.append(table(f"The assembly modes at $q = {q}$ (numbered as \\texttt{{rprsym dk}} prints them).",
                     ["mode", "$x$", "$y$", "$\\alpha$ [rad]", "aspect"], rows))
    sc = m["showcase"]
    if sc is not None:
        out.append(para(f"Mode {sc['from']} to mode {sc['to']}: a closed joint path {escape_tex(sc['loop'])}; {sc['steps']} certified "
                        f"steps, the tracked configuration's closeness to singularity (smallest singular value of the "
                        f"dimensionless inverse Jacobian) at least {f(sc['min_closeness'], 3)} on the samples and "
                        f"$|\\det \\mathbf{{A}}| \\ge {f(sc['det_a_bound'], 4)}$ proved on every step. It starts at the pose "
                        f"{vec(sc['start_pose'], 4)} and ends at {vec(sc['end_pose'], 4)}, mode {sc['to']} of $q$."))
        out.append(figure("motion", f"The mode change {sc['from']} $\\to$ {sc['to']}: the joint path on the slice "
                          f"$\\rho_1 = {m['rho'][0]:g}$ (mode regions shaded, cusps circled), the robot at the start and the end, "
                          "and the closeness to singularity along the path.", results))
        out.append(figure("motion_surface", "The same joint path over the singularity surface near it.", results))
        out.append({"kind": "interactive", "name": "motion", "note": "The motion, animated (plotly, embedded): press play or drag the slider.",
                    "tex_note": "The HTML report animates this motion."})
    rows = [(f"{p['from']}, {p['to']}", f"{p['aspects'][0]:+d}, {p['aspects'][1]:+d}", p["status"],
             escape_tex(p["loop"]) if p["loop"] else ("different aspects" if p["status"] == "impossible" else "none found"))
            for p in m["pairs"]]
    levels = ", ".join(f"{v:g} L" for v in m["levels"] if v > 0)
    where = f"the slice and of slices $\\rho_1 \\pm$ {levels}" if levels else "the slice"
    out.append(table("Every pair of modes at $q$: connectable without a singularity (found, certified), impossible (different aspects) "
                     f"or not found by the search (loops around the nearest cusps of {where}).",
                     ["modes", "aspects", "status", "loop"], rows, "lllp{0.55\\linewidth}"))
    return out


def _proofs(results):
    rows = results["proofs"]
    verified = sum(r["verdict"] == "verified" for r in rows)
    text = (f"Every certified claim above has a proof file in \\texttt{{proofs/}} (format \\texttt{{rprsym-proof/1}}, "
            "\\texttt{docs/proof-format.md}): its claim and the evidence for it, numbers stored exactly. "
            "\\texttt{rprsym check FILE} verifies one with a checker whose trusted base is python-flint's ball arithmetic and the "
            "generated kernels; it shares no code with the searches that wrote the files. This run wrote "
            f"{plural(len(rows), 'proof')} and the checker verified {verified}.")
    table_rows = [(escape_tex(r["what"]), f"\\href{{{r['file']}}}{{{escape_tex(r['name'])}}}" if r["file"] else escape_tex(r["name"]),
                   escape_tex(r["kind"] or "-"), r["pieces"], r["verdict"]) for r in rows]
    return [section("Proofs"), para(text),
            table("The proof files of the report's claims, each checked by \\texttt{rprsym check} as \\texttt{reproduce} wrote it.",
                  ["claim", "file", "kind", "pieces", "verdict"], table_rows, "p{0.4\\linewidth}llrl")]


def _reproducibility(results):
    v = results["versions"]
    rows = [(escape_tex(k), escape_tex(val) if val else "not installed") for k, val in sorted(v.items())]
    s = results["settings"]
    text = (f"Settings: slice $\\rho_1 = {s['slice_rho1']:g}$; surface over $({s['surface_range'][0]:g}, {s['surface_range'][1]:g}]$; "
            f"margin $s = {numeral(s['margin'], True)}$; sampled surface spacing {numeral(s['paper_resolution'])}; global search over $Q_0 \\pm {s['global_radius']:g}$. "
            "Every computation runs with one BLAS thread per task and fixed seeds, so two runs give the same bytes "
            "(results.json, report.tex, report.pdf). Another machine's floats may differ in their last digits (its BLAS "
            f"kernels, its vector sin and cos): every number of this report is written to {SIGNIFICANT} significant "
            "digits, each bound rounded the way that keeps it proved, so that they do not show. Wall-clock times differ "
            "from run to run, so they are not in the PDF: they are in timings.json and in the HTML report.")
    return [section("Reproducibility"), para(text), {"kind": "timings"},
            table("Software used.", ["package", "version"], rows, "ll")]
