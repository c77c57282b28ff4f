"""``python -m rprsym``: the command-line interface."""

import sys

from .cli.main import run

sys.exit(run())
