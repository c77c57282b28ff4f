"""The documentation site: it builds with warnings as errors, and what it shows runs.

The build executes every gallery example (sphinx-gallery) and documents every public name; the
docstrings' examples are run as doctests; the Python blocks of the guide's pages are executed.
"""

import doctest
import importlib
import pathlib
import re
import subprocess
import sys

import pytest

import rprsym
from conftest import ROOT

DOCS = ROOT / "docs"
PAGES = [DOCS / "start.md", DOCS / "methods.md", *sorted((DOCS / "howto").glob("*.md"))]
GALLERY = sorted((DOCS / "gallery").glob("plot_*.py"))


def python_blocks(page):
    return re.findall(r"```python\n(.*?)```", page.read_text(), flags=re.S)


def public_modules():
    """Every module of the package except the CLI and the report (their docs are the CLI page)."""
    for path in sorted((ROOT / "rprsym").rglob("*.py")):
        name = ".".join(path.relative_to(ROOT).with_suffix("").parts)
        if name.endswith("__main__") or ".cli" in name or ".report" in name:
            continue
        yield name.removesuffix(".__init__")


def test_every_public_name_is_in_the_api_reference():
    listed = set(re.findall(r"^   (\S+)$", (DOCS / "api.rst").read_text(), flags=re.M))
    assert set(rprsym.__all__) - listed == set()


def test_every_page_is_in_a_table_of_contents():
    """Sphinx warns on an orphan page; this names the file before a two-minute build does."""
    text = "\n".join(p.read_text() for p in [DOCS / "index.md", DOCS / "howto" / "index.md"])
    for page in [*DOCS.glob("*.md"), *DOCS.glob("*.rst"), *(DOCS / "howto").glob("*.md")]:
        if page.stem not in ("index", "sg_execution_times"):  # the gallery writes the latter, an orphan
            assert re.search(rf"(^|/){re.escape(page.stem)}\s*$", text, flags=re.M), page


@pytest.mark.parametrize("module", list(public_modules()))
def test_docstring_examples(module):
    """Each Examples section runs and prints what it shows (doctest, NumPy's print options fixed)."""
    finder, runner = doctest.DocTestFinder(), doctest.DocTestRunner(optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    for test in finder.find(importlib.import_module(module)):
        runner.run(test)
    assert runner.failures == 0, f"{runner.failures} failing docstring examples in {module}"


@pytest.mark.slow
@pytest.mark.parametrize("page", PAGES, ids=lambda p: p.name)
def test_the_guides_python_blocks_run(page, capsys):
    blocks = python_blocks(page)
    namespace = {}
    for index, block in enumerate(blocks):  # a page's blocks share a namespace, as a reader's session does
        exec(compile(block, f"{page.name} python block {index + 1}", "exec"), namespace)
    assert "Traceback" not in capsys.readouterr().err


@pytest.mark.slow
def test_the_site_builds_with_warnings_as_errors(tmp_path):
    out = tmp_path / "html"
    build = subprocess.run([sys.executable, "-m", "sphinx", "-W", "--keep-going", "-q", "-b", "html", "-d",
                            str(tmp_path / "doctrees"), str(DOCS), str(out)], capture_output=True, text=True, timeout=900)
    assert build.returncode == 0, build.stderr[-4000:]
    for page in ["index", "start", "concepts", "glossary", "api", "cli", "formats", "proof-format",
                 "generated/derivations", "generated/performance", "changelog", "paper", "methods", "architecture",
                 *(f"howto/{p.stem}" for p in PAGES[2:])]:
        assert (out / f"{page}.html").is_file(), page
    for example in GALLERY:  # each example ran and drew its figure (or its animation)
        html = (out / "auto_examples" / f"{example.stem}.html").read_text()
        assert re.search(r'<img [^>]*src="[^"]*sphx_glr_' + example.stem, html) or "<video" in html or "animation" in html, example
    for name in rprsym.__all__:
        assert list((out / "api" / "generated").glob(f"rprsym.{name}.html")), name
    cli = (out / "cli.html").read_text()
    assert all(command in cli for command in ("dk", "slice", "box", "mode-change", "check", "reproduce"))
