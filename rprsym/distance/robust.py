"""Certificates and distances under manufacturing tolerances: what the margin s of Eq. (9) protects.

A built robot differs from its drawing within a Tolerance (rprsym.model.tolerance).  Here a joint box
is certified free for every built robot at once, and the distance d_delta(c) from a center to the
singularity surface of any built robot is bounded:

- `certify_robust`: the box is first certified for the drawing (a refutation there is a refutation for a
  built robot); then the cover of rprsym.distance.certificates prunes on enclosures over the whole
  tolerance box (the six lengths as balls, B3 by the law of cosines in arb).  Where that budget runs
  out, the tolerance box is halved along its widest parameter (each half's center rounded, its
  half-width rounded up so that the halves cover it, checked exactly) and each half certified, down
  to `max_splits` halvings; when a half still fails, the corner robots of the given box are searched
  for a refutation.
  "certified": free for every built robot; "refuted": a witness robot of the box (within it, checked
  exactly) and its verified singular point in the joint box; else "undecided".
- `robust_distance`: upper bound from a witness robot -- the first-order worst corner: each contact's
  distance moves with the lengths as the envelope theorem says (its KKT multipliers times dS/dg), the
  contact that the tolerance box can bring nearest is taken and every length moved against its
  gradient -- whose distance is an upper bound (that robot is built, d_delta <= its d), proved by a verified singular
  point: the drawing's contacts followed to it, the nearest (no surface index for that robot); lower bound
  from the largest cube c +- h certified robustly, h = that upper bound minus 0, 1, 3, 7, ... times
  the predicted margin, then BISECT halvings between the last failure and the first success (a search
  schedule: what is claimed is the cube certified).  The first-order prediction of the margin,
  d minus that contact's predicted distance, is reported beside it.
"""

import dataclasses
from fractions import Fraction

import numpy as np

from ..core import proof_files
from ..core.bounds import down, up
from ..core.errors import InvalidCubeError
from ..model.geometry import LENGTH_FIELDS, Manipulator
from ..model.robot import Robot
from ..model.tolerance import Tolerance
from .certificates import certify_box, check_box
from .chebyshev import check_center
from .contacts import local_contact, nearby_contacts
from .exact import CERTIFY_GAP, exact_distance, upper_bound

MAX_SPLITS = 2  # halvings of the tolerance box (up to 4 boxes) before a certificate is undecided
SPLIT_BUDGET = 100_000  # sub-boxes of the joint cover per box of the tolerance
SEARCH_BUDGET = 30_000  # the same for the certificates of a search (robust_distance, covered_tolerance)
SEARCH_SPLITS = 0  # ... which do not halve the tolerance box: near the enclosures' limit, halves fail where it does
LOWER_STEPS = 8  # cube sizes tried for the robust lower bound, then
COVER_STEPS = 6  # bisections of the tolerance a cube is proved to tolerate
BISECT = 3  # halvings of the interval between the largest certified and the smallest failed size


@dataclasses.dataclass(frozen=True)
class RobustCertificate:
    """Is a joint-space box free of singularities for every built robot within a tolerance?

    Attributes
    ----------
    status : str
        "certified" (free for every built robot), "refuted" or "undecided".
    tolerance_boxes : int
        Boxes of the tolerance the proof used.
    subboxes : int
        Joint-space sub-boxes examined in all.
    witness_robot : Manipulator or None
        A built robot with a verified singular point in the box (refuted only).
    witness, witness_pose : tuple or None
        That point's joint vector and pose (refuted only).
    reason : str or None
        Why undecided.
    proof : dict or None
        The rprsym-proof/1 object (certify_robust(proof=True)).
    """

    status: str
    tolerance_boxes: int
    subboxes: int
    witness_robot: object = None
    witness: tuple = None
    witness_pose: tuple = None
    reason: str = ""
    proof: dict = dataclasses.field(default=None, repr=False, compare=False, metadata={"plain": False})


@dataclasses.dataclass(frozen=True)
class RobustDistance:
    """The distance d_delta of a joint vector to the singularities of every built robot, bounded.

    Attributes
    ----------
    center : tuple
        The joint vector, length unit.
    lower : float or None
        Proved lower bound of d_delta (the robustly certified cube's half-width, weights 1), length unit.
    upper : float or None
        Proved upper bound: the distance to a verified singular point of a built robot (the drawing's
        certified distance or the witness robot's followed contact, whichever is smaller), length unit.
    nominal : Distance
        The drawing's distance d.
    witness_robot : Manipulator or None
        The built robot of the upper bound.
    sensitivity : ndarray (6,) or None
        dd/d(a2x, a3x, a3y, d1, d2, d3) of the contact that governs the prediction (dimensionless).
    first_order : float or None
        The predicted margin d - d_delta (rprsym.distance.robust.first_order), length unit; None when no
        contact has a gradient.
    status : str
        "certified" (both bounds proved) or "undecided".
    certificate : RobustCertificate
        The lower bound's certificate.
    lower_proof, upper_proof : dict or None
        With robust_distance(proof=True), the bounds' proofs.
    """

    center: tuple
    lower: float
    upper: float
    nominal: object
    witness_robot: object
    sensitivity: tuple
    first_order: float
    status: str
    certificate: object
    lower_proof: dict = dataclasses.field(default=None, repr=False, compare=False, metadata={"plain": False})
    upper_proof: dict = dataclasses.field(default=None, repr=False, compare=False, metadata={"plain": False})


def check_tolerance(robot, tolerance):
    """A Tolerance (or a number: every length +- it) checked against the robot: InvalidGeometryError
    unless every built robot is a valid manipulator."""
    robot = Robot.of(robot)
    t = tolerance if isinstance(tolerance, Tolerance) else Tolerance.uniform(tolerance)
    return t.check(robot.manipulator)


def _halves(m, t):
    """The two halves of the tolerance box around m along its widest parameter: (manipulator, tolerance)
    pairs whose boxes cover it (checked exactly: each center rounded, each half-width rounded up)."""
    f = max(LENGTH_FIELDS, key=lambda k: getattr(t, k))
    v, w = getattr(m, f), getattr(t, f)
    out = []
    for side in (-1.0, 1.0):
        c = v + side * w / 2
        h = w / 2
        lo, hi = (Fraction(v) - Fraction(w), Fraction(v)) if side < 0 else (Fraction(v), Fraction(v) + Fraction(w))
        while not (Fraction(c) - Fraction(h) <= lo and Fraction(c) + Fraction(h) >= hi):
            h = float(np.nextafter(h, np.inf))
        out.append((Manipulator(**{**{k: getattr(m, k) for k in LENGTH_FIELDS}, f: c}, name=m.name), dataclasses.replace(t, **{f: h})))
    return out


def _refute_at_corners(robot, c, h, m, t, budget, proof=False):
    """A corner robot of the box (m, t) with a verified singular point in the joint box, or None."""
    for corner in t.corners(m):
        cert = certify_box(Robot(corner), c, h, max_subboxes=budget, proof=proof)
        if cert.status == "refuted":
            return corner, cert
    return None


def certify_robust(robot, center, half_widths, tolerance, max_splits=MAX_SPLITS, max_subboxes=SPLIT_BUDGET, refute=True, proof=False):
    """Certify, refute or leave undecided that the joint box is free for every built robot (see the module).

    Parameters
    ----------
    robot : Robot or Manipulator
        The drawing.
    center, half_widths : sequences of 3 floats
        The joint box, length unit.
    tolerance : Tolerance or float
        The box of built robots (a float: every length +- it), length unit.
    max_splits : int
        Halvings of the tolerance box along its widest length where a cover's budget runs out.
    max_subboxes : int
        Each cover's budget of joint-space sub-boxes.
    refute : bool
        False skips the drawing's certificate and the search of the corner robots (for a search that
        only needs "certified" or not: the bounds of robust_distance, covered_tolerance).
    proof : bool
        A certified result carries the "robust free box" proof (the tree of tolerance boxes, each
        leaf with its cover); a refuted one the witness robot's "singular point in box" proof.

    Returns
    -------
    RobustCertificate

    Examples
    --------
    >>> import rprsym
    >>> from rprsym.distance.robust import certify_robust
    >>> certify_robust(rprsym.Robot.paper(), (20, 20, 20), (1, 1, 1), 0.01).status
    'certified'
    """
    robot = Robot.of(robot)
    c, h = check_box(robot, center, half_widths)
    t = check_tolerance(robot, tolerance)
    m = robot.manipulator
    examined = 0
    if refute and not t.exact:
        # first-order theory's worst built robot: usually refuted at once, before the cover, splits, corners
        signs = first_order(robot, c, t)[1]
        if signs is not None:
            worst = t.shifted(m, dict(zip(LENGTH_FIELDS, signs)))
            cert = certify_box(Robot(worst), c, h, max_subboxes=max_subboxes // 10, proof=proof)
            if cert.status == "refuted":
                return RobustCertificate("refuted", 0, cert.subboxes, worst, cert.witness, cert.witness_pose, proof=cert.proof)
            examined = cert.subboxes
    if refute or (t.exact and not proof):  # the drawing first: its refutation is a built robot's (a search skips it)
        nominal = certify_box(robot, c, h, max_subboxes=max_subboxes, proof=proof)
        if nominal.status == "refuted":
            return RobustCertificate("refuted", 0, nominal.subboxes, m, nominal.witness, nominal.witness_pose, proof=nominal.proof)
        if t.exact and not proof:
            return RobustCertificate(nominal.status, 1, nominal.subboxes, reason="" if nominal.status == "certified" else "budget")
        examined += nominal.subboxes
    stack, done = [(m, t, 0)], 0
    tree, nodes, covers = [], [], []  # the proof's tree of tolerance boxes, depth-first
    while stack:
        bm, bt, depth = stack.pop()
        cert = certify_box(robot if bm is m else Robot(bm), c, h, max_subboxes=max_subboxes, tolerance=bt, proof=proof)
        examined += cert.subboxes
        nodes.append({"lengths": proof_files.hexes(getattr(bm, f) for f in LENGTH_FIELDS),
                      "widths": proof_files.hexes(getattr(bt, f) for f in LENGTH_FIELDS)})
        if cert.status == "certified":
            done += 1
            tree.append("C")
            covers.append(cert.proof)
            continue
        if cert.status == "refuted" and t.contains(m, bm):  # the witness is verified for the half's center robot, built
            return RobustCertificate("refuted", done + 1, examined, bm, cert.witness, cert.witness_pose, proof=cert.proof)
        if depth < max_splits:
            tree.append("S")
            stack += [(hm, ht, depth + 1) for hm, ht in reversed(_halves(bm, bt))]  # the lower half first
            continue
        found = _refute_at_corners(robot, c, h, m, t, max_subboxes // 10, proof) if refute else None  # the given box's corners
        if found is not None:
            corner, cert = found
            return RobustCertificate("refuted", done, examined + cert.subboxes, corner, cert.witness, cert.witness_pose, proof=cert.proof)
        return RobustCertificate("undecided", done, examined, reason=f"a tolerance box {max_splits} halvings deep is neither certified "
                                 "nor refuted at its corners")
    evidence = {"tree": "".join(tree), "nodes": nodes, "covers": covers}
    return RobustCertificate("certified", done, examined, proof=_proof(m, t, c, h, evidence) if proof else None)


def _proof(m, t, c, h, evidence):
    claim = {"kind": "robust free box", "geometry": proof_files.geometry(m),
             "tolerance": proof_files.geometry(t),  # the half-widths' exact decimals, as the geometry's
             "center": proof_files.hexes(c), "half_widths": proof_files.hexes(h)}
    return proof_files.document(claim, evidence)


def first_order(robot, center, tolerance, contacts=None):
    """The first-order prediction of d_delta(center) from the drawing's contacts (rprsym.distance.contacts):
    each contact k moves with the lengths as its geometry_gradient g_k says (the KKT multipliers times
    dS/dg, derivations/geometry_sensitivity.py), so over the tolerance box its distance is lowest at the
    corner moving every length against g_k, d_k - sum_i |g_ki| delta_i; the prediction is the lowest of
    these.  Returns (predicted margin d - d_delta, corner signs of that contact (-1, 0 or +1 per length),
    its g_k); (None, None, None) when no contact has a gradient (every one degenerate).  Floats,
    uncertified: an estimate, and the choice of the witness robot.  `contacts`: the drawing's contacts
    at the center if known (default: rprsym.distance.contacts.nearby_contacts)."""
    robot = Robot.of(robot)
    if contacts is None:
        contacts = nearby_contacts(robot, np.asarray(center, dtype=float))
    contacts = [k for k in contacts if k.geometry_gradient is not None]
    if not contacts:
        return None, None, None
    delta = np.array([getattr(tolerance, f) for f in LENGTH_FIELDS])
    d0 = min(k.distance for k in contacts)
    lowest = [k.distance - float(np.abs(k.geometry_gradient) @ delta) for k in contacts]
    k = contacts[int(np.argmin(lowest))]
    signs = tuple(float(-np.sign(g)) if w else 0.0 for g, w in zip(k.geometry_gradient, delta))
    return float(d0 - min(lowest)), signs, k.geometry_gradient


def robust_distance(robot, center, tolerance, max_splits=SEARCH_SPLITS, max_subboxes=SEARCH_BUDGET, proof=False, nominal=None):
    """The distance d_delta(center) for every built robot, bounded (see the module rprsym.distance.robust).

    Parameters
    ----------
    robot : Robot or Manipulator
        The drawing.
    center : 3 leg lengths
        The joint vector, length unit.
    tolerance : Tolerance or float
        The box of built robots (a float: every length +- it), length unit.
    max_splits, max_subboxes : int
        The lower bound's robust certificates' settings (certify_robust).
    proof : bool
        RobustDistance.lower_proof is then the "robust free box" proof of the cube center +- lower,
        upper_proof the "distance" proof of the witness robot's distance (its geometry that robot).
    nominal : Distance, optional
        The drawing's exact distance at the center if known (with its proof when `proof`).

    Returns
    -------
    RobustDistance

    Examples
    --------
    Every length within +- 0.01 of the drawing's: the distance drops from d = 1.113 to d_delta in
    [1.097, 1.098]:

    >>> import rprsym
    >>> from rprsym.distance.robust import robust_distance
    >>> r = robust_distance(rprsym.Robot.paper(), (20, 20, 20), 0.01)
    >>> r.status, round(r.lower, 3), round(r.upper, 3), round(r.nominal.distance, 3)
    ('certified', 1.097, 1.098, 1.113)
    """
    robot = Robot.of(robot)
    t = check_tolerance(robot, tolerance)
    c = check_center(center, robot)
    d0 = drawing_distance(robot, c, nominal, proof)
    contacts = nearby_contacts(robot, c)
    first, signs, sensitivity = first_order(robot, c, t, contacts)
    proved = [(d0.upper, robot.manipulator, d0.proof)] if d0.status == "certified" else []
    moved = d0.distance
    if signs is not None:
        worst = t.shifted(robot.manipulator, dict(zip(LENGTH_FIELDS, signs)))
        w_upper, w_proof, moved = _witness_upper(Robot(worst), c, contacts, proof)
        if np.isfinite(w_upper):
            proved.append((w_upper, worst, w_proof))
    upper, witness, upper_proof = min(proved, key=lambda x: x[0]) if proved else (None, None, None)
    gap = CERTIFY_GAP * robot.length_scale
    step = max(d0.distance - moved, first or 0.0, gap)
    top = (upper if upper is not None else d0.distance) - gap
    lower, cert, failed = 0.0, None, None
    for k in range(LOWER_STEPS):  # down from the witness's distance: steps of the predicted margin, doubling
        h = top - step * (2**k - 1)
        if h <= 0 or np.any(c - h <= 0):
            break
        attempt = certify_robust(robot, c, [h] * 3, t, max_splits=max_splits, max_subboxes=max_subboxes, refute=False, proof=proof)
        if attempt.status == "certified":
            lower, cert = h, attempt
            break
        failed = h
    for _ in range(BISECT if lower > 0 and failed is not None else 0):  # then halve the interval between
        h = 0.5 * (lower + failed)
        attempt = certify_robust(robot, c, [h] * 3, t, max_splits=max_splits, max_subboxes=max_subboxes, refute=False, proof=proof)
        if attempt.status == "certified":
            lower, cert = h, attempt
        else:
            failed = h
    lower = float(down(lower)) if lower > 0 else 0.0
    status = "certified" if upper is not None and lower > 0 else "undecided"
    return RobustDistance(tuple(map(float, c)), lower, upper, d0, witness, sensitivity, first, status, cert,
                          cert.proof if cert is not None else None, upper_proof)


def _witness_upper(witness, c, contacts, proof):
    """The witness robot's proved upper bound at c without its surface index: the drawing's contacts
    followed to it (`local_contact`), the nearest one's singular point verified.  Returns (upper or inf,
    its proof or None, that contact's float distance)."""
    followed = min((local_contact(witness, c, k.config) for k in contacts), key=lambda k: k.distance)
    upper, proof = upper_bound(witness, c, followed.config, proof=proof)
    return upper, proof, followed.distance


def drawing_distance(robot, c, nominal=None, proof=False):
    """The drawing's exact Distance at the center c: `nominal` if given (it must be the exact, unit-weight
    distance at c: InvalidCubeError otherwise), computed when it is not or when `proof` asks for the proof
    it lacks."""
    if nominal is None or (proof and nominal.proof is None):
        return exact_distance(robot, c, proof=proof)
    if nominal.method != "exact" or tuple(nominal.weights) != (1.0, 1.0, 1.0) or not np.array_equal(nominal.center, c):
        raise InvalidCubeError(f"the nominal distance given is the {nominal.method} distance at {list(nominal.center)} with weights "
                               f"{list(nominal.weights)}: it must be the exact distance at {c.tolist()}, unit weights")
    return nominal


def margin_curve(robot, center, deltas, proofs=None, nominal=None):
    """The margin a tolerance needs, s(delta) = d(c) - d_delta(c), for every length +- delta (length
    unit, each of `deltas`): rows {delta, lower, upper, first_order, status}; lower = d's proved lower
    bound minus d_delta's proved upper bound, upper = d's proved upper bound minus d_delta's proved lower
    bound, each rounded outwards (None where not proved).  With a list `proofs`, the proofs of each
    row's bounds of d_delta are appended to it as (row index, "lower" or "upper", proof).  `nominal`: the
    drawing's exact Distance at the center if known (with its proof when `proofs`), else computed."""
    robot = Robot.of(robot)
    nominal = drawing_distance(robot, check_center(center, robot), nominal, proofs is not None)  # once for every delta
    rows = []
    for k, delta in enumerate(deltas):
        r = robust_distance(robot, center, Tolerance.uniform(delta), proof=proofs is not None, nominal=nominal)
        if proofs is not None:
            proofs += [(k, side, proof) for side, proof in (("lower", r.lower_proof), ("upper", r.upper_proof)) if proof is not None]
        n = r.nominal
        low = float(down(n.lower - r.upper)) if n.status == "certified" and r.upper is not None else None
        high = float(up(n.upper - r.lower)) if n.status == "certified" and r.status == "certified" else None
        rows.append({"delta": float(delta), "lower": low, "upper": high, "first_order": r.first_order, "status": r.status,
                     "d_delta": [r.lower, r.upper], "witness_robot": dataclasses.asdict(r.witness_robot) if r.witness_robot else None})
    return rows


def covered_tolerance(robot, center, half_width, high, steps=COVER_STEPS, proofs=None):
    """The largest uniform tolerance (every length +- delta, delta in [0, high]) for which the cube
    center +- half_width is proved free for every built robot, by bisection: (lower, upper) with the cube
    certified at +- lower (0 if not even the drawing's) and not certified at +- upper (refuted or
    undecided there; None when `high` itself is certified).  With a list `proofs`, the "robust free box"
    proof at +- lower is appended to it (when lower > 0)."""
    robot = Robot.of(robot)
    lo, hi = 0.0, float(high)
    found = {}

    def free(delta):
        cert = certify_robust(robot, center, [half_width] * 3, check_tolerance(robot, delta), max_splits=SEARCH_SPLITS, max_subboxes=SEARCH_BUDGET,
                              refute=False, proof=proofs is not None)
        found[delta] = cert.proof
        return cert.status == "certified"

    if not free(0.0):
        return 0.0, 0.0
    if free(hi):
        lo, hi = hi, None
    else:
        for _ in range(steps):
            mid = 0.5 * (lo + hi)
            if free(mid):
                lo = mid
            else:
                hi = mid
    if proofs is not None and lo > 0:
        proofs.append(found[lo])
    return lo, hi
