"""The declared fields of every proof kind: each field's type, length and range, checked before use.

Part of the independent checker (rprsym.proofs.checker).  `validate(proof)` reads the claim and the
evidence of a proof object (rprsym.proofs.reader) against its kind's declaration and returns them as
plain typed values: numbers as floats (from their hexadecimal strings), lengths of the geometry as
reader.Exact, trees and cells as strings over their alphabet, indices and signs as ints (never bools),
lists of their declared lengths.  A missing field, an unknown one, a wrong type, a length or a value
out of range is an InvalidProofError naming the field (`claim.center[2]: ...`).  What is checked here is
what a field is, one field at a time; what the fields prove together is checked by the kinds' modules.
docs/proof-format.md lists the same declarations for a reader of the format.
"""

from ..core.errors import InvalidProofError
from . import reader

GEOMETRY_FIELDS = ("a2x", "a3x", "a3y", "d1", "d2", "d3")
MAX_AGGREGATES = 64  # KKT aggregates per cover: each F leaf is tested against every one
MAX_EDGES = 4097  # angle edges of a cover (its cells are their count squared)


# --- the vocabulary ---------------------------------------------------------------------------

class Number:
    """A float in float.hex form, with an optional range test."""

    def __init__(self, test=None, what=""):
        self.test, self.what = test, what

    def read(self, value, where):
        x = reader.hex_float(value, where)
        if self.test is not None and not self.test(x):
            raise InvalidProofError(f"{where}: {x!r} must be {self.what}")
        return x


class Decimal:
    """A length of the geometry or of a tolerance: a plain decimal string (reader.Exact)."""

    def __init__(self, test=None, what=""):
        self.test, self.what = test, what

    def read(self, value, where):
        x = reader.exact_decimal(value, where)
        if self.test is not None and not self.test(x.value):
            raise InvalidProofError(f"{where}: {x.text} must be {self.what}")
        return x


class Integer:
    """A JSON integer (not a bool) in [low, high], and one of `only` when given."""

    def __init__(self, low, high, only=None):
        self.low, self.high, self.only = low, high, only

    def read(self, value, where):
        if type(value) is not int or not self.low <= value <= self.high or (self.only is not None and value not in self.only):
            allowed = " or ".join(map(str, self.only)) if self.only else f"an integer in [{self.low}, {self.high}]"
            raise InvalidProofError(f"{where}: must be {allowed}, got {reader.shown(value)}")
        return value


class Flag:
    """true or false."""

    def read(self, value, where):
        if type(value) is not bool:
            raise InvalidProofError(f"{where}: must be true or false, got {reader.shown(value)}")
        return value


class Label:
    """A mode number for the reader (an integer >= 1) or null: not part of the claim."""

    def read(self, value, where):
        return None if value is None else Integer(1, 10**6).read(value, where)


class Tokens:
    """A non-empty string of single-character tokens from `alphabet`."""

    def __init__(self, alphabet):
        self.alphabet = frozenset(alphabet)

    def read(self, value, where):
        if not isinstance(value, str) or not value:
            raise InvalidProofError(f"{where}: must be a non-empty string of the tokens {''.join(sorted(self.alphabet))}, "
                                    f"got {reader.shown(value)}")
        if not set(value) <= self.alphabet:
            bad = next(ch for ch in value if ch not in self.alphabet)
            raise InvalidProofError(f"{where}: unknown token {bad!r} (the tokens here are {''.join(sorted(self.alphabet))})")
        return value


class Choice:
    """One of a few strings."""

    def __init__(self, *choices):
        self.choices = choices

    def read(self, value, where):
        if not isinstance(value, str) or value not in self.choices:
            raise InvalidProofError(f"{where}: must be one of {', '.join(map(repr, self.choices))}, got {reader.shown(value)}")
        return value


class List:
    """A JSON array of `item`, with at least `low` and at most `high` entries."""

    def __init__(self, item, low=0, high=None):
        self.item, self.low, self.high = item, low, high

    def read(self, value, where):
        if not isinstance(value, list):
            raise InvalidProofError(f"{where}: must be a list, got {reader.shown(value)}")
        if len(value) < self.low or (self.high is not None and len(value) > self.high):
            size = f"{self.low}" if self.low == self.high else f"{self.low} to {self.high if self.high is not None else 'any number of'}"
            raise InvalidProofError(f"{where}: must have {size} entries, has {len(value)}")
        return [self.item.read(v, f"{where}[{i}]") for i, v in enumerate(value)]


def vector(n, test=None, what=""):
    return List(Number(test, what), n, n)


class Record:
    """A JSON object with exactly the `required` fields and any of the `optional` ones."""

    def __init__(self, required, optional=None):
        self.required, self.optional = required, optional or {}

    def read(self, value, where):
        if not isinstance(value, dict):
            raise InvalidProofError(f"{where}: must be an object, got {reader.shown(value)}")
        missing = [k for k in self.required if k not in value]
        unknown = sorted(k for k in value if k not in self.required and k not in self.optional)
        if missing:
            raise InvalidProofError(f"{where}: the field {missing[0]!r} is missing")
        if unknown:
            raise InvalidProofError(f"{where}: unknown field {reader.shown(unknown[0])}")
        specs = {**self.required, **self.optional}
        return {k: specs[k].read(v, f"{where}.{k}") for k, v in value.items()}


class Tuple:
    """A JSON array of fixed length, entry i read by specs[i]."""

    def __init__(self, *specs):
        self.specs = specs

    def read(self, value, where):
        if not isinstance(value, list) or len(value) != len(self.specs):
            raise InvalidProofError(f"{where}: must be a list of {len(self.specs)} entries, got {reader.shown(value)}")
        return [s.read(v, f"{where}[{i}]") for i, (s, v) in enumerate(zip(self.specs, value))]


def positive(x):
    return x > 0


def nonnegative(x):
    return x >= 0


# --- the kinds --------------------------------------------------------------------------------

GEOMETRY = Record({"a2x": Decimal(positive, "> 0"), "a3x": Decimal(), "a3y": Decimal(), "d1": Decimal(positive, "> 0"),
                   "d2": Decimal(positive, "> 0"), "d3": Decimal(positive, "> 0")})
TOLERANCE = Record({f: Decimal(nonnegative, ">= 0") for f in GEOMETRY_FIELDS})
LEGS = vector(3, positive, "> 0 (a leg length)")
HALF_WIDTHS = vector(3, positive, "> 0")
CONFIGURATION = Tuple(Number(positive, "> 0 (rho1, a leg length)"), Number(), Number())  # (rho1, theta1, alpha)
SEGMENT = Tuple(CONFIGURATION, CONFIGURATION)
POSE_BOX = Tuple(vector(3), vector(3, positive, "> 0 (a radius)"))  # [mid, rad]
AGGREGATE = Record({"weights": vector(3, nonnegative, ">= 0"), "sides": List(Integer(-1, 1, (-1, 1)), 3, 3),
                    "mu": Number()})
COVER = {"edges": List(Number(), 2, MAX_EDGES), "cells": List(Tokens("RTALSF"), 1)}
FREE_BOX = Record({"rho1": vector(2), **COVER}, {"aggregates": List(AGGREGATE, 0, MAX_AGGREGATES)})
UNREACHABLE = Record({"edges": List(Number(), 2, MAX_EDGES), "cells": List(Tokens("TAL"), 1)})
CONTACT_ROW = Record({"signs": List(Integer(-1, 1), 3, 3), "offsets": vector(3), "mid": vector(4),
                      "rad": vector(4, positive, "> 0 (a radius)"), "inverse": vector(16), "weight": Number(positive, "> 0")})
LABELS = Record({}, {k: Label() for k in ("start_mode", "end_mode", "from_mode", "to_mode")})
STEP = Tuple(Integer(0, 10**9), Number(), Number(), vector(3), vector(3, positive, "> 0 (a radius)"))
ROBOTS = Record({"lengths": vector(6), "widths": vector(6, nonnegative, ">= 0")})  # a box of robots
MODE_BOX = Record({"rho": LEGS, "mid": vector(3), "rad": vector(3, positive, "> 0 (a radius)")})

KINDS = {
    "free box": (Record({"center": LEGS, "half_widths": HALF_WIDTHS}), FREE_BOX),
    "singular point in box": (Record({"center": LEGS, "half_widths": HALF_WIDTHS}), Record({"segment": SEGMENT})),
    "distance": (Record({"center": LEGS, "weights": vector(3, positive, "> 0"), "lower": Number(nonnegative, ">= 0"),
                         "upper": Number(nonnegative, ">= 0")}),
                 Record({"segment": SEGMENT}, {"half_widths": HALF_WIDTHS, "free_box": FREE_BOX})),
    "largest cube": (Record({"bounds": List(vector(2, positive, "> 0 (a leg length)"), 3, 3), "inside": Flag(), "center": LEGS,
                             "lower": Number(nonnegative, ">= 0"), "upper": Number(nonnegative, ">= 0")}),
                     Record({"root": vector(3), "radii": List(Number(positive, "> 0"), 1), "tree": Tokens("8OWUFK"),
                             "segments": List(SEGMENT), "witnesses": List(Integer(0, 10**9)), "unreachable": List(UNREACHABLE)},
                            {"first_order": List(List(CONTACT_ROW, 1)), "half_widths": HALF_WIDTHS, "free_box": FREE_BOX,
                             "mode": POSE_BOX})),
    "motion": (Record({"waypoints": List(LEGS, 2), "start_box": POSE_BOX, "end_box": POSE_BOX, "changes_mode": Flag(),
                       "labels": LABELS}),
               Record({"steps": List(STEP, 1)})),
    "aspects": (Record({"configurations": List(MODE_BOX, 2, 2), "labels": LABELS}), Record({})),
    "slice complete": (Record({"rho1": Number(positive, "> 0"), "witness_distance": Number(positive, "> 0")}),
                       Record({"offset": Number(), "half_side": Number(positive, "> 0"), "tree": Tokens("TAES"),
                               "strands": List(Tuple(Choice("alpha", "theta1"), Number(), Number()))})),
    "robust free box": (Record({"tolerance": TOLERANCE, "center": LEGS, "half_widths": HALF_WIDTHS}),
                        Record({"tree": Tokens("SC"), "nodes": List(ROBOTS, 1), "covers": List(FREE_BOX)})),
}


def validate(proof):
    """The kind, claim and evidence of a proof object, read against the kind's declaration: (kind,
    claim, evidence) as typed values; InvalidProofError naming the first field that is not as declared."""
    Record({"format": Choice(reader.FORMAT), "claim": _Any(), "evidence": _Any()}).read(proof, "the proof")
    claim = proof["claim"]
    if not isinstance(claim, dict):
        raise InvalidProofError(f"claim: must be an object, got {reader.shown(claim)}")
    kind = claim.get("kind")
    if not isinstance(kind, str) or kind not in KINDS:
        raise InvalidProofError(f"claim.kind: unknown proof kind {reader.shown(kind)} (known: {', '.join(sorted(KINDS))})")
    claim_spec, evidence_spec = KINDS[kind]
    fields = {"kind": Choice(kind), "geometry": GEOMETRY, **claim_spec.required}
    typed_claim = Record(fields, claim_spec.optional).read(claim, "claim")
    return kind, typed_claim, evidence_spec.read(proof["evidence"], "evidence")


class _Any:
    def read(self, value, where):
        return value
