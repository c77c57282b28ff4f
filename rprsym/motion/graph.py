"""The assembly modes of one joint vector as a graph: which can change into which without a singularity.

The nodes are the modes of rprsym dk (numbered from 1 in its order), each with its aspect proved
(rprsym.kinematics.verified: a Krawczyk box with det A of one sign, and the count of modes proved);
each pair is an edge with the answer of rprsym.motion.mode_change: "found" (a certified regular
closed joint path, its proof a "motion" that changes mode), "impossible" (different aspects, proved:
an "aspects" proof) or "undecided" (every strategy ran out; the reason says what was tried).  One
search serves every pair (`mode_change.connections`), so a loop screened for one pair answers others.
"""

import dataclasses

from ..kinematics.verified import verified_modes
from ..model.robot import Robot, check_joint_vectors
from . import mode_change, tracking
from .evidence import mode_change_proof


@dataclasses.dataclass(frozen=True)
class ModeGraph:
    """The modes of a joint vector and the answer for every pair.

    Attributes
    ----------
    rho : tuple
        The joint vector, length unit.
    modes : tuple of AssemblyMode
        In rprsym dk's order (mode k is modes[k - 1]).
    count_proved : bool
        True when the number of modes is proved (every mode in a Krawczyk box, the boxes disjoint, as
        many as the proved real roots of the direct-kinematics polynomial).
    changes : tuple of ModeChange
        One per pair (k, l), k < l, in the order (1, 2), (1, 3), ..., (n - 1, n).
    """

    rho: tuple
    modes: tuple
    count_proved: bool
    changes: tuple

    def change(self, k, l):
        """The ModeChange between modes k and l (either order)."""
        k, l = min(k, l), max(k, l)
        return next(c for c in self.changes if (c.from_mode, c.to_mode) == (k, l))

    @property
    def summary(self):
        """{"found": n, "impossible": n, "undecided": n}: the pairs by answer."""
        return {s: sum(c.status == s for c in self.changes) for s in mode_change.STATUSES}


def mode_graph(robot, rho, *, limits=None, levels=mode_change.LEVELS, radii=mode_change.RADII, max_cusps=mode_change.MAX_CUSPS,
               max_steps=tracking.MAX_STEPS):
    """The mode graph of the joint vector rho (see the module).

    Parameters
    ----------
    robot : Robot or Manipulator
    rho : (rho1, rho2, rho3)
        The joint vector, length unit.
    limits : [(lo, hi)] * 3, optional
        Joint limits every path keeps (rprsym.motion.mode_change.mode_change).
    levels, radii, max_cusps, max_steps : the search (rprsym.motion.mode_change)

    Returns
    -------
    ModeGraph

    Examples
    --------
    >>> from rprsym import Robot
    >>> from rprsym.motion.graph import mode_graph
    >>> g = mode_graph(Robot.paper(), (17.0, 16.2, 16.6))   # doctest: +SKIP
    >>> g.summary                                         # doctest: +SKIP
    {'found': 6, 'impossible': 9, 'undecided': 0}
    """
    robot = Robot.of(robot)
    rho = check_joint_vectors(rho, robot)
    modes, boxes = verified_modes(robot, rho)
    changes = mode_change.connections(robot, rho, limits=limits, levels=levels, radii=radii, max_cusps=max_cusps, max_steps=max_steps)
    return ModeGraph(tuple(map(float, rho)), tuple(modes), boxes is not None, tuple(changes))


def proofs(robot, graph):
    """{(k, l): the proof object} of every pair answered "found" or "impossible"."""
    out = {}
    for c in graph.changes:
        proof = mode_change_proof(robot, c)
        if proof is not None:
            out[(c.from_mode, c.to_mode)] = proof
    return out
