"""`rprsym reproduce`: byte-for-byte reproducibility, the report's claims, the offline HTML, other robots.

One draft run on the paper's robot (`--draft`: every task, coarse settings, through the CLI) and one
on another robot (through the API); `pytest -m full` adds a second run of that robot (the CLI, one
process) whose bytes must agree with the first.
The full-detail run is the README's first command; its results.json is committed as
reports/results.json, and the README's headline numbers are checked against it here, its claims
re-verified independently; `pytest -m full` regenerates it and checks that it is what the code
writes.  pdflatex and Chromium are optional on a developer machine (the tests that need them
skip); CI sets RPRSYM_REQUIRE_TOOLS=1, which turns a missing tool into a failure.
"""

import json
import math
import os
import pathlib
import re
import shutil
import subprocess

import numpy as np
import pytest
from conftest import need
from headline import RECORDS, lookup

import rprsym
from rprsym import Manipulator, det_a, direct_kinematics, leg_lengths
from rprsym.cli.main import main
from rprsym.core import markup
from rprsym.distance.certificates import certify_box
from rprsym.model.paper import PAPER
from rprsym.report import compute, digits, render, reproduce

ROOT = pathlib.Path(__file__).resolve().parent.parent

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")


COMMITTED = ROOT / "reports" / "results.json"
WRITTEN = 10.0 ** (1 - digits.SIGNIFICANT)  # results.json's relative precision (rprsym.report.digits)


def singular_to_written_digits(m, pose):
    """det A at a pose written to 8 significant digits vanishes to what that rounding can move it:
    |det A| <= sum_i |d det A / d pose_i| x (pose_i's rounding), twice over."""
    pose = np.asarray(pose, dtype=float)
    slack = 0.0
    for i in range(3):
        step = np.zeros(3)
        step[i] = 1e-6 * max(abs(pose[i]), 1.0)
        slope = abs(det_a(m, pose + step) - det_a(m, pose - step)) / (2 * step[i])
        slack += slope * 0.5 * 10.0 ** (math.floor(math.log10(max(abs(pose[i]), 1e-300))) + 1 - digits.SIGNIFICANT)
    return abs(det_a(m, pose)) <= 2 * slack


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """A draft run of the paper's robot through the CLI, Example 1 only (its Q0 is the paper's, so the
    paper's cube and columns are there; one example keeps CI's time): (None, its folder, None)."""
    b = tmp_path_factory.mktemp("paper")
    assert main(["reproduce", "--draft", "--out", str(b), "--json", "--q0", *map(repr, PAPER["ex1.Q0"])]) == 0
    return None, b, None


@pytest.fixture(scope="module")
def committed():
    """The committed results.json of the full-detail run (`rprsym reproduce`)."""
    return json.loads(COMMITTED.read_text())


@pytest.mark.slow
def test_the_pdf_is_the_same_bytes_when_built_twice(runs, tmp_path):
    need("pdflatex", render.tex_engine())
    _, b, _ = runs
    copy = tmp_path / "copy"
    shutil.copytree(b, copy, ignore=shutil.ignore_patterns("report.pdf"))
    assert render.compile_pdf(copy).read_bytes() == (b / "report.pdf").read_bytes()


@pytest.mark.slow
def test_the_pdf_is_built_when_tex_is_present(runs):
    _, b, _ = runs
    need("pdflatex", render.tex_engine())
    assert (b / "report.pdf").read_bytes().startswith(b"%PDF")
    assert not list(b.glob("report.aux")), "latexmk's auxiliary files are removed"


@pytest.mark.slow
def test_the_pdf_has_scalable_fonts_and_searchable_text(runs):
    _, b, _ = runs
    need("pdflatex", render.tex_engine())
    need("pdffonts and pdftotext (poppler-utils)", shutil.which("pdffonts") and shutil.which("pdftotext"))
    fonts = subprocess.run(["pdffonts", str(b / "report.pdf")], capture_output=True, text=True, check=True).stdout
    rows = fonts.splitlines()[2:]
    assert rows and not [r for r in rows if "Type 3" in r], fonts  # bitmap fonts: unsearchable, blurry
    text = subprocess.run(["pdftotext", str(b / "report.pdf"), "-"], capture_output=True, text=True, check=True).stdout
    words = " ".join(text.split())
    # words with the fi/ff ligatures extract as letters, and the report's own sentences are found
    for needle in ("certified", "singularity-free", "Non-singular assembly-mode changes", "Reproducibility", "Krawczyk"):
        assert needle in words, needle


@pytest.mark.slow
def test_results_json_is_canonical_and_complete(runs):
    _, b, _ = runs
    text = (b / "results.json").read_text()
    data = json.loads(text)
    assert text == json.dumps(data, indent=1, sort_keys=True, allow_nan=False) + "\n"
    assert set(data) >= {"robot", "derivations", "slice", "surface", "examples", "workspace", "versions", "settings", "figures"}
    assert all(all(checks.values()) for checks in data["derivations"].values())
    assert data["paper_robot"] is True


def test_timings_name_the_time_of_every_figure_drawn(runs):
    # where the main process's time goes (the report's critical path is stated from timings.json)
    _, b, _ = runs
    timings, results = json.loads((b / "timings.json").read_text()), json.loads((b / "results.json").read_text())
    assert sorted(timings["figure times"]) == results["figures"] and all(t > 0 for t in timings["figure times"].values())


def test_the_critical_path_is_a_chain_of_tasks_that_wait_for_one_another(runs):
    """The index, then a task needing nothing else or an example's slowest cube search and its slowest
    follow-up; its seconds are its tasks' sum, no task is longer, and the run cannot be shorter."""
    _, b, _ = runs
    timings = json.loads((b / "timings.json").read_text())
    tasks, path = dict(timings["tasks"]), timings["critical path"]
    cpu = {**timings["task cpu"], "index": tasks["index"]}  # the index: its wall seconds (it runs on every core)
    assert path["tasks"][0] == "index" and sorted(cpu) == sorted(tasks)
    assert path["seconds"] == pytest.approx(sum(cpu[name] for name in path["tasks"]))
    assert path["seconds"] >= cpu["index"] + max(v for name, v in cpu.items() if name != "index")
    assert path["seconds"] <= timings["compute"] and timings["task cpu seconds"] == pytest.approx(sum(timings["task cpu"].values()))
    assert all(0 < cpu[name] <= 1.01 * tasks[name] + 0.01 for name in tasks)  # one thread: CPU seconds never exceed wall ones
    if len(path["tasks"]) == 3:  # a cube search, then a task started at its cube, of the same example
        cube, after = (name.split() for name in path["tasks"][1:])
        assert cube[0] == "example" and cube[2] in ("hooke_jeeves_exact", "ascent", "global") and after[1] == cube[1]


@pytest.mark.slow
def test_the_report_numbers_come_from_results_json(runs):
    """The example tables print the exact distances of results.json, to 6 decimals."""
    _, b, _ = runs
    data = json.loads((b / "results.json").read_text())
    tex = (b / "report.tex").read_text()
    for e in data["examples"].values():
        for value in (e["exact_at_q0"]["distance"], e["global"]["distance"]["distance"], e["exact_at_published_center"]["distance"]):
            assert f"{value:.6f}" in tex


PROVED = {"certified", "refuted", "complete", "found", "impossible"}


def proved_claims(data, path=""):
    """Paths of every proved claim in results.json, one per proof file: each proved status (the
    showcase repeats one of the pairs); a certified row of a margin curve proves two bounds of d_delta
    (a robust free box and the witness robot's distance), and a covered tolerance > 0 one more box."""
    if isinstance(data, dict):
        own = [path] if data.get("status") in PROVED and "showcase" not in path else []
        if "/curve/" in path and own:
            own.append(path + " (upper)")
        if path.startswith("/tolerance/") and path.count("/") == 2 and data.get("covered", [0])[0] > 0:
            own.append(path + "/covered")
        return own + [p for k, v in data.items() for p in proved_claims(v, f"{path}/{k}")]
    if isinstance(data, list):
        return [p for i, v in enumerate(data) for p in proved_claims(v, f"{path}/{i}")]
    return []


@pytest.mark.slow
def test_every_proved_claim_has_a_proof_file_the_checker_verifies(runs):
    _, b, _ = runs
    data = json.loads((b / "results.json").read_text())
    rows = data["proofs"]
    assert len(rows) == len(proved_claims(data)) and all(r["verdict"] == "verified" for r in rows)
    sizes = json.loads((b / "timings.json").read_text())["proof bytes"]  # sizes vary with the machine: not in results.json
    assert sorted(sizes) == sorted(r["file"] for r in rows)
    for r in rows:
        assert (b / r["file"]).stat().st_size == sizes[r["file"]] and "claim" not in r and "bytes" not in r
    kinds = {r["kind"] for r in rows}
    assert kinds >= {"distance", "free box", "largest cube", "singular point in box", "slice complete", "aspects", "motion",
                     "robust free box"}, kinds
    largest = next(r for r in rows if r["kind"] == "largest cube")
    assert rprsym.check(b / largest["file"]).status == "verified"  # again, outside reproduce
    html = (b / "index.html").read_text()
    assert f'<a href="{largest["file"]}">' in html
    assert "\t" not in (b / "report.tex").read_text()  # a Python escape slipped into the markup


def test_the_tolerance_section_states_the_proved_margins_of_the_committed_results(committed):
    """The full run's margin curve: each proved s(delta) interval holds the witness's drop, the
    first-order prediction is stated beside it, and the report's text carries the covered tolerance."""
    from rprsym.report import document

    for name, t in committed["tolerance"].items():
        for r in t["curve"]:
            assert r["lower"] is not None and r["lower"] >= 0 and r["first_order"] > 0
            assert r["upper"] is None or r["lower"] <= r["upper"]
        lo, hi = t["covered"]
        assert 0 < lo and (hi is None or lo < hi)
    blocks = document.blocks(committed)
    text = " ".join(b.get("text", "") for b in blocks if b["kind"] == "para")
    assert "is proved free for every robot built within" in text and "s \\ge \\varepsilon" in text
    limits = next(b for b in blocks if b["kind"] == "table" and b["caption"].startswith("Robust joint limits"))
    t = committed["tolerance"]["ex1"]
    h = t["curve"][0]["d_delta"][0]
    assert limits["rows"][0][3] == f"[{t['center'][0] - h:.4f}, {t['center'][0] + h:.4f}]"


def test_the_committed_results_prove_every_claim(committed):
    rows = committed["proofs"]
    assert len(rows) == len(proved_claims(committed)) and all(r["verdict"] == "verified" for r in rows)


def test_the_readme_headline_numbers_are_those_of_the_committed_results(committed):
    assert committed["settings"]["detail"] == "full" and committed["paper_robot"] is True
    for name, (value, tolerance, path) in RECORDS.items():
        np.testing.assert_allclose(lookup(committed, path), value, rtol=0, atol=tolerance, err_msg=name)


@pytest.mark.slow
def test_the_committed_cubes_are_certified_again_and_their_witnesses_singular(committed):
    """Independent of the run that wrote them: every best cube and the whole range's optimum of
    the committed results is certified again by the certifier, and every distance's witness is a
    singular point (IK reproduces it, det A vanishes there relative to a nearby pose)."""
    m = Manipulator.paper()
    cubes = [e[e["best"]] for e in committed["examples"].values()] + [committed["optimum"]]
    for cube in cubes:
        assert certify_box(m, cube["center"], [cube["half_width"]] * 3).status == "certified"
        lower, upper, d = (cube["distance"][k] for k in ("lower", "upper", "distance"))
        assert lower <= d <= upper and cube["half_width"] <= lower
        pose = np.array(cube["distance"]["pose"])
        np.testing.assert_allclose(leg_lengths(m, pose), cube["distance"]["witness"], rtol=WRITTEN)
        assert singular_to_written_digits(m, pose)


@pytest.mark.full
def test_the_committed_results_are_what_reproduce_writes(tmp_path, committed):
    """The full-detail run (minutes): results.json as committed, but for the library versions, with or
    without numba: reproduce takes SLSQP's contacts unless RPRSYM_CONTACTS says otherwise (Newton's same
    contacts agree to ~1e-13 L, and with them the largest cube's gap differs in its 8th digit)."""
    assert not os.environ.get("RPRSYM_CONTACTS")
    reproduce(out=tmp_path, progress=False, pdf=False)
    assert "RPRSYM_CONTACTS" not in os.environ  # restored
    fresh = json.loads((tmp_path / "results.json").read_text())
    assert {k: v for k, v in fresh.items() if k != "versions"} == {k: v for k, v in committed.items() if k != "versions"}


@pytest.mark.slow
def test_the_reported_refutations_are_real_singular_points(runs):
    """Independent of the certifier: each witness of a refuted paper cube lies inside that cube,
    its pose reproduces the witness by IK, and det(A) vanishes there (relative to a nearby pose)."""
    m = Manipulator.paper()
    data = json.loads((runs[1] / "results.json").read_text())
    for name, e in data["examples"].items():
        cube = e["published_cube"]
        assert cube["status"] == "refuted"
        center, half = np.array(PAPER[f"{name}.center_optimized"]), PAPER[f"{name}.dmin_after_margin"]
        w = np.array(cube["witness"])
        assert np.all(np.abs(w - center) <= half)
        pose = np.array(cube["witness_pose"])
        np.testing.assert_allclose(leg_lengths(m, pose), w, rtol=WRITTEN)
        assert singular_to_written_digits(m, pose)


@pytest.mark.slow
def test_the_reported_cubes_are_certified_and_beat_the_sampled_values(runs):
    data = json.loads((runs[1] / "results.json").read_text())
    for name, e in data["examples"].items():
        best = e[e["best"]]
        assert best["certificate"]["status"] == "certified"
        assert math.isclose(best["half_width"], best["distance"]["distance"] - best["margin"], rel_tol=WRITTEN)
        # the sampled distance is an upper bound of the exact one at the same center
        assert e["sampled_at_q0"]["distance"] >= e["exact_at_q0"]["distance"] - 1e-9
        assert e["hooke_jeeves_sampled"]["value"] >= e["hooke_jeeves_sampled"]["exact"]["distance"] - 1e-9
        # the maximal box starts from the cube and only accepts improvements
        box = data["boxes"][name]
        assert box["certificate"]["status"] == "certified" and box["optimality"]["status"] == "local"
        assert box["volume"] >= (2 * best["half_width"]) ** 3 * (1 - WRITTEN)
        assert math.isclose(np.prod(box["weights"]), 1.0, rel_tol=WRITTEN)
        modes = direct_kinematics(Manipulator.paper(), best["center"])
        assert len(modes) == best["certificate"]["modes"] == len(data["workspace"][name]["components"])
        # the ascent beats Hooke-Jeeves, and the certified search proves the best cube the largest in its range
        assert e["ascent"]["distance"]["distance"] >= e["hooke_jeeves_exact"]["distance"]["distance"]
        opt = e["global"]["optimality"]
        assert opt["status"] == "certified" and opt["gap"] <= data["settings"]["tolerance"] * (1 + 1e-9)
        for step in ("hooke_jeeves_exact", "ascent"):
            assert e[step]["distance"]["distance"] <= opt["upper_bound"]
    whole = data["optimum"]
    assert whole["optimality"]["status"] == "certified" and whole["certificate"]["status"] == "certified"
    lo, hi = np.array(data["settings"]["joint_range"]).T
    for e in data["examples"].values():  # a cube centered in the whole range is no larger than its proved bound
        center = np.array(e["global"]["center"])
        if np.all((center >= lo) & (center <= hi)):
            assert e["global"]["distance"]["distance"] <= whole["optimality"]["upper_bound"]


@pytest.mark.slow
def test_html_is_offline(runs):
    """No element refers outside the output directory (links inside the embedded plotly bundle,
    e.g. map attributions, are never fetched: the Chromium test checks requests), math as MathML."""
    _, b, _ = runs
    page = (b / "index.html").read_text()
    markup_only = re.sub(r"<script\b.*?</script>", "", page, flags=re.S)
    refs = re.findall(r"""(?:src|href)\s*=\s*["']([^"']+)""", markup_only)
    external = [r for r in refs if re.match(r"[a-z]+:", r) and not r.startswith(("data:", "#"))]
    assert not external
    assert page.count("<math") > 50 and "surface3d" in page and "Plotly.newPlot" in page


@pytest.mark.slow
def test_html_in_headless_chromium_makes_no_request_and_logs_no_error(runs):
    """Chromium loads index.html from disk; every request must stay in the report's directory."""
    need("chromium", CHROMIUM)
    try:
        import playwright.sync_api as playwright
    except ImportError:
        playwright = None
    need("playwright (pip install 'rprsym[test]')", playwright)
    _, b, _ = runs
    base = b.resolve().as_uri()
    requests, errors = [], []
    flags = ["--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run", "--disable-background-networking",
             "--disable-component-update", "--disable-sync"]
    with playwright.sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, args=flags)
        page = browser.new_page()
        page.on("request", lambda r: requests.append(r.url))
        page.on("console", lambda msg: errors.append(msg.text) if msg.type == "error" else None)
        page.on("pageerror", lambda exc: errors.append(str(exc)))
        page.goto((b / "index.html").resolve().as_uri(), wait_until="load")
        page.wait_for_selector("#surface3d canvas", timeout=30_000)
        page.wait_for_selector("#slices .main-svg", timeout=30_000)
        page.wait_for_timeout(1000)
        mathml = page.locator("math").count()
        explorer = page.evaluate("""() => { const d = document.getElementById('slices');
            const steps = d.layout.sliders[0].steps;
            return {steps: steps.length, shown: steps.map(s => s.args[0].visible.filter(v => v).length),
                    fills: d.data.filter(t => t.fill === 'toself').length, title: d.layout.title.text}; }""")
        page.evaluate("""() => { const s = document.getElementById('slices').layout.sliders[0];
            const step = s.steps[(s.active + 1) % s.steps.length]; return Plotly.update('slices', step.args[0], step.args[1]); }""")
        moved = page.evaluate("() => document.getElementById('slices').layout.title.text")
        browser.close()
    assert not errors
    assert explorer["steps"] == compute.DRAFT.explorer_slices and min(explorer["shown"]) >= 2 and explorer["fills"] >= explorer["steps"]
    assert explorer["title"].startswith("ρ₁ = ") and moved != explorer["title"]
    assert requests and all(u.startswith(base + "/") for u in requests), [u for u in requests if not u.startswith(base)]
    assert mathml > 50


@pytest.mark.parametrize("argv, needle", [
    (["--q0", "1", "2"], "3 numbers per center"),
    (["--q0", "1", "1", "60"], "no assembly mode"),  # rho3 > rho1 + |A1A3| + d3: unreachable
    (["--q0", "-1", "20", "20"], "center"),
    (["--out", "/proc/rprsym-report"], "cannot write report folder /proc/rprsym-report"),
])
def test_bad_reproduce_input_is_one_line_and_exit_2(capsys, argv, needle):
    code = main(["reproduce", *argv])
    err = capsys.readouterr().err
    assert code == 2 and needle in err and err.count("\n") == 1


def test_markup_to_latex_breaks_long_formulas_and_html_escapes_text():
    long = "\\begin{equation}\\label{eq:x}\n" + " + ".join([r"\sin{\left(\alpha \right)}"] * 20) + "\n\\end{equation}\n"
    tex = markup.to_latex(long)
    assert "\\left(" not in tex and "flushleft" in tex
    short = "\\begin{equation}\\label{eq:y}\nx = 0\n\\end{equation}\n"
    assert markup.to_latex(short) == short
    html = markup.to_html("a <b> \\& $x_1 < 2$ \\emph{c}~d")
    assert "&lt;b&gt;" in html and "<em>c</em>" in html and "<math" in html and "\u00a0d" in html and "&amp;" in html
    assert markup.to_latex(markup.escape_tex("a_b #1 50%")) == r"a\_b \#1 50\%"
    assert markup.to_html("\\quad x") == "\u2003x"


def test_displays_carry_the_papers_numbers_and_the_reports_own_are_R_numbered():
    from rprsym import kernels

    text = "".join(kernels.latex_fragments().values())
    tags = dict(re.findall(r"\\label\{eq:([^}]*)\}\\tag\{([^}]*)\}", text))
    assert (tags["eq4"], tags["F1"], tags["F3"], tags["axis2"]) == ("4", "1a", "1c", "3b")  # the paper's Eqs. (1), (3), (4)
    own = {k: v for k, v in tags.items() if k not in ("eq4", "F1", "F2", "F3", "axis1", "axis2", "axis3")}
    assert own and all(v.startswith("R") for v in own.values())
    assert text.count("\\begin{equation}") == len(tags)  # every display has a number
    # a long display, set as breakable text, keeps its number in LaTeX and HTML
    long = "\\begin{equation}\\label{eq:x}\\tag{R9}\n" + " + ".join(["a_{1} b_{2}"] * 40) + "\n\\end{equation}\n"
    assert "(R9)" in markup.to_latex(long) and "flushleft" in markup.to_latex(long)
    assert '<span class="tag">(R9)</span>' in markup.to_html(long)


def test_numbers_and_plurals_in_the_text():
    assert markup.number(1e-05) == "$1 \\times 10^{-5}$" and markup.number(0.25) == "0.25"
    assert markup.scientific(1.5e-15) == "1.5 \\times 10^{-15}" and markup.scientific(0.0) == "0"
    assert (markup.plural(1, "cusp"), markup.plural(6, "cusp"), markup.plural(2, "branch", "branches")) == ("1 cusp", "6 cusps", "2 branches")
    assert markup.listed([1]) == "1" and markup.listed([1, 2, 3]) == "1, 2 and 3"
    assert markup.to_text("$1.5 \\times 10^{-15}$") == "1.5 x 10^-15"


def test_the_pdf_compiles_in_a_relative_folder(tmp_path, monkeypatch):
    # `rprsym reproduce` writes to the relative reports/ by default: the build folder must not nest in it
    need("pdflatex", render.tex_engine())
    monkeypatch.chdir(tmp_path)
    (tmp_path / "reports").mkdir()
    (tmp_path / "reports" / "report.tex").write_text("\\documentclass{article}\\begin{document}certified\\end{document}\n")
    pdf = render.compile_pdf("reports")
    assert pdf.read_bytes().startswith(b"%PDF") and sorted(p.name for p in (tmp_path / "reports").iterdir()) == ["report.pdf", "report.tex"]


def test_the_critical_path_follows_the_tasks_dependencies():
    """An example's follow-up waits for its slowest cube search, not for another example's, and a
    task that waits for nothing can be the whole path after the index."""
    from rprsym.report import compute

    p = compute.plan(Manipulator.paper())
    seconds = {("index",): 1.0, ("optimum",): 10.0, ("example", "ex1", "global"): 5.0, ("example", "ex1", "ascent"): 2.0,
               ("tolerance", "ex1"): 7.0, ("workspace", "ex1"): 1.0, ("example", "ex2", "global"): 6.0, ("box", "ex2"): 0.5,
               ("example", "ex1", "exact_at_q0"): 3.0}
    assert compute.critical_path(p, seconds) == ([("index",), ("example", "ex1", "global"), ("tolerance", "ex1")], 13.0)
    seconds[("optimum",)] = 12.5
    assert compute.critical_path(p, seconds) == ([("index",), ("optimum",)], 13.5)


PAPER_ONLY = {"paper", "exact_at_published_center", "published_cube"}  # sections a robot other than the paper's has not


def _computed(results):
    """results.json without its inputs and the sections that only the paper's robot has."""
    out = {k: v for k, v in results.items() if k not in ("robot", "paper_robot", "settings", "versions", "proofs")}
    out["examples"] = {n: {k: v for k, v in e.items() if k not in PAPER_ONLY} for n, e in out["examples"].items()}
    for t in out["tolerance"].values():
        for row in (t or {}).get("curve", []):
            row.get("witness_robot", {}).pop("name", None)
    return out


@pytest.mark.full
def test_an_ulp_of_geometry_and_another_blas_thread_count_write_the_same_results(runs, tmp_path, monkeypatch):
    """Another machine's last bits, simulated: every length of the geometry one ulp up and two BLAS
    threads.  At stop 38, one ulp changed 1218 numbers of the draft run's results.json (and its
    regular box); written at the digits they carry, none moves (rprsym.report.digits)."""
    m = Manipulator.paper()
    lengths = {k: math.nextafter(getattr(m, k), math.inf) if getattr(m, k) else 0.0 for k in ("a2x", "a3x", "a3y", "d1", "d2", "d3")}
    geometry = tmp_path / "ulp.toml"
    geometry.write_text("[manipulator]\n" + "".join(f"{k} = {v!r}\n" for k, v in lengths.items()))
    monkeypatch.setenv("OPENBLAS_NUM_THREADS", "2")
    out = tmp_path / "ulp"
    assert main(["reproduce", "--draft", "--no-pdf", "--out", str(out), "--geometry", str(geometry), "--q0", *map(repr, PAPER["ex1.Q0"])]) == 0
    fresh, paper = (json.loads((b / "results.json").read_text()) for b in (out, runs[1]))
    assert fresh["robot"]["d1"] == lengths["d1"] != paper["robot"]["d1"]
    assert _computed(fresh) == _computed(paper)
