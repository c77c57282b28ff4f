"""The design card, checked on the source: one way in to the generated code, no private name used
from another module, data flowing one way (the model below the numeric modules below CLI/report)."""

import ast

import pytest

from conftest import ROOT

PACKAGE = ROOT / "rprsym"
MODULES = sorted(p for p in PACKAGE.rglob("*.py") if "_generated" not in p.parts)
# Lower layers never import higher ones.
LAYERS = [
    {"errors", "version", "checks", "output", "angles", "geometry", "kernels", "threads", "jsonable", "paper", "waypoints"},
    {"model"},
    {"evaluate", "trigpoly"},
    {"kinematics"},
    {"slices", "certify", "continuation"},
    {"surface", "surface_index", "pattern_search", "tracking"},
    {"distance", "planning"},
    {"ascent"},
    {"optimum"},
    {"boxes"},
    {"workspace", "examples", "design", "plots", "motion_plots", "markup", "derive"},
    {"report", "cli", "__main__", "__init__"},
]


def layer(name):
    return next(i for i, names in enumerate(LAYERS) if name in names)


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


def test_the_private_name_check_can_fail():
    assert private_uses("from . import slices\nslices._SliceFunction(1, 2)") == ["slices._SliceFunction"]
    assert private_uses("from .plots import _cube_edges") == ["_cube_edges"]
    assert private_uses("from ._generated import pose") == ["_generated"]
    assert private_uses("from ._generated import pose", "kernels.py") == []


@pytest.mark.parametrize("path", MODULES, ids=lambda p: str(p.relative_to(ROOT)))
def test_no_private_name_from_another_module(path):
    """Only rprsym.kernels imports rprsym._generated; no module uses another's private name."""
    assert private_uses(path.read_text(), path.name) == []


@pytest.mark.parametrize("path", [p for p in MODULES if p.parent == PACKAGE], ids=lambda p: p.name)
def test_data_flows_one_way(path):
    """A module imports only from its own layer or below (derivations -> kernels -> model -> numeric -> CLI/report)."""
    here = layer(path.stem)
    tree = ast.parse(path.read_text())
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and node.level == 1:
            names = [node.module.split(".")[0]] if node.module else [a.name for a in node.names]
            for name in names:
                if name == "_generated":
                    continue
                assert layer(name) <= here, f"{path.name} (layer {here}) imports {name} (layer {layer(name)})"
