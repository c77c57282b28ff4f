"""The documentation's generated pages: the derivations' equations and the performance figures.

Written at every build (docs/conf.py) into docs/generated/, which git ignores: the equations come
from the LaTeX the SymPy scripts printed (``rprsym.kernels.latex_fragments``), the figures from
``benchmarks/results.json`` (``python benchmarks/run.py --json > benchmarks/results.json``).
"""

import json
import pathlib
import re

from rprsym import kernels

ROOT = pathlib.Path(__file__).resolve().parent.parent
TITLES = {
    "concurrence": "Eq. (4): the leg axes concurrent (derivations/concurrence.py)",
    "velocity_model": "det(A) from the velocity model (derivations/velocity_model.py)",
    "elimination": "The slice function and the direct kinematics (derivations/elimination.py)",
    "workspace_conic": "det(A) = 0 in the workspace (derivations/workspace_conic.py)",
    "geometry_sensitivity": "Sensitivities to the geometry (derivations/geometry_sensitivity.py)",
}


def markdown_of_latex(tex):
    """A derivation's LaTeX fragment as MyST Markdown: equations kept (amsmath), text made plain."""
    out, in_math = [], False
    for line in tex.splitlines():
        if line.startswith("\\begin{"):
            in_math = True
            out.append("")
        if in_math:
            out.append(re.sub(r"\\label\{[^}]*\}", "", line))
        else:
            text = line.replace("~", " ")
            text = re.sub(r"\\texttt\{([^}]*)\}", lambda m: "`" + m.group(1).replace("\\_", "_") + "`", text)
            out.append(text)
        if line.startswith("\\end{"):
            in_math = False
            out.append("")
    return "\n".join(out)


def derivations_page():
    checks = kernels.derivation_checks()
    parts = [
        "# The derivations, as the SymPy scripts print them",
        "",
        "Each section is the LaTeX that one script of `derivations/` wrote with `sympy.latex` when it",
        "generated the kernels (`rprsym.kernels.latex_fragments()`), followed by the exact checks it ran",
        f"(SymPy {kernels.sympy_version()}). Regenerate with `rprsym derive --write`; a test fails on any",
        "byte that differs from a fresh derivation.",
        "",
    ]
    for name, tex in kernels.latex_fragments().items():
        parts += [f"## {TITLES[name]}", "", markdown_of_latex(tex), "", "Exact checks:", ""]
        parts += [f"- {'passed' if ok else 'FAILED'}: {text}" for text, ok in checks[name].items()]
        parts.append("")
    return "\n".join(parts)


def value_text(value):
    if isinstance(value, float):
        return f"{value:.4g}"
    return str(value)


def rows(values, prefix=""):
    for key, value in values.items():
        if isinstance(value, dict):
            yield from rows(value, f"{prefix}{key}.")
        else:
            yield f"{prefix}{key}", value_text(value)


def performance_page(results):
    machine = results.get("machine", {})
    parts = [
        "# Performance",
        "",
        "Measured by `python benchmarks/run.py --json` (the `bench` extra), every figure a time or a ratio",
        "against a baseline timed in the same run; every timing starts from a new `Robot` (cold caches)",
        "unless its name says warm. Times are seconds (`_s`), rates per second (`per_s`). The machine:",
        "",
    ]
    parts += [f"- {key}: {value}" for key, value in machine.items()]
    for name, values in results.items():
        if name == "machine":
            continue
        parts += ["", f"## {name}", "", "| quantity | value |", "|---|---|"]
        parts += [f"| `{key}` | {text} |" for key, text in rows(values)]
    return "\n".join(parts) + "\n"


def write_pages(folder):
    folder.mkdir(exist_ok=True)
    (folder / "derivations.md").write_text(derivations_page())
    results = json.loads((ROOT / "benchmarks" / "results.json").read_text())
    (folder / "performance.md").write_text(performance_page(results))
