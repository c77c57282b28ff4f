"""Design sweeps: identical tables on every back-end, resumable output, failures as rows, optimization."""

import csv
import dataclasses
import json
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

from rprsym import Manipulator
from rprsym.cli.main import main
from rprsym.core.errors import InvalidSweepError
from rprsym.cubes import boxes
from rprsym.design import evolution, grid, rows
from rprsym.design.sweep import sweep

GRID = {"d1": [16.0, 17.04]}
# a loose tolerance, a coarse index and short strokes: the tests check the sweep's plumbing, not its precision
FAST = rows.Settings(tolerance=5e-2, spacing=1 / 4, max_center_boxes=300, joint_range=(1.9, 2.1))
FAST_CLI = ["--tolerance-fraction", "0.05", "--spacing-fraction", "0.25", "--max-center-boxes", "300", "--range-fraction", "1.9", "2.1"]


def strip(rows):
    return [{k: v for k, v in r.items() if k != "seconds"} for r in rows]


@pytest.fixture(scope="module")
def serial_rows():
    return sweep(GRID, FAST, backend="serial", progress=False)


@pytest.mark.slow
def test_same_table_on_all_back_ends(serial_rows):
    assert [r["status"] for r in serial_rows] == ["certified", "certified"]
    assert [r["optimality"] for r in serial_rows] == ["certified", "certified"]
    assert all(r["gap"] <= 5e-2 * 20.84 and r["distance"] <= r["upper_bound"] for r in serial_rows)
    assert strip(sweep(GRID, FAST, backend="processes", workers=2, progress=False)) == strip(serial_rows)
    assert strip(sweep(GRID, FAST, backend="dask", workers=2, progress=False)) == strip(serial_rows)


@pytest.mark.slow
def test_paper_robot_inside_the_sweep_reproduces_the_single_robot_result(serial_rows):
    row = serial_rows[1]
    assert row["d1"] == 17.04 and grid.geometry({"d1": 17.04}) == grid.geometry({}) == Manipulator(15.91, 0, 10, 17.04, 16.54, 20.84, "sweep")
    s, m = FAST, Manipulator.paper()
    L = m.scale
    single = boxes.optimize_cube(m, None, "global", margin=s.margin * L, tolerance=s.tolerance * L, spacing=s.spacing * L,
                                 max_center_boxes=s.max_center_boxes, bounds=[tuple(v * L for v in s.joint_range)] * 3)
    # equal to rounding: outside a sweep BLAS may use both cores and round a product differently
    assert row["half_width"] == pytest.approx(single.half_widths[0], rel=1e-12) and row["status"] == single.status
    assert (row["center1"], row["center2"], row["center3"]) == pytest.approx(single.center, rel=1e-12)
    assert row["upper_bound"] == pytest.approx(single.optimality.upper_bound, rel=1e-12)


@pytest.mark.slow
def test_sweep_is_resumable_and_writes_csv_and_jsonl(tmp_path, serial_rows):
    first = sweep({"d1": [17.04]}, FAST, out_dir=tmp_path, progress=False)
    again = sweep(GRID, FAST, out_dir=tmp_path, progress=False)
    with (tmp_path / "sweep.csv").open() as fh:
        on_disk = list(csv.DictReader(fh))
    assert len(on_disk) == 2
    # the finished row was not recomputed: its timing is the first run's
    assert float(on_disk[1]["seconds"]) == pytest.approx(first[0]["seconds"])
    lines = [json.loads(x) for x in (tmp_path / "sweep.jsonl").read_text().splitlines()]
    # the journal is in the order the rows finished: d1 = 17.04 first, then 16.0
    assert [(x["d1"], x["half_width"]) for x in lines] == [(r["d1"], r["half_width"]) for r in serial_rows[::-1]]
    # reloaded rows keep their types: numbers are numbers, an unswept parameter is None
    assert strip(again) == strip(serial_rows) and again[1]["d2"] is None and isinstance(again[1]["modes"], int)


# The cheapest settings that still certify: the interrupt and key tests check the journal, not the cube.
QUICK = FAST


@pytest.mark.slow
def test_a_rerun_with_other_settings_or_base_recomputes(tmp_path):
    sweep({"scale": [1.0]}, QUICK, out_dir=tmp_path, progress=False)
    wider = sweep({"scale": [1.0]}, dataclasses.replace(QUICK, margin=0.01), out_dir=tmp_path, progress=False)
    assert wider[0]["half_width"] == pytest.approx(wider[0]["distance"] - 0.01 * 20.84)
    other = Manipulator(15.0, 0.0, 10.0, 17.04, 16.54, 20.84)
    moved = sweep({"scale": [1.0]}, QUICK, out_dir=tmp_path, progress=False, base=other)
    assert moved[0]["distance"] != wider[0]["distance"]
    assert len((tmp_path / "sweep.jsonl").read_text().splitlines()) == 3  # three keys, three rows: none reused


def _sweep_cli(out, **popen):
    # SIGINT at its default action, as from a terminal: a test run started in the background (`cmd &`)
    # has it ignored, and the sweep would rightly keep ignoring it
    argv = [sys.executable, "-m", "rprsym", "sweep", "--param", "scale=0.9:1.1:2", *FAST_CLI, "--json", "--out", str(out)]
    return subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL), **popen)


@pytest.mark.full  # three sweeps in subprocesses (about a minute); a resumed journal: test_sweep_is_resumable...
def test_a_sweep_interrupted_by_sigint_resumes_to_the_table_of_a_straight_run(tmp_path):
    proc = _sweep_cli(tmp_path / "a")
    journal = tmp_path / "a" / "sweep.jsonl"
    deadline = time.monotonic() + 300
    while not (journal.exists() and journal.read_text().count("\n") >= 1):
        assert proc.poll() is None and time.monotonic() < deadline, "the sweep ended before its first row was journalled"
        time.sleep(0.1)
    proc.send_signal(signal.SIGINT)  # Ctrl-C during the second geometry
    _, err = proc.communicate(timeout=120)
    assert (proc.returncode, err) == (130, "rprsym: interrupted\n")
    kept = json.loads(journal.read_text())
    with (tmp_path / "a" / "sweep.csv").open() as fh:
        assert [r["scale"] for r in csv.DictReader(fh)] == ["0.9"]  # the table of what finished
    resumed, straight = _sweep_cli(tmp_path / "a"), _sweep_cli(tmp_path / "b")
    resumed = json.loads(resumed.communicate(timeout=600)[0])["rows"]
    straight = json.loads(straight.communicate(timeout=600)[0])["rows"]
    assert strip(resumed) == strip(straight) and len(straight) == 2
    assert resumed[0]["seconds"] == kept["seconds"]  # reused from the journal, not recomputed


@pytest.mark.slow
def test_invalid_geometries_become_rows_with_the_reason():
    rows = sweep({"d3": [40.0, 20.84]}, FAST, progress=False)
    assert rows[0]["status"] == "invalid" and "triangle inequality" in rows[0]["reason"]
    assert rows[1]["status"] == "certified"


@pytest.mark.parametrize(
    "spec, message",
    [("d9=1:2:3", "unknown parameter 'd9'"), ("d1=5:4:3", "empty range"), ("d1=5:6:0", "must be >= 1"), ("d1", "must look like"), ("d1=a:b:c", "must look like")],
)
def test_bad_parameter_specs(spec, message):
    with pytest.raises(InvalidSweepError, match=message):
        grid.parse_param(spec)


def test_parse_and_grid():
    assert grid.parse_param("d1=12:22:11") == ("d1", list(np.linspace(12, 22, 11)))
    g = grid.grid(dict([grid.parse_param("d1=12:22:3"), grid.parse_param("scale=0.5:1:2")]))
    assert len(g) == 6 and g[0] == {"d1": 12.0, "scale": 0.5}
    m = grid.geometry({"scale": 0.5})
    assert m.d1 == 0.5 * 17.04 and m.a2x == 0.5 * 15.91


@pytest.mark.full  # differential evolution's smallest population is five geometries (about a minute)
def test_optimize_returns_a_certified_design():
    point, row = evolution.optimize({"d1": (16.5, 17.5)}, FAST, maxiter=0, popsize=1)
    assert 16.5 <= point["d1"] <= 17.5 and row["status"] == "certified" and row["optimality"] == "certified"


@pytest.mark.slow
def test_sweep_cli(capsys, tmp_path):
    code = main(["sweep", "--param", "d1=16:17.04:2", "--param", "d3=20.84", "--out", str(tmp_path), *FAST_CLI, "--json"])
    data = json.loads(capsys.readouterr().out)
    assert code == 0 and len(data["rows"]) == 2 and all(r["optimality"] == "certified" for r in data["rows"])
    assert (tmp_path / "sweep_map.png").stat().st_size > 5_000


@pytest.mark.parametrize("argv, message", [(["sweep", "--param", "x=1:2:3"], "unknown parameter"), (["sweep", "--param", "d1=3:1:2"], "empty range")])
def test_sweep_cli_errors(capsys, argv, message):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and message in err
