"""Shared test set-up: the deterministic hypothesis profile, geometry strategies, the derivations."""

import math
import os
import pathlib

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, settings
from hypothesis import strategies as st

from rprsym import Manipulator, Robot

ROOT = pathlib.Path(__file__).resolve().parent.parent

# Deterministic: the same examples on every run and machine, so a failure reproduces.
settings.register_profile(
    "deterministic", derandomize=True, deadline=None, print_blob=True, suppress_health_check=[HealthCheck.too_slow]
)
settings.load_profile("deterministic")

# One robot for the whole session, shared with the command line run in-process (Robot.shared): its
# slices and surface index are built once, not per module or per command.
PAPER_ROBOT = Robot.paper().share()


@st.composite
def manipulators(draw):
    """Valid random geometries: base and platform of comparable size, no near-degenerate triangle."""
    a2x = draw(st.floats(3.0, 30.0))
    a3x = draw(st.floats(-15.0, 30.0))
    a3y = draw(st.floats(-20.0, 20.0))
    if math.hypot(a3x, a3y) < 1.0 or math.hypot(a3x - a2x, a3y) < 1.0:
        a3y += 5.0  # keep A3 away from A1 and A2
    d1 = draw(st.floats(3.0, 30.0))
    d3 = draw(st.floats(3.0, 30.0))
    beta = draw(st.floats(0.2, math.pi - 0.2))
    d2 = math.sqrt(d1**2 + d3**2 - 2 * d1 * d3 * math.cos(beta))
    # comparable sizes: the slice tracer misses branches when the platform is several times the
    # base (tests/test_slices.py::test_a_platform_much_larger_than_the_base, a known limitation)
    base, plat = max(a2x, math.hypot(a3x, a3y), math.hypot(a3x - a2x, a3y)), max(d1, d2, d3)
    assume(1 / 3 <= plat / base <= 3)
    return Manipulator(a2x=a2x, a3x=a3x, a3y=a3y, d1=d1, d2=d2, d3=d3, name="random")


@st.composite
def any_proportions(draw):
    """Valid random geometries whose platform is 0.1 to 10 times the base (log-uniform): the
    proportions where slice tracing once missed branches, for the proofs that must cover them all."""
    a2x = draw(st.floats(3.0, 30.0))
    a3x = draw(st.floats(-15.0, 30.0))
    a3y = draw(st.floats(-20.0, 20.0))
    if math.hypot(a3x, a3y) < 1.0 or math.hypot(a3x - a2x, a3y) < 1.0:
        a3y += 5.0
    d1, d3 = draw(st.floats(0.3, 1.0)), draw(st.floats(0.3, 1.0))
    beta = draw(st.floats(0.2, math.pi - 0.2))
    d2 = math.sqrt(d1**2 + d3**2 - 2 * d1 * d3 * math.cos(beta))
    base = max(a2x, math.hypot(a3x, a3y), math.hypot(a3x - a2x, a3y))
    k = 10.0 ** draw(st.floats(-1.0, 1.0)) * base / max(d1, d2, d3)
    return Manipulator(a2x=a2x, a3x=a3x, a3y=a3y, d1=k * d1, d2=k * d2, d3=k * d3, name="random")


REQUIRE_TOOLS = os.environ.get("RPRSYM_REQUIRE_TOOLS") == "1"  # CI: a missing tool fails, not skips


def need(tool, found):
    """Skip when an optional system tool (pdflatex, Chromium, poppler) is missing; fail under RPRSYM_REQUIRE_TOOLS=1."""
    if not found:
        if REQUIRE_TOOLS:
            pytest.fail(f"{tool} is required here (RPRSYM_REQUIRE_TOOLS=1) but not installed")
        pytest.skip(f"{tool} not installed")


def scaled(manipulator, k):
    """The same robot with every length multiplied by k (as if given in another unit)."""
    from rprsym.model.geometry import LENGTH_FIELDS

    return Manipulator(**{f: getattr(manipulator, f) * k for f in LENGTH_FIELDS}, name=f"{manipulator.name} x {k:g}")


def random_poses(rng, n, manipulator):
    """n poses (x, y, alpha) around the base, over a box scaled to the robot."""
    s = manipulator.scale
    return np.column_stack([rng.uniform(-1.5 * s, 2 * s, n), rng.uniform(-1.5 * s, 2 * s, n), rng.uniform(-np.pi, np.pi, n)])


@pytest.fixture(scope="session")
def derivations():
    """Every derivation, run once per session (about 20 s): name -> Derivation."""
    pytest.importorskip("sympy")
    from rprsym.cli import derive

    return derive.run()


def outcome(proof, **expected):
    """The checker's answer about a proof object: "verified", "rejected" (its evidence or its claim fails)
    or "refused" (not a proof: a field not as docs/proof-format.md declares it, InvalidProofError)."""
    from rprsym.core.errors import InvalidProofError
    from rprsym.proofs import checker

    try:
        return checker.check_proof(proof, **expected).status
    except InvalidProofError:
        return "refused"
