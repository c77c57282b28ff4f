"""`rprsym check`: proof files verified by the independent checker (rprsym.proofs.checker); the
--proof option of the commands that write them."""

from ..proofs import checker
from ..proofs import format as proof_format
from .tables import emit, table


def written(args, proof, status):
    """Write the proof (--proof) if there is one: the table row saying where, or why not."""
    if args.proof is None:
        return []
    if proof is None:
        return [("proof", f"none written: the status is {status}, not proved")]
    return [("proof", str(proof_format.write(args.proof, proof)))]


def cmd_check(args):
    """Exit 0 when every file verifies, 1 when one is rejected; a file that is not a proof exits 2 (its error)."""
    verdicts = [(path, checker.check(path)) for path in args.files]
    rows = [(path, v.status, v.kind, v.pieces, f"{v.seconds:.3f}", v.claim if v.status == "verified" else v.reason)
            for path, v in verdicts]
    lines = [f"{v.status}: {v.claim if v.status == 'verified' else v.reason} ({path})" for path, v in verdicts]
    payload = [{"file": path, "status": v.status, "kind": v.kind, "claim": v.claim, "reason": v.reason, "pieces": v.pieces,
                "seconds": v.seconds, "tightest": v.tightest} for path, v in verdicts]
    emit(args, payload, table(["file", "verdict", "kind", "pieces", "seconds", "claim or first failing piece"], rows)
         + "\n\n" + "\n".join(lines))
    return 0 if all(v.status == "verified" for _, v in verdicts) else 1
