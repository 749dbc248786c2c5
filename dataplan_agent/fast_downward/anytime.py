"""Run the anytime search under two clocks: a *budget* for improving, a *time limit* for any plan at all.

Anytime LAMA writes ``sas_plan.1``, ``sas_plan.2``, ... each cheaper than the last.  A caller that
can wait ``budget_s`` seconds for a better plan, but must not give up before ``time_limit_s`` if no
plan exists yet, runs it here: once the budget has passed *and* a complete plan file exists (or the
time limit has passed), the search gets ``SIGXCPU``, which it handles like its own CPU limit (it
exits with code 23 and keeps the plans written); one second later it is killed.  All times are wall
clock [s].  The search's output goes to files (not pipes), so nothing blocks while we poll.
"""

from __future__ import annotations

import os
import re
import signal
import subprocess
import time
from dataclasses import dataclass
from pathlib import Path

from dataplan_agent.fast_downward.outcomes import DEADLINE_SIGNAL

__all__ = ["AnytimeRun", "first_solution_s", "run_anytime"]

_POLL_S = 0.01  # how often to look for a plan file once the budget has passed [s]
_GRACE_S = 1.0  # after the signal, wait this long before SIGKILL [s]
_SOLUTION = re.compile(r"^\[t=([0-9.eE+-]+)s[^\]]*\] Solution found!", re.MULTILINE)


@dataclass(frozen=True, slots=True)
class AnytimeRun:
    """A finished search: exit code (``None`` if killed), output, wall seconds, and whether we stopped it."""

    returncode: int | None
    stdout: str
    stderr: str
    seconds: float
    hit_deadline: bool  # stopped at the time limit without a plan
    stopped_at_budget: bool  # stopped after the budget with a plan in hand


def first_solution_s(stdout: str) -> float | None:
    """Seconds from the search's start to its first ``Solution found!`` line (its own clock)."""
    m = _SOLUTION.search(stdout)
    return float(m.group(1)) if m else None


_TICKS = os.sysconf("SC_CLK_TCK") if hasattr(os, "sysconf") else 100


def cpu_seconds(pid: int) -> float | None:
    """CPU seconds (user + system) a running process has used, from ``/proc`` (Linux); ``None`` elsewhere."""
    try:
        with open(f"/proc/{pid}/stat", "rb") as f:
            fields = f.read().rsplit(b")", 1)[1].split()
        return (int(fields[11]) + int(fields[12])) / _TICKS  # utime, stime (fields 14 and 15)
    except (OSError, IndexError, ValueError):
        return None


def _has_plan(work: Path) -> bool:
    for p in work.glob("sas_plan*"):
        try:
            text = p.read_text()
        except OSError:
            continue
        if "; cost = " in text:  # the last line: the file is complete
            return True
    return False


def _signal(proc: subprocess.Popen[bytes], sig: int) -> None:
    try:
        os.killpg(proc.pid, sig)
    except (ProcessLookupError, PermissionError):
        pass


def _budget_spent(pid: int, started: float, budget_s: float, clock: str) -> bool:
    if clock == "cpu":
        used = cpu_seconds(pid)
        if used is not None:
            return used >= budget_s
    return time.perf_counter() - started >= budget_s


def run_anytime(cmd: list[str], work: Path, sas_text: str, time_limit_s: float, budget_s: float,
                limit_resources: object = None, budget_clock: str = "wall") -> AnytimeRun:
    """Run ``cmd`` in ``work`` with ``sas_text`` on stdin; stop it as the module docstring says.

    ``limit_resources``, if given, is called with the child's pid (rlimits as a backstop).
    ``budget_clock="cpu"`` counts the budget in the search's CPU seconds (as Fast Downward's own limits
    do; on a loaded machine a wall-clock budget buys less search), ``"wall"`` in wall seconds.
    """
    t0 = time.perf_counter()
    (work / "input.sas").write_text(sas_text)
    with open(work / "input.sas", "rb") as stdin, open(work / "stdout.log", "wb") as out, \
            open(work / "stderr.log", "wb") as err:
        proc = subprocess.Popen(cmd, cwd=work, stdin=stdin, stdout=out, stderr=err, start_new_session=True)
        if callable(limit_resources):
            limit_resources(proc.pid)
        stopped_budget = hit_deadline = False
        try:
            try:
                proc.wait(timeout=min(budget_s, time_limit_s))
            except subprocess.TimeoutExpired:
                while proc.poll() is None:
                    elapsed = time.perf_counter() - t0
                    if _budget_spent(proc.pid, t0, budget_s, budget_clock) and _has_plan(work):
                        stopped_budget = True
                        break
                    if elapsed >= time_limit_s:
                        hit_deadline = True
                        break
                    time.sleep(_POLL_S)
                if proc.poll() is None:
                    _signal(proc, DEADLINE_SIGNAL)
                    try:
                        proc.wait(timeout=_GRACE_S)
                    except subprocess.TimeoutExpired:
                        _signal(proc, signal.SIGKILL)
                        proc.wait()
        except BaseException:  # never leave a planner running
            _signal(proc, signal.SIGKILL)
            proc.wait()
            raise
    rc: int | None = proc.returncode
    if rc is not None and rc < 0 and rc != -DEADLINE_SIGNAL:
        rc = None
    stdout = (work / "stdout.log").read_text(errors="replace")
    stderr = (work / "stderr.log").read_text(errors="replace")
    return AnytimeRun(rc, stdout, stderr, time.perf_counter() - t0, hit_deadline, stopped_budget)
