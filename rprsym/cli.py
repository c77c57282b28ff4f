"""Command-line interface: ``rprsym COMMAND ...`` (also ``python -m rprsym``).

Every command prints a readable table, or JSON with --json (angles in radians).
Usage errors and bad input print one line on stderr and exit with code 2; a failed
derivation check exits with code 1.
"""

import argparse
import importlib
import json
import math
import pathlib
import sys

from .errors import RprsymError
from .geometry import Manipulator
from .kinematics import aspect, det_a, direct_kinematics, leg_lengths

DERIVATIONS = ("concurrence", "velocity_model", "elimination")


class UsageError(RprsymError):
    """A command line that argparse rejects."""


class _Parser(argparse.ArgumentParser):
    def error(self, message):
        raise UsageError(message)


def _number(text):
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"not a finite number: {text!r}")
    return value


def table(headers, rows):
    """Plain-text table: numbers right-aligned (floats to 10 significant digits), text left-aligned."""
    cells = [[f"{v:.10g}" if isinstance(v, float) else str(v) for v in row] for row in rows]
    numeric = [bool(rows) and all(isinstance(r[i], (int, float)) for r in rows) for i in range(len(headers))]
    widths = [max([len(h)] + [len(r[i]) for r in cells]) for i, h in enumerate(headers)]

    def line(values):
        return "  ".join(v.rjust(w) if num else v.ljust(w) for v, w, num in zip(values, widths, numeric)).rstrip()

    return "\n".join([line(headers), line(["-" * w for w in widths])] + [line(r) for r in cells])


def _geometry(args):
    return Manipulator.from_toml(args.geometry) if args.geometry else Manipulator.paper()


def _emit(args, payload, text):
    print(json.dumps(payload, indent=2, sort_keys=True) if args.json else text)


def _derivations_dir():
    path = pathlib.Path(__file__).resolve().parent.parent / "derivations"
    if not path.is_dir():
        raise RprsymError(f"rprsym derive needs the source checkout: no derivations/ at {path}")
    return path


def cmd_derive(args):
    try:
        import sympy
    except ImportError:
        raise RprsymError("rprsym derive needs SymPy: pip install 'rprsym[derive]'") from None
    path = _derivations_dir()
    sys.path.insert(0, str(path))
    try:
        results = {}
        for name in DERIVATIONS:
            derivation = importlib.import_module(name).derive()
            results[name] = derivation.checks
            if args.write:
                derivation.write()
    finally:
        sys.path.remove(str(path))
    flat = {check: ok for checks in results.values() for check, ok in checks.items()}
    payload = {"checks": flat, "derivations": results, "sympy": sympy.__version__, "passed": all(flat.values())}
    rows = [(name, "PASS" if ok else "FAIL", check) for name, checks in results.items() for check, ok in checks.items()]
    _emit(args, payload, table(["derivation", "result", "check"], rows))
    return 0 if payload["passed"] else 1


def cmd_ik(args):
    m = _geometry(args)
    pose = [args.x, args.y, args.alpha]
    rho = leg_lengths(m, pose)
    det = float(det_a(m, pose))
    sign = int(aspect(m, pose))
    payload = {"pose": pose, "rho": rho.tolist(), "det_a": det, "det_sign": sign, "geometry": m.name}
    text = table(["rho1", "rho2", "rho3", "det A", "aspect"], [(*map(float, rho), det, f"{sign:+d}")])
    _emit(args, payload, text)
    return 0


def cmd_dk(args):
    m = _geometry(args)
    rho = [args.rho1, args.rho2, args.rho3]
    modes = direct_kinematics(m, rho)
    solutions = [{"x": s.x, "y": s.y, "alpha": s.alpha, "det_sign": s.det_sign} for s in modes]
    payload = {"rho": rho, "solutions": solutions, "geometry": m.name}
    rows = [(i + 1, s.x, s.y, s.alpha, math.degrees(s.alpha), f"{s.det_sign:+d}") for i, s in enumerate(modes)]
    text = f"{len(modes)} assembly mode(s) at rho = {rho}\n" + table(
        ["#", "x", "y", "alpha [rad]", "alpha [deg]", "aspect"], rows
    )
    _emit(args, payload, text)
    return 0


def build_parser():
    parser = _Parser(prog="rprsym", description="Singularities of planar 3-RPR parallel manipulators.")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    common = _Parser(add_help=False)
    common.add_argument("--json", action="store_true", help="print JSON instead of a table")
    common.add_argument("--geometry", metavar="FILE.toml", help="robot geometry (default: the paper's robot)")

    p = sub.add_parser("derive", parents=[common], help="run the SymPy derivations and print their checks")
    p.add_argument("--write", action="store_true", help="also regenerate rprsym/_generated and reports/derivations")
    p.set_defaults(func=cmd_derive)

    p = sub.add_parser("ik", parents=[common], help="inverse kinematics of a pose (x, y, alpha [rad])")
    for name in ("x", "y", "alpha"):
        p.add_argument(name, type=_number)
    p.set_defaults(func=cmd_ik)

    p = sub.add_parser("dk", parents=[common], help="all assembly modes of a joint vector")
    for name in ("rho1", "rho2", "rho3"):
        p.add_argument(name, type=_number)
    p.set_defaults(func=cmd_dk)
    return parser


def main(argv=None):
    """Entry point; returns the exit code (0 ok, 1 failed check, 2 bad input)."""
    try:
        args = build_parser().parse_args(argv)
        return args.func(args)
    except RprsymError as exc:
        print(f"rprsym: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
