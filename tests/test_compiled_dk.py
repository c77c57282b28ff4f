"""The compiled direct kinematics (backend="numba") against the NumPy reference: the same modes on
random robots at any scale and at the hard places (alpha = pi, double roots, D = 0, no mode)."""

import os
import pathlib
import subprocess
import sys

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.optimize import brentq

from rprsym import Manipulator, aspect, direct_kinematics_batch, kernels, leg_lengths
from rprsym.core.errors import InvalidValueError, MissingExtraError
from rprsym.kinematics import compiled, direct

from conftest import manipulators, random_poses, scaled
from test_kinematics import pose_distance, singular_pose

ROOT = pathlib.Path(__file__).resolve().parent.parent
pytestmark = pytest.mark.skipif(not compiled.available(), reason="numba is not installed (the extra rprsym[fast])")


def assert_same_modes(m, rho, numba_batch, numpy_batch, atol):
    """Equal counts and aspects; poses within atol (length units; alpha scaled by the robot)."""
    np.testing.assert_array_equal(numba_batch.count, numpy_batch.count)
    np.testing.assert_array_equal(numba_batch.det_sign, numpy_batch.det_sign)
    for i in range(len(rho)):
        k = numba_batch.count[i]
        gap = pose_distance(m, numba_batch.poses[i, :k], numpy_batch.poses[i, :k])
        assert gap.max(initial=0) <= atol, (rho[i], gap)
        assert np.all(np.isnan(numba_batch.poses[i, k:]))


@pytest.mark.slow
@settings(max_examples=60)
@given(manipulators(), st.integers(0, 2**32 - 1), st.sampled_from([1e-3, 1.0, 1e3]))
def test_numba_equals_numpy_over_random_robots_poses_and_scales(m, seed, k):
    m = scaled(m, k)
    poses = random_poses(np.random.default_rng(seed), 64, m)
    rho = leg_lengths(m, poses)
    fast = direct_kinematics_batch(m, rho, backend="numba")
    reference = direct_kinematics_batch(m, rho)
    # rounding apart; near a double root a pose is determined to ~sqrt(rounding) only (1e-6 L)
    assert_same_modes(m, rho, fast, reference, atol=1e-6 * m.scale)
    for i in range(len(rho)):
        sols = fast.poses[i, : fast.count[i]]
        assert np.max(np.abs(leg_lengths(m, sols) - rho[i]), initial=0) <= direct.DK_TOLERANCE * max(m.scale, rho[i].max())
        assert pose_distance(m, sols, poses[i]).min() <= 1e-6 * m.scale
        assert np.array_equal(fast.det_sign[i, : fast.count[i]], aspect(m, sols))


def test_numba_equals_numpy_on_the_paper_robot():
    m = Manipulator.paper()
    rho = leg_lengths(m, random_poses(np.random.default_rng(11), 2000, m))
    fast, reference = direct_kinematics_batch(m, rho, backend="numba"), direct_kinematics_batch(m, rho)
    assert set(fast.count) >= {2, 4}
    assert_same_modes(m, rho, fast, reference, atol=1e-6 * m.scale)
    # away from double roots the poses agree to rounding
    regular = np.abs(aspect(m, reference.poses[:, 0])) > 0
    assert np.nanmax(np.abs(fast.poses[regular] - reference.poses[regular])) <= 1e-6


def degenerate_angle(m):
    """An alpha where D(alpha) = 0 (the three leg circles' centres collinear, x = X/D is 0/0)."""
    d = lambda a: float(kernels.platform_position(a, 20.0, 20.0, 20.0, **m.kernel_geometry)[2])
    grid = np.linspace(-np.pi, np.pi, 721)
    values = np.array([d(a) for a in grid])
    i = np.flatnonzero(np.sign(values[:-1]) != np.sign(values[1:]))[0]
    return brentq(d, grid[i], grid[i + 1], xtol=1e-15)


@pytest.mark.parametrize("k", [1e-3, 1.0])
def test_hard_places(k):
    """alpha = pi (t = tan(alpha/2) at infinity), double roots on the surface, D(alpha) = 0."""
    m = Manipulator.paper()
    poses = [np.array([8.0, 21.0, np.pi]), np.array([8.0, 21.0, -np.pi])]
    poses += [singular_pose(m, y, alpha) for y, alpha in [(20.0, 0.4), (-5.0, 2.0), (10.0, -1.2)]]
    a_star = degenerate_angle(m)
    poses += [np.array([3.0, 18.0, a_star]), np.array([-12.0, 4.0, a_star])]
    m = scaled(m, k)
    poses = np.array(poses) * [k, k, 1.0]
    rho = leg_lengths(m, poses)
    fast = direct_kinematics_batch(m, rho, backend="numba")
    for i, pose in enumerate(poses):
        sols = fast.poses[i, : fast.count[i]]
        assert pose_distance(m, sols, pose).min() <= 1e-5 * m.scale
        assert np.max(np.abs(leg_lengths(m, sols) - rho[i])) <= direct.DK_TOLERANCE * max(m.scale, rho[i].max())
    reference = direct_kinematics_batch(m, rho)
    for i in range(len(poses)):
        a, b = fast.poses[i, : fast.count[i]], reference.poses[i, : reference.count[i]]
        # each mode of one is a mode of the other, up to coalescing: on the surface (rows 2-4) a
        # double root, rounded, may be one mode or two within ~sqrt(rounding) L of each other
        for x, y in ((a, b), (b, a)):
            assert all(pose_distance(m, y, mode).min() <= 1e-5 * m.scale for mode in x)
        if not 2 <= i <= 4:
            assert fast.count[i] == reference.count[i]


def test_unreachable_joint_vectors_have_no_mode():
    m = Manipulator.paper()
    fast = direct_kinematics_batch(m, [(1.0, 1.0, 100.0), (1.0, 1.0, 1.0)], backend="numba")
    assert list(fast.count) == [0, 0] and np.all(np.isnan(fast.poses))


@pytest.mark.slow
def test_threads_do_not_change_the_result():
    m = Manipulator.paper()
    rho = leg_lengths(m, random_poses(np.random.default_rng(4), 2 * direct.CHUNK + 17, m))
    a = direct_kinematics_batch(m, rho, threads=1, backend="numba")
    b = direct_kinematics_batch(m, rho, threads=2, backend="numba")
    np.testing.assert_array_equal(a.poses, b.poses)
    np.testing.assert_array_equal(a.det_sign, b.det_sign)


def test_an_empty_batch():
    fast = direct_kinematics_batch(Manipulator.paper(), np.zeros((0, 3)), backend="numba")
    assert fast.poses.shape == (0, direct.MAX_MODES, 3) and fast.count.shape == (0,)


def test_a_bad_backend_is_named():
    with pytest.raises(InvalidValueError, match="'fortran'"):
        direct_kinematics_batch(Manipulator.paper(), [(20.0, 20.0, 20.0)], backend="fortran")


def test_a_missing_numba_names_the_extra(monkeypatch):
    monkeypatch.setattr(compiled, "numba", None)
    with pytest.raises(MissingExtraError, match=r"rprsym\[fast\]"):
        direct_kinematics_batch(Manipulator.paper(), [(20.0, 20.0, 20.0)], backend="numba")


def test_the_cache_is_keyed_by_every_compiled_source(monkeypatch, tmp_path):
    """numba checks only each function's own file: a cached loop would keep a changed callee's old
    code.  Every compiled function's file is in SOURCES, and any byte of them moves the cache."""
    from rprsym.kinematics import compiled_roots

    files = {pathlib.Path(f.py_func.__code__.co_filename).resolve()
             for module in (compiled, compiled_roots) for f in vars(module).values() if hasattr(f, "py_func")}
    assert files and files <= set(compiled_roots.SOURCES)
    copies = []
    for i, path in enumerate(compiled_roots.SOURCES):
        copy = tmp_path / f"{i}.py"
        copy.write_bytes(path.read_bytes())
        copies.append(copy)
    monkeypatch.setattr(compiled_roots, "SOURCES", tuple(copies))
    seen = {compiled_roots.cache_dir()}
    for copy in copies:  # a byte more in any of them: a new directory
        copy.write_bytes(copy.read_bytes() + b"\n")
        seen.add(compiled_roots.cache_dir())
    assert len(seen) == len(copies) + 1


@pytest.mark.full  # a compile with bounds checks: half a minute
def test_no_access_out_of_bounds(tmp_path):
    """numba does not check indices: compiled afresh with NUMBA_BOUNDSCHECK=1 (in a new cache), the
    loop runs over random and hard joint vectors without an IndexError."""
    script = (
        "import numpy as np, sys\n"
        "sys.path.insert(0, 'tests')\n"
        "from conftest import random_poses\n"
        "from rprsym import Manipulator, direct_kinematics_batch, leg_lengths\n"
        "m = Manipulator.paper()\n"
        "rho = leg_lengths(m, random_poses(np.random.default_rng(5), 3000, m))\n"
        "rho = np.vstack([rho, [(1.0, 1.0, 100.0), (20.0, 20.0, 20.0)], leg_lengths(m, [[8.0, 21.0, np.pi]])])\n"
        "print(direct_kinematics_batch(m, rho, backend='numba').count.sum())\n"
    )
    env = {**os.environ, "NUMBA_BOUNDSCHECK": "1", "XDG_CACHE_HOME": str(tmp_path)}
    done = subprocess.run([sys.executable, "-c", script], env=env, capture_output=True, text=True, cwd=ROOT, timeout=600)
    assert done.returncode == 0, done.stderr[-2000:]
    assert int(done.stdout.split()[-1]) > 3000


@pytest.mark.full  # a compile without a cache: twenty seconds
def test_an_unwritable_cache_compiles_without_one(tmp_path):
    """Where the cache directory cannot be made (here XDG_CACHE_HOME is a file), the loop compiles
    uncached and gives the same modes; nothing is written, not even numba's cache beside the sources
    (which checks only each function's own file)."""
    blocker = tmp_path / "not-a-directory"
    blocker.write_text("")
    script = ("from rprsym import Manipulator, direct_kinematics_batch\n"
              "print(direct_kinematics_batch(Manipulator.paper(), [(20.0, 20.0, 20.0)], backend='numba').count[0])\n")
    env = {**os.environ, "XDG_CACHE_HOME": str(blocker)}

    def in_tree():  # numba's fallback cache beside the sources: it must not be used
        return {p: p.stat().st_mtime_ns for p in (ROOT / "rprsym").rglob("*.nb[ic]")}

    before = in_tree()
    done = subprocess.run([sys.executable, "-c", script], env=env, capture_output=True, text=True, cwd=ROOT, timeout=600)
    assert done.returncode == 0, done.stderr[-2000:]
    assert int(done.stdout.split()[-1]) == direct_kinematics_batch(Manipulator.paper(), [(20.0, 20.0, 20.0)]).count[0]
    assert blocker.is_file() and blocker.read_text() == ""
    assert in_tree() == before


def test_numpy_users_do_not_import_numba():
    """numba costs ~0.3 s to import: the NumPy back-end, the default, never loads it."""
    script = ("import sys\nfrom rprsym import Manipulator, direct_kinematics_batch\n"
              "direct_kinematics_batch(Manipulator.paper(), [(20.0, 20.0, 20.0)])\nprint('numba' in sys.modules)\n")
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, cwd=ROOT, timeout=120)
    assert done.returncode == 0, done.stderr[-2000:]
    assert done.stdout.split()[-1] == "False"
