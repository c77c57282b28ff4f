"""The proof file of a slice's completeness (rprsym-proof/1, kind "slice complete"), for `rprsym check`:
the torus cover of rprsym.singular.completeness, each strand cell with its axis and witness."""

from ..core import proof_files
from . import completeness


def slice_proof(robot, slice_):
    """The proof of a complete Slice (rprsym.singular.tracer.trace_slice): the cover's tree in
    depth-first order ("T"/"A" splits, "E" a cell where S has no zero, "S" one arc), each strand cell's
    monotone axis and witness (a traced vertex on its arc, in the cover's coordinates); None unless
    the slice is complete."""
    c = slice_.completeness
    if c is None or c.status != "complete":
        return None
    claim = {"kind": "slice complete", "geometry": proof_files.geometry(robot.manipulator), "rho1": float(slice_.rho1).hex(),
             "witness_distance": float(completeness.WITNESS).hex()}
    strands = [[cell.axis, *proof_files.hexes(cell.witness)] for cell in c.cells if cell.reason == "strand"]
    evidence = {"offset": float(completeness.OFFSET).hex(), "half_side": float(completeness.PI_UP).hex(), "tree": c.tree,
                "strands": strands}
    return proof_files.document(claim, evidence)
