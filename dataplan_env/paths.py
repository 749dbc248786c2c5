"""Where the project's data lives: ``assets/`` (households, kinds, costs, tasks) and ``pddl/``.

In a checkout these are top-level folders; in an installed wheel they are copied into the
``dataplan_env`` package (see ``[tool.hatch.build.targets.wheel.force-include]``).
"""

from __future__ import annotations

from pathlib import Path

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
