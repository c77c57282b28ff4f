"""The command line's help texts: each command's description and an example (its --help epilog).

Lengths are in the robot's unit (its geometry file's `unit`, if it names one), angles in radians; L is
the robot's length scale (its largest base or platform dimension), in which every default is given.
"""

import textwrap

ROBOT = "docs/examples/robot_mm.toml"

COMMANDS = {
    "derive": ("Run the SymPy derivation scripts (derivations/) in isolation and print their exact checks; --write "
               "regenerates the kernels in rprsym/_generated.", "rprsym derive"),
    "ik": ("The inverse kinematics of one pose: the three leg lengths, det A of Eq. (2) and its sign (the aspect). "
           "The pose is B1's position (x, y) and the angle alpha of B1 -> B2, in rprsym's frame (A1 at the origin, "
           "A2 on the positive x-axis).", f"rprsym ik 100 200 0.5 --geometry {ROBOT}"),
    "dk": ("Every real assembly mode of one joint vector (the direct kinematics, up to 6 modes), numbered from 1 "
           "in the order every other command uses, with its pose and aspect (the sign of det A).",
           f"rprsym dk 250 406.312345 131.873129 --geometry {ROBOT}"),
    "slice": ("The singular curves of the slice rho1 = RHO1 of the joint space (Section IV), proved complete; its "
              "cusps, proved triple roots; its regions, each with its number of assembly modes proved at a point "
              "inside it.", f"rprsym slice 250 --geometry {ROBOT} --plot slice.png --proof slice.json.gz"),
    "surface": ("The joint-space singularity surface over rho1 in (A, B]: traced slices stacked and meshed (Fig. 4); "
                "--explore writes a slider over the slices.", f"rprsym surface --geometry {ROBOT} --plot surface.png "
                "--explore slices.html"),
    "distance": ("The Chebyshev distance d from a joint vector to the singularity surface (Eq. (7)): the largest "
                 "cube centered there that holds no singular joint vector has half-width d. --method exact proves "
                 "a lower and an upper bound.", f"rprsym distance 250 300 200 --geometry {ROBOT} --proof d.json.gz"),
    "box": ("A singularity-free cube (or box) of joint limits (Section V): the center moved to make it larger "
            "(--optimizer ascent: a local max-min ascent; hooke-jeeves: the paper's; global: the certified largest "
            "cube over --range), then shrunk by the margin s of Eq. (9) and proved free.",
            f"rprsym box 250 300 200 --optimizer global --range 100 600 --geometry {ROBOT} --proof box.json.gz"),
    "certify": ("Prove a box of joint limits free of singularities, or refute it with a singular point inside it "
                "(ball arithmetic, a cover of the box's configurations).",
                f"rprsym certify 250 300 200 --half-widths 40 40 40 --geometry {ROBOT} --proof free.json.gz"),
    "check": ("Verify proof files with the independent checker (it shares no code with the search that wrote them); "
              "--geometry and --expect say which robot and which claim the proof must be about.",
              f"rprsym check box.json.gz --geometry {ROBOT} --expect kind=largest-cube --expect lower=60"),
    "workspace": ("The direct-kinematics images of a joint box in the workspace (Figs. 6, 7, 9): their components, "
                  "one per aspect when the box is singularity-free, and the largest regular box and cylinder inside.",
                  f"rprsym workspace 250 300 200 --half-widths 40 40 40 --geometry {ROBOT} --plot images.png"),
    "sweep": ("The certified largest cube of every robot of a grid of link dimensions (a design study), resumable "
              "from its journal, serial, on processes or on Dask.",
              f"rprsym sweep --param d1=80:120:3 --param d3=70:110:3 --geometry {ROBOT} --out sweep/"),
    "examples": ("Examples 1 and 2 of Section V.B every way (the paper's numbers, the sampled and the exact "
                 "distances, Hooke-Jeeves, the ascent, the certified largest cube), in one table.", "rprsym examples"),
    "path": ("Follow one assembly mode along a joint path (the waypoints of a CSV file, straight between them), every "
             "step certified: regular to the end, singular at a proved crossing, or undecided.",
             f"rprsym path waypoints.csv --start-mode 1 --geometry {ROBOT} --animate motion.gif"),
    "mode-change": ("A closed joint path from RHO back to RHO that takes one assembly mode to another without a "
                    "singularity (cusp loops, a path in pose space inside the aspect, compositions), certified; or "
                    "impossible (different aspects, proved); or undecided, with what was tried.",
                    f"rprsym mode-change 250 406.312345 131.873129 --from 1 --to 3 --geometry {ROBOT} --proof mc.json.gz"),
    "modes": ("With a joint vector: every pair of its modes answered (found, impossible, undecided), a figure of "
              "the graph. Without: where the robot's modes are over its joint range, and whether it can change "
              "assembly mode without a singularity.",
              f"rprsym modes 250 406.312345 131.873129 --geometry {ROBOT} --plot graph.png --proofs proofs/"),
    "reproduce": ("The whole paper, reproduced and checked: report.pdf and an offline index.html, results.json, "
                  "the figures, the mesh and the proof file of every certified claim.", "rprsym reproduce --out reports/"),
}


def description(name):
    """The command's description, wrapped to 78 columns."""
    return textwrap.fill(COMMANDS[name][0], 78)


def epilog(name):
    """The command's --help epilog: an example, and the units."""
    return (f"example:\n  {COMMANDS[name][1]}\n\nLengths are in the robot's unit, angles in radians; L is the robot's "
            "length scale (its largest base or platform dimension).")
