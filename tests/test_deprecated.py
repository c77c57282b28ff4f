"""Old spellings of options and JSON fields keep working for one version, each with a warning."""

import json

import pytest

from rprsym.cli.deprecated import OPTIONS, modernize
from rprsym.cli.main import main


def run(argv, capsys):
    code = main(argv)
    out = capsys.readouterr()
    return code, out.out, out.err


@pytest.mark.parametrize("old, new", [
    (["certify", "--center", "20", "20", "20", "--half-widths", "1", "1", "1", "--budget", "5000", "--json"],
     ["certify", "20", "20", "20", "--half-widths", "1", "1", "1", "--max-subboxes", "5000", "--json"]),
    (["workspace", "--center", "20", "20", "20", "--half-widths", "0.5", "0.5", "0.5", "--grid", "32", "--json"],
     ["workspace", "20", "20", "20", "--half-widths", "0.5", "0.5", "0.5", "--grid", "32", "--json"]),
    (["box", "20", "20", "20", "--optimizer", "global", "--budget=40", "--json"],
     ["box", "20", "20", "20", "--optimizer", "global", "--max-center-boxes", "40", "--json"]),
], ids=["certify", "workspace", "box"])
def test_an_old_option_gives_the_new_ones_result_and_a_warning(old, new, capsys):
    code_old, out_old, err_old = run(old, capsys)
    code_new, out_new, err_new = run(new, capsys)
    assert code_old == code_new == 0 and "deprecated" in err_old and "deprecated" not in err_new
    a, b = json.loads(out_old), json.loads(out_new)
    for payload in (a, b):
        payload.pop("seconds", None)
    assert a == b


def test_every_old_option_is_rewritten_and_the_rest_left_alone():
    for (command, old), new in OPTIONS.items():
        assert modernize([command, "1", "2", "3", old, "7", "--json"]) == [command, "1", "2", "3", new, "7", "--json"]
    assert modernize(["check", "box.json.gz"]) == ["check", "box.json.gz"]
    assert modernize(["box", "1", "2", "3", "--shape", "box"]) == ["box", "1", "2", "3", "--shape", "box"]


def test_moved_json_fields_are_also_under_their_old_names(capsys):
    _, out, _ = run(["box", "20", "20", "20", "--optimizer", "global", "--max-center-boxes", "40", "--json"], capsys)
    box = json.loads(out)
    assert box["upper_bound"] == box["optimality"]["upper_bound"] and "upper_bound" in box["deprecated"]
    _, out, _ = run(["mode-change", "17", "16.2", "16.6", "--from", "2", "--to", "3", "--json"], capsys)
    change = json.loads(out)
    assert change["tracked"] == change["motion"] and change["motion"]["status"] == "regular" and "tracked" in change["deprecated"]
