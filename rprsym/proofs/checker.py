"""The independent proof checker behind `rprsym check`.

Its trusted base is python-flint (arb balls), the generated kernels (rprsym.kernels, checked against
a fresh SymPy derivation by the tests) and the modules of rprsym.proofs (this one, `pieces`: numbers,
covers and segments, `cube`: the largest cube's tree, `robust`: a box free for every built robot, `motion`: Krawczyk boxes, `slices`: a slice's
cover, `format`: the file); it imports nothing of the search, the
optimizers, the tracker or the certifier (tests/test_layout.py enforces it) and re-derives
everything it needs from the claim: the geometry as balls around the claim's decimal strings (B3
by the law of cosines in arb), the claimed box from its center and half-widths, each piece of the
evidence verified on its own and the claim concluded from the pieces.  docs/proof-format.md is the
specification; see there for what each kind claims and what proves it.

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
import decimal
import time
from fractions import Fraction

from flint import arb

from ..core.errors import InvalidProofError
from . import cube, motion, pieces, robust, slices
from . import format as proof_format


@dataclasses.dataclass(frozen=True)
class Verdict:
    """status "verified" or "rejected"; claim : the claim in words; reason : the first failing
    piece (None when verified); pieces : pieces verified; seconds : the check's time; tightest : for
    a largest cube, about the smallest upper bound the evidence proves (the largest leaf bound, to
    a float: a claim may be weaker than its evidence), else None."""

    status: str
    kind: str
    claim: str
    reason: str
    pieces: int
    seconds: float
    tightest: float = None


def check(path):
    """Check the proof file at `path`: a Verdict; InvalidProofError if it is not a proof."""
    return check_proof(proof_format.read(path))


def check_proof(proof):
    """Check a proof object (the parsed file): a Verdict."""
    start = time.perf_counter()
    claim = proof["claim"]
    kind = claim.get("kind")
    if kind not in CHECKS:
        raise InvalidProofError(f"unknown proof kind {kind!r} (known: {', '.join(sorted(CHECKS))})")
    try:
        g = _geometry(claim.get("geometry"))
        words, count, *tightest = CHECKS[kind](g, claim, proof["evidence"])
    except pieces.Rejected as e:
        return Verdict("rejected", kind, kind, str(e), 0, time.perf_counter() - start)
    except InvalidProofError:
        raise
    except (KeyError, TypeError, ValueError, IndexError, AttributeError) as e:
        return Verdict("rejected", kind, kind, f"malformed evidence ({type(e).__name__}: {e})", 0, time.perf_counter() - start)
    return Verdict("verified", kind, words, None, count, time.perf_counter() - start, *tightest)


def _length(text):
    """A decimal string as a ball: the exact point when it is a float's exact value, else arb's
    enclosure of the decimal."""
    if not isinstance(text, str):
        raise TypeError(f"a length must be a decimal string, got {text!r}")
    exact = decimal.Decimal(text)
    value = float(text)
    return arb(value) if decimal.Decimal(value) == exact else arb(text)


def _geometry(fields):
    """The kernels' geometry in balls from the claim's decimal strings: each ball holds the decimal;
    b3x = (d1^2 + d3^2 - d2^2) / (2 d1), b3y = sqrt(d3^2 - b3x^2) (B3 left of B1->B2)."""
    if not isinstance(fields, dict) or set(fields) != set(proof_format.GEOMETRY_FIELDS):
        raise InvalidProofError(f"the claim's geometry must have exactly {', '.join(proof_format.GEOMETRY_FIELDS)}")
    try:
        v = {k: _length(fields[k]) for k in proof_format.GEOMETRY_FIELDS}
    except (ValueError, TypeError, decimal.InvalidOperation) as e:
        raise InvalidProofError(f"the claim's geometry is not decimal numbers: {e}") from None
    return pieces.kernel_geometry(*(v[k] for k in proof_format.GEOMETRY_FIELDS))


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
    c = pieces.numbers(claim["center"], 3)
    w = pieces.numbers(claim["weights"], 3)
    lower, upper = pieces.number(claim["lower"]), pieces.number(claim["upper"])
    if not all(x > 0 for x in w) or not 0 <= lower <= upper:
        raise pieces.Rejected("weights must be > 0 and 0 <= lower <= upper")
    n = 0
    if lower > 0:
        h = pieces.numbers(evidence["half_widths"], 3)
        if not all(Fraction(lower) * Fraction(wi) <= Fraction(hi) for wi, hi in zip(w, h)):
            raise pieces.Rejected("the free box is smaller than lower x weights")
        pieces.box({"center": claim["center"], "half_widths": evidence["half_widths"]})
        n += pieces.free_box_pieces(g, c, h, evidence["free_box"])
    rho = pieces.singular_segment(g, evidence["segment"])
    gap = [abs(r - arb(ci)) / arb(wi) for r, ci, wi in zip(rho, c, w)]
    if not all(x <= arb(upper) for x in gap):
        raise pieces.Rejected("the witness's singular point is not certainly within upper of the center")
    return f"the distance from {pieces.vec(c)} to the singularity surface lies in [{lower!r}, {upper!r}]", n + 1


CHECKS = {"free box": _free_box, "singular point in box": _singular_point, "distance": _distance, "largest cube": cube.largest_cube,
          "motion": motion.motion, "aspects": motion.aspects, "slice complete": slices.slice_complete,
          "robust free box": robust.robust_free_box}
