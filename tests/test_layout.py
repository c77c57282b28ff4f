"""The design card, checked on the source: the layers are folders and every import goes down (or stays
in its folder), only rprsym.kernels imports rprsym._generated, no module uses another's private name,
numeric code never imports SymPy, and no module is longer than about 400 lines."""

import ast
import pathlib
import subprocess
import sys

import pytest

from conftest import ROOT

PACKAGE = ROOT / "rprsym"
MODULES = sorted(p for p in PACKAGE.rglob("*.py") if "_generated" not in p.parts)
# The house: each folder (or top-level module) and its layer; an import may only go to a lower layer
# or stay inside its own folder.  docs/architecture.md's table lists the same folders.
LAYERS = {
    "core": 0, "version": 0, "kernels": 0,
    "model": 1,
    "kinematics": 2, "proofs": 2,
    "singular": 3,
    "distance": 4,
    "cubes": 5,
    "workspace": 6, "motion": 6, "design": 6,
    "plotting": 7,
    "report": 8, "cli": 8, "__init__": 8, "__main__": 8,
}
MAX_LINES = 420


def room(relative):
    """The folder (or the top-level module) of a module, given its path relative to rprsym/."""
    parts = pathlib.PurePath(relative).parts
    return parts[0] if len(parts) > 1 else pathlib.PurePath(relative).stem


def imported_rooms(source, relative):
    """(line, room) of every import of the package's own modules in `source`, the text of the module
    at `relative` (its path inside rprsym/): relative imports resolved against its folder, absolute
    `rprsym.` ones as they are written."""
    tree = ast.parse(source)
    depth = len(pathlib.PurePath(relative).parts) - 1  # 0 for rprsym/x.py, 1 for rprsym/room/x.py
    out = []
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            if node.level:
                if node.level == 1 and depth == 1:
                    out.append((node.lineno, room(relative)))
                    continue
                names = (node.module or "").split(".") if node.module else [a.name for a in node.names]
                out += [(node.lineno, names[0])] if node.module else [(node.lineno, n) for n in names]
            elif (node.module or "").startswith("rprsym."):
                out.append((node.lineno, node.module.split(".")[1]))
        elif isinstance(node, ast.Import):
            out += [(node.lineno, a.name.split(".")[1]) for a in node.names if a.name.startswith("rprsym.")]
    return out


def private_uses(source, filename="module.py"):
    """Private names this source takes from the package: imported ones, and attributes of imported modules."""
    tree = ast.parse(source)
    out, aliases = [], set()
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and (node.level or (node.module or "").startswith("rprsym")):
            for alias in node.names:
                aliases.add(alias.asname or alias.name)
                if alias.name.startswith("_") and not alias.name.startswith("__"):
                    out.append(alias.name)
            if "_generated" in (node.module or "").split(".") and filename != "kernels.py":
                out.append(node.module)
    for node in ast.walk(tree):
        if isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name) and node.value.id in aliases:
            if node.attr.startswith("_") and not node.attr.startswith("__"):
                out.append(f"{node.value.id}.{node.attr}")
    return out


def test_the_checks_can_fail():
    assert private_uses("from . import tracer\ntracer._refine(1, 2)") == ["tracer._refine"]
    assert private_uses("from .files import _closed") == ["_closed"]
    assert private_uses("from ._generated import pose") == ["_generated"]
    assert private_uses("from ._generated import pose", "kernels.py") == []
    source = "from ..cubes.optimum import largest_cube\nfrom . import geometry\nfrom .. import kernels\nimport rprsym.cli.main\n"
    assert [r for _, r in imported_rooms(source, "model/robot.py")] == ["cubes", "model", "kernels", "cli"]
    assert [r for _, r in imported_rooms("from .core import errors\n", "__init__.py")] == ["core"]


def test_every_folder_has_a_layer():
    rooms = {room(p.relative_to(PACKAGE)) for p in MODULES}
    assert rooms <= set(LAYERS), rooms - set(LAYERS)
    assert {"core", "model", "kinematics", "singular", "distance", "cubes", "workspace", "motion", "design", "plotting",
            "report", "cli"} <= rooms


@pytest.mark.parametrize("path", MODULES, ids=lambda p: str(p.relative_to(ROOT)))
def test_imports_go_down(path):
    """derivations -> kernels -> model -> numeric layers -> plotting -> CLI and report: no import upward."""
    relative = path.relative_to(PACKAGE)
    here = LAYERS[room(relative)]
    for line, target in imported_rooms(path.read_text(), relative):
        if target == "_generated":
            assert path.name == "kernels.py", f"{path.name}:{line} imports rprsym._generated (only rprsym.kernels may)"
            continue
        assert LAYERS[target] <= here, f"{path.relative_to(ROOT)}:{line} ({room(relative)}, layer {here}) imports {target} (layer {LAYERS[target]})"


@pytest.mark.parametrize("path", MODULES, ids=lambda p: str(p.relative_to(ROOT)))
def test_no_private_name_from_another_module(path):
    assert private_uses(path.read_text(), path.name) == []


@pytest.mark.parametrize("path", MODULES, ids=lambda p: str(p.relative_to(ROOT)))
def test_modules_of_one_idea_stay_short(path):
    assert len(path.read_text().splitlines()) <= MAX_LINES


NUMERIC = [p for p in MODULES if room(p.relative_to(PACKAGE)) != "cli"]


@pytest.mark.parametrize("path", NUMERIC, ids=lambda p: str(p.relative_to(ROOT)))
def test_numeric_code_never_imports_sympy(path):
    tree = ast.parse(path.read_text())
    names = [a.name for n in ast.walk(tree) if isinstance(n, ast.Import) for a in n.names]
    names += [n.module or "" for n in ast.walk(tree) if isinstance(n, ast.ImportFrom) and not n.level]
    assert not [n for n in names if n.split(".")[0] == "sympy"]


def test_the_checker_trusts_only_flint_the_kernels_and_its_own_parsing():
    """rprsym/proofs imports nothing of the search (distance, cubes, motion, singular, kinematics), the
    robot model or the writers (rprsym.core.proof_files): of core only its errors, the generated
    kernels and its own modules (reader, schema, claims and the kinds)."""
    for path in sorted((PACKAGE / "proofs").glob("*.py")):
        source = path.read_text()
        rooms = {r for _, r in imported_rooms(source, path.relative_to(PACKAGE))}
        assert rooms <= {"core", "kernels", "proofs"}, (path.name, rooms)
        core = {n.module for n in ast.walk(ast.parse(source)) if isinstance(n, ast.ImportFrom) and (n.module or "").startswith("core")}
        assert core <= {"core.errors"}, (path.name, core)


def test_the_trusted_base_is_the_checker_the_kernels_and_the_errors():
    """The rprsym modules `import rprsym.proofs.checker` loads, measured in a fresh interpreter: the
    package root, the errors, the kernels and the checker's own modules; no model, no search, no writer."""
    code = "import sys, rprsym.proofs.checker; print(' '.join(sorted(m for m in sys.modules if m.startswith('rprsym'))))"
    loaded = set(subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout.split())
    own = {f"rprsym.proofs.{p.stem}" for p in (PACKAGE / "proofs").glob("*.py") if p.stem != "__init__"}
    generated = {f"rprsym._generated.{p.stem}" for p in (PACKAGE / "_generated").glob("*.py") if p.stem != "__init__"}
    allowed = {"rprsym", "rprsym.version", "rprsym.core", "rprsym.core.errors", "rprsym.kernels", "rprsym._generated",
               "rprsym.proofs"} | own | generated
    assert loaded <= allowed, sorted(loaded - allowed)
    assert {"rprsym.proofs.checker", "rprsym.proofs.reader", "rprsym.kernels"} <= loaded