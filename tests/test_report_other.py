"""`rprsym reproduce` for a robot that is not the paper's: the paper left out, any printable name in
the PDF, a missing TeX said in one line, and (`pytest -m full`) a second run, through the CLI on one
process, byte-identical to the first.  One draft run (`--draft`, one example), in its own test file so
that it runs beside the paper's report tests on another worker.  All of it is in the `full` tier
(`pytest -m full`): CI's ten minutes hold one draft report, the paper's."""

import html
import json
import shutil
import subprocess

import pytest
from conftest import need

pytestmark = pytest.mark.full

BYTE_IDENTICAL = ["results.json", "report.tex", "surface.ply"]

from rprsym import Manipulator
from rprsym.cli.main import main
from rprsym.cubes.examples import length_ratio
from rprsym.model.paper import PAPER
from rprsym.report import render, reproduce

# Every TeX special, a dollar pair, and characters pdflatex cannot set (Greek, CJK) beside ones it can.
NAME = "test_robot #1 {a}% \\ $x$ ~^& \u03a9\u540d \u201cq\u201d \u00e9"


def other_manipulator():
    return Manipulator(a2x=14.0, a3x=1.0, a3y=11.0, d1=15.5, d2=15.0, d3=19.0, name=NAME)


def other_q0(m):
    return [length_ratio(m) * v for v in PAPER["ex1.Q0"]]  # Example 1's Q0 scaled: one example keeps the draft short


@pytest.fixture(scope="module")
def other_robot(tmp_path_factory):
    """Another robot (not the paper's), with TeX hidden (the paper columns and the PDF are left out),
    one example, a draft through the API: (m, its folder, the outcome)."""
    m = other_manipulator()
    out = tmp_path_factory.mktemp("other")
    mp = pytest.MonkeyPatch()
    mp.setattr(render, "tex_engine", lambda: None)
    try:
        outcome = reproduce(m, out, q0s=[other_q0(m)], progress=False, draft=True)
    finally:
        mp.undo()
    return m, out, outcome


def test_other_robot_report_leaves_out_the_paper(other_robot):
    m, out, _ = other_robot
    data = json.loads((out / "results.json").read_text())
    tex = (out / "report.tex").read_text()
    assert data["paper_robot"] is False and data["robot"]["d1"] == m.d1
    assert all("paper" not in e and "published_cube" not in e for e in data["examples"].values())
    assert "paper, at" not in tex and "Fig.~3 equivalent" not in tex
    assert r"test\_robot \#1" in tex  # the name is escaped for LaTeX
    page = (out / "index.html").read_text()
    assert "paper, at" not in page and "Fig.\u00a03 equivalent" not in page and html.escape(NAME, quote=False) in page


def test_any_printable_name_compiles_and_titles_the_pdf(other_robot):
    _, out, _ = other_robot
    need("pdflatex", render.tex_engine())
    pdf = render.compile_pdf(out)
    info = subprocess.run(["pdfinfo", str(pdf)], capture_output=True, text=True).stdout if shutil.which("pdfinfo") else ""
    # pdflatex cannot set Omega or CJK in T1: they are printed as their code points, the rest literally
    assert not info or '"test_robot #1 {a}% \\ $x$ ~^& [U+03A9][U+540D] \u201cq\u201d \u00e9"' in info
    pdf.unlink()


def test_other_robot_without_tex_says_how_to_get_it(other_robot):
    _, out, outcome = other_robot
    assert outcome.pdf is None and "apt-get install" in outcome.pdf_message
    assert (out / "report.tex").exists() and (out / "index.html").exists() and not (out / "report.pdf").exists()


def test_two_runs_give_the_same_bytes(other_robot, tmp_path):
    """The API on the default pool (the fixture) and the CLI with a geometry file on one process: the
    same files, byte for byte (a second run: in the `full` tier, for CI's time)."""
    m, a, _ = other_robot
    toml = tmp_path / "other.toml"
    toml.write_text("[manipulator]\n" + f"name = {json.dumps(NAME)}\n"
                    + "".join(f"{k} = {getattr(m, k)!r}\n" for k in ("a2x", "a3x", "a3y", "d1", "d2", "d3")))
    b = tmp_path / "cli"
    mp = pytest.MonkeyPatch()
    mp.setattr(render, "tex_engine", lambda: None)
    mp.setenv("RPRSYM_THREADS", "1")  # the pool of one process
    try:
        assert main(["reproduce", "--draft", "--geometry", str(toml), "--out", str(b), "--json", "--q0", *map(repr, other_q0(m))]) == 0
    finally:
        mp.undo()
    names = BYTE_IDENTICAL + sorted(str(p.relative_to(a)) for p in (a / "figures").iterdir())
    different = [n for n in names if (a / n).read_bytes() != (b / n).read_bytes()]
    assert not different
    assert len(names) >= 15
