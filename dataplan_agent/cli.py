"""The ``dataplan`` command line.  Heavy libraries are imported inside each command, so
``dataplan --help`` starts fast."""

from __future__ import annotations

import argparse
import importlib
import sys
from collections.abc import Sequence

from dataplan_agent.commands import COMMAND_MODULES


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="dataplan", description="DaTAPlan household: anticipate, plan jointly, "
                                "collaborate.  See README.md.")
    sub = p.add_subparsers(dest="command", required=True)
    for name in COMMAND_MODULES:
        importlib.import_module(f"dataplan_agent.commands.{name}").register(sub)
    return p


def main(argv: Sequence[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    from dataplan_env.household import HouseholdError

    try:
        return int(args.func(args))
    except BrokenPipeError:  # `dataplan scenarios | head`: the reader left; not an error of ours
        sys.stderr.close()
        return 0
    except (HouseholdError, ValueError, KeyError, OSError) as exc:
        message = exc.args[0] if isinstance(exc, KeyError) and exc.args else exc
        print(f"dataplan: error: {message}", file=sys.stderr)
        return 2
    except RuntimeError as exc:  # a missing tool (Fast Downward not installed), with its install hint
        print(f"dataplan: error: {exc}", file=sys.stderr)
        return 3


if __name__ == "__main__":
    sys.exit(main())
