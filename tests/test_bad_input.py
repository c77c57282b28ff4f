"""The bad-input corpus: every class of bad input ends in one clear line (CLI: exit 2, one stderr
line naming the value) or a specific RprsymError (API), never a traceback, a NaN or a stale file.

The classes follow issue 13: geometry files, numbers (non-finite, <= 0, beyond the supported
magnitudes), sizes beyond the stated limits (memory, time), output paths, options the chosen
method would ignore, usage.  Each case runs before any long work starts, so the corpus is fast.
"""

import json
import os
import re
import subprocess
import sys

import numpy as np
import pytest

from rprsym import Manipulator, Robot, direct_kinematics, direct_kinematics_batch
from rprsym.cli.main import main
from rprsym.core import errors, output
from rprsym.core.errors import InvalidOutputError
from rprsym.cubes import boxes, optimum, pattern_search
from rprsym.distance import contacts
from rprsym.distance.certificates import certify_box
from rprsym.distance.exact import distance, exact_distance
from rprsym.motion import continuation, mode_change, tracking
from rprsym.singular.regions import mode_regions
from rprsym.singular.tracer import trace_slice
from rprsym.workspace.images import workspace_image

GEOMETRY = "[manipulator]\na2x = {a2x}\na3x = 0\na3y = 10\nd1 = {d1}\nd2 = 16.54\nd3 = {d3}\n{extra}"
FILES = {
    "binary.toml": b"\xff\xfe\x00bad",
    "huge.toml": GEOMETRY.format(a2x="1e300", d1=17.04, d3=20.84, extra=""),
    "tiny.toml": "[manipulator]\na2x = 15.91e-300\na3x = 0\na3y = 10e-300\nd1 = 17.04e-300\nd2 = 16.54e-300\nd3 = 20.84e-300\n",
    "digits.toml": GEOMETRY.format(a2x="9" * 400, d1=17.04, d3=20.84, extra=""),
    "missing.toml": "[manipulator]\na2x = 15.91\na3x = 0\na3y = 10\nd1 = 17.04\nd2 = 16.54\n",
    "syntax.toml": "[manipulator\n",
    "triangle.toml": GEOMETRY.format(a2x=15.91, d1=1, d3=40, extra=""),
    "string.toml": GEOMETRY.format(a2x='"x"', d1=17.04, d3=20.84, extra=""),
    "control.toml": GEOMETRY.format(a2x=15.91, d1=17.04, d3=20.84, extra='name = "a\\u0007b"\n'),
    "extra.toml": GEOMETRY.format(a2x=15.91, d1=17.04, d3=20.84, extra="colour = 1\n"),
    "nan.toml": GEOMETRY.format(a2x="nan", d1=17.04, d3=20.84, extra=""),
    "path-nan.csv": "rho1,rho2,rho3\n17,16.2,16.6\n17,nan,16\n",
    "path-negative.csv": "17,16.2,16.6\n17,-1,16\n",
    "path-one.csv": "17,16.2,16.6\n",
    "path-same.csv": "17,16.2,16.6\n17,16.2,16.6\n",
    "path-columns.csv": "17,16.2\n17,18,19\n",
    "path-text.csv": "17,16.2,16.6\n17,abc,19\n",
    "path-empty.csv": "rho1,rho2,rho3\n",
    "path-binary.csv": b"\xff\xfe\x00",
    "path-unreachable.csv": "1,1,60\n17,16,16\n",
    "path-ok.csv": "17,16.2,16.6\n17,18,20\n",
    "null-reason/sweep.jsonl": json.dumps({"key": "k", "d1": 17.04, "status": "invalid", "reason": None, **{c: None for c in (
        "a2x", "a3x", "a3y", "d2", "d3", "scale", "center1", "center2", "center3", "distance", "upper_bound", "gap", "optimality",
        "half_width", "modes", "seconds")}}) + "\n",
}


@pytest.fixture
def bad(tmp_path, monkeypatch):
    """A folder of bad geometry files (and a FIFO, a directory), the working directory of the test."""
    for name, content in FILES.items():
        (tmp_path / name).parent.mkdir(exist_ok=True)
        (tmp_path / name).write_bytes(content if isinstance(content, bytes) else content.encode())
    (tmp_path / "zero").mkdir()
    (tmp_path / "zero" / "sweep.jsonl").symlink_to("/dev/zero")
    (tmp_path / "fifo").mkdir()
    os.mkfifo(tmp_path / "fifo" / "sweep.jsonl")
    os.mkfifo(tmp_path / "fifo.toml")
    (tmp_path / "dir.toml").mkdir()
    (tmp_path / "plot.png").mkdir()
    (tmp_path / "a-file").write_text("x")
    monkeypatch.chdir(tmp_path)
    return tmp_path


GEOMETRY_FILES = [
    (["--geometry", "/nonexistent.toml"], "cannot read geometry file /nonexistent.toml"),
    (["--geometry", ""], "geometry file must be a path"),
    (["--geometry", "binary.toml"], "is not UTF-8 text"),
    (["--geometry", "huge.toml"], "a2x = 1e+300 is above the supported magnitude"),
    (["--geometry", "tiny.toml"], "below the supported"),
    (["--geometry", "digits.toml"], "(400 digits) is out of range"),
    (["--geometry", "missing.toml"], "[manipulator] is missing d3"),
    (["--geometry", "syntax.toml"], "malformed TOML"),
    (["--geometry", "triangle.toml"], "violate the triangle inequality"),
    (["--geometry", "string.toml"], "a2x must be a number, got 'x'"),
    (["--geometry", "nan.toml"], "a2x"),
    (["--geometry", "control.toml"], "printable characters"),
    (["--geometry", "extra.toml"], "unknown key(s) colour"),
    (["--geometry", "dir.toml"], "is not a regular file"),
    (["--geometry", "fifo.toml"], "is not a regular file"),  # reading a FIFO would block forever
    (["--geometry", "/dev/zero"], "is not a regular file"),  # reading it would exhaust the memory
]

NUMBERS = [
    (["ik", "1e300", "1e300", "0"], "has a magnitude above the supported"),
    (["ik", "nan", "0", "0"], "argument x: not a finite number: 'nan'"),
    (["ik", "1", "2", "inf"], "argument alpha: not a finite number"),
    (["ik", "a", "b", "c"], "argument x: not a number: 'a'"),
    (["dk", "1e150", "1e150", "1e150"], "has a magnitude above the supported"),
    (["dk", "0", "20", "20"], "has a leg length <= 0"),
    (["dk", "-1", "20", "20"], "has a leg length <= 0"),
    (["dk", "20", "20", "1e400"], "not a finite number: '1e400'"),
    (["slice", "1e300"], "rho1 = 1e+300 is above the supported 10000 L"),
    (["slice", "0"], "rho1 = 0.0 must be finite and > 0"),
    (["slice", "17", "--grid", "1.5"], "not an integer: '1.5'"),
    (["slice", "17", "--grid", "0"], "must be >= 1, got 0"),
    (["surface", "--rho1-max", "1e300"], "reaches beyond the supported 10000 L"),
    (["surface", "--rho1-min", "9", "--rho1-max", "2"], "non-empty"),
    (["distance", "35", "25", "45", "--method", "sampled", "--resolution", "0"], "resolution = 0.0 must be a finite length > 0"),
    (["distance", "35", "25", "45", "--method", "sampled", "--resolution", "nan"], "not a finite number: 'nan'"),
    (["distance", "0", "25", "45"], "has a leg length <= 0"),
    (["box", "40", "50", "40", "--margin", "-1"], "margin s = -1.0 must be >= 0"),
    (["box", "40", "50", "40", "--optimizer", "hooke-jeeves", "--step", "0"], "step = 0.0 must be a finite length > 0"),
    (["box", "40", "50", "40", "--optimizer", "hooke-jeeves", "--reduction", "1.5"], "reduction = 1.5 must be in (0, 1)"),
    (["box", "40", "50", "40", "--optimizer", "hooke-jeeves", "--step", "1", "--final-step", "2"], "final step = 2.0 is above"),
    (["box", "40", "50", "40", "--optimizer", "global", "--tolerance", "0"], "tolerance = 0.0 must be a finite length > 0"),
    # below what a distance proves (issue 35: 2.1e-8 ran 47-94 s towards a gap it cannot reach)
    (["box", "30", "50", "35", "--optimizer", "global", "--tolerance", "2.1e-8"], "tolerance = 2.1e-08 is below the supported 1e-07 L"),
    (["box", "40", "50", "40", "--optimizer", "global", "--range", "50", "10", "10", "50", "10", "50"], "empty or inverted"),
    (["box", "40", "50", "40", "--optimizer", "global", "--range", "1", "2"], "lies outside the joint range"),
    # within the ranges' 20 L, but no budget bounds its time (issue 35: still running after 60 s)
    (["box", "30", "50", "35", "--optimizer", "global", "--range", "1", "416"], "covers joint ranges of sides up to 5 L = 104.2"),
    (["workspace", "40", "50", "40", "--half-widths", "0", "1", "1"], "must be > 0"),
    (["workspace", "40", "50", "40", "--half-widths", "1e300", "1", "1"], "reaches a leg length <= 0"),
    (["certify", "1e300", "1e300", "1e300", "--half-widths", "1e299", "1e299", "1e299"], "magnitude above the supported"),
    (["certify", "40", "50", "40", "--half-widths", "-1", "1", "1"], "must be > 0"),
    (["sweep", "--param", "d1=inf:1:2"], "d1 must be finite"),
    (["sweep", "--param", "d1=2:1:2"], "empty range"),
    (["sweep", "--param", "d1=1:2:2.5"], "must be a whole number"),
    (["sweep", "--param", "d1=1:2:2", "--margin-fraction", "0"], "margin fraction = 0.0 must be > 0"),
    (["sweep", "--param", "d1=1:2:2", "--tolerance-fraction", "2"], "tolerance fraction = 2.0 is above"),
    (["reproduce", "--q0", "nan", "20", "20"], "not a finite number"),
    (["reproduce", "--q0", "-1", "20", "20"], "has a leg length <= 0"),
    (["reproduce", "--q0", "1", "1", "60"], "has no assembly mode"),
    (["box", "40", "50", "40", "--optimizer", "hooke-jeeves", "--range", "50", "10"], "empty or inverted"),
    (["box", "40", "50", "40", "--optimizer", "hooke-jeeves", "--range", "-1", "60"], "leg length <= 0"),
    (["box", "40", "50", "40", "--optimizer", "hooke-jeeves", "--range", "1", "1000"], "above the supported"),
    (["box", "40", "50", "40", "--optimizer", "hooke-jeeves", "--range", "10", "20"], "lies outside the joint range"),
    (["distance", "35", "25", "45", "--resolution", "1"], "--resolution (the sampled surface's spacing) applies to --method sampled"),
    (["sweep", "--param", "d1=17.04", "--out", "zero"], "sweep.jsonl is not a regular file"),
    (["sweep", "--param", "d1=17.04", "--out", "fifo"], "sweep.jsonl is not a regular file"),
    (["sweep", "--param", "d1=17.04", "--out", "null-reason"], "line 1 is not a sweep row"),
]

LIMITS = [  # requests that would exhaust the memory or run for hours: refused up front, the limit named
    (["surface", "--slices", "100000000"], "above the limit 5000"),
    (["distance", "35", "25", "45", "--method", "sampled", "--resolution", "1e-3"], "below the supported 0.0005 L"),
    (["distance", "1e6", "1e6", "1e6"], "magnitude above the supported"),
    (["box", "40", "50", "40", "--optimizer", "hooke-jeeves", "--step", "1e100"], "above the supported 1 L"),
    (["box", "40", "50", "40", "--margin", "1e100"], "above the supported 10 L"),
    (["box", "40", "50", "40", "--optimizer", "hooke-jeeves", "--final-step", "1e-300"], "below the supported 1e-09 L"),
    (["workspace", "40", "50", "40", "--half-widths", "1", "1", "1", "--grid", "100000"], "above the limit 256"),
    (["workspace", "40", "50", "40", "--half-widths", "1", "1", "1", "--grid", "2"], "must be >= 8"),
    (["certify", "40", "50", "40", "--half-widths", "1", "1", "1", "--max-subboxes", "1000000000000"], "above the limit 100000000"),
    (["sweep", "--param", "d1=1:2:1000000000"], "above the limit 10000"),
    (["sweep", "--param", "d1=1:2:200", "--param", "d2=1:2:200"], "above the limit 10000"),
]

OUTPUT_PATHS = [
    (["slice", "17", "--plot", "x.jpg"], "unknown format '.jpg' for x.jpg: use .pdf, .png, .svg"),
    (["slice", "17", "--plot", "/proc/x.png"], "cannot write figure /proc/x.png"),
    (["slice", "17", "--plot", "a-file/x.png"], "under a-file: it is a file"),
    (["slice", "17", "--plot", "dir.toml"], "unknown format"),
    (["slice", "17", "--plot", "plot.png"], "figure plot.png: it is a directory"),
    (["slice", "17", "--plot", ""], "figure must be a path"),
    (["surface", "--mesh", "out.dxf"], "unknown format '.dxf'"),
    (["surface", "--mesh", "half.ply", "--points", "/proc/p.npz"], "cannot write"),
    (["surface", "--points", "p.txt"], "unknown format '.txt' for p.txt: use .npz"),
    (["workspace", "40", "50", "40", "--half-widths", "1", "1", "1", "--plot", "x.gif"], "unknown format '.gif'"),
    (["sweep", "--param", "d1=1:2:2", "--out", "a-file"], "it is a file"),
    (["sweep", "--param", "d1=1:2:2", "--out", "/proc/x"], "cannot write sweep folder /proc/x"),
    (["reproduce", "--out", "/proc/rep"], "cannot write report folder /proc/rep"),
    (["reproduce", "--out", "a-file"], "it is a file"),
    (["reproduce", "--out", ""], "report folder must be a path"),
    (["certify", "40", "50", "40", "--half-widths", "1", "1", "1", "--proof", "/proc/p.json"], "cannot write proof file"),
    (["certify", "40", "50", "40", "--half-widths", "1", "1", "1", "--proof", "p.txt"], "unknown format '.txt'"),
    (["distance", "40", "50", "40", "--proof", "p.gz"], "must end in .json.gz"),
    (["distance", "40", "50", "40", "--method", "sampled", "--proof", "p.json"], "a sampled distance proves nothing"),
    (["check", "/nonexistent/proof.json"], "cannot read proof"),
    (["check", "a-file"], "cannot read proof"),
]

MOTIONS = [
    (["path", "path-nan.csv", "--start-mode", "1"], "line 3: leg lengths must be finite and > 0"),
    (["path", "path-negative.csv", "--start-mode", "1"], "line 2: leg lengths must be finite and > 0"),
    (["path", "path-one.csv", "--start-mode", "1"], "at least two waypoints"),
    (["path", "path-same.csv", "--start-mode", "1"], "zero length"),
    (["path", "path-columns.csv", "--start-mode", "1"], "line 1: expected 3 values"),
    (["path", "path-text.csv", "--start-mode", "1"], "line 2: not a number"),
    (["path", "path-empty.csv", "--start-mode", "1"], "holds no waypoint"),
    (["path", "path-binary.csv", "--start-mode", "1"], "is not UTF-8 text"),
    (["path", "/nonexistent.csv", "--start-mode", "1"], "cannot read waypoint file"),
    (["path", "dir.toml", "--start-mode", "1"], "is not a regular file"),
    (["path", "path-unreachable.csv", "--start-mode", "1"], "has no assembly mode"),
    (["path", "path-ok.csv", "--start-mode", "7"], "start mode 7 does not exist"),
    (["path", "path-ok.csv", "--start-mode", "0"], "must be >= 1"),
    (["path", "path-ok.csv", "--start-pose", "0", "0", "0"], "is not at the first waypoint"),
    (["path", "path-ok.csv"], "one of the arguments --start-mode --start-pose is required"),
    (["path", "path-ok.csv", "--start-mode", "1", "--animate", "x.png"], "use .gif"),
    (["path", "path-ok.csv", "--start-mode", "1", "--plot", "/proc/x.png"], "cannot write figure"),
    (["mode-change", "1", "1", "60", "--from", "1", "--to", "2"], "has no assembly mode"),
    (["mode-change", "17", "16.2", "16.6", "--from", "1", "--to", "9"], "to mode 9 does not exist"),
    (["mode-change", "17", "16.2", "16.6", "--from", "2", "--to", "2"], "the same mode"),
    (["mode-change", "17", "nan", "16.6", "--from", "1", "--to", "2"], "not a finite number"),
]

USAGE = [
    (["nosuchcommand"], "invalid choice"),
    (["dk"], "the following arguments are required"),
    (["ik", "1", "2"], "required: alpha"),
    (["derive", "--geometry", "x.toml"], "unrecognized arguments"),  # derive reads no robot
    (["box", "40", "50", "40", "--step", "2"], "--step applies to --optimizer hooke-jeeves, not ascent"),
    (["box", "40", "50", "40", "--optimizer", "global", "--reduction", "0.7"], "--reduction applies to --optimizer hooke-jeeves"),
    (["box", "40", "50", "40", "--inside"], "--inside applies to --optimizer global"),
    (["box", "40", "50", "40", "--shape", "box", "--optimizer", "global"], "--shape box takes --optimizer ascent"),
    (["workspace", "40", "50", "40", "--half-widths", "1", "1"], "expected 3 arguments"),
    (["sweep", "--param", "d1=1:2"], "must look like name=start:stop:count"),
    (["sweep", "--param", "zz=1:2:2"], "unknown parameter 'zz'"),
    (["sweep", "--param", "d1=1:2:2", "--param", "d1=1:2:2"], "given twice"),
    (["sweep", "--param", "d1=1:2:2", "--workers", "0"], "must be >= 1, got 0"),
    (["reproduce", "--q0", "1", "2"], "3 numbers per center, got 2"),
]


# after some work: the exact distance at the start (a center on the singularity surface: the exact
# distance's witness at Example 1's Q0)
AFTER_WORK = [
    (["box", "29.765982281161367", "30.234017718838626", "39.76598228116138"], "lies on the singularity surface"),
    (["box", "29.765982281161367", "30.234017718838626", "39.76598228116138", "--optimizer", "global"], "lies on the singularity surface"),
]


def _one_line(capsys, argv, needle):
    code = main(argv)
    out, err = capsys.readouterr()
    assert (code, err.count("\n")) == (2, 1), err
    assert err.startswith("rprsym: error: ") and needle in err, err
    return out


@pytest.mark.parametrize("argv, needle", GEOMETRY_FILES, ids=[a[1] for a, _ in GEOMETRY_FILES])
def test_bad_geometry_files(bad, capsys, argv, needle):
    _one_line(capsys, ["dk", "20", "20", "20", *argv], needle)


@pytest.mark.parametrize("argv, needle", NUMBERS + LIMITS + MOTIONS + USAGE, ids=[" ".join(a) for a, _ in NUMBERS + LIMITS + MOTIONS + USAGE])
def test_bad_numbers_limits_and_usage(bad, capsys, argv, needle):
    _one_line(capsys, argv, needle)


@pytest.mark.slow
@pytest.mark.parametrize("argv, needle", AFTER_WORK, ids=[" ".join(a) for a, _ in AFTER_WORK])
def test_bad_input_found_after_some_work(bad, capsys, argv, needle):
    _one_line(capsys, argv, needle)


@pytest.mark.parametrize("argv, needle", OUTPUT_PATHS, ids=[" ".join(a) for a, _ in OUTPUT_PATHS])
def test_bad_output_paths_are_refused_before_the_work_and_leave_nothing(bad, capsys, argv, needle):
    before = set(os.listdir(bad))
    _one_line(capsys, argv, needle)
    assert set(os.listdir(bad)) == before  # no half-written mesh, no sweep.csv, no report folder


def test_examples_reads_the_geometry_it_is_given(bad, capsys):
    _one_line(capsys, ["examples", "--geometry", "/nonexistent.toml"], "cannot read geometry file")


def test_an_unreachable_joint_vector_is_a_result_not_an_error(capsys):
    # rho3 > rho1 + |A1A3| + d3: no pose closes the loop; that is an answer (no assembly mode).
    assert main(["dk", "1", "1", "60", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["solutions"] == []


@pytest.mark.slow
def test_distance_at_a_singular_point_is_zero_not_an_error(capsys):
    # The witness `distance 35 25 45` prints: a point of the surface (issue 13, point 4).
    assert main(["distance", "29.765982281161367", "30.234017718838626", "39.76598228116138", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["distance"] < 1e-6 * Robot.paper().length_scale


@pytest.mark.slow
def test_a_broken_pipe_is_quiet():
    # `rprsym slice 17 --json | head -c 1`: the reader goes away after one byte of an output far larger
    # than the pipe's buffer, so the writer meets a closed pipe: no traceback, exit 141 like a shell pipeline.
    proc = subprocess.run(f"{sys.executable} -m rprsym slice 17 --json | head -c 1 >/dev/null; exit ${{PIPESTATUS[0]}}",
                          shell=True, executable="/bin/bash", capture_output=True, text=True, timeout=120)
    assert (proc.returncode, proc.stderr) == (141, ""), proc.stderr


@pytest.mark.slow
@pytest.mark.parametrize("argv", [["--version"], ["dk", "20", "25", "30", "--json"]])
def test_a_full_disk_is_one_line_and_exit_2(argv):
    with open("/dev/full", "w") as full:
        proc = subprocess.run([sys.executable, "-m", "rprsym", *argv], stdout=full, stderr=subprocess.PIPE, text=True, timeout=60)
    assert (proc.returncode, proc.stderr) == (2, "rprsym: error: cannot write the output: No space left on device\n")


def test_an_impossible_mode_change_draws_why_and_says_it_animates_nothing(bad, capsys):
    assert main(["mode-change", "17", "16.2", "16.6", "--from", "1", "--to", "2", "--plot", "m.png", "--animate", "m.gif", "--json"]) == 0
    out, err = capsys.readouterr()
    assert json.loads(out)["status"] == "impossible" and (bad / "m.png").exists() and not (bad / "m.gif").exists()
    assert err == "rprsym: note: no animation written: the mode change is impossible, there is no motion to animate\n"


M = Manipulator.paper()
RHO, POSE = [17.0, 16.2, 16.6], (-7.6, -12.9, -0.3)
BOUNDS = [(30.0, 40.0)] * 3
# (the call, the error class it must raise -- the specific one, not just any RprsymError -- and
# words of its message)
API = [
    (lambda: direct_kinematics(M, "abc"), errors.InvalidJointVectorError, "joint vector"),
    (lambda: direct_kinematics(M, {"a": 1}), errors.InvalidJointVectorError, "joint vector"),
    (lambda: direct_kinematics(M, [1 + 2j, 20, 20]), errors.InvalidJointVectorError, "joint vector"),
    (lambda: direct_kinematics(M, [True, True, True]), errors.InvalidJointVectorError, "joint vector"),
    (lambda: direct_kinematics(M, None), errors.InvalidJointVectorError, "joint vector"),
    (lambda: direct_kinematics(None, [20, 20, 20]), errors.InvalidGeometryError, "a Robot or a Manipulator, got NoneType"),
    (lambda: direct_kinematics(M, [20, 20]), errors.InvalidJointVectorError, "joint vector"),
    (lambda: direct_kinematics_batch(M, [[20, 20, 20]], threads=-1), errors.InvalidThreadsError, "threads"),
    (lambda: Manipulator.from_toml(None), errors.GeometryFileError, "geometry file"),
    (lambda: Manipulator.from_mapping(None), errors.GeometryFileError, "must be a table"),
    (lambda: Manipulator.from_mapping([1, 2]), errors.GeometryFileError, "must be a table"),
    (lambda: Manipulator(1e300, 0, 10, 17.04, 16.54, 20.84), errors.InvalidGeometryError, "a2x"),
    (lambda: Manipulator(15.91, 0, 10, 17.04, 16.54, float("nan")), errors.InvalidGeometryError, "d3"),
    (lambda: Manipulator(15.91, 0, 10, 17.04, 16.54, "20"), errors.InvalidGeometryError, "d3"),
    (lambda: distance(M, [35, 25, 45], method="sampled", resolution=float("nan")), errors.InvalidLengthError, "resolution"),
    (lambda: distance(M, [35, 25, 45], resolution=1.0), errors.InvalidCubeError, "applies to method 'sampled'"),
    (lambda: boxes.check_margin(M, True), errors.InvalidCubeError, "margin"),
    (lambda: certify_box(M, [40, 50, 40], [1, 1, 1], max_subboxes=float("nan")), errors.InvalidBoxError, "max_subboxes"),
    (lambda: certify_box(M, [1e300] * 3, [1e299] * 3), errors.InvalidBoxError, "magnitude"),
    (lambda: pattern_search.hooke_jeeves(lambda x: 0.0, [1.0, 1.0, 1.0], step=float("nan"), final_step=1e-3), errors.InvalidSearchError, "step"),
    (lambda: workspace_image(M, [40, 50, 40], [1, 1, 1], grid=0), errors.InvalidBoxError, "grid"),
    (lambda: workspace_image(M, [40, 50, 40], [1, 1, 1], samples=0), errors.InvalidBoxError, "samples"),
    (lambda: mode_regions(trace_slice(M, 17.0), extent=(0, 10)), errors.InvalidSliceError, "region extent"),
    # issue 19: calls that raised a bare NumPy or Python error, or were accepted
    (lambda: tracking.closeness(M, [0.0, 20.0, 20.0], POSE), errors.InvalidJointVectorError, "leg length <= 0"),
    (lambda: tracking.closeness(M, RHO, (float("nan"), 0.0, 0.0)), errors.InvalidPoseError, "not finite"),
    (lambda: tracking.mode_index(M, RHO, (1.0, 2.0)), errors.InvalidPoseError, "last axis of length 3"),
    (lambda: optimum.reachable_start(M, BOUNDS, samples=-1), errors.InvalidSearchError, "samples per axis"),
    (lambda: optimum.reachable_start(M, BOUNDS, samples=0), errors.InvalidSearchError, "samples per axis"),
    (lambda: exact_distance(M, [35, 25, 45], max_rounds=1.5), errors.InvalidCubeError, "max_rounds must be an integer"),
    (lambda: exact_distance(M, [35, 25, 45], max_rounds=-1), errors.InvalidCubeError, "max_rounds = -1 must be >= 1"),
    (lambda: continuation.follow(M, [RHO, [17.0, 17.0, 17.0]], POSE, spacing=0), errors.InvalidLengthError, "spacing = 0"),
    (lambda: continuation.follow(M, [RHO, [17.0, 17.0, 17.0]], POSE, spacing=-1), errors.InvalidLengthError, "spacing = -1"),
    (lambda: mode_change.mode_change(M, RHO, 1, 3, max_cusps=-1), errors.InvalidPlanError, "max_cusps = -1"),
    (lambda: mode_change.mode_change(M, RHO, 1, 3, radii=(0.0,)), errors.InvalidPlanError, "radii"),
    (lambda: contacts.local_contact(M, [35, 25, float("nan")], (17.0, 0.1, 0.2)), errors.InvalidCubeError, "not finite"),
    (lambda: contacts.local_contact(M, [0.0, 25.0, 45.0], (17.0, 0.1, 0.2)), errors.InvalidCubeError, "leg length <= 0"),
    (lambda: contacts.follow(M, [[35.0, 25.0, float("nan")]], []), errors.InvalidCubeError, "not finite"),
    (lambda: tracking.track(M, np.tile(RHO, (tracking.MAX_WAYPOINTS + 1, 1)) + np.arange(tracking.MAX_WAYPOINTS + 1)[:, None] * 1e-6,
                            start_mode=1), errors.InvalidPathError, "above the limit"),
]


@pytest.mark.parametrize("call, error, needle", API, ids=[f"api{i}" for i in range(len(API))])
def test_bad_api_calls_raise_a_specific_error_naming_the_value(call, error, needle):
    with pytest.raises(error, match=re.escape(needle)):
        call()


def test_numpy_scalars_are_numbers():
    assert boxes.check_margin(M, np.float32(0.1)) == pytest.approx(0.1)
    assert len(direct_kinematics(M, np.array([20, 25, 30], dtype=np.int64))) >= 2


def test_a_failed_write_is_a_clear_error():
    with pytest.raises(InvalidOutputError, match="cannot write /proc/rprsym-test.txt"):
        output.write_text("/proc/rprsym-test.txt", "x")
