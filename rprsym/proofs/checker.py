"""The independent proof checker behind `rprsym check`.

Its trusted base is python-flint (arb balls), the generated kernels (rprsym.kernels, checked against
a fresh SymPy derivation by the tests) and the modules of rprsym.proofs: `reader` (the file's bytes
to JSON, every size bounded), `schema` (each field's declared type, length and range), `claims` (claims
as exact numbers, and when one implies another), `pieces` (covers and segments), `cube` and
`first_order` (the largest cube's tree), `robust` (a box free for every built robot), `motion`
(Krawczyk boxes) and `slices` (a slice's cover).  It imports nothing of the search, the optimizers,
the tracker, the certifier or the robot model (tests/test_layout.py enforces it; `import
rprsym.proofs.checker` loads no other rprsym module but rprsym.core.errors and the kernels), and
re-derives everything it needs from the claim: the geometry as balls around the claim's exact
decimals (B3 by the law of cosines in arb), each piece of the evidence verified on its own and the
claim concluded from the pieces.  docs/proof-format.md is the specification: for each kind, the
theorem the evidence proves, as numbered steps naming the function that checks each.

Kinds: "free box" (no singular configuration has its leg lengths in the box), "singular point in
box" (one has), "distance" (lower <= d(center) <= upper, d the weighted Chebyshev distance to the
singularity surface), "largest cube" (over a joint range of centers, the largest free cube's
half-width lies in [lower, upper]), "motion" (a tracked configuration stays non-singular along a
joint path; with changes_mode, a closed path that ends at another assembly mode), "aspects" (two
configurations of opposite det A signs: no non-singular motion joins them), "slice complete" (every
singular configuration of a slice lies on one of the arcs of a cover, each through its witness),
"robust free box" (no robot built within a tolerance of the drawing has a singular configuration in
the box: `robust`).
"""

import dataclasses
import math
import time
from fractions import Fraction

from flint import arb

from ..core.errors import InvalidProofError
from . import claims, cube, motion, pieces, reader, robust, schema, slices


@dataclasses.dataclass(frozen=True)
class Verdict:
    """The checker's answer about one proof.

    Attributes
    ----------
    status : str
        "verified" (every piece verified, the claim follows, and it implies what was expected) or
        "rejected".
    kind : str
        The proof's kind.
    claim : str
        The claim in words, its numbers as the shortest decimals of the file's doubles.
    reason : str or None
        The first failing piece, or what the claim lacks against the expectation; None when verified.
    pieces : int
        Pieces of the evidence verified.
    seconds : float
        The check's wall-clock time.
    tightest : float or None
        For a largest cube, about the smallest upper bound the evidence proves (the largest leaf bound,
        to a float: a claim may be weaker than its evidence); else None.
    robot : str
        The six lengths of the robot the claim is about, in words.
    geometry : dict
        The six lengths exactly as the file writes them (decimal strings).
    statement : dict
        The claim as exact numbers (rprsym.proofs.claims.exact): what `--expect` is compared with.
    """

    status: str
    kind: str
    claim: str
    reason: str
    pieces: int
    seconds: float
    tightest: float = None
    robot: str = ""
    geometry: dict = None
    statement: dict = None


def check(path, geometry=None, expect=None, tolerance=None):
    """Check the proof file at `path` (.json or .json.gz).

    Parameters
    ----------
    path : str or path-like
        The proof file.
    geometry : Manipulator or mapping, optional
        The robot the proof must be about: anything with the six lengths a2x, a3x, a3y, d1, d2, d3 as
        attributes or keys (floats, read exactly).  A proof about another robot is rejected, naming the
        lengths that differ.
    expect : mapping, optional
        The claim expected, as fields of the kind (rprsym.proofs.claims.EXPECTABLE: e.g. {"kind": "free
        box", "center": (35, 25, 45), "half_widths": 5}); a proof whose claim does not imply it is
        rejected, naming the difference.
    tolerance : Tolerance or mapping, optional
        For a "robust free box" proof, the built robots it must cover: the six half-widths (as
        attributes or keys); the file's tolerance must be at least these.  A proof of another kind is
        about the drawing alone: with a tolerance wider than 0 it is rejected (verified, but not the
        claim expected).

    Returns
    -------
    Verdict

    Raises
    ------
    InvalidProofError
        When the file is not a proof: unreadable, not JSON, beyond the format's limits, or a field
        that is not as declared (docs/proof-format.md); the message names the field.

    Examples
    --------
    A proof written by the search (here a free box's, as ``rprsym certify --proof`` writes it),
    checked by the checker alone:

    >>> import json, pathlib, tempfile, rprsym
    >>> box = rprsym.certify_box(rprsym.Robot.paper(), (20, 20, 20), (1, 1, 1), proof=True)
    >>> path = pathlib.Path(tempfile.mkdtemp()) / "box.json"
    >>> _ = path.write_text(json.dumps(box.proof))
    >>> v = rprsym.check(path)
    >>> v.status, v.claim
    ('verified', 'the box (20.0, 20.0, 20.0) +- (1.0, 1.0, 1.0) holds no singular configuration (2461 leaves)')
    """
    return check_proof(reader.read_file(path), geometry, expect, tolerance)


def check_bytes(raw, geometry=None, expect=None, tolerance=None):
    """Check a proof given as the bytes of its file (see `check`)."""
    return check_proof(reader.parse(raw), geometry, expect, tolerance)


def check_proof(proof, geometry=None, expect=None, tolerance=None):
    """Check a proof object (the parsed JSON of a file, see `check`): a Verdict."""
    start = time.perf_counter()
    kind, claim, evidence = schema.validate(proof)
    statement = claims.exact(kind, claim)
    wanted = _wanted(statement, geometry, expect, tolerance)
    written = {f: claim["geometry"][f].text for f in schema.GEOMETRY_FIELDS}
    robot = robot_words(claim["geometry"])

    def verdict(status, words, reason, count=0, tightest=None):
        return Verdict(status, kind, words, reason, count, time.perf_counter() - start, tightest, robot, written, statement)

    try:
        g = _geometry(claim["geometry"])
        words, count, *tightest = CHECKS[kind](g, claim, evidence)
    except pieces.Rejected as e:
        return verdict("rejected", kind, str(e))
    except InvalidProofError:  # a cross-reference of the evidence out of range: not a proof
        raise
    except (ArithmeticError, ValueError, TypeError, IndexError, KeyError, MemoryError) as e:
        # not reached by any file the schema accepts (the fuzzer of tests/test_checker_fuzz.py looks
        # for one); if it were, the claim is not proved, and the file gets a verdict, not a traceback
        return verdict("rejected", kind, f"the checker could not evaluate the evidence ({type(e).__name__}: {e})")
    difference = None if wanted is None else claims.implies(kind, statement, wanted)
    if difference is None and kind != "robust free box" and tolerance is not None and any(_given_lengths(tolerance, "tolerance")):
        difference = "the claim is about the drawing alone, not every robot built within the tolerance"
    if difference is not None:
        return verdict("rejected", words, f"verified, but not the claim expected: {difference}", count, *tightest)
    return verdict("verified", words, None, count, *tightest)


def _wanted(statement, geometry, expect, tolerance):
    """The exact claim expected from `geometry`, `expect` and `tolerance` (None: nothing expected)."""
    robust = statement["kind"] == "robust free box" and tolerance is not None
    if geometry is None and not expect and not robust:
        return None
    wanted = claims.expected(statement, dict(expect or {}))
    if geometry is not None:
        wanted["geometry"] = _given_lengths(geometry, "geometry")
    if robust and wanted["kind"] == "robust free box":
        wanted["tolerance"] = _given_lengths(tolerance, "tolerance")
    return wanted


def _given_lengths(source, what):
    """The six lengths of a Manipulator, a Tolerance or a mapping, exactly."""
    out = []
    for field in schema.GEOMETRY_FIELDS:
        value = source.get(field) if isinstance(source, dict) else getattr(source, field, None)
        number = isinstance(value, (int, float, Fraction)) and not isinstance(value, bool)
        if not number or (isinstance(value, float) and not math.isfinite(value)):
            raise InvalidProofError(f"the expected {what}'s {field} must be a finite number, got {reader.shown(value)}")
        out.append(Fraction(value))
    return tuple(out)


def robot_words(geometry):
    """The six lengths in words: a length that is a double's exact decimal (as rprsym writes them) as
    that double's shortest decimal, any other as written."""
    def shown(x):
        return repr(float(x.value)) if Fraction(float(x.value)) == x.value else x.text
    return ", ".join(f"{f} = {shown(geometry[f])}" for f in schema.GEOMETRY_FIELDS)


def _ball(x):
    """An exact decimal as a ball holding it: exact when it is a double, else the quotient of two exact integers."""
    return arb(float(x.value)) if Fraction(float(x.value)) == x.value else arb(x.value.numerator) / arb(x.value.denominator)


def _geometry(fields):
    """The kernels' geometry in balls from the claim's exact decimals, after checking exactly that they
    describe a valid robot (a2x and the sides > 0: the schema; a platform triangle that is not flat; A3
    on neither A1 nor A2)."""
    v = {f: fields[f].value for f in schema.GEOMETRY_FIELDS}
    sides = sorted((v["d1"], v["d2"], v["d3"]))
    if not sides[2] < sides[0] + sides[1]:
        raise pieces.Rejected("the geometry's platform sides d1, d2, d3 make no triangle (or a flat one)")
    if (v["a3x"], v["a3y"]) in ((0, 0), (v["a2x"], 0)):
        raise pieces.Rejected("the geometry's A3 coincides with A1 or A2")
    return pieces.kernel_geometry(*(_ball(fields[f]) for f in schema.GEOMETRY_FIELDS))


def _free_box(g, claim, evidence):
    c, h = pieces.box(claim)
    n = pieces.free_box_pieces(g, c, h, evidence)
    return f"the box {pieces.vec(c)} +- {pieces.vec(h)} holds no singular configuration ({n} leaves)", n


# --- a singular point ----------------------------------------------------------------------

def _singular_point(g, claim, evidence):
    c, h = pieces.box(claim)
    rho = pieces.singular_segment(g, evidence["segment"])
    if not all(r >= arb(ci) - arb(hi) and r <= arb(ci) + arb(hi) for r, ci, hi in zip(rho, c, h)):
        raise pieces.Rejected("the witness's joint vectors are not certainly inside the box")
    return f"the box {pieces.vec(c)} +- {pieces.vec(h)} holds a singular configuration", 1


# --- a distance ------------------------------------------------------------------------------

def _distance(g, claim, evidence):
    c, w, lower, upper = claim["center"], claim["weights"], claim["lower"], claim["upper"]
    if not lower <= upper:
        raise pieces.Rejected("lower must be <= upper")
    n = 0
    if lower > 0:
        if "half_widths" not in evidence or "free_box" not in evidence:
            raise pieces.Rejected("a lower bound > 0 needs the evidence's half_widths and free_box")
        h = evidence["half_widths"]
        if not all(Fraction(lower) * Fraction(wi) <= Fraction(hi) for wi, hi in zip(w, h)):
            raise pieces.Rejected("the free box is smaller than lower x weights")
        pieces.box({"center": c, "half_widths": h})
        n += pieces.free_box_pieces(g, c, h, evidence["free_box"])
    rho = pieces.singular_segment(g, evidence["segment"])
    gap = [abs(r - arb(ci)) / arb(wi) for r, ci, wi in zip(rho, c, w)]
    if not all(x <= arb(upper) for x in gap):
        raise pieces.Rejected("the witness's singular point is not certainly within upper of the center")
    return (f"the distance from {pieces.vec(c)} (weights {pieces.vec(w)}) to the singularity surface lies in "
            f"[{lower!r}, {upper!r}]"), n + 1


CHECKS = {"free box": _free_box, "singular point in box": _singular_point, "distance": _distance, "largest cube": cube.largest_cube,
          "motion": motion.motion, "aspects": motion.aspects, "slice complete": slices.slice_complete,
          "robust free box": robust.robust_free_box}
