"""Proof files of motions (rprsym-proof/1): a tracked motion's chained Krawczyk boxes ("motion") and
two configurations of opposite aspects ("aspects"), for `rprsym check` (docs/proof-format.md)."""

from ..core import proof_files


def motion_proof(robot, motion, changes_mode=False):
    """The proof of a regular Motion (rprsym.motion.tracking.track): kind "motion", the start box,
    every certified step (segment, t0, t1, pose box) and the end box; with `changes_mode` it also
    claims that the closed path ends at another assembly mode.  None unless the motion is regular."""
    if motion.status != "regular" or motion.start_box is None or motion.end_box is None:
        return None
    claim = {"kind": "motion", "geometry": proof_files.geometry(robot.manipulator),
             "waypoints": [proof_files.hexes(q) for q in motion.waypoints], "start_box": _box(motion.start_box),
             "end_box": _box(motion.end_box), "changes_mode": bool(changes_mode),
             "labels": {"start_mode": motion.start_mode, "end_mode": motion.end_mode}}
    steps = [[int(k), float(t0).hex(), float(t1).hex(), proof_files.hexes(mid), proof_files.hexes(rad)]
             for k, t0, t1, mid, rad in motion.trail]
    return proof_files.document(claim, {"steps": steps})


def aspects_proof(robot, configurations, labels=None):
    """The proof that two configurations have opposite aspects: kind "aspects", each given as (joint
    vector, ModeBox of rprsym.kinematics.verified: its pose box, the one solution there)."""
    claim = {"kind": "aspects", "geometry": proof_files.geometry(robot.manipulator),
             "configurations": [{"rho": proof_files.hexes(rho), "mid": proof_files.hexes(b.center), "rad": proof_files.hexes(b.radius)}
                                for rho, b in configurations], "labels": labels or {}}
    return proof_files.document(claim, {})


def mode_change_proof(robot, change):
    """The proof of a ModeChange (rprsym.motion.mode_change): "found" by its certified loop
    (a "motion" that changes mode), "impossible" by the two modes' boxes ("aspects"); else None."""
    labels = {"from_mode": change.from_mode, "to_mode": change.to_mode}
    if change.status == "found":
        return motion_proof(robot, change.motion, changes_mode=True)
    if change.status == "impossible":
        return aspects_proof(robot, [(change.rho, b) for b in change.boxes], labels)
    return None


def _box(box):
    mid, rad = box
    return [proof_files.hexes(mid), proof_files.hexes(rad)]
