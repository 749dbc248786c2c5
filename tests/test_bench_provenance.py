"""Benchmark rows carry the checkout's commit, read without running git."""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import pytest

from dataplan_agent.bench.provenance import git_revision

ROOT = Path(__file__).resolve().parent.parent


@pytest.mark.skipif(not (ROOT / ".git").exists() or shutil.which("git") is None, reason="not a git checkout")
def test_git_revision_is_the_checked_out_commit() -> None:
    head = subprocess.run(["git", "rev-parse", "HEAD"], cwd=ROOT, capture_output=True, text=True, check=True)
    assert git_revision() == head.stdout.strip()


def test_git_revision_outside_a_checkout_is_unknown(tmp_path: Path) -> None:
    assert git_revision(tmp_path) == "unknown"
