"""Design sweeps: identical tables on every back-end, resumable output, failures as rows, optimization."""

import csv
import json

import numpy as np
import pytest

from rprsym import Manipulator, boxes, design
from rprsym.cli import main

GRID = {"d1": [16.0, 17.04]}


def strip(rows):
    return [{k: v for k, v in r.items() if k != "seconds"} for r in rows]


@pytest.fixture(scope="module")
def serial_rows():
    return design.sweep(GRID, backend="serial", progress=False)


@pytest.mark.slow
def test_same_table_on_all_back_ends(serial_rows):
    assert [r["status"] for r in serial_rows] == ["certified", "certified"]
    assert strip(design.sweep(GRID, backend="processes", workers=2, progress=False)) == strip(serial_rows)
    assert strip(design.sweep(GRID, backend="dask", workers=2, progress=False)) == strip(serial_rows)


@pytest.mark.slow
def test_paper_robot_inside_the_sweep_reproduces_the_single_robot_result(serial_rows):
    row = serial_rows[1]
    assert row["d1"] == 17.04 and design.geometry({"d1": 17.04}) == design.geometry({}) == Manipulator(15.91, 0, 10, 17.04, 16.54, 20.84, "sweep")
    s = design.Settings()
    m = Manipulator.paper()
    L = m.scale
    single = boxes.optimize_cube(m, [1.35 * L] * 3, "global", margin=s.margin * L, resolution=s.resolution * L, final_step=s.final_step * L,
                                 bounds=[(0.2 * L, 2.5 * L)] * 3, seed=s.seed,
                                 search={"starts": s.starts, "maxiter": s.generations, "popsize": s.population})
    # equal to rounding: outside a sweep BLAS may use both cores and round a product differently
    assert row["half_width"] == pytest.approx(single.half_widths[0], rel=1e-12) and row["status"] == single.certificate.status
    assert (row["center1"], row["center2"], row["center3"]) == pytest.approx(single.center, rel=1e-12)


@pytest.mark.slow
def test_sweep_is_resumable_and_writes_csv_and_jsonl(tmp_path, serial_rows):
    first = design.sweep({"d1": [17.04]}, out_dir=tmp_path, progress=False)
    again = design.sweep(GRID, out_dir=tmp_path, progress=False)
    with (tmp_path / "sweep.csv").open() as fh:
        on_disk = list(csv.DictReader(fh))
    assert len(on_disk) == 2
    # the finished row was not recomputed: its timing is the first run's
    assert float(on_disk[1]["seconds"]) == pytest.approx(first[0]["seconds"])
    lines = [json.loads(x) for x in (tmp_path / "sweep.jsonl").read_text().splitlines()]
    assert [float(x["half_width"]) for x in lines] == pytest.approx([float(r["half_width"]) for r in serial_rows])
    assert len(again) == 2


@pytest.mark.slow
def test_invalid_geometries_become_rows_with_the_reason():
    rows = design.sweep({"d3": [40.0, 20.84]}, progress=False)
    assert rows[0]["status"] == "invalid" and "triangle inequality" in rows[0]["reason"]
    assert rows[1]["status"] == "certified"


@pytest.mark.parametrize(
    "spec, message",
    [("d9=1:2:3", "unknown parameter 'd9'"), ("d1=5:4:3", "empty range"), ("d1=5:6:0", "must be >= 1"), ("d1", "must look like"), ("d1=a:b:c", "must look like")],
)
def test_bad_parameter_specs(spec, message):
    with pytest.raises(design.InvalidSweepError, match=message):
        design.parse_param(spec)


def test_parse_and_grid():
    assert design.parse_param("d1=12:22:11") == ("d1", list(np.linspace(12, 22, 11)))
    g = design.grid(dict([design.parse_param("d1=12:22:3"), design.parse_param("scale=0.5:1:2")]))
    assert len(g) == 6 and g[0] == {"d1": 12.0, "scale": 0.5}
    m = design.geometry({"scale": 0.5})
    assert m.d1 == 0.5 * 17.04 and m.a2x == 0.5 * 15.91


@pytest.mark.slow
def test_optimize_returns_a_certified_design():
    point, row = design.optimize({"d1": (15.0, 19.0)}, maxiter=1, popsize=2)
    assert 15.0 <= point["d1"] <= 19.0 and row["status"] == "certified"


@pytest.mark.slow
def test_sweep_cli(capsys, tmp_path):
    code = main(["sweep", "--param", "d1=16:17.04:2", "--param", "d3=20.84", "--out", str(tmp_path), "--json"])
    data = json.loads(capsys.readouterr().out)
    assert code == 0 and len(data["rows"]) == 2
    assert (tmp_path / "sweep_map.png").stat().st_size > 5_000


@pytest.mark.parametrize("argv, message", [(["sweep", "--param", "x=1:2:3"], "unknown parameter"), (["sweep", "--param", "d1=3:1:2"], "empty range")])
def test_sweep_cli_errors(capsys, argv, message):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and message in err
