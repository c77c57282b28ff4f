"""A mutation fuzzer over real proofs of every kind: the checker must hold against any file.

Each mutant is a real proof (tests/proof_samples.py) with one field of its claim or its evidence
dropped, duplicated, swapped with a sibling, retyped, stringified, emptied, negated, set to inf, NaN
or a huge number, nested deeply, or (for the token strings of trees and cells) given a forged token.
Two properties, for every mutant:

1. the checker answers within a time bound: verified or rejected (exit 0 or 1 in the CLI), or refused
   as not a proof (InvalidProofError, exit 2) -- never another exception, never a hang;
2. when it says verified, the mutant's claim is implied by the original's
   (rprsym.proofs.claims.implies): a mutation can weaken what a proof claims, never strengthen it.
   One exception: a mutant about another robot whose lengths all lie within 1e-9 of the original's (a
   decimal cut past its double's digits) may verify, the evidence's margins covering so small a change;
   implication cannot judge a claim about another robot, so its claim must be implied once its
   geometry is set back to the original's.  Likewise a pose box re-shaped around the same midpoint that
   still passes its Krawczyk test names the same configuration by another box (`renamed`).

The README's test command runs MUTANTS examples per kind; `pytest -m full` runs FULL_MUTANTS.
"""

import contextlib
import json
import signal

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from proof_samples import NAMES, sample

from rprsym.core.errors import InvalidProofError
from rprsym.proofs import checker, claims, schema

MUTANTS = 150
FULL_MUTANTS = 10_000
TIME_BOUND = 60.0  # seconds per mutant: a hang detector (the originals check in 0.004-0.4 s), not a speed test

OPERATIONS = ("drop", "duplicate", "swap", "retype", "stringify", "empty", "negate", "inf", "nan", "huge", "tiny", "nest",
              "token")
RETYPED = (0, 1, -1, 2.5, True, False, None, "", "x", [], {}, [0], {"a": 1}, "0x1.0000000000000p+0")
HUGE = ("0x1.fffffffffffffp+255", "0x1.0000000000000p+1000", "0x1." + "f" * 500 + "p+0", "9" * 5000, 10**30, "1e999999")
TINY = ("0x0.0000000000001p-1022", "0x0.0p+0", "-0x0.0p+0", "0." + "0" * 1099 + "1")
TOKENS = "RTALSF8OWUKCEX?,\x00 LS"


def paths(proof):
    """Every (container path, key) of the proof, the claim's and the evidence's apart (an iterative walk)."""
    out = {"claim": [], "evidence": []}
    stack = [(proof[part], (part,), part) for part in ("claim", "evidence")] + [(proof, (), "claim")]
    while stack:
        value, where, part = stack.pop()
        keys = list(value) if isinstance(value, dict) else range(len(value)) if isinstance(value, list) else []
        for k in keys:
            out[part].append(where + (k,))
            stack.append((value[k], where + (k,), part))
    return out


PATHS = {}


def mutate(proof, path, op, pick):
    """The JSON bytes of `proof` with the operation `op` applied at `path` (pick: a number choosing among
    the operation's variants)."""
    parent = proof
    for k in path[:-1]:
        parent = parent[k]
    key, value = path[-1], parent[path[-1]]
    siblings = list(parent) if isinstance(parent, dict) else list(range(len(parent)))
    marker = None
    if op == "drop":
        del parent[key]
    elif op == "duplicate":
        if isinstance(parent, list):
            parent.insert(key, value)
        else:  # a key written twice: only the text can hold it
            marker = key
            parent["\x00duplicate"] = value
    elif op == "swap":
        other = siblings[pick % len(siblings)]
        parent[key], parent[other] = parent[other], value
    elif op == "retype":
        parent[key] = RETYPED[pick % len(RETYPED)]
    elif op == "stringify":
        parent[key] = json.dumps(value) if pick % 2 else str(value)
    elif op == "empty":
        parent[key] = ("", [], {}, 0)[pick % 4]
    elif op == "negate":
        parent[key] = _negated(value)
    elif op == "inf":
        parent[key] = ("inf", "-inf", "0x1.0000000000000p+1024", "Infinity", float("inf"))[pick % 5]
    elif op == "nan":
        parent[key] = ("nan", "NaN", float("nan"), "-nan")[pick % 4]
    elif op == "huge":
        parent[key] = HUGE[pick % len(HUGE)]
    elif op == "tiny":
        parent[key] = TINY[pick % len(TINY)]
    elif op == "nest":
        depth = (3, 20, 1100)[pick % 3]
        nested = value
        for _ in range(min(depth, 20)):
            nested = [nested]
        parent[key] = nested if depth <= 20 else "\x00deep"
    elif op == "token":
        parent[key] = _forged_tokens(value, pick)
    text = json.dumps(proof, separators=(",", ":"), allow_nan=True)
    if marker is not None:
        text = text.replace('"\\u0000duplicate"', json.dumps(marker), 1)
    if '"\\u0000deep"' in text:
        text = text.replace('"\\u0000deep"', "[" * 1100 + json.dumps(value) + "]" * 1100, 1)
    return text.encode()


def _negated(value):
    if isinstance(value, str):
        return value[1:] if value.startswith("-") else "-" + value
    if isinstance(value, bool):
        return not value
    if isinstance(value, (int, float)):
        return -value
    if isinstance(value, list):
        return [_negated(v) for v in value]
    return value


def _forged_tokens(value, pick):
    if not isinstance(value, str) or not value:
        return TOKENS[pick % len(TOKENS)]
    at = pick % len(value)
    forged = TOKENS[(pick // len(value)) % len(TOKENS)]
    return (value[:at] + forged + value[at + 1:], value[:at] + forged + value[at:], value[:at] + value[at + 1:], [value])[pick % 4]


@contextlib.contextmanager
def time_bound(seconds):
    def expired(signum, frame):
        raise TimeoutError(f"the checker did not answer within {seconds} s")

    previous = signal.signal(signal.SIGALRM, expired)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)


def check_mutant(name, data):
    original = sample(name)
    if name not in PATHS:
        PATHS[name] = paths(original)
    part = data.draw(st.sampled_from([p for p in ("claim", "evidence") if PATHS[name][p]]), label="part")
    path = data.draw(st.sampled_from(PATHS[name][part]), label="path")
    op = data.draw(st.sampled_from(OPERATIONS), label="operation")
    pick = data.draw(st.integers(0, 10**6), label="variant")
    raw = mutate(original, path, op, pick)
    with time_bound(TIME_BOUND):
        try:
            verdict = checker.check_bytes(raw)
        except InvalidProofError as e:
            assert str(e) and "\n" not in str(e)  # one line, naming the field
            return "refused"
    assert verdict.status in ("verified", "rejected")
    assert "could not evaluate" not in (verdict.reason or ""), verdict.reason  # the schema lets no such input through
    if verdict.status == "verified":
        kind, claim, _ = schema.validate(json.loads(raw))
        ref_kind, ref_claim, _ = schema.validate(sample(name))
        stronger, weaker = claims.exact(ref_kind, ref_claim), claims.exact(kind, claim)
        if neighbours(stronger["geometry"], weaker["geometry"]):
            # a length's decimal cut far past its double's digits: another robot, whose claim the
            # original's cannot imply; the rest of the claim must still be implied
            weaker["geometry"] = stronger["geometry"]
        renamed(stronger, weaker)
        difference = claims.implies(ref_kind, stronger, weaker)
        assert difference is None, (path, op, pick, difference)
    return verdict.status


def renamed(stronger, weaker):
    """A pose box of a motion or an aspects claim re-shaped around the same midpoint (its radii permuted or
    changed) that still passes its Krawczyk test names the same configuration by another box: set it back."""
    for key in ("start_box", "end_box"):
        if key in weaker and weaker[key] != stronger[key] and weaker[key][0] == stronger[key][0]:
            weaker[key] = stronger[key]
    if "configurations" in weaker:
        mids = {(rho, mid): rad for rho, mid, rad in stronger["configurations"]}
        weaker["configurations"] = tuple(sorted((rho, mid, mids.get((rho, mid), rad)) for rho, mid, rad in weaker["configurations"]))


def neighbours(a, b):
    """True when two geometries (six exact lengths) differ, each length by at most 1e-9 of the largest."""
    scale = max(abs(x) for x in a)
    return a != b and all(abs(x - y) <= scale / 10**9 for x, y in zip(a, b))


FUZZ = settings(max_examples=MUTANTS, suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])


@pytest.mark.slow
@pytest.mark.parametrize("name", NAMES)
@FUZZ
@given(data=st.data())
def test_no_mutant_breaks_the_checker(name, data):
    check_mutant(name, data)


@pytest.mark.full
@pytest.mark.parametrize("name", NAMES)
@settings(FUZZ, max_examples=FULL_MUTANTS)
@given(data=st.data())
def test_no_mutant_of_ten_thousand_breaks_the_checker(name, data):
    check_mutant(name, data)


def test_the_mutations_reach_every_answer():
    """The fuzzer is not vacuous: on one sample, its operations give all three answers."""
    original = sample("free box")
    answers = set()
    for path, op, pick in [(("claim", "center", 0), "huge", 0), (("claim", "center", 0), "retype", 1),
                           (("claim", "half_widths", 0), "swap", 1), (("evidence", "cells", 0), "token", 1)]:
        try:
            answers.add(checker.check_bytes(mutate(sample("free box"), path, op, pick)).status)
        except InvalidProofError:
            answers.add("refused")
    assert answers == {"verified", "rejected", "refused"}, answers
    assert checker.check_proof(original).status == "verified"
