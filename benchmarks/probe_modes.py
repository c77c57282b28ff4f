"""Probe: mode changes on random robots nobody tuned for, every same-aspect pair at a rich joint vector.

    .venv/bin/python benchmarks/probe_modes.py [--robots 20] [--seed 0] [--out rows.jsonl]

Each robot: a base drawn as in the tests, a platform 0.1 to 10 times the base (log-uniform), every length
scaled by 10^u (u uniform in [-3, 3]: units from 1e-3 to 1e3).  Its joint vector: on the slice rho1 = f L
(f uniform in [0.3, 1.5]), a grid of 120 x 120 joint vectors (rho2, rho3) over the slice's curves is
classified by the direct kinematics, and the grid point with the most modes (4 or 6) farthest from any
point of another count is taken -- a choice that uses neither the regions nor the planner.  Then every
pair of its modes of one aspect is given to rprsym.motion.mode_change.connections, and each found change's
proof is verified by the independent checker.  Prints one line per robot, then found / pairs in all, the
time per mode change and per joint vector; with --out, one JSON row per robot.
"""

import argparse
import json
import sys
import time

import numpy as np
from probe_slices import draw_robot
from scipy import ndimage

from rprsym import Manipulator, Robot
from rprsym.kinematics.direct import direct_kinematics, direct_kinematics_batch
from rprsym.motion import mode_change
from rprsym.motion.evidence import mode_change_proof
from rprsym.proofs import checker
from rprsym.singular.tracer import trace_slice

GRID = 120


def draw(rng):
    """One random valid robot (probe_slices.draw_robot: any proportions), every length scaled by 10^u
    (u uniform in [-3, 3]: any unit), and its slice rho1."""
    m = draw_robot(rng)
    unit = 10 ** rng.uniform(-3, 3)
    m = Manipulator(*(getattr(m, f) * unit for f in ("a2x", "a3x", "a3y", "d1", "d2", "d3")), name="probe")
    return m, rng.uniform(0.3, 1.5) * m.scale


def rich_joint_vector(robot, rho1):
    """The grid joint vector of the slice with the most modes (>= 4), farthest from another count; or None."""
    s = trace_slice(robot, rho1)
    if not s.branches:
        return None
    pts = s.points
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    r2, r3 = (np.linspace(max(lo[i], 0) + 1e-9, hi[i], GRID) for i in (0, 1))
    R2, R3 = np.meshgrid(r2, r3, indexing="ij")
    q = np.column_stack([np.full(R2.size, rho1), R2.ravel(), R3.ravel()])
    counts = direct_kinematics_batch(robot, q).count.reshape(R2.shape)
    most = counts.max()
    if most < 4:
        return None
    depth = ndimage.distance_transform_edt(counts == most)
    i, j = np.unravel_index(np.argmax(depth), depth.shape)
    return np.array([rho1, r2[i], r3[j]])


def probe(m, rho1):
    robot = Robot(m)
    q = rich_joint_vector(robot, rho1)
    if q is None:
        return {"robot": list(map(float, (m.a2x, m.a3x, m.a3y, m.d1, m.d2, m.d3))), "rho": None}
    modes = direct_kinematics(robot, q)
    start = time.perf_counter()
    pairs = [c for c in mode_change.connections(robot, q) if c.aspects[0] == c.aspects[1]]
    seconds = time.perf_counter() - start
    verified = sum(checker.check_proof(mode_change_proof(robot, c)).status == "verified" for c in pairs if c.status == "found")
    return {"robot": list(map(float, (m.a2x, m.a3x, m.a3y, m.d1, m.d2, m.d3))), "rho": q.tolist(), "modes": len(modes),
            "pairs": len(pairs), "found": sum(c.status == "found" for c in pairs), "verified": verified, "seconds": seconds,
            "strategies": [getattr(c, "strategy", None) for c in pairs], "undecided": [c.reason for c in pairs if c.status != "found"]}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--robots", type=int, default=20)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--out", help="one JSON row per robot")
    args = ap.parse_args(argv)
    rng = np.random.default_rng(args.seed)
    rows = []
    for n in range(args.robots):
        m, rho1 = draw(rng)
        row = probe(m, rho1)
        rows.append(row)
        if row["rho"] is None:
            print(f"{n:3d}  no joint vector with 4 or more modes on the slice rho1 = {rho1 / m.scale:.3f} L")
            continue
        print(f"{n:3d}  {row['modes']} modes, {row['found']}/{row['pairs']} same-aspect pairs found, {row['verified']} proofs verified, "
              f"{row['seconds']:.1f} s  ({', '.join(str(s) for s in row['strategies'])})", flush=True)
    done = [r for r in rows if r["rho"] is not None]
    found, pairs = sum(r["found"] for r in done), sum(r["pairs"] for r in done)
    secs = sum(r["seconds"] for r in done)
    print(f"found {found}/{pairs} same-aspect pairs at {len(done)} joint vectors ({len(rows) - len(done)} robots without one); "
          f"{sum(r['verified'] for r in done)} proofs verified; {secs / max(pairs, 1):.2f} s per pair, "
          f"{secs / max(len(done), 1):.1f} s per joint vector")
    if args.out:
        with open(args.out, "w") as f:
            f.writelines(json.dumps(r) + "\n" for r in rows)
    return 0 if found == pairs else 1


if __name__ == "__main__":
    sys.exit(main())
