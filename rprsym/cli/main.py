"""Command-line interface: ``rprsym COMMAND ...`` (also ``python -m rprsym``).

Every command prints a readable table, or JSON with --json (angles in radians).
Usage errors and bad input print one line on stderr and exit with code 2; a failed
derivation check exits with code 1; Ctrl-C exits with 130 and SIGTERM with 143 (one line, the
finished part of a sweep kept); a closed output pipe (``rprsym dk ... | head``) exits with 141.
Every input is checked, and every output path, before the work starts.
"""

import importlib
import os
import signal
import sys
import threading
import warnings

import numpy as np

from ..core import interrupts
from ..core.errors import RprsymError
from .deprecated import modernize
from .parser import build_parser


class Terminated(KeyboardInterrupt):
    """SIGTERM, raised in the main thread: handled as Ctrl-C is (process pools stopped, finished work kept)."""


def _terminate(signum, frame):
    raise Terminated


def main(argv=None):
    """Entry point; returns the exit code (0 ok, 1 failed check, 2 bad input, 130/143 interrupted, 141 closed pipe).

    Floating-point warnings are silenced: every input is range-checked first, so what remains
    are the expected ones of sampling far from the robot (a NaN sample that is then discarded).
    """
    in_main = threading.current_thread() is threading.main_thread()
    previous = signal.signal(signal.SIGTERM, _terminate) if in_main else None
    try:
        with warnings.catch_warnings(), np.errstate(all="ignore"):
            warnings.simplefilter("ignore", RuntimeWarning)
            try:
                args = build_parser().parse_args(modernize(sys.argv[1:] if argv is None else argv))
            except SystemExit as exc:  # --help, --version: printed, to be flushed inside these handlers
                sys.stdout.flush()
                return exc.code
            module, name = args.func.rsplit(".", 1)  # the command's module, imported only when it runs
            with interrupts.deferred():  # a signal inside an import could be lost there (see interrupts)
                command = getattr(importlib.import_module(f"{__package__}.{module}"), name)
            code = command(args)
            sys.stdout.flush()  # a full disk or a closed pipe shows here, inside the handlers below
            return code
    except RprsymError as exc:
        print(f"rprsym: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt as exc:  # Ctrl-C, or SIGTERM as Terminated
        return _interrupted(exc)
    except BrokenPipeError:
        # the reader went away (| head): nothing more to say; stop Python's flush at exit failing again
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 141
    except OSError as exc:  # stdout on a full disk (`rprsym ... --json > /full/x`): one line, not a traceback
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        print(f"rprsym: error: cannot write the output: {exc.strerror or exc}", file=sys.stderr)
        return 2
    finally:
        if in_main:
            signal.signal(signal.SIGTERM, previous)


def _interrupted(exc):
    """The one line and the exit code of an interrupt: 143 for SIGTERM (Terminated), 130 for Ctrl-C."""
    terminated = isinstance(exc, Terminated)
    print("rprsym: terminated" if terminated else "rprsym: interrupted", file=sys.stderr)
    return 143 if terminated else 130


def run():
    """The console script and ``python -m rprsym``: main's exit code.  An interrupted run (130, 143)
    exits at once, its output flushed: at a normal exit the interpreter joins every process pool's
    manager thread, and one whose worker a signal killed while it was sending a result can be left
    waiting for the rest of that message forever (CPython 3.11; 2 of 89 SIGTERMs during the surface
    index's build under load hung so, before this exit)."""
    code = main()
    if code in (130, 143):
        sys.stdout.flush()
        sys.stderr.flush()
        os._exit(code)
    return code


if __name__ == "__main__":
    sys.exit(run())
