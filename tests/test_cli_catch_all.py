"""The CLI's catch-all: any exception is one line and a non-zero exit; ``--debug`` shows the traceback."""

from __future__ import annotations

import argparse
import warnings

import pytest

from dataplan_agent import cli
from dataplan_env.errors import BadInputError, InternalError, ToolError
from dataplan_env.geometry import NoPathError


def _raising(exc: BaseException):  # type: ignore[no-untyped-def]
    def command(args: argparse.Namespace) -> int:
        raise exc

    return command


@pytest.fixture
def broken_tasks(monkeypatch: pytest.MonkeyPatch):  # type: ignore[no-untyped-def]
    """`dataplan tasks` replaced by a command raising the exception the test sets."""
    box: dict[str, BaseException] = {}
    real = cli.build_parser

    def parser() -> argparse.ArgumentParser:
        p = real()
        sub = next(a for a in p._actions if isinstance(a, argparse._SubParsersAction))
        sub.choices["tasks"].set_defaults(func=lambda args: _raising(box["exc"])(args))
        return p

    monkeypatch.setattr(cli, "build_parser", parser)
    return box


@pytest.mark.parametrize(
    ("exc", "code", "start"),
    [
        (ZeroDivisionError("division by zero"), 4, "dataplan: internal error: ZeroDivisionError: division by zero"),
        (RecursionError("maximum recursion depth exceeded"), 4, "dataplan: internal error: RecursionError"),
        (MemoryError(), 4, "dataplan: internal error: MemoryError"),
        (ValueError("bad value\nsecond line"), 2, "dataplan: error: bad value second line"),
        (KeyError("no such key"), 2, "dataplan: error: no such key"),
        (RuntimeError("Fast Downward is not installed"), 3, "dataplan: error: Fast Downward"),
        (KeyboardInterrupt(), 130, "dataplan: interrupted"),
        (BadInputError("widen the door"), 2, "dataplan: error: widen the door"),
        (ToolError("install Fast Downward"), 3, "dataplan: error: install Fast Downward"),
        (InternalError("broken contract"), 4, "dataplan: internal error: InternalError: broken contract"),
        # the project's kind wins over the builtin base kept for callers (a RuntimeError would exit 3)
        (NoPathError("no path; widen a door"), 2, "dataplan: error: no path; widen a door"),
    ],
)
def test_any_exception_is_one_line_and_a_non_zero_exit(
    broken_tasks: dict[str, BaseException], capsys: pytest.CaptureFixture[str], exc: BaseException, code: int,
    start: str,
) -> None:
    broken_tasks["exc"] = exc
    assert cli.main(["tasks"]) == code
    out, err = capsys.readouterr()
    assert err.count("\n") == 1 and err.startswith(start) and "Traceback" not in err and out == ""
    if code == 4:
        assert "--debug" in err


def test_debug_shows_the_traceback(broken_tasks: dict[str, BaseException]) -> None:
    broken_tasks["exc"] = ZeroDivisionError("division by zero")
    with pytest.raises(ZeroDivisionError):
        cli.main(["--debug", "tasks"])
    with pytest.raises(ZeroDivisionError):
        cli.main(["tasks", "--debug"])  # accepted after the command too


def test_debug_from_the_environment(broken_tasks: dict[str, BaseException], monkeypatch: pytest.MonkeyPatch) -> None:
    broken_tasks["exc"] = ZeroDivisionError("division by zero")
    monkeypatch.setenv("DATAPLAN_DEBUG", "1")
    with pytest.raises(ZeroDivisionError):
        cli.main(["tasks"])


def test_long_messages_are_cut_to_one_bounded_line(broken_tasks: dict[str, BaseException],
                                                   capsys: pytest.CaptureFixture[str]) -> None:
    broken_tasks["exc"] = ValueError("x" * 100_000)
    assert cli.main(["tasks"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and len(err) <= cli.MAX_MESSAGE + len("dataplan: error: \n")


def test_warnings_print_in_the_cli_format(monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str],
                                          broken_tasks: dict[str, BaseException]) -> None:
    def warn_then_succeed(args: argparse.Namespace) -> int:
        warnings.warn("something odd\nhappened", UserWarning, stacklevel=1)
        return 0

    real = cli.build_parser

    def parser() -> argparse.ArgumentParser:
        p = real()
        sub = next(a for a in p._actions if isinstance(a, argparse._SubParsersAction))
        sub.choices["scenarios"].set_defaults(func=warn_then_succeed)
        return p

    monkeypatch.setattr(cli, "build_parser", parser)
    assert cli.main(["scenarios"]) == 0
    err = capsys.readouterr().err
    assert err == "dataplan: warning: something odd happened\n"
