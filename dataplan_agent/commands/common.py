"""Helpers shared by the CLI commands."""

from __future__ import annotations

import argparse
import json
from typing import Any


def emit(obj: Any) -> None:
    """Print one JSON document (the ``--json`` output of every command)."""
    print(json.dumps(obj, indent=2))


def seed_arg(text: str) -> int:
    """An argparse type: a seed, an integer >= 0."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"a seed is an integer >= 0, got '{text}'") from None
    if value < 0:
        raise argparse.ArgumentTypeError(f"a seed is an integer >= 0, got {value}")
    return value
