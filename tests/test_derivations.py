"""The derivations: every exact check passes, the checked-in kernels are what they generate, every
generated kernel is public and agrees with SymPy at 30 digits, and `rprsym derive --json` reports
the checks (all of it in one test file, so that one worker runs the derivations once)."""

import json
import subprocess
import sys
import zlib

import numpy as np
import pytest
from conftest import ROOT

from rprsym import Manipulator, kernels
from rprsym.cli import derive
from rprsym.cli.main import main

ANGLES = {"alpha", "theta1", "theta2", "theta3"}


def random_arguments(rng, symbols, n):
    """n random values per argument: geometry from random robots, angles in [-pi, pi] (a scalar twin's
    cos_alpha and sin_alpha those of one), lengths in [2, 40]."""
    robots = []
    for _ in range(n):
        d1, d3, beta = rng.uniform(8, 25), rng.uniform(8, 25), rng.uniform(0.3, 2.8)
        d2 = np.sqrt(d1**2 + d3**2 - 2 * d1 * d3 * np.cos(beta))
        robots.append(Manipulator(rng.uniform(5, 25), rng.uniform(-10, 20), rng.uniform(3, 20), d1, d2, d3))
    values = {}
    alpha = rng.uniform(-np.pi, np.pi, n)  # a scalar twin's (cos_alpha, sin_alpha): of an angle, as its callers pass
    for s in symbols:
        name = str(s)
        if name in robots[0].kernel_geometry:
            values[name] = np.array([r.kernel_geometry[name] for r in robots])
        elif name in ANGLES:
            values[name] = rng.uniform(-np.pi, np.pi, n)
        elif name in ("cos_alpha", "sin_alpha"):
            values[name] = np.cos(alpha) if name == "cos_alpha" else np.sin(alpha)
        else:
            values[name] = rng.uniform(2, 40, n)
    return values


def derived_kernels(derivations):
    for d in derivations.values():
        for _, items in d.modules.values():
            yield from (item for item in items if hasattr(item, "outputs"))


@pytest.mark.slow
def test_every_generated_kernel_is_public(derivations):
    assert {k.name for k in derived_kernels(derivations)} <= set(kernels.__all__)
    assert all(hasattr(kernels, n) for n in kernels.__all__)


@pytest.mark.slow
def test_kernels_agree_with_sympy_at_30_digits(derivations):
    """Relative error <= 1e-12 against evalf(30); the scale is the output's largest sampled magnitude
    where the value itself cancels to near zero (then only absolute accuracy is meaningful)."""
    import sympy as sp

    n = 12
    checked = 0
    for kernel in derived_kernels(derivations):
        # each kernel its own points, whatever the kernels listed before it
        args = random_arguments(np.random.default_rng([7, zlib.crc32(kernel.name.encode())]), kernel.args, n)
        f = getattr(kernels, kernel.name)
        if kernel.scalar:  # a scalar twin: floats in, a float or a tuple out, point by point
            numeric = np.array([np.ravel(f(**{k: float(v[i]) for k, v in args.items()})) for i in range(n)])
        else:
            numeric = f(**args).reshape(n, -1)
        exact = np.array(
            [
                [float(e.evalf(30, subs={s: sp.Float(float(args[str(s)][i]), 30) for s in kernel.args})) for e in kernel.outputs]
                for i in range(n)
            ]
        )
        scale = np.maximum(np.abs(exact), 1e-6 * np.max(np.abs(exact), axis=0))
        worst = np.max(np.abs(numeric - exact) / np.where(scale > 0, scale, 1.0))
        assert worst <= 1e-12, f"{kernel.name}: relative error {worst:.2e}"
        checked += 1
    assert checked >= 10


@pytest.mark.slow
def test_derive_json_reports_all_checks_passing(derivations, monkeypatch, capsys):
    monkeypatch.setattr(derive, "run", lambda: derivations)  # the session's run: the command prints it
    assert main(["derive", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["passed"] and len(data["checks"]) >= 15 and all(data["checks"].values())
    assert data["checks"] == {c: ok for d in derivations.values() for c, ok in d.checks.items()}



@pytest.mark.slow
def test_every_symbolic_check_passes(derivations):
    failed = [f"{name}: {check}" for name, d in derivations.items() for check, ok in d.checks.items() if not ok]
    assert not failed
    assert sum(len(d.checks) for d in derivations.values()) >= 15


@pytest.mark.slow
def test_checked_in_kernels_match_a_fresh_derivation(derivations, tmp_path):
    """The SymForce pattern: regenerate into a temp dir and compare bytes.

    On failure regenerate with `python derivations/<script>.py` (or `rprsym derive --write`).
    """
    for d in derivations.values():
        d.write(kernels_dir=tmp_path / "kernels", tex_dir=tmp_path / "tex")
    generated = sorted((tmp_path / "kernels").glob("*.py"))
    checked_in = sorted(p for p in (ROOT / "rprsym" / "_generated").glob("*.py") if p.name != "__init__.py")
    assert [p.name for p in generated] == [p.name for p in checked_in]
    for fresh, current in zip(generated, checked_in):
        assert fresh.read_text() == current.read_text(), f"{current.name} is stale: regenerate it"
    fragments = sorted((tmp_path / "tex").iterdir())
    assert [p.name for p in fragments] == sorted(p.name for p in (ROOT / "rprsym" / "_generated" / "tex").iterdir())
    for fresh in fragments:
        assert fresh.read_text() == (ROOT / "rprsym" / "_generated" / "tex" / fresh.name).read_text(), f"{fresh.name} is stale"


@pytest.mark.slow
@pytest.mark.parametrize("script", ["concurrence.py", "velocity_model.py"])
def test_scripts_run_alone_and_exit_zero(script, tmp_path):
    result = subprocess.run(
        [sys.executable, str(ROOT / "derivations" / script), "--kernels-dir", str(tmp_path), "--tex-dir", str(tmp_path)],
        capture_output=True,
        text=True,
    )
    assert result.returncode == 0, result.stderr
    assert "FAIL" not in result.stdout and "PASS" in result.stdout


def test_numeric_code_never_imports_sympy():
    code = (
        "import sys, rprsym, rprsym.cli\n"
        "m = rprsym.Manipulator.paper()\n"
        "rprsym.direct_kinematics(m, rprsym.leg_lengths(m, [10.0, 12.0, 0.7]))\n"
        "assert 'sympy' not in sys.modules, 'sympy imported'\n"
    )
    subprocess.run([sys.executable, "-c", code], check=True)


def test_generated_headers_name_script_and_sympy_version():
    for path in (ROOT / "rprsym" / "_generated").glob("*.py"):
        if path.name == "__init__.py":
            continue
        head = path.read_text().splitlines()[:5]
        assert any("Generated by derivations/" in line and "SymPy" in line and "operations" in line for line in head)
        assert any("DO NOT EDIT" in line for line in head)


@pytest.mark.slow
def test_running_a_derivation_from_python_leaves_nothing_behind():
    pytest.importorskip("sympy")
    import sys

    from rprsym.cli import derive

    path, before = list(sys.path), set(sys.modules)
    result = derive.run(["concurrence"])
    assert all(result["concurrence"].checks.values())
    assert sys.path == path
    assert not {"_model", "_codegen", "concurrence"} & set(sys.modules)
    assert not [n for n in set(sys.modules) - before if "derivations" in str(getattr(sys.modules[n], "__file__", ""))]


@pytest.fixture
def codegen():
    """derivations/_codegen.py as a module (SymPy needed), without touching sys.path."""
    pytest.importorskip("sympy")
    import importlib.util

    spec = importlib.util.spec_from_file_location("rprsym_test_codegen", ROOT / "derivations" / "_codegen.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.mark.parametrize("source, message", [
    ("-1/3*x", "not a float exactly"),  # an inexact constant the array kernel would take as exact
    ("numpy.sqrt(2)*x", "function of numbers"),
    ("x**2", "no interval twin"),
    ("numpy.exp(x)", "no interval twin"),
])
def test_an_interval_twin_refuses_what_it_cannot_enclose(codegen, source, message):
    import ast

    with pytest.raises(ValueError, match=message):
        codegen._interval_expr(ast.parse(source, mode="eval").body, set())
    assert codegen._interval_expr(ast.parse("(1/2)*x - 2*x", mode="eval").body, set()) == "iv.sub(iv.mul((0.5, 0.5), x), iv.mul((2.0, 2.0), x))"


def test_an_interval_twin_refuses_a_statement_it_does_not_know_and_a_wrong_output_count(codegen):
    import sympy as sp

    x = sp.Symbol("rho1")
    kernel = codegen.Kernel("probe", (x,), [x], "", "", (), intervals=True)
    source = "def probe(rho1):\n    '''doc'''\n    _c0 = rho1\n    _c0 += rho1\n    return _value(_c0)\n"
    with pytest.raises(ValueError, match="statement"):
        codegen.interval_twin_source(kernel, source)
    source = "def probe(rho1):\n    '''doc'''\n    return _stack(rho1, rho1)\n"
    with pytest.raises(ValueError, match="2 outputs"):
        codegen.interval_twin_source(kernel, source)
