"""The README's set-up commands and its runnable examples."""

import re

import pytest

from conftest import ROOT

README = (ROOT / "README.md").read_text()


def python_blocks():
    return re.findall(r"```python\n(.*?)```", README, flags=re.S)


def test_readme_begins_with_the_two_set_up_commands():
    first = re.search(r"```sh\n(.*?)```", README, flags=re.S).group(1).strip().splitlines()
    assert len(first) == 2 and first[0].endswith("rprsym reproduce") and "pytest" in first[1]


@pytest.mark.slow
@pytest.mark.parametrize("index", range(len(python_blocks())))
def test_python_examples_run(index, capsys):
    exec(compile(python_blocks()[index], f"README.md python block {index + 1}", "exec"), {})
    assert "Traceback" not in capsys.readouterr().err
