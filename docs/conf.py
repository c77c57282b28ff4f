"""Sphinx configuration of rprsym's documentation site.

Build: ``python -m sphinx -W -b html docs docs/_build/html`` (the ``docs`` extra); the tests build it
with warnings as errors (tests/test_docs.py).  Two pages are written at build time from what the
package holds, so they cannot drift from it: the derivations' equations (printed by the SymPy scripts'
``sympy.latex``, ``rprsym.kernels.latex_fragments``) and the performance page (from the committed
``benchmarks/results.json`` written by ``python benchmarks/run.py --json``).
"""

import pathlib
import sys

DOCS = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(DOCS))

import generate  # noqa: E402  (docs/generate.py: the two generated pages)

import rprsym  # noqa: E402

project = "rprsym"
author = "the rprsym developers"
copyright = "2026, the rprsym developers"
release = rprsym.__version__
version = release

extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.mathjax",
    "sphinx.ext.intersphinx",
    "numpydoc",
    "myst_parser",
    "sphinx_gallery.gen_gallery",
    "sphinxarg.ext",
]

source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
exclude_patterns = ["_build", "examples", "gallery", "**/README.md"]
myst_enable_extensions = ["dollarmath", "amsmath", "colon_fence", "deflist"]
myst_heading_anchors = 3
suppress_warnings = ["myst.header", "config.cache"]  # the gallery's scraper is a function: no pickled env cache

autosummary_generate = True
autodoc_default_options = {"members": False}
autodoc_typehints = "none"
numpydoc_show_class_members = False
numpydoc_class_members_toctree = False
numpydoc_xref_param_type = False

def figure_scraper(block, block_vars, gallery_conf):
    """Save the matplotlib Figures an example holds (rprsym.plotting makes them without pyplot).

    sphinx-gallery's own scraper finds only pyplot's figures; rprsym's figure functions return a
    ``matplotlib.figure.Figure`` with no pyplot manager (so a server never opens a window), found here
    among the example's globals.  Each figure is shown once, after the block that made it.
    """
    from matplotlib.figure import Figure
    from sphinx_gallery.scrapers import figure_rst

    paths = []
    for value in list(block_vars["example_globals"].values()):
        if isinstance(value, Figure) and value.canvas.manager is None and not getattr(value, "rprsym_shown", False):
            path = next(block_vars["image_path_iterator"])
            value.savefig(path, dpi=110)
            value.rprsym_shown = True
            paths.append(path)
    return figure_rst(paths, gallery_conf["src_dir"])


sphinx_gallery_conf = {
    "image_scrapers": ("matplotlib", figure_scraper),
    "examples_dirs": "gallery",
    "gallery_dirs": "auto_examples",
    "filename_pattern": r"/plot_",
    "abort_on_example_error": True,
    "download_all_examples": False,
    "remove_config_comments": True,
    "within_subsection_order": "FileNameSortKey",
    "matplotlib_animations": (True, "jshtml"),  # frames in the page: no ffmpeg needed
    "reset_modules_order": "both",
}

html_theme = "pydata_sphinx_theme"
html_title = f"rprsym {release}"
html_theme_options = {
    "navigation_with_keys": False,
    "show_toc_level": 2,
    "header_links_before_dropdown": 5,
    "secondary_sidebar_items": ["page-toc"],
}
html_show_sourcelink = False
html_last_updated_fmt = None

intersphinx_mapping = {}


def literal_bars(app, what, name, obj, options, lines):
    """Render a docstring's ``|x|`` (an absolute value or a norm, written for ``help()``) as written.

    reST reads ``|x|`` as a substitution; outside inline literals every bar is escaped, except on the
    lines of a grid table.
    """
    for i, line in enumerate(lines):
        if line.lstrip().startswith(("|", "+-", "+=")):
            continue
        parts = line.split("``")
        lines[i] = "``".join(part if k % 2 else part.replace("|", "\\|") for k, part in enumerate(parts))


def setup(app):
    app.connect("builder-inited", lambda app: generate.write_pages(DOCS / "generated"))
    app.connect("autodoc-process-docstring", literal_bars, priority=400)
