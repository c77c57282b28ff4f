"""The checker's own reader of proof files: bytes in, a JSON object out, every limit stated and enforced.

Part of the independent checker (rprsym.proofs.checker): it shares nothing with the writers
(rprsym.core.proof_files), so a bug in how rprsym writes a proof cannot hide in how it is read.
Everything a file can make the checker do is bounded here, before any of it is used:

- the file is a regular file of at most MAX_FILE_BYTES (a FIFO or a device is refused without
  blocking), gzip-compressed or not (recognised by its magic bytes), decompressed to at most
  MAX_JSON_BYTES, one gzip member and nothing after it;
- the text is UTF-8 JSON: no NaN or Infinity literals, no duplicate keys, integers of at most
  MAX_INT_DIGITS digits, objects and arrays nested at most MAX_DEPTH deep (checked by an
  iterative walk; a deeper file is refused before any field is read);
- numbers are strings of two lexical forms (`hex_float`, `exact_decimal`), capped in length and
  magnitude, so no conversion can overflow or run long (a decimal with a 10^8 exponent is refused
  by its form, not evaluated).

Every violation is an InvalidProofError whose one-line message names the field (exit 2 in the CLI).
"""

import dataclasses
import os
import re
import stat
import zlib
from fractions import Fraction

from ..core.errors import InvalidProofError

FORMAT = "rprsym-proof/1"
MAX_FILE_BYTES = 64 << 20  # the file as stored
MAX_JSON_BYTES = 64 << 20  # the JSON text, decompressed (60 times the largest proof of `rprsym reproduce`)
MAX_DEPTH = 12  # nesting of objects and arrays (the format needs 6)
MAX_INT_DIGITS = 12  # a JSON integer: an index, a sign, a mode number
MAX_EXPONENT = 255  # a number's magnitude is below 2^256 (hexadecimal exponent at most +255)
MAX_INTEGER_DIGITS = 78  # an exact decimal's digits before the point (2^256 has 78)
MAX_FRACTION_DIGITS = 1100  # and after it (a double's exact decimal has at most 1074)

HEX_FLOAT = re.compile(r"-?0x[01]\.[0-9a-f]{1,13}p[+-][0-9]{1,4}")
EXACT_DECIMAL = re.compile(rf"(-?)([0-9]{{1,{MAX_INTEGER_DIGITS}}})(?:\.([0-9]{{1,{MAX_FRACTION_DIGITS}}}))?")


@dataclasses.dataclass(frozen=True)
class Exact:
    """An exact decimal of the file: its text as written and its value."""

    text: str
    value: Fraction


def read_file(path):
    """The proof object (a dict) in the file at `path`; InvalidProofError if it is not one."""
    return parse(_file_bytes(path), f"cannot read proof {str(path)!r}")


def parse(raw, source="the proof"):
    """The proof object in `raw` (bytes of a .json or .json.gz file); InvalidProofError if it is not one."""
    if not isinstance(raw, (bytes, bytearray)):
        raise InvalidProofError(f"{source}: a proof is bytes, got {type(raw).__name__}")
    if raw[:2] == b"\x1f\x8b":
        raw = _gunzip(raw, source)
    if len(raw) > MAX_JSON_BYTES:
        raise InvalidProofError(f"{source}: the JSON text is larger than {MAX_JSON_BYTES} bytes")
    try:
        text = bytes(raw).decode("utf-8")
    except UnicodeDecodeError as e:
        raise InvalidProofError(f"{source}: not UTF-8 text ({e.reason} at byte {e.start})") from None
    proof = _json(text, source)
    if not isinstance(proof, dict):
        raise InvalidProofError(f"{source}: not a proof (a JSON object), got a JSON {type(proof).__name__}")
    if proof.get("format") != FORMAT:
        raise InvalidProofError(f"{source}: not an {FORMAT} proof (its \"format\" is {shown(proof.get('format'))})")
    return proof


def hex_float(text, where):
    """The float written as `float.hex` writes it (its one canonical spelling), finite, |x| < 2^256."""
    if not isinstance(text, str):
        raise InvalidProofError(f"{where}: a number must be a hexadecimal string such as \"0x1.1000000000000p+4\", got {shown(text)}")
    if len(text) > 24 or not HEX_FLOAT.fullmatch(text):
        raise InvalidProofError(f"{where}: {shown(text)} is not a number in float.hex form (\"-0x1.<13 hex digits>p+<exponent>\")")
    exponent = int(text.rsplit("p", 1)[1])
    if exponent > MAX_EXPONENT:
        raise InvalidProofError(f"{where}: {shown(text)} is beyond the format's magnitude 2^{MAX_EXPONENT + 1}")
    value = float.fromhex(text) if exponent >= -1022 else None
    if value is None or value.hex() != text:
        raise InvalidProofError(f"{where}: {shown(text)} is not a double's canonical float.hex spelling")
    return value


def exact_decimal(text, where):
    """A plain decimal string (digits, an optional point and sign; no exponent), |x| < 2^256: an Exact."""
    if not isinstance(text, str):
        raise InvalidProofError(f"{where}: a length must be a decimal string such as \"16.54\", got {shown(text)}")
    match = EXACT_DECIMAL.fullmatch(text)
    if match is None:
        raise InvalidProofError(f"{where}: {shown(text)} is not a plain decimal (digits and a point, at most "
                                f"{MAX_INTEGER_DIGITS} before and {MAX_FRACTION_DIGITS} after it, no exponent)")
    sign, whole, fraction = match.groups()
    value = Fraction(int(whole + (fraction or "")), 10 ** len(fraction or "")) * (-1 if sign else 1)
    if abs(value) >= 2 ** (MAX_EXPONENT + 1):
        raise InvalidProofError(f"{where}: {shown(text)} is beyond the format's magnitude 2^{MAX_EXPONENT + 1}")
    return Exact(text, value)


def _file_bytes(path):
    """At most MAX_FILE_BYTES + 1 bytes of a regular file, opened without blocking on a FIFO."""
    try:
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0))
    except (OSError, TypeError, ValueError) as e:
        raise InvalidProofError(f"cannot read proof {str(path)!r}: {getattr(e, 'strerror', None) or e}") from None
    try:
        if not stat.S_ISREG(os.fstat(fd).st_mode):
            raise InvalidProofError(f"cannot read proof {str(path)!r}: not a regular file")
        with os.fdopen(fd, "rb", closefd=False) as f:
            raw = f.read(MAX_FILE_BYTES + 1)
    except OSError as e:
        raise InvalidProofError(f"cannot read proof {str(path)!r}: {e.strerror or e}") from None
    finally:
        os.close(fd)
    if len(raw) > MAX_FILE_BYTES:
        raise InvalidProofError(f"cannot read proof {str(path)!r}: a proof file is at most {MAX_FILE_BYTES} bytes")
    return raw


def _gunzip(raw, source):
    """One gzip member, decompressed to at most MAX_JSON_BYTES (a bomb is refused as it expands)."""
    inflate = zlib.decompressobj(wbits=16 + zlib.MAX_WBITS)
    try:
        out = inflate.decompress(bytes(raw), MAX_JSON_BYTES + 1)
    except zlib.error as e:
        raise InvalidProofError(f"{source}: not a valid gzip file ({e})") from None
    if len(out) > MAX_JSON_BYTES:
        raise InvalidProofError(f"{source}: expands past {MAX_JSON_BYTES} bytes")
    if not inflate.eof or inflate.unused_data:
        raise InvalidProofError(f"{source}: a gzip file that is truncated or has data after its end")
    return out


def _json(text, source):
    import json  # here, not at the top: the reader's only use of it

    def no_constants(name):
        raise ValueError(f"{name} is not JSON")

    def no_duplicates(pairs):
        keys = [k for k, _ in pairs]
        if len(set(keys)) != len(keys):
            raise ValueError(f"a duplicate key {next(k for k in keys if keys.count(k) > 1)!r}")
        return dict(pairs)

    def integer(digits):
        if len(digits.lstrip("-")) > MAX_INT_DIGITS:
            raise ValueError(f"an integer of more than {MAX_INT_DIGITS} digits")
        return int(digits)

    try:
        value = json.loads(text, parse_constant=no_constants, object_pairs_hook=no_duplicates, parse_int=integer)
    except RecursionError:
        raise InvalidProofError(f"{source}: JSON nested deeper than the format's {MAX_DEPTH} levels") from None
    except ValueError as e:
        raise InvalidProofError(f"{source}: not valid JSON ({e})") from None
    _check_depth(value, source)
    return value


def _check_depth(value, source):
    """Objects and arrays nested at most MAX_DEPTH deep: an iterative walk (no recursion on the depth)."""
    stack = [(value, 1)]
    while stack:
        item, depth = stack.pop()
        children = item.values() if isinstance(item, dict) else item if isinstance(item, list) else ()
        for child in children:
            if isinstance(child, (dict, list)):
                if depth + 1 > MAX_DEPTH:
                    raise InvalidProofError(f"{source}: JSON nested deeper than the format's {MAX_DEPTH} levels")
                stack.append((child, depth + 1))


def shown(value):
    """A value of the file as an error message shows it: its repr, cut to 40 characters."""
    text = repr(value)
    return text if len(text) <= 40 else text[:37] + "..."
