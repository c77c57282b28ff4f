"""Claims as exact numbers, and when one claim implies another.

Part of the independent checker (rprsym.proofs.checker).  `exact(kind, claim)` turns a validated
claim (rprsym.proofs.schema) into exact values: every number a Fraction (a float's exact value, a
decimal's exact value), vectors as tuples.  `implies(kind, stronger, weaker)` says whether the first
claim implies the second, per kind (docs/proof-format.md, "Expected claims"): a free box implies
every box inside it, a distance interval every wider one, and so on.  It is the test behind
`rprsym check --expect` and the oracle of the tests' mutation fuzzer: a mutant of a proof that
verifies must claim something the original's claim implies.  `expected(kind, claim, expect)`
builds the claim a user expects from the fields they give (the others taken from the file's claim).
"""

import math
from fractions import Fraction

from ..core.errors import InvalidProofError
from . import reader

LENGTH_FIELDS = ("a2x", "a3x", "a3y", "d1", "d2", "d3")
# the claim fields a user may state with --expect, per kind, with how many numbers each takes
# (a 3-vector or 6-vector also accepts one number for all its entries; "bool" a true or false)
EXPECTABLE = {
    "free box": {"center": 3, "half_widths": 3},
    "singular point in box": {"center": 3, "half_widths": 3},
    "distance": {"center": 3, "weights": 3, "lower": 1, "upper": 1},
    "largest cube": {"bounds": 6, "inside": "bool", "center": 3, "lower": 1, "upper": 1},
    "motion": {"waypoints": "3k", "changes_mode": "bool"},
    "aspects": {"rho": 3},
    "slice complete": {"rho1": 1, "witness_distance": 1},
    "robust free box": {"tolerance": 6, "center": 3, "half_widths": 3},
}
EXPECTABLE_SHAPES = {key: shape for fields in EXPECTABLE.values() for key, shape in fields.items()}


def exact(kind, claim):
    """The claim's fields as exact values (Fractions, tuples of them, bools); the labels, which are
    for the reader only, are left out."""
    out = {"kind": kind, "geometry": _lengths(claim["geometry"])}
    for key, value in claim.items():
        if key == "tolerance":
            out[key] = _lengths(value)
        elif key == "configurations":
            out[key] = tuple(sorted((_value(c["rho"]), _value(c["mid"]), _value(c["rad"])) for c in value))
        elif key not in ("kind", "geometry", "labels"):
            out[key] = _value(value)
    return out


def _lengths(fields):
    return tuple(fields[f].value for f in LENGTH_FIELDS)


def _value(value):
    if isinstance(value, bool):
        return value
    if isinstance(value, float):
        return Fraction(value)
    return tuple(_value(v) for v in value)


def implies(kind, stronger, weaker):
    """None when the claim `stronger` implies `weaker` (both `exact`, `kind` the stronger's), else the
    first difference in words."""
    if weaker["kind"] != kind:
        return f"the file proves a {kind!r} claim, not a {weaker['kind']!r} one"
    if weaker["geometry"] != stronger["geometry"]:
        names = [f for f, a, b in zip(LENGTH_FIELDS, stronger["geometry"], weaker["geometry"]) if a != b]
        return f"the file is about another robot ({', '.join(names)} differ)"
    return IMPLIES[kind](stronger, weaker)


def _box(claim):
    return [(c - h, c + h) for c, h in zip(claim["center"], claim["half_widths"])]


def _inside(inner, outer):
    return all(a >= c and b <= d for (a, b), (c, d) in zip(inner, outer))


def _free_box(s, w):
    return None if _inside(_box(w), _box(s)) else "the expected box is not inside the box the file proves free"


def _singular_point(s, w):
    return None if _inside(_box(s), _box(w)) else "the box the file proves to hold a singular point is not inside the expected one"


def _distance(s, w):
    if (w["center"], w["weights"]) != (s["center"], s["weights"]):
        return "another center or other weights"
    return None if w["lower"] <= s["lower"] and w["upper"] >= s["upper"] else "the expected interval does not hold the proved one"


def _largest_cube(s, w):
    if not _inside(w["bounds"], s["bounds"]):
        return "the expected range is not inside the file's"
    if s["inside"] and not w["inside"]:
        return "the file bounds the cubes inside the range, not every cube centered in it"
    if w["upper"] < s["upper"]:
        return "the expected upper bound is below the proved one"
    if w["lower"] > 0:
        cube = [(c - w["lower"], c + w["lower"]) for c in w["center"]]
        if w["center"] != s["center"] or w["lower"] > s["lower"]:
            return "the expected free cube is not the file's (another center, or a larger half-width)"
        if not _inside([(c, c) for c in w["center"]], w["bounds"]) or (w["inside"] and not _inside(cube, w["bounds"])):
            return "the expected free cube is not in the expected range"
    return None


def _motion(s, w):
    if (w["waypoints"], w["start_box"], w["end_box"]) != (s["waypoints"], s["start_box"], s["end_box"]):
        return "another path or other start and end boxes"
    return None if s["changes_mode"] or not w["changes_mode"] else "the file's motion does not change the assembly mode"


def _aspects(s, w):
    if "rho" in w and any(rho != w["rho"] for rho, _, _ in s["configurations"]):
        return "the configurations are not both at the expected joint vector"
    return None if w["configurations"] == s["configurations"] else "other configurations"


def _slice(s, w):
    if w["rho1"] != s["rho1"]:
        return "another slice"
    return None if w["witness_distance"] >= s["witness_distance"] else "the expected witness distance is below the proved one"


def _robust(s, w):
    if not all(a <= b for a, b in zip(w["tolerance"], s["tolerance"])):
        return "the expected tolerance is not within the file's"
    return _free_box(s, w)


IMPLIES = {"free box": _free_box, "singular point in box": _singular_point, "distance": _distance,
           "largest cube": _largest_cube, "motion": _motion, "aspects": _aspects, "slice complete": _slice,
           "robust free box": _robust}


def expected(claim, expect):
    """The claim a user expects: the exact claim `claim` with the fields of `expect` (a mapping of
    field names to values: numbers, sequences of numbers, decimal strings such as "35,25,45", true or
    false; "kind" the expected kind) put in its place; InvalidProofError for a field the kind does not
    have or a value of the wrong shape."""
    out = dict(claim)
    kind = expect.get("kind", claim["kind"])
    if not isinstance(kind, str) or kind.replace("-", " ") not in EXPECTABLE:
        raise InvalidProofError(f"--expect kind: {reader.shown(kind)} is not a proof kind ({', '.join(sorted(EXPECTABLE))})")
    out["kind"] = kind = kind.replace("-", " ")
    for key, value in expect.items():
        if key == "kind":
            continue
        shape = EXPECTABLE[kind].get(key)
        if shape is None:
            raise InvalidProofError(f"--expect {key}: not a field a {kind!r} claim can be expected to have "
                                    f"({', '.join(EXPECTABLE[kind])})")
        out[key] = _flag(value, key) if shape == "bool" else _shaped(key, _numbers(value, shape, key))
    return out


def _shaped(key, values):
    if key == "bounds":
        return tuple(values[i:i + 2] for i in (0, 2, 4))
    if key == "waypoints":
        return tuple(values[i:i + 3] for i in range(0, len(values), 3))
    return values[0] if EXPECTABLE_SHAPES.get(key) == 1 else values


def _flag(value, key):
    if isinstance(value, bool):
        return value
    if value in ("true", "false"):
        return value == "true"
    raise InvalidProofError(f"--expect {key}: must be true or false, got {reader.shown(value)}")


def _numbers(value, shape, key):
    """The expected numbers of a field, exactly: a Python number is its exact value, a string a
    comma-separated list of plain decimals, each read as the double nearest it (so "41.6655" is the
    center `rprsym certify 41.6655 ...` proved).  One number stands for every entry of a vector."""
    items = value.split(",") if isinstance(value, str) else list(value) if isinstance(value, (list, tuple)) else [value]
    numbers = tuple(_number(v, key) for v in items)
    if shape == "3k":
        if not numbers or len(numbers) % 3:
            raise InvalidProofError(f"--expect {key}: three leg lengths per waypoint, got {len(numbers)} numbers")
        return numbers
    if len(numbers) == 1 and shape in (3, 6):
        numbers *= shape
    if shape == 6 and key == "bounds" and len(numbers) == 2:
        numbers *= 3
    if len(numbers) != shape:
        raise InvalidProofError(f"--expect {key}: {shape} numbers, got {len(numbers)}")
    return numbers


def _number(value, key):
    if isinstance(value, bool) or not isinstance(value, (int, float, Fraction, str)):
        raise InvalidProofError(f"--expect {key}: not a number: {reader.shown(value)}")
    if isinstance(value, str):  # the double nearest the decimal, as every rprsym command reads its numbers
        return Fraction(float(reader.exact_decimal(value.strip(), f"--expect {key}").value))
    if isinstance(value, float) and not math.isfinite(value):
        raise InvalidProofError(f"--expect {key}: not a finite number: {value!r}")
    return Fraction(value)
