"""A minimal TOML writer for tests: any JSON-like value as inline TOML (``tomllib`` reads it back).

Used by the fuzz tests to put generated household data on disk; handles exactly what ``tomllib``
produces (tables, arrays, strings, integers, floats including nan/inf, booleans).
"""

from __future__ import annotations

import json
import math
from typing import Any


def value(v: Any) -> str:
    """One TOML value (inline tables and arrays)."""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if math.isnan(v):
            return "nan"
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return repr(v)
    if isinstance(v, str):
        return json.dumps(v)  # JSON string escapes are valid TOML basic-string escapes
    if isinstance(v, list):
        return "[" + ", ".join(value(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{" + ", ".join(f"{json.dumps(str(k))} = {value(x)}" for k, x in v.items()) + "}"
    raise TypeError(f"no TOML form for {type(v).__name__}")


def dumps(doc: dict[str, Any]) -> str:
    """A document: one ``key = value`` line per top-level key."""
    return "".join(f"{json.dumps(str(k))} = {value(v)}\n" for k, v in doc.items())
