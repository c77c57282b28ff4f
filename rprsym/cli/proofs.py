"""`rprsym check`: proof files verified by the independent checker (rprsym.proofs.checker); the
--proof option of the commands that write them."""

import sys

from ..core import proof_files
from ..core.errors import InvalidProofError, UsageError
from ..model.geometry import Manipulator
from ..model.tolerance import Tolerance
from ..proofs import checker
from .tables import emit, table


def written(args, proof, status):
    """Write the proof (--proof) if there is one: the table row saying where, or why not."""
    if args.proof is None:
        return []
    if proof is None:
        return [("proof", f"none written: the status is {status}, not proved")]
    return [("proof", str(proof_files.write(args.proof, proof)))]


def cmd_check(args):
    """Exit 0 when every file verifies (and implies what --geometry and --expect state), 1 when one is
    rejected, 2 when one is not a proof (one line on stderr for each such file)."""
    geometry = Manipulator.from_toml(args.geometry) if args.geometry else None
    tolerance = Tolerance.from_toml(args.geometry) if args.geometry else None
    expect = expectations(args.expect or [])
    verdicts, malformed = [], []
    for path in args.files:
        try:
            verdicts.append((path, checker.check(path, geometry, expect, tolerance)))
        except InvalidProofError as e:
            if len(args.files) == 1:
                raise
            malformed.append(path)
            print(f"rprsym: error: {path}: {e}", file=sys.stderr)
    rows = [(path, v.status, v.kind, v.pieces, f"{v.seconds:.3f}", v.claim if v.status == "verified" else v.reason)
            for path, v in verdicts]
    lines = [f"{v.status}: {v.claim if v.status == 'verified' else v.reason}\n  robot: {v.robot} ({path})" for path, v in verdicts]
    payload = [{"file": path, "status": v.status, "kind": v.kind, "claim": v.claim, "reason": v.reason, "pieces": v.pieces,
                "seconds": v.seconds, "tightest": v.tightest, "geometry": v.geometry} for path, v in verdicts]
    payload += [{"file": path, "status": "malformed"} for path in malformed]
    emit(args, payload, table(["file", "verdict", "kind", "pieces", "seconds", "claim or first failing piece"], rows)
         + "\n\n" + "\n".join(lines))
    if malformed:
        return 2
    return 0 if all(v.status == "verified" for _, v in verdicts) else 1


def expectations(items):
    """--expect FIELD=VALUE options as a mapping (UsageError for one without "=" or a field given twice)."""
    out = {}
    for item in items:
        key, sep, value = item.partition("=")
        key = key.strip()
        if not sep or not key:
            raise UsageError(f"--expect {item!r}: give FIELD=VALUE, e.g. --expect kind=free-box --expect half_widths=5,5,5")
        if key in out:
            raise UsageError(f"--expect {key} is given twice")
        out[key] = value.strip()
    return out
