"""Old spellings of the command line and of its JSON, kept for one version (until rprsym 0.3).

A script written for an earlier version keeps working: an old option is rewritten to its new
spelling before the parser sees it, with one warning line on stderr naming the new one; a JSON field
that moved is written under its old name too, and `deprecated` maps each old name to the new.
CHANGELOG.md lists every rename under Changed.
"""

import sys

UNTIL = "0.3"
# (command, old option) -> the new option
OPTIONS = {
    ("certify", "--budget"): "--max-subboxes",
    ("box", "--budget"): "--max-center-boxes",
}
# commands whose joint vector was `--center R1 R2 R3` and is now three positional numbers
CENTER = {"certify", "workspace"}
# command -> {old JSON field: the new field's path}
FIELDS = {
    "box": {"upper_bound": ("optimality", "upper_bound")},
    "mode-change": {"tracked": ("motion",)},
}


def warn(old, new):
    print(f"rprsym: warning: {old} is deprecated, use {new} (the old spelling goes in rprsym {UNTIL})", file=sys.stderr)


def modernize(argv):
    """argv with every old option of its command (its first word that is not an option) in its new spelling."""
    argv = list(argv)
    at = next((i for i, a in enumerate(argv) if not a.startswith("-")), None)
    if at is None:
        return argv
    command, out, rest = argv[at], argv[:at + 1], argv[at + 1:]
    i = 0
    while i < len(rest):
        name, eq, value = rest[i].partition("=")
        if (command, name) in OPTIONS:
            warn(name, OPTIONS[command, name])
            out += [OPTIONS[command, name]] + ([value] if eq else [])
        elif command in CENTER and name == "--center" and not eq:
            warn("--center R1 R2 R3", "three positional leg lengths")
            out[at + 1:at + 1] = rest[i + 1:i + 4]  # the parser reads positionals anywhere after the command
            i += 3
        else:
            out.append(rest[i])
        i += 1
    return out


def old_fields(command, payload):
    """The JSON payload of `command` with its moved fields also under their old names, and `deprecated`."""
    moved = {}
    for old, path in FIELDS.get(command, {}).items():
        value = payload
        for key in path:
            value = value.get(key) if isinstance(value, dict) else None
        if old not in payload and value is not None:
            moved[old] = value
    if not moved:
        return payload
    names = {old: ".".join(FIELDS[command][old]) for old in moved}
    return {**payload, **moved, "deprecated": {old: f"use {new}; {old} goes in rprsym {UNTIL}" for old, new in names.items()}}
