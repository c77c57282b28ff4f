"""Output files and folders: checked before the work starts, written atomically.

`file` and `directory` refuse, with one line naming the path, what cannot be written: an empty
path, a directory where a file should go, a path under a file, a folder or file that is not
writable, an unknown suffix.  `atomic` writes to a temporary name beside the target and renames it
into place only when the writing succeeded, so an interrupted or failed run never leaves a
half-written file.
"""

import contextlib
import os
import pathlib
import tempfile

from .errors import InvalidOutputError


def _path(path, what):
    if path is None or (isinstance(path, (str, bytes)) and not path) or not isinstance(path, (str, os.PathLike)):
        raise InvalidOutputError(f"{what} must be a path, got {path!r}")
    return pathlib.Path(path)


def _probe(folder, what):
    """Create and remove a scratch folder in `folder`: the one test that also holds for root
    (os.access says yes to root everywhere, yet /proc or a read-only mount refuse)."""
    try:
        os.rmdir(tempfile.mkdtemp(prefix=".rprsym-probe-", dir=folder))
    except OSError as e:
        raise InvalidOutputError(f"cannot write {what} ({folder}: {e.strerror or e})") from None


def _creatable(folder, what):
    """The nearest existing ancestor of `folder` must be a directory we can write into."""
    for ancestor in (folder, *folder.parents):
        if ancestor.exists():
            if not ancestor.is_dir():
                raise InvalidOutputError(f"cannot write {what} under {ancestor}: it is a file")
            _probe(ancestor, what)
            return
    raise InvalidOutputError(f"cannot write {what}: no existing folder above {folder}")


def file(path, suffixes=None, what="output file"):
    """A writable file path (its folder may not exist yet); `suffixes`: the allowed endings (lower case)."""
    p = _path(path, what)
    if suffixes is not None and p.suffix.lower() not in suffixes:
        raise InvalidOutputError(f"unknown format {p.suffix!r} for {p}: use {', '.join(sorted(suffixes))}")
    if p.is_dir():
        raise InvalidOutputError(f"cannot write {what} {p}: it is a directory")
    if p.exists() and not os.access(p, os.W_OK):
        raise InvalidOutputError(f"cannot write {what} {p}: permission denied")
    _creatable(p.parent, f"{what} {p}")
    return p


def directory(path, what="output folder"):
    """A folder that exists and is writable, or can be created."""
    p = _path(path, what)
    if p.exists():
        if not p.is_dir():
            raise InvalidOutputError(f"cannot write into {what} {p}: it is a file")
        _probe(p, f"into {what} {p}")
        return p
    _creatable(p.parent, f"{what} {p}")
    return p


@contextlib.contextmanager
def atomic(path):
    """Yield a temporary path beside `path` (same suffix); on success it replaces `path`, on failure it is removed."""
    path = pathlib.Path(path)
    tmp = path.with_name(f".{path.stem}.{os.getpid()}.partial{path.suffix}")
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        yield tmp
        os.replace(tmp, path)
    except OSError as e:
        # A disk that fills up or a folder removed during the work: one line, not a traceback.
        raise InvalidOutputError(f"cannot write {path}: {e.strerror or e}") from None
    finally:
        with contextlib.suppress(OSError):
            tmp.unlink(missing_ok=True)


def write_text(path, text):
    """Write text to `path` atomically; returns the path."""
    with atomic(path) as tmp:
        tmp.write_text(text, encoding="utf-8")
    return pathlib.Path(path)
