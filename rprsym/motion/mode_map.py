"""Where a robot's assembly modes are, over its joint range, and whether it can change mode without a
singularity.

The joint range is searched slice by slice (rho1 at SLICES levels across the first leg's range): each
slice is traced and divided into its regions (rprsym.singular.regions, within the range's rho2 and rho3
limits), and every region becomes a `Spot`: its representative joint vector (the point farthest from the
region's boundary), with its number of modes proved there.  The spots with the most modes (4 or 6,
where a robot has them) are where its mode changes are to be looked for: the map then tries, richest
and largest first, the pairs of modes of one aspect at up to TRIES spots (rprsym.motion.mode_change),
and stops at the first mode change found -- a certified motion with its proof.  Not finding one is
said as such ("none found at N spots of M slices"), never as a proof that none exists.
"""

import dataclasses

import numpy as np

from ..core.checks import count
from ..core.errors import InvalidPlanError
from ..model.robot import Robot
from ..singular.regions import mode_regions
from ..singular.tracer import trace_slice
from . import mode_change

SLICES = 12  # rho1 levels searched across the first leg's range
TRIES = 4  # spots whose same-aspect pairs are tried for a mode change


@dataclasses.dataclass(frozen=True)
class Spot:
    """A region of a slice, represented by one joint vector.

    Attributes
    ----------
    rho : tuple
        The representative joint vector, length unit.
    modes : int
        Its number of assembly modes.
    proved : bool
        True when that number is proved there.
    area : float
        The region's area in its slice, length unit^2.
    clearance : float
        The point's distance to the region's boundary, length unit.
    """

    rho: tuple
    modes: int
    proved: bool
    area: float
    clearance: float


@dataclasses.dataclass(frozen=True)
class ModeMap:
    """The modes over a joint range.

    Attributes
    ----------
    limits : tuple of 3 (lo, hi)
        The joint range searched, length unit.
    slices : tuple of float
        The rho1 levels searched.
    spots : tuple of Spot
        Every region of every slice searched, the most modes first, then the largest.
    most : int
        The most modes of a spot (0 if none).
    change : ModeChange or None
        The first mode change found (a certified motion; rprsym.motion.evidence.mode_change_proof), or None.
    tried : tuple of tuple
        The joint vectors whose same-aspect pairs were tried, in order.
    answer : str
        The answer to "can it change assembly mode without a singularity?" in words.
    """

    limits: tuple
    slices: tuple
    spots: tuple
    most: int
    change: object
    tried: tuple
    answer: str


def mode_map(robot, limits=None, slices=SLICES, tries=TRIES):
    """The mode map of a robot over its joint range (see the module).

    Parameters
    ----------
    robot : Robot or Manipulator
    limits : [(lo, hi)] * 3, optional
        The joint range, length unit (default rprsym.model.robot.JOINT_RANGE x L); the mode changes
        tried keep within it.
    slices : int
        rho1 levels searched (2 to 200).
    tries : int
        Spots whose same-aspect pairs are tried for a mode change (0 to 100).

    Returns
    -------
    ModeMap

    Examples
    --------
    >>> from rprsym import Robot
    >>> from rprsym.motion.mode_map import mode_map
    >>> m = mode_map(Robot.paper())          # doctest: +SKIP
    >>> m.most, m.change.status              # doctest: +SKIP
    (6, 'found')
    """
    robot = Robot.of(robot)
    lim = np.array(robot.joint_range(limits), dtype=float)
    n = count(slices, "slices", 2, 200, InvalidPlanError)
    tries = count(tries, "tries", 0, 100, InvalidPlanError)
    levels = lim[0, 0] + (np.arange(n) + 0.5) * (lim[0, 1] - lim[0, 0]) / n
    frame = (lim[1, 0], lim[1, 1], lim[2, 0], lim[2, 1])
    spots = []
    for r1 in levels:
        for r in mode_regions(trace_slice(robot, float(r1)), frame=frame).regions:
            spots.append(Spot((float(r1), *r.point), r.modes, r.proved, r.area, r.clearance))
    spots.sort(key=lambda s: (-s.modes, -s.area))
    most = spots[0].modes if spots else 0
    change, tried = None, []
    for spot in (s for s in spots if s.modes >= 2):
        if change is not None or len(tried) >= tries:
            break
        tried.append(spot.rho)
        change = _first_change(robot, spot.rho, lim)
    where = f"{len(tried)} spot{'s' if len(tried) != 1 else ''} of {n} slices"
    if change is not None:
        answer = (f"yes: modes {change.from_mode} -> {change.to_mode} at rho = ({', '.join(f'{v:.6g}' for v in change.rho)}) by a "
                  f"{change.strategy}, certified")
    elif most < 2:
        answer = f"no joint vector with two modes or more found on {n} slices (not proved)"
    else:
        answer = f"none found at {where} (not proved: another spot or a wider range may have one)"
    return ModeMap(tuple(map(tuple, lim.tolist())), tuple(map(float, levels)), tuple(spots), most, change, tuple(tried), answer)


def _first_change(robot, rho, limits):
    """The first same-aspect pair of the modes at rho that mode_change finds, or None."""
    found = [c for c in mode_change.connections(robot, rho, limits=limits, first=True) if c.status == "found"]
    return found[0] if found else None
