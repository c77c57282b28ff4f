"""Running the SymPy derivation scripts of the source checkout (derivations/*.py) from Python.

The scripts import their helpers (_model, _codegen) from their own folder, as they do when run
alone.  `run` puts that folder on sys.path only while they run and removes every module loaded
from it afterwards, so nothing of the derivations stays behind in the calling process.
"""

import contextlib
import importlib
import pathlib
import sys

from ..core.errors import DerivationError
from ..kernels import DERIVATIONS

DIRECTORY = pathlib.Path(__file__).resolve().parents[2] / "derivations"


@contextlib.contextmanager
def _scripts(directory):
    """derivations/ importable for the duration of the block, and forgotten after it."""
    folder = str(directory)
    sys.path.insert(0, folder)
    try:
        yield
    finally:
        sys.path.remove(folder)
        for name, module in list(sys.modules.items()):
            origin = getattr(module, "__file__", None)
            if origin and pathlib.Path(origin).resolve().parent == directory:
                del sys.modules[name]


def run(names=DERIVATIONS, directory=DIRECTORY):
    """Run the derivations `names`: {name: Derivation} (checks, kernel sources, LaTeX fragment).

    DerivationError when SymPy (the derive extra) or the derivations/ folder is missing.
    """
    try:
        import sympy  # noqa: F401
    except ImportError:
        raise DerivationError("the derivations need SymPy: pip install 'rprsym[derive]'") from None
    directory = pathlib.Path(directory).resolve()
    if not directory.is_dir():
        raise DerivationError(f"the derivations need the source checkout: no derivations/ at {directory}")
    with _scripts(directory):
        return {name: importlib.import_module(name).derive() for name in names}
