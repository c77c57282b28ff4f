"""Probe: random robots of any proportions, one random slice each, proved complete and checked by brute force.

    .venv/bin/python benchmarks/probe_slices.py [--robots 200] [--seed 0]

Each robot: a base drawn as in the tests, a platform 0.1 to 10 times the base (log-uniform), a slice
rho1 = (0.05 to 1.5) x L.  The slice is traced and its completeness proved (rprsym.singular.completeness);
independently, the brute-force sampler (rprsym.singular.sampling.grid_sample: det A sign changes on a
grid of the torus, bisected) gives singular points, and the largest distance from one of them to the
traced curves (densified every 2e-4 L) is the "miss", in units of L: a missing branch shows as a miss
of the order of the branch's size.  Prints one line per robot and a summary; exit 1 if any slice is
not proved complete or misses a brute-force point by more than MISS_RTOL.
"""

import argparse
import math
import sys
import time

import numpy as np
from scipy.spatial import cKDTree

from rprsym import Manipulator, Robot
from rprsym.core.errors import InvalidGeometryError
from rprsym.singular.sampling import grid_sample
from rprsym.singular.tracer import trace_slice

MISS_RTOL = 1e-2  # a brute-force point farther than this x L from the curves is a missed branch
DENSITY = 2e-4  # the traced chords are densified every DENSITY x L before the distance query


def draw(rng):
    """One random valid robot and its slice rho1."""
    m = draw_robot(rng)
    return m, rng.uniform(0.05, 1.5) * m.scale


def draw_robot(rng):
    """One random valid robot: a base as in the tests, a platform 0.1 to 10 times the base (log-uniform)."""
    while True:
        a2x, a3x, a3y = rng.uniform(3, 30), rng.uniform(-15, 30), rng.uniform(-20, 20)
        if math.hypot(a3x, a3y) < 1 or math.hypot(a3x - a2x, a3y) < 1:
            continue
        base = max(a2x, math.hypot(a3x, a3y), math.hypot(a3x - a2x, a3y))
        d1, d3, beta = rng.uniform(0.3, 1.0), rng.uniform(0.3, 1.0), rng.uniform(0.2, math.pi - 0.2)
        d2 = math.sqrt(d1**2 + d3**2 - 2 * d1 * d3 * math.cos(beta))
        k = 10 ** rng.uniform(-1, 1) * base / max(d1, d2, d3)
        try:
            return Manipulator(a2x, a3x, a3y, d1 * k, d2 * k, d3 * k, name="probe")
        except InvalidGeometryError:
            continue


def miss(m, s, brute):
    """The largest distance (units of L) from a brute-force point to the traced curves."""
    if not len(brute):
        return 0.0
    dense = []
    for b in s.branches:
        p = np.vstack([b.points, b.points[:1]])
        for a, c in zip(p[:-1], p[1:]):
            n = max(1, int(np.hypot(*(c - a)) / (DENSITY * m.scale)))
            dense.append(a + np.linspace(0, 1, n, endpoint=False)[:, None] * (c - a))
    if not dense:
        return math.inf
    return float(cKDTree(np.concatenate(dense)).query(brute)[0].max() / m.scale)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--robots", type=int, default=200)
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args(argv)
    rng = np.random.default_rng(args.seed)
    bad, worst, seconds = 0, 0.0, []
    for i in range(args.robots):
        m, rho1 = draw(rng)
        t = time.perf_counter()
        s = trace_slice(Robot(m), rho1)
        seconds.append(time.perf_counter() - t)
        gap = miss(m, s, grid_sample(Robot(m), rho1))
        worst = max(worst, gap)
        ratio = max(m.d1, m.d2, m.d3) / max(m.a2x, math.hypot(m.a3x, m.a3y), math.hypot(m.a3x - m.a2x, m.a3y))
        failed = s.status != "complete" or gap > MISS_RTOL
        bad += failed
        print(f"{i + 1:4d} platform/base {ratio:6.3f} rho1/L {rho1 / m.scale:5.3f} {s.status:9s} branches {len(s.branches):2d} "
              f"miss/L {gap:.1e} {seconds[-1]:.3f} s{'  FAILED ' + repr(m) if failed else ''}", flush=True)
    print(f"{args.robots - bad} of {args.robots} slices proved complete and within {MISS_RTOL:g} L of brute force; "
          f"largest miss {worst:.2e} L; slice + proof median {np.median(seconds):.3f} s, max {max(seconds):.3f} s")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
