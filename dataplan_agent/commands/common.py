"""Helpers shared by the CLI commands."""

from __future__ import annotations

import json
from typing import Any

DEFAULT_HOUSEHOLD = "household-1"


def emit(obj: Any) -> None:
    """Print one JSON document (the ``--json`` output of every command)."""
    print(json.dumps(obj, indent=2))
