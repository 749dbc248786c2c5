"""Run a planner process under a wall-clock deadline, in its own process group, with best-effort rlimits."""

from __future__ import annotations

import os
import signal
import subprocess
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

try:
    import resource
except ImportError:  # Windows: no rlimits, the wall-clock deadline still applies
    resource = None  # type: ignore[assignment]

from dataplan_agent.fast_downward.outcomes import DEADLINE_SIGNAL

__all__ = ["ProcessRun", "kill_group", "limit_resources", "run_process", "signal_group"]

_GRACE_S = 1.0  # after SIGXCPU at the deadline, wait this long before SIGKILL (seconds)


@dataclass(frozen=True, slots=True)
class ProcessRun:
    """One finished subprocess: exit code (``None`` if we had to SIGKILL it), output, wall seconds."""

    returncode: int | None
    stdout: str
    stderr: str
    seconds: float
    hit_deadline: bool


def run_process(
    cmd: list[str],
    cwd: Path,
    stdin_text: str | None,
    deadline_s: float,
    *,
    deadline_signal: int | None,
    cpu_limit_s: int | None,
    memory_limit_mb: int | None = None,
    on_start: Callable[[int], None] | None = None,
) -> ProcessRun:
    """Run ``cmd`` in its own process group; at ``deadline_s`` (wall seconds) send ``deadline_signal``
    (or SIGKILL the group if ``None``), then SIGKILL the group after a grace period.

    With ``cpu_limit_s`` the child also gets CPU-time (that many seconds) and memory (``memory_limit_mb``
    MiB) rlimits.  ``on_start``, if given, is called with the child's pid once it runs.
    """
    t0 = time.perf_counter()
    proc = subprocess.Popen(
        cmd, cwd=cwd, text=True, errors="replace", start_new_session=True,
        stdin=subprocess.PIPE if stdin_text is not None else subprocess.DEVNULL,
        stdout=subprocess.PIPE, stderr=subprocess.PIPE,
    )
    if cpu_limit_s is not None:
        limit_resources(proc.pid, cpu_limit_s, memory_limit_mb)
    if on_start is not None:
        on_start(proc.pid)
    hit_deadline = False
    try:
        try:
            out, err = proc.communicate(stdin_text, timeout=deadline_s)
        except subprocess.TimeoutExpired:
            hit_deadline = True
            if deadline_signal is not None:
                signal_group(proc, deadline_signal)
                try:
                    out, err = proc.communicate(timeout=_GRACE_S)
                except subprocess.TimeoutExpired:
                    kill_group(proc)
                    out, err = proc.communicate()
            else:
                kill_group(proc)
                out, err = proc.communicate()
    except BaseException:  # e.g. KeyboardInterrupt: never leave a planner running
        kill_group(proc)
        proc.wait()
        raise
    seconds = time.perf_counter() - t0
    rc: int | None = proc.returncode
    if hit_deadline and rc is not None and rc < 0 and rc != -DEADLINE_SIGNAL:
        rc = None  # we killed it
    return ProcessRun(rc, out or "", err or "", seconds, hit_deadline)


def limit_resources(pid: int, cpu_limit_s: int, memory_limit_mb: int | None) -> None:
    """Best-effort rlimits on a just-started child (Linux ``prlimit``; skipped elsewhere)."""
    prlimit = getattr(resource, "prlimit", None)
    if prlimit is None:
        return
    try:
        prlimit(pid, resource.RLIMIT_CPU, (cpu_limit_s, cpu_limit_s + 1))
        if memory_limit_mb is not None:
            nbytes = memory_limit_mb * 1024 * 1024
            prlimit(pid, resource.RLIMIT_AS, (nbytes, nbytes))
    except (OSError, ValueError):
        pass  # the child already exited, or limits are not permitted: the wall-clock deadline remains


def signal_group(proc: subprocess.Popen[str], sig: int) -> None:
    """Send ``sig`` to the child's process group (POSIX; elsewhere to the child only)."""
    try:
        if hasattr(os, "killpg"):
            os.killpg(proc.pid, sig)
        else:
            proc.send_signal(sig)
    except (ProcessLookupError, PermissionError):
        pass


def kill_group(proc: subprocess.Popen[str]) -> None:
    """SIGKILL the child's process group (elsewhere the child only)."""
    if hasattr(os, "killpg"):
        signal_group(proc, signal.SIGKILL)
    else:
        proc.kill()
