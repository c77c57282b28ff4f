"""Plain data of rprsym's results: JSON-able copies and their canonical text."""

import dataclasses
import json

import numpy as np


def plain(value):
    """JSON-able copy: dataclasses to dicts (but for fields marked metadata={"plain": False}, such as
    a proof, which goes to its own file), tuples to lists, NumPy to Python numbers and lists."""
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        return {f.name: plain(getattr(value, f.name)) for f in dataclasses.fields(value) if f.metadata.get("plain", True)}
    if isinstance(value, dict):
        return {str(k): plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [plain(v) for v in value]
    if isinstance(value, np.ndarray):
        return plain(value.tolist())
    if isinstance(value, np.generic):
        return value.item()
    return value


def dumps(data, indent=1):
    """The canonical text of plain data: sorted keys, repr floats, no NaN, final newline."""
    return json.dumps(data, indent=indent, sort_keys=True, allow_nan=False) + "\n"
