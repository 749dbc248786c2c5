"""The one root of the project's exceptions, and its three kinds.

Every exception class of ``dataplan_env`` and ``dataplan_agent`` derives from :class:`DataplanError`
through exactly one of :class:`BadInputError`, :class:`ToolError` or :class:`InternalError` (a rule in
``tests/test_layout_rules.py``).  Classes keep their builtin bases too (``ValueError``,
``RuntimeError``...), so callers that catch those still catch them.  The ``dataplan`` CLI maps the
three kinds to its exit codes 2, 3 and 4 (``dataplan_agent.cli.EXIT_CODES``).

This module imports nothing, so any module may import it without creating an import circle.
"""

from __future__ import annotations


class DataplanError(Exception):
    """The root: ``except DataplanError`` catches every error this project raises on purpose."""


class BadInputError(DataplanError):
    """The caller's input is wrong (a household file, a task name, an option); the message names the fix."""


class ToolError(DataplanError):
    """An external tool or optional package is missing or failed (Fast Downward, OpenGL, a model file)."""


class InternalError(DataplanError):
    """A broken internal contract, i.e. a bug; please report it with the traceback."""


__all__ = ["BadInputError", "DataplanError", "InternalError", "ToolError"]
