"""Real proofs of every kind, written by the search code, for the tests that attack the checker.

`sample(name)` makes one (once per process) and returns a fresh deep copy; `NAMES` lists them: every
kind, and the node kinds a largest cube's tree can hold (the small `inside` range has splits, O, W,
U and F leaves; the ridge around Example 1's optimum has K leaves; the edge contact's distance has F
leaves in its cover, proved by KKT aggregates).
"""

import copy
import functools

import numpy as np
from conftest import PAPER_ROBOT

CENTER = (41.6655, 24.8045, 44.1449)  # Example 1's optimum (to 4 decimals): d = 7.0569
EDGE_CENTER = (20.26966861807677, 40.8953676704966, 31.24383660747275)  # d = 2.96986, an edge contact
Q = np.array([17.0, 16.2, 16.6])  # a 6-mode joint vector of the slice rho1 = 17
CUSP = np.array([15.96297361832481, 26.596306885952036])  # a cusp of that slice

NAMES = ("free box", "singular point in box", "distance", "largest cube", "largest cube K", "motion", "mode change",
         "aspects", "slice complete", "robust free box")


def sample(name):
    """A fresh copy of the real proof `name` (one of NAMES)."""
    return copy.deepcopy(_made(name))


@functools.cache
def _made(name):
    from rprsym import direct_kinematics
    from rprsym.cubes.optimum import largest_cube
    from rprsym.distance.certificates import certify_box
    from rprsym.distance.exact import exact_distance
    from rprsym.distance.robust import certify_robust
    from rprsym.model.tolerance import Tolerance
    from rprsym.motion import mode_change, tracking
    from rprsym.motion.evidence import mode_change_proof, motion_proof
    from rprsym.singular.evidence import slice_proof
    from rprsym.singular.tracer import trace_slice

    robot = PAPER_ROBOT
    if name == "free box":
        return certify_box(robot, CENTER, [6.0] * 3, proof=True).proof
    if name == "singular point in box":
        return certify_box(robot, CENTER, [7.2] * 3, proof=True).proof
    if name == "distance":
        return exact_distance(robot, EDGE_CENTER, proof=True).proof
    if name == "largest cube":
        return largest_cube(robot, bounds=[(3.0, 13.0), (8.0, 12.0), (3.0, 13.0)], inside=True, tolerance=0.2, proof=True).proof
    if name == "largest cube K":
        return largest_cube(robot, bounds=[(41.0, 43.0), (24.0, 26.0), (43.0, 45.0)], tolerance=0.01, proof=True).proof
    if name == "motion":
        path = np.array([Q, Q + [0.0, 0.3, -0.2], Q + [0.2, 0.5, 0.0]])
        return motion_proof(robot, tracking.track(robot, path, start_mode=1))
    if name == "mode change":
        loop = mode_change.circle(17.0, CUSP, Q, 1.0, -1)
        return motion_proof(robot, tracking.track(robot, loop, start_mode=2), changes_mode=True)
    if name == "aspects":
        modes = direct_kinematics(robot, Q)
        k, m = next((i, j) for i in range(1, 7) for j in range(i + 1, 7) if modes[i - 1].det_sign != modes[j - 1].det_sign)
        return mode_change_proof(robot, mode_change.mode_change(robot, Q, k, m))
    if name == "slice complete":
        return slice_proof(robot, trace_slice(robot, 17.0))
    if name == "robust free box":
        # +-1e-2 L at half-width 5: the whole box of robots needs 4440 sub-boxes, each half 4306-4308, so
        # a budget of 4375 makes the search halve it once (tree "SCC")
        tolerance = Tolerance.uniform(1e-2 * robot.length_scale)
        return certify_robust(robot, CENTER, [5.0] * 3, tolerance, max_splits=2, max_subboxes=4375, proof=True).proof
    raise KeyError(name)
