"""The command line's grammar: every command, its arguments and options, and the function that runs it.

Joint vectors (a distance's or a cube's center, a certificate's box center, a mode change's joint
vector) are positional everywhere: three leg lengths RHO1 RHO2 RHO3.
"""

import argparse
import math
import sys

from ..core.errors import UsageError
from ..version import __version__
from . import help as help_texts

# Defaults printed in the help (tests/test_cli.py checks them against the constants they document,
# which the parser does not import: `rprsym --version` and `rprsym dk` start without SciPy).
MAX_SUBBOXES = 400_000  # rprsym.distance.certificates.MAX_SUBBOXES
MAX_CENTER_BOXES = 100_000  # rprsym.cubes.optimum.BUDGET


class Parser(argparse.ArgumentParser):
    """An argparse parser that raises UsageError (one line, exit 2) instead of exiting."""

    def error(self, message):
        raise UsageError(message)


class Version(argparse.Action):
    """--version, printed so that a failed write is an error (argparse's own action ignores it)."""

    def __init__(self, option_strings, dest, **kwargs):
        super().__init__(option_strings, dest, nargs=0, help="print the version and exit")

    def __call__(self, parser, namespace, values, option_string=None):
        sys.stdout.write(f"rprsym {__version__}\n")
        sys.stdout.flush()
        parser.exit()


def number(text):
    """A finite float."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"not a finite number: {text!r}")
    return value


def positive_int(text):
    """An integer >= 1."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not an integer: {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be >= 1, got {value}")
    return value


def joint_vector(p, help_text):
    for i, name in enumerate(("rho1", "rho2", "rho3"), 1):
        p.add_argument(name, type=number, metavar=name.upper(), help=f"{help_text}: leg {i}'s length (robot's unit)")


def motion_options(p):
    p.add_argument("--plot", metavar="FILE", help="the path on its slice, the robot, the closeness (.png, .pdf, .svg)")
    p.add_argument("--animate", metavar="FILE.gif", help="an animation of the motion")


def tolerance_option(p):
    p.add_argument("--geometry-tolerance", type=number, metavar="DELTA",
                   help="every length of the geometry +- DELTA (robot's unit): the result holds for every built robot "
                        "(default: the geometry file's [tolerance] table, if any)")


def range_option(p, what):
    p.add_argument("--range", type=number, nargs="+", metavar="RHO", help=f"LO HI for every leg, or LO1 HI1 LO2 HI2 LO3 HI3: {what}")


def proof_option(p, what):
    p.add_argument("--proof", metavar="FILE.json[.gz]",
                   help=f"write the proof of {what} (rprsym-proof/1; verify it with `rprsym check`)")


def command(sub, name, parents, summary):
    """A subcommand's parser: its one-line summary (in `rprsym --help`), its description and an example
    (rprsym.cli.help)."""
    return sub.add_parser(name, parents=parents, help=summary, description=help_texts.description(name),
                          epilog=help_texts.epilog(name), formatter_class=argparse.RawDescriptionHelpFormatter)


def build_parser():
    parser = Parser(prog="rprsym", description="Singularities of planar 3-RPR parallel manipulators.")
    parser.add_argument("--version", action=Version)
    sub = parser.add_subparsers(dest="command", required=True, parser_class=Parser)
    output_format = Parser(add_help=False)
    output_format.add_argument("--json", action="store_true", help="print JSON instead of a table")
    common = Parser(add_help=False, parents=[output_format])
    common.add_argument("--geometry", metavar="FILE.toml", help="robot geometry (default: the paper's robot)")

    p = command(sub, "derive", [output_format], "run the SymPy derivations and print their checks (geometry-free)")
    p.add_argument("--write", action="store_true", help="also regenerate rprsym/_generated (kernels and LaTeX fragments)")
    p.set_defaults(func="studies.cmd_derive")

    p = command(sub, "ik", [common], "inverse kinematics of a pose (x, y, alpha [rad])")
    for name, what in (("x", "B1's x (robot's unit)"), ("y", "B1's y (robot's unit)"), ("alpha", "the angle of B1 -> B2 (rad)")):
        p.add_argument(name, type=number, help=what)
    p.set_defaults(func="kinematics.cmd_ik")

    p = command(sub, "dk", [common], "all assembly modes of a joint vector")
    joint_vector(p, "the joint vector's leg lengths")
    p.set_defaults(func="kinematics.cmd_dk")

    p = command(sub, "slice", [common], "singular curves, cusps and mode regions of a slice rho1 = const")
    p.add_argument("rho1", type=number, metavar="RHO1", help="the slice's first leg length (robot's unit)")
    p.add_argument("--plot", metavar="FILE", help="write the Fig. 3 equivalent (.png, .pdf, .svg)")
    p.add_argument("--grid", type=positive_int, help=argparse.SUPPRESS)  # deprecated: the regions come from the traced curves
    proof_option(p, "a complete slice (the torus cover of its completeness proof)")
    p.set_defaults(func="singular.cmd_slice")

    p = command(sub, "surface", [common], "the joint-space singularity surface for rho1 in (A, B]")
    p.add_argument("--rho1-min", type=number, default=0.0, metavar="A", help="the lower end of the rho1 range, excluded (default 0)")
    p.add_argument("--rho1-max", type=number, metavar="B", help="the upper end (default 2.4 L, L the robot's length scale: 50 for the paper's robot)")
    p.add_argument("--slices", type=positive_int, default=50, help="traced slices (default 50)")
    p.add_argument("--levels", type=positive_int, default=100, help="rho1 levels of the mesh (default 100)")
    p.add_argument("--mesh", metavar="FILE", help="write the mesh (.ply, .stl, .obj)")
    p.add_argument("--points", metavar="FILE.npz", help="write the traced slice points")
    p.add_argument("--plot", metavar="FILE", help="write the Fig. 4 equivalent (.png, .pdf, .svg)")
    p.add_argument("--explore", metavar="FILE.html", help="write the slice explorer: a slider over the traced slices, each with its "
                   "regions by mode count and its cusps (one offline HTML file)")
    p.set_defaults(func="singular.cmd_surface")

    p = command(sub, "distance", [common], "Chebyshev distance from a joint vector to the singularities")
    joint_vector(p, "the center's leg lengths")
    p.add_argument("--method", choices=["exact", "sampled"], default="exact",
                   help="exact: the distance to the true surface, its bounds proved (default); sampled: to a sampled surface, "
                        "the paper's Eq. (7), an upper bound")
    p.add_argument("--resolution", type=number, help="sampled: the surface's spacing (default L / 40, L the robot's length scale)")
    proof_option(p, "a certified distance's lower and upper bounds")
    tolerance_option(p)
    p.set_defaults(func="cubes.cmd_distance")

    p = command(sub, "box", [common], "maximal singularity-free cube or box and its joint limits")
    joint_vector(p, "the start center's leg lengths")
    p.add_argument("--optimizer", choices=["ascent", "hooke-jeeves", "global"], default="ascent",
                   help="ascent: local max-min ascent (default); hooke-jeeves: the paper's; global: the certified largest cube")
    p.add_argument("--shape", choices=["cube", "box"], default="cube",
                   help="cube: equal half-widths (default); box: three half-widths, the largest volume (local)")
    p.add_argument("--range", type=number, nargs="+", metavar="RHO",
                   help="joint range of the center: LO HI for every leg, or LO1 HI1 LO2 HI2 LO3 HI3 (default [0.2 L, 2.5 L])")
    p.add_argument("--inside", action="store_true", help="global: the whole cube must lie inside the range")
    p.add_argument("--tolerance", type=number, help="global: the gap to prove (default L / 10000)")
    p.add_argument("--max-center-boxes", type=positive_int, metavar="N",
                   help=f"global: boxes of centers examined before 'undecided' (default {MAX_CENTER_BOXES})")
    p.add_argument("--method", choices=["exact", "sampled"], help="hooke-jeeves: the distance it climbs (default exact)")
    p.add_argument("--margin", type=number, help="security value s of Eq. (9) (default L / 200, L the robot's length scale)")
    p.add_argument("--step", type=number, help="hooke-jeeves: initial step (default L / 20)")
    p.add_argument("--reduction", type=number, help="hooke-jeeves: step reduction factor (default 0.5)")
    p.add_argument("--final-step", type=number, help="hooke-jeeves: final step (default L / 20000)")
    proof_option(p, "global: the certified largest cube over the range (its lower and upper bounds)")
    tolerance_option(p)
    p.set_defaults(func="cubes.cmd_box")

    p = command(sub, "certify", [common], "prove a joint-space box singularity-free, or refute it")
    joint_vector(p, "the box's center")
    p.add_argument("--half-widths", type=number, nargs=3, required=True, metavar="H",
                   help="the box's half-widths along rho1, rho2, rho3 (robot's unit)")
    p.add_argument("--max-subboxes", type=positive_int, default=MAX_SUBBOXES, metavar="N",
                   help=f"sub-boxes of the cover examined before 'undecided' (default {MAX_SUBBOXES})")
    proof_option(p, "a certified (free) or refuted (singular point) box")
    tolerance_option(p)
    p.set_defaults(func="cubes.cmd_certify")

    p = command(sub, "check", [output_format], "verify proof files (rprsym-proof/1) with the independent checker")
    p.add_argument("files", nargs="+", metavar="FILE", help="proof files (.json or .json.gz)")
    p.add_argument("--geometry", metavar="FILE.toml",
                   help="the robot every proof must be about (its six lengths, exactly; a [tolerance] table: the built robots "
                        "a robust proof must cover): a proof of another robot is rejected")
    p.add_argument("--expect", action="append", metavar="FIELD=VALUE",
                   help="a field of the claim expected, repeatable (kind=free-box, center=35,25,45, half_widths=5, lower=5.2, ...: "
                        "docs/proof-format.md, 'Expected claims'): a proof whose claim does not imply it is rejected")
    p.set_defaults(func="proofs.cmd_check")

    p = command(sub, "workspace", [common], "DK images of a joint-space box: components, aspects, regular workspace")
    joint_vector(p, "the box's center")
    p.add_argument("--half-widths", type=number, nargs=3, required=True, metavar="H",
                   help="the box's half-widths along rho1, rho2, rho3 (robot's unit)")
    p.add_argument("--grid", type=positive_int, default=128, help="voxels per axis (default 128)")
    p.add_argument("--plot", metavar="FILE", help="write the Fig. 6 / Fig. 9 equivalent")
    p.set_defaults(func="studies.cmd_workspace")

    p = command(sub, "sweep", [common], "largest certified cube over a grid of link dimensions")
    p.add_argument("--param", action="append", required=True, metavar="NAME=START:STOP:COUNT",
                   help="a swept parameter (a2x, a3x, a3y, d1, d2, d3 or scale); repeat for a grid")
    p.add_argument("--backend", choices=["serial", "processes", "dask"], default="serial",
                   help="serial (default), processes on this machine, or Dask (--scheduler)")
    p.add_argument("--scheduler", metavar="ADDRESS", help="dask scheduler address (default: a local cluster)")
    p.add_argument("--workers", type=positive_int, help="processes or Dask workers (default: the CPU count)")
    p.add_argument("--margin-fraction", type=number, default=0.005,
                   help="security value s of Eq. (9) as a fraction of each robot's length scale L (default 0.005)")
    p.add_argument("--tolerance-fraction", type=number,
                   help="the gap each robot's certified search proves, a fraction of its L (default 0.001)")
    p.add_argument("--range-fraction", type=number, nargs=2, metavar=("LO", "HI"),
                   help="every leg's stroke [LO L, HI L] in which the cube's center lies (default 0.2 2.5)")
    p.add_argument("--spacing-fraction", type=number, help="the surface index's spacing, a fraction of L (default 1/32)")
    p.add_argument("--max-center-boxes", type=positive_int, metavar="N", help="boxes of centers per robot before 'undecided' (default 20000)")
    p.add_argument("--out", metavar="DIR", help="write sweep.csv, sweep.jsonl (resumable) and the map")
    tolerance_option(p)
    p.set_defaults(func="studies.cmd_sweep")

    p = command(sub, "examples", [common], "Examples 1 and 2 of Section V.B, paper vs computed (Q0 scaled to another robot)")
    p.set_defaults(func="cubes.cmd_examples")

    p = command(sub, "path", [common], "track an assembly mode along a joint path, every step certified")
    p.add_argument("waypoints", metavar="WAYPOINTS.csv", help="columns rho1, rho2, rho3, a waypoint a row (an optional header line)")
    start = p.add_mutually_exclusive_group(required=True)
    start.add_argument("--start-mode", type=positive_int, metavar="MODE", help="the mode at the first waypoint, as rprsym dk numbers them")
    start.add_argument("--start-pose", type=number, nargs=3, metavar=("X", "Y", "ALPHA"), help="the start pose instead")
    motion_options(p)
    proof_option(p, "a regular motion (its chained Krawczyk boxes)")
    p.set_defaults(func="motions.cmd_path")

    p = command(sub, "mode-change", [common], "a non-singular assembly-mode change: a closed joint path between two modes")
    joint_vector(p, "the joint vector's leg lengths")
    p.add_argument("--from", dest="from_mode", type=positive_int, required=True, metavar="MODE", help="the start mode (rprsym dk numbering)")
    p.add_argument("--to", dest="to_mode", type=positive_int, required=True, metavar="MODE", help="the end mode")
    range_option(p, "the joint limits every waypoint keeps (default: any leg of at least 0.02 L for cusp loops, the default "
                    "range [0.2 L, 2.5 L] widened to hold the joint vector for pose paths)")
    motion_options(p)
    proof_option(p, "a found (the certified loop) or impossible (opposite aspects) mode change")
    p.set_defaults(func="motions.cmd_mode_change")

    p = command(sub, "modes", [common], "a joint vector's modes as a graph of mode changes; without one, where "
                       "the robot's modes are over its joint range and whether it can change mode without a singularity")
    p.add_argument("rho", type=number, nargs="*", metavar="RHO", help="RHO1 RHO2 RHO3: the joint vector (none: the whole joint range)")
    range_option(p, "the joint range (default [0.2 L, 2.5 L]); the mode changes keep within it")
    p.add_argument("--slices", type=positive_int, metavar="N", help="the map: rho1 levels searched (default 12)")
    p.add_argument("--tries", type=int, metavar="N", help="the map: joint vectors whose pairs are tried for a mode change (default 4)")
    p.add_argument("--plot", metavar="FILE", help="the mode graph beside the poses, or the map (.png, .pdf, .svg)")
    p.add_argument("--proofs", metavar="DIR", help="write each found or impossible mode change's proof into DIR")
    p.set_defaults(func="motions.cmd_modes")

    p = command(sub, "reproduce", [common], "the whole paper: report.tex/pdf, offline index.html, results.json, figures")
    p.add_argument("--out", metavar="DIR", default="reports", help="output directory (default reports/)")
    p.add_argument("--q0", type=number, nargs="+", metavar="RHO", help="initial cube centers, 3 numbers each (default: the paper's, scaled)")
    p.add_argument("--no-pdf", action="store_true", help="do not compile report.pdf")
    p.add_argument("--draft", action="store_true",
                   help="every task at coarse settings (the searches' gap 1e-2 L, coarser grids): checks the pipeline in a "
                        "fraction of the time; its claims are proved but less tight, and the report is titled a draft")
    p.set_defaults(func="studies.cmd_reproduce")
    return parser
