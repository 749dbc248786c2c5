"""A new machine: empty cache folders, a fresh clone, a command run from an empty folder.

These run the package in child processes (as a user would) with every cache and data folder empty, so
the first-run paths are what is tested: the grounding, the OMPL travel distances and the translator
all run cold.  stderr may hold only the one-line first-run notices of :mod:`dataplan_env.progress`.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
NOTICE = re.compile(r"^dataplan: .+ \((first run, )?a few seconds\)\.\.\.$")


def fresh_env(tmp: Path, pythonpath: Path = ROOT) -> dict[str, str]:
    """The environment of a new machine: empty cache, data and home folders, no dataplan settings."""
    env = {k: v for k, v in os.environ.items() if not k.startswith("DATAPLAN_")}
    for name in ("cache", "data", "home"):
        (tmp / name).mkdir()
    env.update(XDG_CACHE_HOME=str(tmp / "cache"), XDG_DATA_HOME=str(tmp / "data"), HOME=str(tmp / "home"),
               PYTHONPATH=str(pythonpath), MUJOCO_GL=env.get("MUJOCO_GL", "egl"))
    return env


def run(args: list[str], env: dict[str, str], cwd: Path) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, *args], env=env, cwd=cwd, capture_output=True, text=True,
                          timeout=300, check=False)


def noise(stderr: str) -> list[str]:
    """The stderr lines that are not first-run notices."""
    return [line for line in stderr.splitlines() if line.strip() and not NOTICE.match(line)]


def test_cold_cache_work_is_announced_once_and_warm_runs_are_silent(tmp_path: Path) -> None:
    env = fresh_env(tmp_path) | {"DATAPLAN_NOTICE_AFTER_S": "0"}  # announce whatever its speed here
    work = tmp_path / "work"
    work.mkdir()
    made = run(["-c", "import dataplan_env; dataplan_env.make('household-v0').reset(seed=0)"], env, work)
    assert made.returncode == 0, made.stderr
    assert "dataplan: building the grounding cache for household-1 (first run, a few seconds)..." in \
        made.stderr.splitlines()
    assert "dataplan: computing the travel distances with OMPL (first run, a few seconds)..." in \
        made.stderr.splitlines()
    assert noise(made.stderr) == []

    # the grounding and distances are cached now; the translator's mutex groups are not
    cold = run(["-m", "dataplan_agent.cli", "plan", "--tasks", "serve_drink/juice"], env, work)
    assert cold.returncode == 0, cold.stderr
    assert "status solved" in cold.stdout
    assert cold.stderr.splitlines() == [
        "dataplan: running the Fast Downward translator for the mutex groups (first run, a few seconds)..."]

    warm = run(["-m", "dataplan_agent.cli", "plan", "--tasks", "serve_drink/juice"], env, work)
    assert warm.returncode == 0 and "status solved" in warm.stdout
    assert warm.stderr == ""
    assert list(work.iterdir()) == []  # nothing written where the command ran
    assert any((tmp_path / "cache" / "dataplan").glob("grounding-*.json"))


def test_first_plan_on_an_empty_cache_ends_without_binding_noise(tmp_path: Path) -> None:
    # OMPL is imported (travel distances) and the planner runs in the same process: at exit, nanobind
    # reports every OMPL object still alive (it did while the command skipped the final collection)
    env = fresh_env(tmp_path)
    work = tmp_path / "work"
    work.mkdir()
    cold = run(["-m", "dataplan_agent.cli", "plan", "--tasks", "serve_drink/juice"], env, work)
    assert cold.returncode == 0, cold.stderr
    assert "nanobind" not in cold.stderr and "leaked" not in cold.stderr
    assert noise(cold.stderr) == []
    assert list(work.iterdir()) == []


@pytest.mark.skipif(shutil.which("git") is None or not (ROOT / ".git").exists(),
                    reason="needs git and a git checkout to clone")
def test_quick_start_demo_from_a_fresh_clone(tmp_path: Path) -> None:
    clone = tmp_path / "clone"
    subprocess.run(["git", "clone", "--quiet", "--no-hardlinks", str(ROOT), str(clone)], check=True,
                   capture_output=True, timeout=60)
    env = fresh_env(tmp_path, pythonpath=clone)
    work = tmp_path / "work"
    work.mkdir()
    code = "import dataplan_env, dataplan_agent; print(dataplan_env.__file__); print(dataplan_agent.__file__)"
    where = run(["-c", code], env, work)
    assert all(Path(line).is_relative_to(clone) for line in where.stdout.split()), where.stdout

    demo = run(["-m", "dataplan_agent.cli", "demo"], env, work)
    assert demo.returncode == 0, demo.stderr
    assert re.search(r"^success True  makespan \d+\.\d s", demo.stdout, re.MULTILINE), demo.stdout[-2000:]
    assert noise(demo.stderr) == []
    assert list(work.iterdir()) == []


@pytest.mark.skipif(os.environ.get("CI") != "true", reason="checks the folders .ci/run sets")
def test_ci_uses_its_own_empty_cache_folder() -> None:
    cache = Path(os.environ["DATAPLAN_CACHE_DIR"])
    assert not cache.is_relative_to(ROOT)  # not the checkout's .pytest_cache of local runs
    assert cache.is_relative_to(os.environ["XDG_CACHE_HOME"])
