"""Helpers shared by the CLI commands."""

from __future__ import annotations

import argparse
import json
from typing import Any


def emit(obj: Any) -> None:
    """Print one JSON document (the ``--json`` output of every command)."""
    print(json.dumps(obj, indent=2))


def bench_subparsers(sub: Any) -> Any:
    """The ``bench`` command's sub-commands (created on first use, so several modules can add theirs)."""
    bench = sub.choices.get("bench")
    if bench is None:
        bench = sub.add_parser("bench", help="run a benchmark of the paper's hypotheses")
        bench.add_subparsers(dest="benchmark", required=True)
    for action in bench._actions:
        if isinstance(action, argparse._SubParsersAction):
            return action
    raise RuntimeError("the bench parser has no sub-commands")  # pragma: no cover - internal invariant


def seed_arg(text: str) -> int:
    """An argparse type: a seed, an integer >= 0."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"a seed is an integer >= 0, got '{text}'") from None
    if value < 0:
        raise argparse.ArgumentTypeError(f"a seed is an integer >= 0, got {value}")
    return value
