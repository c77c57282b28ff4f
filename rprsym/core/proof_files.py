"""Writing proof files (rprsym-proof/1): numbers written exactly, files written atomically.

A proof is one JSON object, optionally gzip-compressed (`.json.gz`):

    {"format": "rprsym-proof/1", "claim": {...}, "evidence": {...}}

Floats are written as `float.hex` writes them (e.g. "0x1.1000000000000p+4" for 17.0), so nothing is
lost to decimal rounding; the geometry as the exact decimal values of its six lengths.  The search
code (distance, cubes, singular, motion) writes its proofs with these helpers; the independent
checker (rprsym.proofs) reads them with a strict reader of its own (rprsym.proofs.reader) and shares
nothing with this module.  docs/proof-format.md specifies every kind.
"""

import decimal
import gzip
import json
import pathlib

from . import output
from .errors import InvalidProofError

FORMAT = "rprsym-proof/1"
GEOMETRY_FIELDS = ("a2x", "a3x", "a3y", "d1", "d2", "d3")


def hexes(values):
    """Floats (any iterable) as exact hexadecimal strings, e.g. ``hexes([17.0]) == ["0x1.1000000000000p+4"]``."""
    return [float(v).hex() for v in values]


def geometry(manipulator):
    """The claim's geometry: each length as the exact decimal value of the float the computation used
    (a TOML's "16.54" is the float 16.5399999999999991473...; the proof is about that robot).
    `manipulator` is anything with the six attributes a2x, a3x, a3y, d1, d2, d3 (a Manipulator, a
    Tolerance)."""
    return {f: format(decimal.Decimal(float(getattr(manipulator, f))), "f") for f in GEOMETRY_FIELDS}


def check_path(path):
    """A proof file path, checked before the work: a writable .json or .json.gz file."""
    p = output.file(path, {".json", ".gz"}, "proof file")
    if p.suffix.lower() == ".gz" and not p.name.lower().endswith(".json.gz"):
        raise InvalidProofError(f"a compressed proof file must end in .json.gz, got {p.name!r}")
    return p


def document(claim, evidence):
    """The proof object of a claim and its evidence."""
    return {"format": FORMAT, "claim": claim, "evidence": evidence}


def write(path, proof):
    """Write a proof to `path` atomically: gzip-compressed when the name ends in .gz."""
    path = pathlib.Path(path)
    text = json.dumps(proof, sort_keys=True, separators=(",", ":"), allow_nan=False) + "\n"
    with output.atomic(path) as tmp:
        tmp.write_bytes(gzip.compress(text.encode(), mtime=0) if path.suffix == ".gz" else text.encode())
    return path
