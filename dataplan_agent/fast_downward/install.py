"""Find a Fast Downward install without importing it (it is GPL; this project only runs it).

:func:`importlib.util.find_spec` locates the ``up_fast_downward`` package without running its
``__init__`` (which would also fail: it imports ``unified_planning``).
"""

from __future__ import annotations

import importlib.util
import os
import sys
from dataclasses import dataclass
from pathlib import Path

from dataplan_env.errors import ToolError

PIP_INSTALL_HINT = "pip install up-fast-downward==1.0.0"
ROOT_ENV_VAR = "DATAPLAN_FAST_DOWNWARD_ROOT"
"""Optional override: a Fast Downward checkout/build dir containing ``fast-downward.py`` and ``builds/``."""


class FastDownwardNotFoundError(ToolError, RuntimeError):
    """Fast Downward (driver or search binary) is not installed where we look; the message names the fix."""


@dataclass(frozen=True, slots=True)
class FastDownwardInstall:
    """Paths of a Fast Downward install: ``root/fast-downward.py`` and ``root/builds/release/bin/downward``."""

    root: Path
    driver: Path
    search_binary: Path


def locate_fast_downward(root: str | os.PathLike[str] | None = None) -> FastDownwardInstall:
    """Find Fast Downward without importing it.

    Looks in ``root`` if given, else in ``$DATAPLAN_FAST_DOWNWARD_ROOT``, else in the installed
    ``up_fast_downward`` package (``<site-packages>/up_fast_downward/downward``).

    Raises:
        FastDownwardNotFoundError: with the ``pip install`` command (or the missing path) in the message.
    """
    if root is None and os.environ.get(ROOT_ENV_VAR):
        root = os.environ[ROOT_ENV_VAR]
    if root is None:
        try:
            spec = importlib.util.find_spec("up_fast_downward")  # does not run __init__
        except (ImportError, ValueError):
            spec = None
        if spec is None or not spec.submodule_search_locations:
            raise FastDownwardNotFoundError(
                f"Fast Downward is not installed for {sys.executable}: the package 'up-fast-downward' "
                f"was not found. Fix: {sys.executable} -m {PIP_INSTALL_HINT} "
                f"(or set {ROOT_ENV_VAR} to a Fast Downward build directory)."
            )
        root = Path(next(iter(spec.submodule_search_locations))) / "downward"
    root_path = Path(root)
    driver = root_path / "fast-downward.py"
    binary = root_path / "builds" / "release" / "bin" / ("downward.exe" if os.name == "nt" else "downward")
    for path, what in ((driver, "driver"), (binary, "search binary")):
        if not path.is_file():
            raise FastDownwardNotFoundError(
                f"Fast Downward {what} not found at {path}. Fix: reinstall it with "
                f"`{sys.executable} -m {PIP_INSTALL_HINT} --force-reinstall`, or point {ROOT_ENV_VAR} "
                "at a directory containing fast-downward.py and builds/release/bin/downward."
            )
    if not os.access(binary, os.X_OK):
        raise FastDownwardNotFoundError(f"Fast Downward search binary {binary} is not executable. Fix: chmod +x it.")
    return FastDownwardInstall(root=root_path, driver=driver, search_binary=binary)
