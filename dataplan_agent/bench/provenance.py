"""Provenance of benchmark rows: the checkout's git revision and the installed package version.

Depends on nothing benchmark-specific, so every benchmark (and the report) can use it.
"""

from __future__ import annotations

import platform
from pathlib import Path

__all__ = ["git_revision", "machine", "package_version"]

def git_revision(root: Path | None = None) -> str:
    """The checkout's commit (read from ``.git`` without running git), or ``"unknown"``."""
    if root is None:  # the checkout this file lives in (none for an installed wheel)
        here = Path(__file__).resolve()
        root = next((p for p in here.parents if (p / ".git").exists()), here.parent)
    git = root / ".git"
    try:
        if git.is_file():  # a worktree: "gitdir: <path>"
            git = (root / git.read_text(encoding="utf-8").split(":", 1)[1].strip()).resolve()
        head = (git / "HEAD").read_text(encoding="utf-8").strip()
        if not head.startswith("ref:"):
            return head
        ref = head.split(":", 1)[1].strip()
        bases = [git]
        if (git / "commondir").is_file():  # a worktree's refs live in the main repository
            bases.append((git / (git / "commondir").read_text(encoding="utf-8").strip()).resolve())
        for base in bases:
            if (base / ref).is_file():
                return (base / ref).read_text(encoding="utf-8").strip()
            packed = base / "packed-refs"
            if packed.is_file():
                for line in packed.read_text(encoding="utf-8").splitlines():
                    if line.endswith(" " + ref):
                        return line.split(" ", 1)[0]
    except (OSError, IndexError):
        pass
    return "unknown"


def package_version() -> str:
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("dataplan")
    except PackageNotFoundError:
        return "unknown"


def machine() -> dict[str, str]:
    """The machine a run was made on: cores, processor, Python and OS (for reports)."""
    import os

    return {"cores": str(os.cpu_count() or "unknown"), "processor": platform.processor() or platform.machine(),
            "python": platform.python_version(), "os": f"{platform.system()} {platform.release()}"}
