"""`rprsym path` and `rprsym mode-change`: certified tracking along a joint path, and non-singular
assembly-mode changes; their figures and animations."""

import pathlib
import sys

from ..core import output, proof_files
from ..core.errors import UsageError
from ..core.jsonable import plain
from ..kinematics.direct import direct_kinematics
from ..motion import graph, mode_map, tracking, waypoints
from ..motion.evidence import mode_change_proof, motion_proof
from ..motion.mode_change import mode_change
from ..plotting import files
from ..plotting import modes as modes_plots
from ..plotting import motion as motion_plots
from ..singular.regions import mode_regions
from ..singular.tracer import trace_slice
from .proofs import written
from .tables import emit, in_unit, joint_range, robot_of, table, value_header, vector


def motion_rows(motion, first="status"):
    """The table rows of a tracked motion; `first` names its status row."""
    c = motion.crossing
    return [(first, motion.status + (" (certified)" if motion.certified else "")),
            ("start mode", motion.start_mode), ("end mode", motion.end_mode if motion.end_mode else "-"),
            ("end pose (x, y, alpha)", vector(motion.end_pose, 6)),
            ("min closeness sigma_min(N)", f"{motion.min_closeness:.6g}"),
            ("|det A| certified >= (length unit^4)", f"{motion.det_a_bound:.6g}"),
            ("certified steps (rejected)", f"{motion.steps} ({motion.rejected})"),
            ("crossing (path parameter s, rho)", "-" if c is None else f"s = {c.s:.9g}, rho = {vector(c.rho, 6)}"),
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
        files.save(motion_plots.motion_figure(robot.manipulator, motion, s, mode_regions(s)), args.plot)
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
         f"tracked motion along {len(w)} waypoints\n" + table(["quantity", value_header(robot)], rows))
    return 0


def cmd_mode_change(args):
    robot = robot_of(args)
    check_outputs(args)
    rho = [args.rho1, args.rho2, args.rho3]
    plan = mode_change(robot, rho, args.from_mode, args.to_mode, limits=joint_range(args))
    rows = [("status", plan.status), ("reason", plan.reason), ("aspects (det A signs)", f"{plan.aspects[0]:+d}, {plan.aspects[1]:+d}"),
            ("strategy", plan.strategy or "-"), ("path", plan.loop or "-"), ("cusp loops screened", plan.searched)]
    if plan.motion is not None:
        rows += motion_rows(plan.motion, first="tracking")
        write_outputs(args, robot, plan.motion)
    else:
        if args.plot is not None:  # why there is no motion: the two poses and their aspects
            modes = direct_kinematics(robot, rho)
            poses = [modes[k - 1].pose for k in (plan.from_mode, plan.to_mode)]
            files.save(modes_plots.modes_figure(robot.manipulator, plan, poses), args.plot)
        if args.animate is not None:
            print(f"rprsym: note: no animation written: the mode change is {plan.status}, there is no motion to animate", file=sys.stderr)
    rows += written(args, mode_change_proof(robot, plan), plan.status)
    emit(args, {**plain(plan), **({"proof": rows[-1][1]} if args.proof else {})}, f"assembly-mode change {plan.from_mode} -> {plan.to_mode} at rho = {rho}\n" + table(["quantity", value_header(robot)], rows))
    return 0


def cmd_modes(args):
    """`rprsym modes RHO1 RHO2 RHO3`: the mode graph of a joint vector; `rprsym modes`: the robot's mode map."""
    robot = robot_of(args)
    if len(args.rho) not in (0, 3):
        raise UsageError(f"modes takes a joint vector RHO1 RHO2 RHO3, or nothing (the whole joint range), got {len(args.rho)} numbers")
    if args.plot is not None:
        files.check_path(args.plot)
    if args.proofs is not None:
        output.directory(args.proofs, "proof folder")
    return _graph(args, robot) if args.rho else _map(args, robot)


def _graph(args, robot):
    if args.slices is not None or args.tries is not None:
        raise UsageError("--slices and --tries apply to the mode map (`rprsym modes` without a joint vector)")
    g = graph.mode_graph(robot, args.rho, limits=joint_range(args))
    saved = _write_proofs(args, robot, g)
    if args.plot is not None:
        files.save(modes_plots.mode_graph_figure(robot.manipulator, g, robot.manipulator.unit), args.plot)
    aspect = {1: "+1", -1: "-1", 0: "not proved"}
    rows = [(k + 1, m.x, m.y, m.alpha, aspect[m.det_sign]) for k, m in enumerate(g.modes)]
    pairs = [(c.from_mode, c.to_mode, c.status, c.strategy or "-", saved.get((c.from_mode, c.to_mode), "-"),
              c.loop if c.status == "found" else c.reason) for c in g.changes]
    s = g.summary
    text = (f"{len(g.modes)} assembly modes at rho = {list(g.rho)} ({'count proved' if g.count_proved else 'count not proved'}); "
            f"{s['found']} changes found, {s['impossible']} impossible (different aspects), {s['undecided']} undecided\n"
            + table(["mode", in_unit(robot, "x"), in_unit(robot, "y"), "alpha [rad]", "aspect"], rows) + "\n\n"
            + table(["from", "to", "answer", "strategy", "proof", "path or reason"], pairs))
    payload = {"rho": list(g.rho), "count_proved": g.count_proved, "summary": s,
               "modes": [{"mode": k + 1, "x": m.x, "y": m.y, "alpha": m.alpha, "aspect": m.det_sign} for k, m in enumerate(g.modes)],
               "changes": [{**plain(c), "proof": saved.get((c.from_mode, c.to_mode))} for c in g.changes]}
    emit(args, payload, text)
    return 0


def _write_proofs(args, robot, g):
    """--proofs DIR: each answered pair's proof as mode-change-K-L.json.gz; {(k, l): path}."""
    if args.proofs is None:
        return {}
    folder = pathlib.Path(args.proofs)
    folder.mkdir(parents=True, exist_ok=True)
    return {kl: str(proof_files.write(folder / f"mode-change-{kl[0]}-{kl[1]}.json.gz", proof)) for kl, proof in graph.proofs(robot, g).items()}


def _map(args, robot):
    m = mode_map.mode_map(robot, limits=joint_range(args), slices=args.slices or mode_map.SLICES,
                          tries=mode_map.TRIES if args.tries is None else args.tries)
    saved = {}
    if args.proofs is not None and m.change is not None:
        folder = pathlib.Path(args.proofs)
        folder.mkdir(parents=True, exist_ok=True)
        c = m.change
        saved["proof"] = str(proof_files.write(folder / f"mode-change-{c.from_mode}-{c.to_mode}.json.gz", mode_change_proof(robot, c)))
    if args.plot is not None:
        files.save(modes_plots.mode_map_figure(m, robot.manipulator.unit), args.plot)
    best = [s for s in m.spots if s.modes == m.most][:10]
    rows = [(i + 1, *s.rho, s.modes, "yes" if s.proved else "no", s.area, s.clearance) for i, s in enumerate(best)]
    counts = {k: sum(s.modes == k for s in m.spots) for k in sorted({s.modes for s in m.spots}, reverse=True)}
    text = (f"mode map over the joint range {[list(b) for b in m.limits]} ({len(m.slices)} slices rho1): regions by modes "
            + ", ".join(f"{k}: {n}" for k, n in counts.items()) + f"\nthe joint vectors with the most modes ({m.most}; each a region's "
            "point farthest from its boundary, the count proved there):\n"
            + table(["#", in_unit(robot, "rho1"), in_unit(robot, "rho2"), in_unit(robot, "rho3"), "modes", "proved",
                     in_unit(robot, "region area", 2), in_unit(robot, "clearance")], rows)
            + f"\n\ncan it change assembly mode without a singularity? {m.answer}"
            + ("" if m.change is None else f"\n  path: {m.change.loop}" + (f"\n  proof: {saved['proof']}" if saved else "")))
    payload = {"limits": [list(b) for b in m.limits], "slices": list(m.slices), "most": m.most, "answer": m.answer,
               "spots": plain(m.spots), "tried": [list(t) for t in m.tried],
               "change": None if m.change is None else {**plain(m.change), **saved}}
    emit(args, payload, text)
    return 0
