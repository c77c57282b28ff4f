"""`rprsym path` and `rprsym mode-change`: certified tracking along a joint path, and non-singular
assembly-mode changes; their figures and animations."""

import sys

from ..core import proof_files
from ..core.jsonable import plain
from ..motion import tracking, waypoints
from ..motion.evidence import mode_change_proof, motion_proof
from ..motion.mode_change import mode_change
from ..plotting import files
from ..plotting import motion as motion_plots
from ..singular.regions import mode_regions
from ..singular.tracer import trace_slice
from .proofs import written
from .tables import emit, robot_of, table, vector

REGION_GRID = 120  # cells per axis of the mode regions drawn under a motion


def motion_rows(motion):
    """The table rows of a tracked motion."""
    c = motion.crossing
    return [("status", motion.status + (" (certified)" if motion.certified else "")),
            ("start mode", motion.start_mode), ("end mode", motion.end_mode if motion.end_mode else "-"),
            ("end pose (x, y, alpha)", vector(motion.end_pose, 6)),
            ("min closeness sigma_min(N)", f"{motion.min_closeness:.6g}"),
            ("|det A| certified >=", f"{motion.det_a_bound:.6g}"),
            ("certified steps (rejected)", f"{motion.steps} ({motion.rejected})"),
            ("crossing s, rho", "-" if c is None else f"s = {c.s:.9g}, rho = {vector(c.rho, 6)}"),
            ("crossing pose", "-" if c is None else vector(c.pose, 6))] + ([("reason", motion.reason)] if motion.reason else [])


def check_outputs(args):
    """--plot, --animate and --proof, checked before the work."""
    if args.proof is not None:
        proof_files.check_path(args.proof)
    if args.plot is not None:
        files.check_path(args.plot)
    if args.animate is not None:
        motion_plots.check_gif(args.animate)


def write_outputs(args, robot, motion):
    """--plot and --animate of a tracked motion."""
    if args.plot is not None:
        s = trace_slice(robot, float(motion.waypoints[0][0]))
        files.save(motion_plots.motion_figure(robot.manipulator, motion, s, mode_regions(s, grid=REGION_GRID)), args.plot)
    if args.animate is not None:
        motion_plots.animation_gif(robot.manipulator, motion, args.animate)


def cmd_path(args):
    robot = robot_of(args)
    check_outputs(args)
    w = waypoints.read_csv(args.waypoints)
    motion = tracking.track(robot, w, start_mode=args.start_mode, start_pose=args.start_pose, progress=not args.json)
    write_outputs(args, robot, motion)
    rows = motion_rows(motion) + written(args, motion_proof(robot, motion), motion.status)
    emit(args, {**plain(motion), **({"proof": rows[-1][1]} if args.proof else {})},
         f"tracked motion along {len(w)} waypoints\n" + table(["quantity", "value"], rows))
    return 0


def cmd_mode_change(args):
    robot = robot_of(args)
    check_outputs(args)
    rho = [args.rho1, args.rho2, args.rho3]
    plan = mode_change(robot, rho, args.from_mode, args.to_mode)
    rows = [("status", plan.status), ("reason", plan.reason), ("aspects (det A signs)", f"{plan.aspects[0]:+d}, {plan.aspects[1]:+d}"),
            ("loop", plan.loop or "-"), ("loops screened", plan.searched)]
    if plan.motion is not None:
        rows += motion_rows(plan.motion)
        write_outputs(args, robot, plan.motion)
    elif args.plot is not None or args.animate is not None:
        print(f"rprsym: note: no figure written: the mode change is {plan.status}, there is no motion to draw", file=sys.stderr)
    rows += written(args, mode_change_proof(robot, plan), plan.status)
    emit(args, {**plain(plan), **({"proof": rows[-1][1]} if args.proof else {})}, f"assembly-mode change {plan.from_mode} -> {plan.to_mode} at rho = {rho}\n" + table(["quantity", "value"], rows))
    return 0
