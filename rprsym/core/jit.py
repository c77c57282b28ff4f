"""numba, where installed (the optional extra ``rprsym[fast]``), with a cache that knows its sources.

`njit(sources)` compiles with numba's ``njit`` (error_model "numpy": a float division by zero gives
inf or NaN, as in NumPy, rather than raising) and caches the machine code on disk in
`cache_dir(sources)`.  numba's own cache checks only the file of each function, so a cached
caller would keep a changed callee's old code: the directory is keyed by the bytes of every
source compiled into the functions instead.  Where it cannot be written, nothing is cached and
each process compiles again.

`rebuilt` gives a function the compiled versions of the plain-Python functions it calls (module
globals, or attributes of a module global), so that one source serves as plain Python and, once
rebuilt and compiled, in numba (rprsym.core.compiled_intervals).
"""

import functools
import hashlib
import importlib.util
import os
import pathlib
import tempfile
import threading
import types

from .errors import InvalidValueError, MissingExtraError


# this file: it sets the compile options (numba's own cache key holds none of them), so it keys every cache
OPTIONS_SOURCE = pathlib.Path(__file__).resolve()
_CACHE_DIR_LOCK = threading.Lock()


@functools.cache  # find_spec reads the file system: ~40 us, and the hot paths ask on every batch
def available():
    """True when numba is installed (``pip install 'rprsym[fast]'``); nothing is imported."""
    return importlib.util.find_spec("numba") is not None


def chosen(variable, compiled, plain):
    """True where the compiled path is taken, by the environment variable `variable`: unset or empty,
    where numba is installed; the value `compiled`, always (MissingExtraError without numba); the value
    `plain`, never.  InvalidValueError for any other value (a typo must not choose silently)."""
    choice = os.environ.get(variable, "").strip().lower()
    if choice not in ("", compiled, plain):
        raise InvalidValueError(f"{variable} = {os.environ[variable]!r} must be {compiled}, {plain} or empty")
    if choice == compiled and not available():
        raise MissingExtraError(f"{variable} = {compiled} needs numba: pip install 'rprsym[fast]'")
    return choice != plain and available()


@functools.cache
def load():
    """The numba module, imported now (a few tenths of a second), or None where it is not installed."""
    try:
        import numba
    except ImportError:  # the extra is optional: every NumPy path needs none of this
        return None
    return numba


def cache_dir(sources):
    """numba's cache for functions compiled from `sources` (paths): ~/.cache/rprsym/numba-<hash of
    their bytes and of OPTIONS_SOURCE's> (XDG_CACHE_HOME).  Each file enters with its length, so that
    no two lists of contents hash alike."""
    digest = hashlib.sha256()
    for path in (OPTIONS_SOURCE, *sources):
        data = pathlib.Path(path).read_bytes()
        digest.update(len(data).to_bytes(8, "little") + data)
    digest = digest.hexdigest()[:16]
    home = pathlib.Path(os.environ.get("XDG_CACHE_HOME") or pathlib.Path.home() / ".cache")
    return home / "rprsym" / f"numba-{digest}"


def writable_cache_dir(sources):
    """cache_dir(sources) if it can be made and written, else None (no home, a read-only one)."""
    try:
        directory = cache_dir(sources)
        directory.mkdir(parents=True, exist_ok=True)
        tempfile.TemporaryFile(dir=directory).close()
        return str(directory)
    except (OSError, RuntimeError):
        return None


def njit(sources, **options):
    """A decorator: numba.njit(**options), cached in cache_dir(sources) (numba reads its CACHE_DIR as
    it decorates); the identity without numba (the functions stay plain Python)."""
    numba = load()
    if numba is None:
        return lambda function: function
    directory = writable_cache_dir(sources)

    def decorate(function):
        if directory is None:
            return numba.njit(cache=False, error_model="numpy", **options)(function)
        with _CACHE_DIR_LOCK:  # numba's CACHE_DIR is one global: two threads decorating must not mix theirs
            saved, numba.config.CACHE_DIR = numba.config.CACHE_DIR, directory
            try:
                return numba.njit(cache=True, error_model="numpy", **options)(function)
            finally:
                numba.config.CACHE_DIR = saved

    return decorate


def rebuilt(function, replacements):
    """`function` with some of its globals replaced ({name: object}; a module global may be replaced by
    a namespace module of compiled functions): the same code, calling what `replacements` gives."""
    scope = dict(function.__globals__)
    scope.update(replacements)
    out = types.FunctionType(function.__code__, scope, function.__name__, function.__defaults__, function.__closure__)
    out.__qualname__, out.__doc__, out.__module__ = function.__qualname__, function.__doc__, function.__module__
    return out


def namespace(name, functions):
    """A module object holding `functions` ({name: compiled function}), to replace a module global."""
    module = types.ModuleType(name)
    module.__dict__.update(functions)
    return module
