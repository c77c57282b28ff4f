"""The exact distance from a joint vector to the singularity surface (Section V.A), with its proof.

`exact_distance`: the minimum over the continuous surface.  The nearest contacts are found from the
seeds of the surface index (rprsym.distance.contacts); that no contact anywhere is closer is then
*proved*: rprsym.distance.certificates.certify_box certifies the box of half-widths
(d - CERTIFY_GAP L) w; if it finds a singular witness instead, the witness seeds a new refinement
and the loop repeats.  The edge contacts give the certificate their KKT aggregates, which prune
around them (rprsym.distance.aggregates; an edge contact's certificate at the paper's robot: 1.8e5
sub-boxes without, 1.0e4 with).  With status "certified" the distance is exact to CERTIFY_GAP L
(1.04e-6 for the paper's robot) and its witness is a singular configuration at distance d.
"""

import numpy as np

from ..core import proof_files
from ..core.bounds import down
from ..core.checks import count
from ..core.errors import InvalidCubeError
from ..model.robot import Robot
from . import index
from .certificates import certify_box
from .chebyshev import check_center, check_weights, record
from .contacts import local_contact, nearby_contacts, nearest_first
from .sampled import sampled_distance

HINT_RANGE = 1e-2  # contacts within this fraction of the nearest one's distance give the certificate KKT aggregates
CERTIFY_GAP = 5e-8  # the box certified to prove a distance d is (d - CERTIFY_GAP x L) w
MAX_ROUNDS = 100  # refinement rounds from witnesses (each one certificate)


def exact_distance(robot, center, *, weights=None, spacing=None, certify=True, max_rounds=6, proof=False):
    """The exact weighted Chebyshev distance (see the module rprsym.distance.exact), with its certificate.

    Parameters
    ----------
    robot : Robot or Manipulator
    center : 3 leg lengths, the center Q0
    weights : 3 values > 0, optional
        The box shape (default the cube, (1, 1, 1)).
    spacing : float, optional
        Spacing of the surface index that seeds the refinement (default
        rprsym.distance.index.SPACING x L).
    certify : bool
        Prove the result with rprsym.distance.certificates.certify_box (status "certified"); False
        skips the proof (status "uncertified"), for optimizers that only compare values.
    max_rounds : int
        Refinement rounds from certifier witnesses before giving up (status "refuted").
    proof : bool
        Return the proof of a certified distance as Distance.proof (rprsym-proof/1, kind
        "distance": the free box's cover behind `lower`, the witness's segment behind `upper`).

    Returns
    -------
    Distance (method "exact")

    Examples
    --------
    The distance of the paper's Q0 = (20, 20, 20): a vertex contact (the nearest singular point touches
    a corner of the cube), proved within CERTIFY_GAP L:

    >>> import rprsym
    >>> d = rprsym.exact_distance(rprsym.Robot.paper(), (20, 20, 20))
    >>> round(d.distance, 4), d.contact, d.status
    (1.1126, 'vertex', 'certified')
    >>> d.lower <= d.distance <= d.upper
    True
    """
    robot = Robot.of(robot)
    c, w = check_center(center, robot), check_weights(weights)
    max_rounds = count(max_rounds, "max_rounds", 1, MAX_ROUNDS, InvalidCubeError)
    contacts = nearby_contacts(robot, c, weights=w, spacing=spacing)
    # d is the nearest contact's distance (an optimizer climbs it); the witness, of the contacts equally
    # near (within TIE L: at a maximal box several are), the one every machine picks
    shown = nearest_first(contacts, c, robot.length_scale)[0]
    best = (contacts[0].distance, np.array(shown.witness), np.array(shown.config))
    # the contacts about as near as the best: the certificate's KKT aggregates (hints: sound whatever they are)
    hints = [k for k in contacts if k.distance <= contacts[0].distance * (1 + HINT_RANGE)]
    status, lower, free = "uncertified", None, None
    for _ in range(max_rounds if certify else 0):
        half = (best[0] - CERTIFY_GAP * robot.length_scale) * w
        if best[0] <= CERTIFY_GAP * robot.length_scale:
            # on (or within the gap of) the surface: 0 <= d <= the witness's distance < the gap, which
            # proves d to the gap once the witness is a true singular point
            status, lower = "certified", 0.0
            break
        if np.any(c - half <= 0):
            break
        cert = certify_box(robot, c, half, proof=proof, contacts=hints)
        status = cert.status
        if status == "certified":  # the float box c +/- half is free: d >= min half_i / w_i
            lower, free = float(np.min(down(half / w))), (half, cert.proof)
        if status != "refuted":
            break
        # a singular point inside the box: refine from it
        contact = local_contact(robot, c, robot.config_of(cert.witness_pose), w)
        witness = (float(np.max(np.abs(np.array(cert.witness) - c) / w)), np.array(cert.witness), robot.config_of(cert.witness_pose))
        best = min(witness, (contact.distance, np.array(contact.witness), np.array(contact.config)), key=lambda b: b[0])
        hints = [contact] + hints
    upper = index.witness_upper(robot, [best[2]], [c], w)[0] if status == "certified" else np.inf
    if status == "certified" and not np.isfinite(upper):
        status, lower = "undecided", None  # the witness is not proved singular: one side only
    bounds = (lower, upper) if status == "certified" else (None, None)
    evidence = _proof(robot, c, w, bounds, free, best[2]) if proof and status == "certified" else None
    return record(robot, c, w, *best, "exact", status, bounds, evidence)


def upper_bound(robot, center, config, proof=False):
    """A proved upper bound of the distance d(center) (unit weights) from one candidate singular
    configuration (rho1, theta1, alpha), without the surface index: its joint vector's distance when
    rprsym.distance.index.witness_upper verifies a singular point there, else inf.  With `proof`, also
    the rprsym-proof/1 "distance" proof of 0 <= d <= upper (the witness's segment only), else None.
    Returns (upper, proof)."""
    robot = Robot.of(robot)
    c, w = check_center(center, robot), np.ones(3)
    upper = float(index.witness_upper(robot, [config], [c], w)[0])
    if not np.isfinite(upper):
        return upper, None
    return upper, _proof(robot, c, w, (0.0, upper), None, np.asarray(config, dtype=float)) if proof else None


def _proof(robot, c, w, bounds, free, config):
    """The rprsym-proof/1 object of a certified distance: lower from the free box (none when lower
    is 0), upper from the segment across the witness where S changes sign."""
    lo, hi = index.segments(robot, [config])
    claim = {"kind": "distance", "geometry": proof_files.geometry(robot.manipulator), "center": proof_files.hexes(c),
             "weights": proof_files.hexes(w), "lower": float(bounds[0]).hex(), "upper": float(bounds[1]).hex()}
    evidence = {"segment": [proof_files.hexes(lo[0]), proof_files.hexes(hi[0])]}
    if free is not None:
        evidence.update(half_widths=proof_files.hexes(free[0]), free_box=free[1]["evidence"])
    return proof_files.document(claim, evidence)


def distance(robot, center, method="exact", *, weights=None, resolution=None, certify=True):
    """Chebyshev distance from `center` to the singularity surface by `method`: "exact" (certified
    unless certify=False) or "sampled" (on the surface sampled every `resolution`, which only the
    sampled method reads)."""
    if method == "sampled":
        return sampled_distance(robot, center, weights=weights, resolution=resolution)
    if method == "exact":
        if resolution is not None:
            raise InvalidCubeError("resolution is the sampled surface's spacing: it applies to method 'sampled', not 'exact'")
        return exact_distance(robot, center, weights=weights, certify=certify)
    raise InvalidCubeError(f"unknown distance method {method!r}: use 'exact' or 'sampled'")
