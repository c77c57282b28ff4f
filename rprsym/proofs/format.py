"""The proof file format rprsym-proof/1: numbers written exactly, files read and written whole.

A proof is one JSON object (optionally gzip-compressed, `.json.gz`):

    {"format": "rprsym-proof/1", "claim": {...}, "evidence": {...}}

Floats are written as their exact hexadecimal form (`float.hex`, e.g. "0x1.1p+4"), so nothing is
lost to decimal rounding; the geometry is written as the exact decimal values of its six lengths, which
the checker reads into balls enclosing those decimals (exact points when they are floats).  docs/proof-format.md describes every kind.
The search code writes proofs with these helpers; the checker (rprsym.proofs.checker) reads them
with its own parsing and trusts nothing else of the search.
"""

import decimal
import gzip
import json
import pathlib

from ..core import output
from ..core.errors import InvalidProofError

FORMAT = "rprsym-proof/1"
GEOMETRY_FIELDS = ("a2x", "a3x", "a3y", "d1", "d2", "d3")


def hexes(values):
    """Floats (any iterable) as exact hexadecimal strings."""
    return [float(v).hex() for v in values]


def geometry(manipulator):
    """The claim's geometry: each length as the exact decimal value of the float the computation used
    (a TOML's "16.54" is the float 16.5399999999999991473...; the proof is about that robot)."""
    return {f: str(decimal.Decimal(float(getattr(manipulator, f)))) for f in GEOMETRY_FIELDS}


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


def read(path):
    """The proof object in `path` (.json or .json.gz); InvalidProofError if it is not one."""
    path = pathlib.Path(path)
    try:
        raw = path.read_bytes()
        if raw[:2] == b"\x1f\x8b":
            raw = gzip.decompress(raw)
        proof = json.loads(raw.decode())
    except (OSError, EOFError, ValueError, UnicodeDecodeError) as e:
        raise InvalidProofError(f"cannot read proof {str(path)!r}: {e}") from None
    if not isinstance(proof, dict) or proof.get("format") != FORMAT:
        raise InvalidProofError(f"{str(path)!r} is not an {FORMAT} proof (its \"format\" is {proof.get('format') if isinstance(proof, dict) else None!r})")
    if not isinstance(proof.get("claim"), dict) or not isinstance(proof.get("evidence"), dict):
        raise InvalidProofError(f"{str(path)!r} has no claim or no evidence object")
    return proof
