"""The command line: tables, JSON schemas, exit codes, one-line errors."""

import json
import subprocess
import sys

import numpy as np
import pytest

import rprsym
from rprsym import Manipulator, leg_lengths
from rprsym.cli.main import main


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_ik_json(capsys):
    code, out, _ = run(capsys, "ik", "10", "12", "0.7", "--json")
    data = json.loads(out)
    assert code == 0
    np.testing.assert_allclose(data["rho"], leg_lengths(Manipulator.paper(), [10, 12, 0.7]), rtol=1e-15)
    assert data["aspect"] in (-1, 1)


def test_dk_json_schema_and_round_trip(capsys):
    rho = leg_lengths(Manipulator.paper(), [10, 12, 0.7]).tolist()
    code, out, _ = run(capsys, "dk", *map(repr, rho), "--json")
    data = json.loads(out)
    assert code == 0 and data["rho"] == rho
    assert all(set(s) == {"mode", "x", "y", "alpha", "aspect"} and s["aspect"] in (-1, 1) for s in data["solutions"])
    assert [s["mode"] for s in data["solutions"]] == list(range(1, len(data["solutions"]) + 1))
    assert any(abs(s["x"] - 10) < 1e-9 and abs(s["y"] - 12) < 1e-9 and abs(s["alpha"] - 0.7) < 1e-9 for s in data["solutions"])


def test_dk_table(capsys):
    code, out, _ = run(capsys, "dk", "14.98", "15.38", "12")
    assert code == 0
    assert out.startswith("6 assembly modes at")
    assert "alpha [rad]" in out and len(out.strip().splitlines()) == 3 + 6


def test_geometry_option(capsys, tmp_path):
    m = Manipulator(10.0, 4.0, 8.0, 6.0, 5.0, 7.0, name="small")
    path = tmp_path / "small.toml"
    path.write_text(m.to_toml())
    code, out, _ = run(capsys, "ik", "1", "2", "0.3", "--geometry", str(path), "--json")
    assert code == 0
    assert json.loads(out)["rho"] == pytest.approx(leg_lengths(m, [1, 2, 0.3]).tolist(), rel=1e-15)


@pytest.mark.parametrize(
    "argv, message",
    [
        (["dk", "1", "-2", "3"], "leg length <= 0"),
        (["dk", "1", "nan", "3"], "not a finite number"),
        (["dk", "1", "2"], "required: RHO3"),
        (["dk", "1", "x", "3"], "not a number: 'x'"),
        (["ik", "1", "2", "3", "--geometry", "/no/such.toml"], "cannot read geometry file"),
        (["frobnicate"], "invalid choice"),
        ([], "required: command"),
    ],
)
def test_bad_input_is_one_line_and_exit_2(capsys, argv, message):
    code, out, err = run(capsys, *argv)
    assert code == 2
    assert err.count("\n") == 1 and err.startswith("rprsym: error:") and message in err


def test_bad_geometry_file_exit_2(capsys, tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text("[manipulator]\na2x = -1\na3x = 0\na3y = 10\nd1 = 17\nd2 = 16\nd3 = 20\n")
    code, _, err = run(capsys, "dk", "1", "2", "3", "--geometry", str(path))
    assert code == 2 and "a2x = -1.0 must be > 0" in err


def test_module_entry_point_has_no_traceback():
    result = subprocess.run([sys.executable, "-m", "rprsym", "dk", "0", "1", "2"], capture_output=True, text=True)
    assert result.returncode == 2
    assert "Traceback" not in result.stderr and result.stderr.count("\n") == 1


def test_version(capsys):
    assert main(["--version"]) == 0 and capsys.readouterr().out.strip() == f"rprsym {rprsym.__version__}"


def test_the_help_prints_the_defaults_it_documents():
    """The parser does not import the modules whose defaults its help prints (a fast start): they must agree."""
    from rprsym.cli import parser
    from rprsym.cubes import optimum
    from rprsym.distance import certificates

    assert (parser.MAX_SUBBOXES, parser.MAX_CENTER_BOXES) == (certificates.MAX_SUBBOXES, optimum.BUDGET)


def test_the_command_line_starts_without_the_heavy_libraries():
    code = ("import sys\nfrom rprsym.cli.main import main\nassert main(['dk', '20', '25', '30', '--json']) == 0\n"
            "heavy = [m for m in ('scipy.optimize', 'matplotlib', 'skimage', 'sympy') if m in sys.modules]\nassert not heavy, heavy\n")
    subprocess.run([sys.executable, "-c", code], check=True, capture_output=True)
