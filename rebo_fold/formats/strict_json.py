"""Strict JSON: what every report, manifest and ``--json`` answer is written as.

Numpy scalars and arrays become plain numbers and lists; a value that is not
finite becomes ``null`` (JSON has no NaN), and ``allow_nan=False`` guarantees
that nothing else slips through.
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping
from enum import Enum
from typing import Any


def json_ready(obj: Any) -> Any:
    """``obj`` with numpy values as Python ones, tuples as lists, NaN/inf as None, enums as their value."""
    if isinstance(obj, Mapping):
        return {k: json_ready(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [json_ready(v) for v in obj]
    if isinstance(obj, Enum):
        return obj.value
    if hasattr(obj, "tolist") and not isinstance(obj, (str, bytes)):
        obj = obj.tolist()
        if isinstance(obj, list):
            return json_ready(obj)
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    return obj


def dumps(obj: Any) -> bytes:
    """Readable, strict JSON bytes (keys keep their order)."""
    return (json.dumps(json_ready(obj), indent=1, ensure_ascii=False, allow_nan=False) + "\n").encode()


def dumps_text(obj: Any) -> str:
    """The same as text, without the trailing newline (for printing)."""
    return json.dumps(json_ready(obj), indent=1, allow_nan=False)
