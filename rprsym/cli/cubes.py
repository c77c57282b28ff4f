"""`rprsym distance`, `box`, `certify` and `examples`: distances, cubes and boxes, their certificates,
and the paper's examples."""

from ..core import proof_files
from ..core.errors import UsageError
from ..core.jsonable import plain
from ..core.markup import to_text
from ..cubes import boxes, comparison, examples
from ..cubes import robust as robust_cubes
from ..distance import robust
from ..distance.certificates import certify_box
from ..distance.exact import distance, exact_distance
from .proofs import written
from .tables import emit, joint_range, lengths_text, robot_of, table, tolerance_of, tolerance_text, value_header, vector


def cmd_distance(args):
    robot = robot_of(args)
    tolerance = tolerance_of(args, robot)
    if tolerance is not None:
        if args.proof is not None or args.method != "exact":
            raise UsageError("a geometry tolerance needs --method exact and no --proof (a proof file names one robot)")
        return _distance_robust(args, robot, tolerance)
    if args.resolution is not None and args.method != "sampled":
        raise UsageError("--resolution (the sampled surface's spacing) applies to --method sampled, not exact")
    if args.proof is not None:
        if args.method != "exact":
            raise UsageError("--proof needs --method exact: a sampled distance proves nothing")
        proof_files.check_path(args.proof)
    center = [args.rho1, args.rho2, args.rho3]
    if args.proof is not None:
        d = exact_distance(robot, center, proof=True)
    else:
        d = distance(robot, center, method=args.method, resolution=args.resolution)
    proved = f"[{d.lower:.12g}, {d.upper:.12g}] (width {d.upper - d.lower:.3g})" if d.status == "certified" else "none"
    rows = [("center", vector(d.center)), ("distance", d.distance), ("proved bounds [lower, upper]", proved),
            ("witness (rho)", vector(d.witness)), ("witness pose (x, y, alpha)", vector(d.pose)), ("contact", d.contact),
            ("method", d.method), ("status", d.status)]
    rows += written(args, d.proof, d.status)
    emit(args, {**plain(d), **({"proof": rows[-1][1]} if args.proof else {})}, table(["quantity", value_header(robot)], rows))
    return 0


# The options of `box` that only one optimizer reads: given to another, they would be silently ignored.
OPTIMIZER_OPTIONS = {"step": "hooke-jeeves", "reduction": "hooke-jeeves", "final_step": "hooke-jeeves", "method": "hooke-jeeves",
                     "tolerance": "global", "max_center_boxes": "global", "inside": "global", "proof": "global"}


def optimizer_options(args):
    """The optimizer-specific options given (the others keep the API's defaults), checked against --optimizer."""
    given = {name: getattr(args, name) for name in OPTIMIZER_OPTIONS if getattr(args, name) is not None and getattr(args, name) is not False}
    for name in given:
        if args.optimizer != OPTIMIZER_OPTIONS[name]:
            raise UsageError(f"--{name.replace('_', '-')} applies to --optimizer {OPTIMIZER_OPTIONS[name]}, not {args.optimizer}")
    return given


def cmd_box(args):
    robot = robot_of(args)
    start = [args.rho1, args.rho2, args.rho3]
    bounds = joint_range(args)
    options = optimizer_options(args)
    tolerance = tolerance_of(args, robot)
    if tolerance is not None:
        return _box_robust(args, robot, start, bounds, options, tolerance)
    if args.proof is not None:
        proof_files.check_path(args.proof)
        options["proof"] = True
    if args.shape == "cube":
        if args.optimizer == "global":
            options["progress"] = not args.json
        b = boxes.optimize_cube(robot, start, optimizer=args.optimizer, margin=args.margin, bounds=bounds, **options)
    elif args.optimizer == "ascent":
        b = boxes.optimize_box(robot, start, margin=args.margin, bounds=bounds)
    else:
        raise UsageError("--shape box takes --optimizer ascent (a box's shape is optimized locally)")
    o = b.optimality
    rows = [("status", b.status), ("start", vector(b.start, 6)), ("optimized center", vector(b.center, 6)),
            ("exact distance d (before margin)", b.distance.distance),
            ("contacts", ", ".join(k.kind for k in b.contacts) or b.distance.contact)]
    if o.upper_bound is not None:
        rows += [("largest cube centered in the range", f"{o.status} (centers with an assembly mode): d <= {o.upper_bound:.6f}, gap {o.gap:.6f} ({o.center_boxes} boxes of centers)")]
    else:
        rows += [("optimality", f"local ({o.stop})")]
    if b.shape == "box":
        rows += [("box shape w", vector(b.distance.weights, 6))]
    rows += [("margin s", b.margin), ("half-widths (d - s) w", vector(b.half_widths, 6))]
    rows += [(f"rho{i + 1} limits", f"[{lo:.6f}, {hi:.6f}]") for i, (lo, hi) in enumerate(b.joint_limits)]
    rows += [("certificate", f"{b.certificate.status} ({b.certificate.subboxes} sub-boxes)"),
             ("assembly modes in the box", str(b.certificate.modes) if b.certificate.modes is not None else "-")]
    rows += written(args, o.proof, o.status)
    emit(args, {**plain(b), **({"proof": rows[-1][1]} if args.proof else {})}, table(["quantity", value_header(robot)], rows))
    return 0


def cmd_certify(args):
    robot = robot_of(args)
    tolerance = tolerance_of(args, robot)
    if args.proof is not None:
        proof_files.check_path(args.proof)
    if tolerance is not None:
        return _certify_robust(args, robot, tolerance)
    c = certify_box(robot, [args.rho1, args.rho2, args.rho3], args.half_widths, max_subboxes=args.max_subboxes,
                    proof=args.proof is not None)
    rows = [("status", c.status), ("sub-boxes examined", c.subboxes),
            ("witness (rho)", vector(c.witness) if c.witness else "-"),
            ("witness pose", vector(c.witness_pose) if c.witness_pose else "-"),
            ("assembly modes", str(c.modes) if c.modes is not None else "-")]
    rows += written(args, c.proof, c.status)
    emit(args, {**plain(c), **({"proof": rows[-1][1]} if args.proof else {})}, table(["quantity", value_header(robot)], rows))
    return 0


def _certify_robust(args, robot, tolerance):
    c = robust.certify_robust(robot, [args.rho1, args.rho2, args.rho3], args.half_widths, tolerance, max_subboxes=args.max_subboxes,
                              proof=args.proof is not None)
    w = c.witness_robot
    said = {"certified": "certified for every built robot", "refuted": "refuted: a built robot (the witness robot) is singular in the box"}
    rows = [("status", f"{said.get(c.status, c.status)} (tolerances {tolerance_text(tolerance)})"),
            ("tolerance boxes", c.tolerance_boxes), ("sub-boxes examined", c.subboxes),
            ("witness robot", "-" if w is None else lengths_text(w)),
            ("witness (rho)", vector(c.witness) if c.witness else "-")] + ([("reason", c.reason)] if c.reason else [])
    rows += written(args, c.proof, c.status)
    emit(args, {**plain(c), **({"proof": rows[-1][1]} if args.proof else {})}, table(["quantity", value_header(robot)], rows))
    return 0


def _box_robust(args, robot, start, bounds, options, tolerance):
    if args.shape != "cube" or args.optimizer not in robust_cubes.OPTIMIZERS or args.proof is not None:
        raise UsageError("a geometry tolerance takes --shape cube, --optimizer ascent or global and no --proof (a proof file names one robot)")
    gap = options.pop("tolerance", None)
    if args.optimizer == "global":
        options["progress"] = not args.json
    b = robust_cubes.robust_cube(robot, start, tolerance, args.optimizer, margin=args.margin, bounds=bounds, gap=gap, **options)
    d = b.distance
    rows = [("status", (f"{b.status} for every built robot" if b.status == "certified" else b.status) + (f" ({b.reason})" if b.reason else "")),
            ("tolerances", tolerance_text(tolerance)),
            ("optimized center", vector(b.center, 6)), ("nominal distance d", d.nominal.distance),
            ("proved bounds of d_delta [lower, upper]", f"[{d.lower:.9g}, {'-' if d.upper is None else format(d.upper, '.9g')}]"),
            ("first-order prediction of d - d_delta", f"{d.first_order:.6g}" if d.first_order is not None else "-")]
    if b.upper_bound is not None:
        rows += [("largest cube for every built robot", f"in [{b.lower_bound:.6f}, {b.upper_bound:.6f}], gap {b.gap:.6f}"),
                 *((f"  upper bound from the {name}", f"{o['upper_bound']:.6f} ({o['status']}, {o['center_boxes']} boxes of centers)")
                   for name, o in b.optima.items())]
    else:
        rows += [("optimality", "local (the drawing's ascent)")]
    rows += [("margin s (left for the joint sensors)", b.margin), ("half-width h - s", b.half_width if b.half_width is not None else "-")]
    rows += [(f"rho{i + 1} limits", f"[{lo:.6f}, {hi:.6f}]") for i, (lo, hi) in enumerate(b.joint_limits or ())]
    emit(args, plain(b), table(["quantity", value_header(robot)], rows))
    return 0


def _distance_robust(args, robot, tolerance):
    d = robust.robust_distance(robot, [args.rho1, args.rho2, args.rho3], tolerance)
    n = d.nominal
    rows = [("center", vector(d.center)), ("nominal distance d", n.distance),
            ("proved bounds of d_delta [lower, upper]", f"[{d.lower:.12g}, {d.upper:.12g}]" if d.status == "certified" else
             f"lower {d.lower:.12g}, upper {d.upper if d.upper is not None else '-'}"),
            ("margin d - d_delta", f"[{n.lower - d.upper:.6g}, {n.upper - d.lower:.6g}]" if d.status == "certified" and n.status == "certified" else "-"),
            ("first-order prediction", f"{d.first_order:.6g}" if d.first_order is not None else "-"),
            ("witness robot", lengths_text(d.witness_robot) if d.witness_robot is not None else "-"), ("status", d.status)]
    emit(args, plain(d), table(["quantity", value_header(robot)], rows))
    return 0


def cmd_examples(args):
    from tqdm import tqdm

    robot = robot_of(args)
    settings = examples.Settings.scaled(robot)
    payload, text = {}, []
    for e in tqdm(examples.paper_examples(robot), desc="examples", unit="example", disable=args.json):
        summary = examples.summary(e, examples.run(robot, e, settings))
        payload[e.name] = summary
        rows = [[to_text(c) for c in row] for row in comparison.comparison(summary, settings.resolution, settings.global_radius)]
        text.append(f"Example {e.name[2:]}: Q0 = {vector(e.q0, 6)}\n" + table([to_text(c) for c in comparison.COLUMNS], rows))
    emit(args, payload, "\n\n".join(text))
    return 0
