"""The rows of issue 36's target table, timed in one process on the paper's robot.

Run ``python benchmarks/targets.py`` (prints JSON).  To compare two versions, run it in each
checkout (``PYTHONPATH=<checkout> python <checkout>/benchmarks/targets.py``) on the same machine,
one after the other: the rows are wall times, so only such pairs are comparable.
"""

import json
import tempfile
import time

import numpy as np

from rprsym import Manipulator, Robot
from rprsym.cubes import optimum
from rprsym.design.sweep import sweep
from rprsym.distance import index
from rprsym.distance.exact import exact_distance
from rprsym.distance.robust import robust_distance
from rprsym.report import reproduce
from rprsym.singular.tracer import trace_slice


def best(f, repeat):
    """Best wall time of `repeat` calls (s) and the last result."""
    times, out = [], None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = f()
        times.append(time.perf_counter() - t0)
    return min(times), out


def main():
    m = Manipulator.paper()
    L = m.scale
    out = {}
    robot = Robot(m)
    out["index build s (2 processes)"], _ = best(lambda: index.build(robot, (0.0, 3.5 * L), workers=2), 1)
    rng = np.random.default_rng(0)
    centers = [np.array(c) for c in [(35, 25, 45), (30, 50, 35)]] + list(rng.uniform(15, 45, (30, 3)))
    for c in centers:
        exact_distance(robot, c, certify=False)  # warm: every tile they need is built
    out["exact distance uncertified, warm, median ms"] = 1e3 * float(np.median([best(lambda: exact_distance(robot, c, certify=False), 1)[0] for c in centers]))
    out["exact distance certified, warm, median of 12 s"] = float(np.median([best(lambda: exact_distance(robot, c), 1)[0] for c in centers[:12]]))
    out["exact distance certified, new Robot s"], _ = best(lambda: exact_distance(Robot(m), (35, 25, 45)), 3)
    out["slice rho1 = 17 proved complete s"], s = best(lambda: trace_slice(Robot(m), 17.0), 3)
    out["slice status"] = s.status
    out["largest cube over the default range, 1e-4 L, warm index s"], o = best(lambda: optimum.largest_cube(robot, (35, 25, 45)), 1)
    out["largest cube: boxes of centers, gap"] = [o.center_boxes, o.gap]
    out["robust distance at (20, 20, 20), +-1e-3 L s"], d = best(lambda: robust_distance(robot, (20, 20, 20), 1e-3 * L), 2)
    out["robust distance: bounds, status"] = [d.lower, d.upper, d.status]
    rows = sweep({"d1": [17.04]}, backend="serial", progress=False)
    out["design sweep, one geometry (d1 = 17.04), serial s"] = float(rows[0]["seconds"])
    with tempfile.TemporaryDirectory() as tmp:
        out["reproduce without the PDF, all cores s"], _ = best(lambda: reproduce(out=tmp, progress=False, pdf=False), 1)
    print(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
