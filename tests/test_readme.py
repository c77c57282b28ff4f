"""The README: the front page, beginning with the two set-up commands.

Its guide, examples and reference live in the documentation site (tests/test_docs.py runs their code).
"""

import re

from conftest import ROOT

README = (ROOT / "README.md").read_text()


def test_readme_begins_with_the_two_set_up_commands():
    first = re.search(r"```sh\n(.*?)```", README, flags=re.S).group(1).strip().splitlines()
    assert len(first) == 2 and first[0].endswith("rprsym reproduce") and "pytest" in first[1]


def test_readme_is_a_front_page_that_points_to_the_docs():
    assert len(README.splitlines()) <= 150
    for page in re.findall(r"`(docs/[\w/.-]+\.(?:md|toml))`", README):
        assert (ROOT / page).is_file(), page
