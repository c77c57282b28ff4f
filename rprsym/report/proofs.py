"""The report's proofs: every certified claim of the report written as a proof file and checked.

`reproduce` computes with proof=True; here each proved result (a distance, a free or refuted box, a
largest cube, a complete slice, a mode change found or impossible) becomes proofs/<name>.json.gz (rprsym-proof/1), and
the independent checker (rprsym.proofs.checker) verifies each file once all are written, on a pool.  results.json lists
them (file, kind, claim, bytes, verdict, pieces: the same bytes every run); the check times go to
timings.json.
"""

import time

from ..core import output, proof_files, threads
from ..cubes import examples
from ..motion.evidence import mode_change_proof
from ..proofs import checker
from ..singular.evidence import slice_proof

FOLDER = "proofs"


PROVED = ("certified", "refuted")  # the statuses a certificate or a distance proves


def _safe_box(name, b):
    """A SafeBox's proofs: its distance, its certificate and (global search) its largest cube."""
    out = _distance(f"{name}-distance", "the exact distance at the center", b.distance)
    if b.certificate.status in PROVED:
        out.append((f"{name}-cube", f"the {b.shape} after the margin ({b.certificate.status})", b.certificate.proof))
    if b.optimality.status == "certified":
        out.append((f"{name}-largest-cube", "the largest cube over the range", b.optimality.proof))
    return out


def _distance(name, what, d):
    return [(name, what, d.proof)] if d is not None and d.status == "certified" else []


def _example(p, raw, e):
    out = []
    for step in examples.steps(e):
        r = raw.get(("example", e.name, step))
        if r is None:
            continue
        key = f"{e.name}-{step.replace('_', '-')}"
        if r.cube is not None:
            out += _safe_box(key, r.cube)
            continue
        out += _distance(f"{key}-distance", f"the exact distance ({step.replace('_', ' ')})", r.distance)
        if r.certificate is not None and r.certificate.status in PROVED:
            out.append((f"{key}-cube", f"the published cube after the margin ({r.certificate.status})", r.certificate.proof))
    return out


def _tolerance(name, summary, proofs):
    """The tolerance section's proofs: each margin-curve row's bounds of d_delta, the covered tolerance."""
    out = []
    for k, side, proof in proofs["curve"]:
        delta = summary["curve"][k]["delta"]
        what = (f"d_delta >= its lower bound at +-{delta:g} (free for every built robot)" if side == "lower" else
                f"d_delta <= its upper bound at +-{delta:g} (the witness robot's distance)")
        out.append((f"{name}-tolerance-{k + 1}-{side}", what, proof))
    for proof in proofs["covered"]:
        out.append((f"{name}-tolerance-covered", f"the cube d - s free for every robot built within +-{summary['covered'][0]:g}", proof))
    return out


def candidates(p, raw):
    """(name, what, proof or None) of every proved claim of the raw results, in report order."""
    out = _safe_box("optimum", raw[("optimum",)])
    for e in p.examples:
        out += _example(p, raw, e)
        if raw.get(("box", e.name)) is not None:
            out += _safe_box(f"{e.name}-box", raw[("box", e.name)])
        if raw.get(("tolerance", e.name)) is not None:
            out += _tolerance(e.name, *raw[("tolerance", e.name)])
    s = raw[("slice",)][0]
    if s.status == "complete":
        out.append(("slice", f"the slice rho1 = {s.rho1:g} is complete", slice_proof(p.robot, s)))
    _, _, pairs = raw[("motion",)]
    for m in pairs:
        if m.status in ("found", "impossible"):
            out.append((f"mode-change-{m.from_mode}-{m.to_mode}", f"modes {m.from_mode} -> {m.to_mode}: {m.status}",
                        mode_change_proof(p.robot, m)))
    return out


def write(p, raw, folder, workers=None):
    """Write every proof, then check each file on a pool of `workers` processes (default the CPU
    count; the checks are independent): (rows for results.json, {file: check seconds}, {file: bytes}).
    A proved claim without its proof file is listed with verdict "missing" (it would be a bug).  A row
    holds no number of the file (its claim, its size): their last digits depend on the machine, and
    results.json must not (rprsym.report.digits); `rprsym check FILE` prints the claim."""
    folder = output.directory(folder, "proof folder")
    folder.mkdir(parents=True, exist_ok=True)
    written = [(name, what, proof and proof_files.write(folder / f"{name}.json.gz", proof)) for name, what, proof in candidates(p, raw)]
    paths = [path for _, _, path in written if path]
    with threads.pool(min(threads.count(workers), max(len(paths), 1))) as pool:
        checked = dict(zip(paths, threads.ordered(pool, _check, paths)))
    rows, seconds, sizes = [], {}, {}
    for name, what, path in written:
        if not path:
            rows.append({"file": None, "name": name, "what": what, "kind": None, "verdict": "missing", "pieces": 0})
            continue
        file = f"{FOLDER}/{path.name}"
        v, seconds[file] = checked[path]
        sizes[file] = path.stat().st_size
        rows.append({"file": file, "name": name, "what": what, "kind": v.kind, "verdict": v.status, "pieces": v.pieces}
                    | ({} if v.status == "verified" else {"reason": v.reason}))
    return rows, seconds, sizes


def _check(path):
    """(the checker's Verdict on the file, its wall-clock seconds) -- run in a worker."""
    start = time.perf_counter()
    v = checker.check(path)
    return v, time.perf_counter() - start
