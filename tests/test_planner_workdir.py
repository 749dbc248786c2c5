"""Planner work folders: named after their process, and swept once that process has gone."""

from __future__ import annotations

import os
import subprocess
import sys

from dataplan_agent.fast_downward import workdir


def test_folders_of_ended_processes_are_swept_and_live_ones_kept(tmp_path) -> None:
    ended = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"], capture_output=True, text=True,
                           check=True)
    dead_pid = int(ended.stdout)  # that process has exited (a reused pid would be kept: alive)
    stale = tmp_path / f"{workdir.PREFIX}{dead_pid}-abc"
    live = tmp_path / f"{workdir.PREFIX}{os.getppid()}-def"  # the parent of this process runs
    mine = tmp_path / f"{workdir.PREFIX}{os.getpid()}-ghi"
    other = tmp_path / "dataplan-fd-oldstyle"  # no pid in the name: not ours to judge
    for d in (stale, live, mine, other):
        d.mkdir()
        (d / "sas_plan").write_text("(wait)\n")
    removed = workdir.sweep_stale(tmp_path)
    assert removed == [stale]
    assert not stale.exists() and live.exists() and mine.exists() and other.exists()


def test_a_work_folder_carries_the_pid(monkeypatch, tmp_path) -> None:
    monkeypatch.setattr(workdir.tempfile, "tempdir", str(tmp_path))
    monkeypatch.setattr(workdir, "_swept", False)
    path = workdir.work_dir()
    assert path.parent == tmp_path and path.name.startswith(f"{workdir.PREFIX}{os.getpid()}-") and path.is_dir()
