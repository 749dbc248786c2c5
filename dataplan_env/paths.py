"""Where the project's files live: its data (``assets/``, ``pddl/``) and the user's folders.

In a checkout ``assets/`` and ``pddl/`` are top-level folders; in an installed wheel they are copied
into the ``dataplan_env`` package (see ``[tool.hatch.build.targets.wheel.force-include]``).  What the
package writes goes to the user's folders of :mod:`platformdirs`, never to the working directory:
caches to :func:`cache_dir`, data worth keeping (anticipation recordings) to :func:`data_dir`.
"""

from __future__ import annotations

import os
from pathlib import Path

import platformdirs

APP_NAME = "dataplan"
CACHE_DIR_ENV = "DATAPLAN_CACHE_DIR"
"""Environment variable naming the cache folder (wins over ``$XDG_CACHE_HOME`` and the platform's)."""

_PACKAGE = Path(__file__).resolve().parent


def _first_existing(name: str) -> Path:
    for candidate in (_PACKAGE / name, _PACKAGE.parent / name):
        if candidate.is_dir():
            return candidate
    raise FileNotFoundError(
        f"dataplan data folder '{name}' not found next to {_PACKAGE}; reinstall the package "
        "(pip install dataplan) or run from a full checkout."
    )


def assets_dir() -> Path:
    return _first_existing("assets")


def pddl_dir() -> Path:
    return _first_existing("pddl")


def domain_path() -> Path:
    return pddl_dir() / "household" / "domain.pddl"


def household_path(name: str) -> Path:
    return assets_dir() / "households" / f"{name}.toml"


def household_names() -> list[str]:
    return sorted(p.stem for p in (assets_dir() / "households").glob("*.toml"))


def cache_dir() -> Path:
    """The cache folder (groundings, costs, travel distances, mutex groups, planning states, the env's
    compiled tables):
    ``$DATAPLAN_CACHE_DIR``, else ``$XDG_CACHE_HOME/dataplan`` (on every platform), else the platform's
    user cache folder (``~/.cache/dataplan`` on Linux, ``~/Library/Caches/dataplan`` on macOS)."""
    configured = os.environ.get(CACHE_DIR_ENV)
    if configured:
        return Path(configured).expanduser()
    xdg = os.environ.get("XDG_CACHE_HOME")
    if xdg:
        return Path(xdg).expanduser() / APP_NAME
    return platformdirs.user_cache_path(APP_NAME, appauthor=False)


def data_dir() -> Path:
    """The folder for data worth keeping that the user did not place elsewhere: ``$XDG_DATA_HOME/dataplan``
    (on every platform), else the platform's user data folder (``~/.local/share/dataplan`` on Linux)."""
    xdg = os.environ.get("XDG_DATA_HOME")
    if xdg:
        return Path(xdg).expanduser() / APP_NAME
    return platformdirs.user_data_path(APP_NAME, appauthor=False)
