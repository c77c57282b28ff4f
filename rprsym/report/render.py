"""Templates -> report.tex and index.html, and the PDF compile."""

import os
import pathlib
import shutil
import subprocess
import tempfile

import jinja2
from markupsafe import Markup

from .. import kernels
from ..core import markup
from ..core.errors import LatexError

TEMPLATES = pathlib.Path(__file__).resolve().parent / "templates"
TEX_PACKAGES = "texlive-latex-base texlive-latex-recommended latexmk lmodern"
TEX_HINT = ("no TeX engine found (pdflatex with the Latin Modern fonts): report.pdf not built; on Debian/Ubuntu: "
            f"apt-get install -y --no-install-recommends {TEX_PACKAGES}")


def _environment(latex):
    if latex:
        env = jinja2.Environment(loader=jinja2.FileSystemLoader(TEMPLATES), block_start_string="((*", block_end_string="*))",
                                 variable_start_string="(((", variable_end_string=")))", comment_start_string="((=",
                                 comment_end_string="=))", trim_blocks=True, lstrip_blocks=True, autoescape=False,
                                 undefined=jinja2.StrictUndefined, keep_trailing_newline=True)
        env.filters["tex"] = markup.to_latex
        env.filters["literal"] = lambda text: markup.to_latex(markup.escape_tex(text))  # plain text, e.g. the PDF's title
    else:
        env = jinja2.Environment(loader=jinja2.FileSystemLoader(TEMPLATES), autoescape=True, trim_blocks=True, lstrip_blocks=True,
                                 undefined=jinja2.StrictUndefined, keep_trailing_newline=True)
        env.filters["html"] = lambda text: Markup(markup.to_html(text))
    env.filters["plain"] = markup.to_text
    return env


def latex(title, results, blocks):
    """The text of report.tex."""
    return _environment(True).get_template("report.tex.j2").render(title=title, results=results, blocks=blocks, fragments=kernels.latex_fragments())


def html(title, results, blocks, interactive, timings, has_pdf):
    """The text of index.html; `interactive`: {name: trusted HTML} (the plotly views, whose plotly.js is
    embedded once in the head, before any of them); `has_pdf`: link report.pdf."""
    plotly_js = ""
    if interactive:
        from plotly.offline import get_plotlyjs

        plotly_js = Markup(f'<script type="text/javascript">{get_plotlyjs()}</script>')
    return _environment(False).get_template("index.html.j2").render(
        title=title, results=results, blocks=blocks, fragments=kernels.latex_fragments(), interactive={k: Markup(v) for k, v in interactive.items()}, timings=timings,
        has_pdf=has_pdf, plotly_js=plotly_js)


def tex_engine():
    """The first line of `pdflatex --version`, or None when there is no TeX engine able to build the
    report (pdflatex, and lmodern.sty: without scalable fonts the PDF's text is bitmaps)."""
    exe = shutil.which("pdflatex")
    if exe is None or not _has_style("lmodern.sty"):
        return None
    out = subprocess.run([exe, "--version"], capture_output=True, text=True, check=False).stdout
    return out.splitlines()[0].strip() if out else None


def _has_style(name):
    kpsewhich = shutil.which("kpsewhich")
    found = subprocess.run([kpsewhich, name], capture_output=True, text=True, check=False).stdout if kpsewhich else ""
    return bool(found.strip())


def compile_pdf(directory):
    """latexmk (or pdflatex twice) on report.tex in `directory`, built in a temporary folder there
    and moved into place only when it succeeded (a failed compile leaves no report.pdf and no
    auxiliary files).  The PDF's bytes depend only on the .tex and the figures (no dates, no
    trailer ID; SOURCE_DATE_EPOCH honoured, 0 by default)."""
    directory = pathlib.Path(directory).resolve()  # latexmk runs in it: a relative -outdir would nest
    env = {**os.environ, "SOURCE_DATE_EPOCH": os.environ.get("SOURCE_DATE_EPOCH", "0"), "FORCE_SOURCE_DATE": "1"}
    with tempfile.TemporaryDirectory(prefix=".latex-", dir=directory) as build:
        flags = ["-interaction=nonstopmode", "-halt-on-error", f"-output-directory={build}"]
        if shutil.which("latexmk"):
            commands = [["latexmk", "-pdf", "-quiet", f"-outdir={build}", f"-pdflatex=pdflatex {' '.join(flags)} %O %S", "report.tex"]]
        else:
            commands = [["pdflatex", *flags, "report.tex"]] * 2
        for command in commands:
            done = subprocess.run(command, cwd=directory, env=env, capture_output=True, text=True, check=False)
            if done.returncode != 0:
                raise LatexError(f"pdflatex failed on {directory / 'report.tex'}: {_first_error(pathlib.Path(build) / 'report.log')}")
        os.replace(pathlib.Path(build) / "report.pdf", directory / "report.pdf")
    return directory / "report.pdf"


def _first_error(log):
    lines = log.read_text(errors="replace").splitlines() if log.exists() else []
    return next((line for line in lines if line.startswith("!")), "see report.log")
