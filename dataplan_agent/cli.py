"""The ``dataplan`` command line.  Heavy libraries are imported inside each command, so
``dataplan --help`` starts fast."""

from __future__ import annotations

import argparse
import importlib
import logging
import os
import sys
import warnings
from collections.abc import Sequence
from typing import TextIO

from dataplan_agent.commands import COMMAND_MODULES
from dataplan_env.errors import BadInputError, InternalError, ToolError

MAX_MESSAGE = 600
"""The longest error or warning line the CLI prints [characters]."""


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="dataplan", description="DaTAPlan household: anticipate, plan jointly, "
                                "collaborate.  See README.md.")
    p.add_argument("--debug", action="store_true",
                   help="show the Python traceback of an error (also accepted after the command)")
    sub = p.add_subparsers(dest="command", required=True)
    for name in COMMAND_MODULES:
        importlib.import_module(f"dataplan_agent.commands.{name}").register(sub)
    return p


def main(argv: Sequence[str] | None = None) -> int:
    """Run one command; every failure ends in one ``dataplan: ...`` line on stderr and a non-zero code.

    Exit codes: 0 success, 1 a command's own negative outcome (unsolvable goal, unfinished episode),
    2 bad input (argparse usage errors too), 3 a missing or failing external tool, 4 an internal error
    (a bug: please report it with the ``--debug`` traceback), 130 interrupted (Ctrl-C).
    """
    args_list = list(sys.argv[1:] if argv is None else argv)
    debug = "--debug" in args_list or os.environ.get("DATAPLAN_DEBUG", "") not in ("", "0")
    args = build_parser().parse_args([a for a in args_list if a != "--debug"])
    library_log = logging.getLogger("dataplan_agent")
    if not library_log.handlers:  # warnings reach the user once, as `dataplan: warning:`, not via logging too
        library_log.addHandler(logging.NullHandler())
    with warnings.catch_warnings():
        if not debug:
            warnings.showwarning = _show_warning
        try:
            return _run(args)
        except BaseException as exc:  # the catch-all: one line, never a traceback (unless --debug)
            if debug or isinstance(exc, SystemExit):
                raise
            return report(exc)


def _run(args: argparse.Namespace) -> int:
    try:
        return int(args.func(args))
    except BrokenPipeError:  # `dataplan scenarios | head`: the reader left; not an error of ours
        sys.stderr.close()
        return 0


def one_line(message: object, limit: int = MAX_MESSAGE) -> str:
    """``message`` on one line, at most ``limit`` characters."""
    text = " ".join(str(message).split())
    return text if len(text) <= limit else text[: limit - 3] + "..."


EXIT_CODES: tuple[tuple[type[BaseException], int], ...] = (
    (KeyboardInterrupt, 130),
    (BadInputError, 2),
    (ToolError, 3),
    (InternalError, 4),
    # builtin exceptions from outside the project's own classes (first match wins)
    (RecursionError, 4),
    (NotImplementedError, 2),
    (ValueError, 2),
    (KeyError, 2),
    (OSError, 2),
    (RuntimeError, 3),
)
"""The one map from an exception to the CLI's exit code (see :func:`main`); anything else exits 4."""


def exit_code(exc: BaseException) -> int:
    """The exit code for ``exc``: its first matching class in :data:`EXIT_CODES`, else 4 (internal)."""
    return next((code for kind, code in EXIT_CODES if isinstance(exc, kind)), 4)


def report(exc: BaseException) -> int:
    """Print the one-line message for ``exc`` and return the exit code (see :func:`main`)."""
    code = exit_code(exc)
    if code == 130:
        print("dataplan: interrupted", file=sys.stderr)
    elif code == 4:
        print(f"dataplan: internal error: {type(exc).__name__}: {one_line(exc)} (run again with --debug for "
              "the traceback, and please report it)", file=sys.stderr)
    else:  # bad input (2) or a missing or failing tool (3): the message names the fix
        message = exc.args[0] if isinstance(exc, KeyError) and exc.args else exc
        print(f"dataplan: error: {one_line(message)}", file=sys.stderr)
    return code


def _show_warning(message: Warning | str, category: type[Warning], filename: str, lineno: int,
                  file: TextIO | None = None, line: str | None = None) -> None:
    """Warnings in the CLI's format: ``dataplan: warning: <message>`` (one line)."""
    print(f"dataplan: warning: {one_line(message)}", file=sys.stderr)


if __name__ == "__main__":
    sys.exit(main())
