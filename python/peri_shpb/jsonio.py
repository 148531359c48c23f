"""JSON as every output of the package writes it: valid JSON (RFC 8259), which has no NaN
or Infinity; a value that cannot be computed (NaN, an infinity) is null. numpy scalars and
arrays become plain numbers and lists."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np


def plain(value):
    """`value` with every non-finite float as None and numpy types as Python's."""
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    if isinstance(value, (float, np.floating)):
        return float(value) if math.isfinite(value) else None
    if isinstance(value, np.integer):
        return int(value)
    if isinstance(value, dict):
        return {key: plain(item) for key, item in value.items()}
    if isinstance(value, (list, tuple)):
        return [plain(item) for item in value]
    if isinstance(value, np.ndarray):
        return plain(value.tolist())
    if isinstance(value, Path):
        return str(value)
    return value


def dumps(value, **kwargs) -> str:
    """json.dumps of plain(value), refusing anything that would not be valid JSON."""
    return json.dumps(plain(value), allow_nan=False, **kwargs)


def nan_for_none(value):
    """The reverse for a number read back: null is NaN."""
    return math.nan if value is None else value
