"""Fast Downward's exit codes and plan files -> a status and a message that names the fix.

Plan files decide success, not the exit code: anytime LAMA exits 23 (out of time) after writing plans.
"""

from __future__ import annotations

import re
import signal
from pathlib import Path

from dataplan_agent.fast_downward.result import PlanStatus
from dataplan_agent.fast_downward.sas import read_plan

# --- Exit codes (driver/returncodes.py; https://www.fast-downward.org/latest/documentation/exit-codes/)
SUCCESS = 0
TRANSLATE_UNSOLVABLE = 10
SEARCH_UNSOLVABLE = 11
SEARCH_UNSOLVED_INCOMPLETE = 12
SEARCH_UNSOLVABLE_WITHIN_BOUND = 13
TRANSLATE_OUT_OF_MEMORY = 20
TRANSLATE_OUT_OF_TIME = 21
SEARCH_OUT_OF_MEMORY = 22
SEARCH_OUT_OF_TIME = 23
SEARCH_OUT_OF_MEMORY_AND_TIME = 24
_EXIT_NAMES = {
    1: "SEARCH_PLAN_FOUND_AND_OUT_OF_MEMORY", 2: "SEARCH_PLAN_FOUND_AND_OUT_OF_TIME",
    3: "SEARCH_PLAN_FOUND_AND_OUT_OF_MEMORY_AND_TIME", 10: "TRANSLATE_UNSOLVABLE",
    11: "SEARCH_UNSOLVABLE", 12: "SEARCH_UNSOLVED_INCOMPLETE", 13: "SEARCH_UNSOLVABLE_WITHIN_BOUND",
    20: "TRANSLATE_OUT_OF_MEMORY", 21: "TRANSLATE_OUT_OF_TIME", 22: "SEARCH_OUT_OF_MEMORY",
    23: "SEARCH_OUT_OF_TIME", 24: "SEARCH_OUT_OF_MEMORY_AND_TIME", 30: "TRANSLATE_CRITICAL_ERROR",
    31: "TRANSLATE_INPUT_ERROR", 32: "SEARCH_CRITICAL_ERROR", 33: "SEARCH_INPUT_ERROR",
    34: "SEARCH_UNSUPPORTED", 35: "DRIVER_CRITICAL_ERROR", 36: "DRIVER_INPUT_ERROR",
    37: "DRIVER_UNSUPPORTED",
}

# SIGXCPU is what the kernel sends at a CPU rlimit; Fast Downward catches it and exits 23 gracefully.
DEADLINE_SIGNAL: int = getattr(signal, "SIGXCPU", signal.SIGTERM)  # no SIGXCPU on Windows
_KILLED_BY_LIMIT = {-DEADLINE_SIGNAL, -getattr(signal, "SIGKILL", 9)}
_COST_LINE = re.compile(r"^; cost = (\d+) \((?:unit cost|general cost)\)\s*$")
_TAIL_LINES = 15


def _tail(stdout: str, stderr: str) -> str:
    text = stderr.strip() or stdout.strip()
    lines = text.splitlines()[-_TAIL_LINES:]
    return "\n".join(lines) if lines else "(no output)"


def collect_plans(work: Path, prefix: str = "sas_plan") -> list[tuple[tuple[str, ...], int]]:
    """Complete plan files (``prefix``, ``prefix.1``, ``prefix.2``, ...) in the order written, as (steps, cost).

    A file without the final ``; cost = N`` line (killed while writing) is skipped.
    """
    def index(path: Path) -> int | None:
        if path.name == prefix:
            return 0
        suffix = path.name[len(prefix) + 1:]
        return int(suffix) if path.name.startswith(prefix + ".") and suffix.isdigit() else None

    files = sorted((i, p) for p in work.glob(prefix + "*") if (i := index(p)) is not None)
    plans = []
    for _, path in files:
        text = path.read_text()
        lines = text.rstrip("\n").splitlines()
        match = _COST_LINE.match(lines[-1]) if lines else None
        if match:
            plans.append((tuple(read_plan(text)), int(match.group(1))))
    return plans


def classify(
    returncode: int | None,
    hit_deadline: bool,
    plans: list[tuple[tuple[str, ...], int]],
    stdout: str,
    stderr: str,
    time_limit_s: float,
    alias: str,
    limit_kind: str,
    input_hint: str = "check the input",
) -> tuple[PlanStatus, str]:
    """Map a search outcome to (status, message).  Plan files decide success, not the exit code.

    ``returncode`` is ``None`` if the process had to be killed; ``limit_kind`` (e.g. ``"wall-clock"``)
    and ``input_hint`` (what to check on bad input) only shape the message.
    """
    raise_hint = f"raise time_limit_s (CLI: --time-limit) above {time_limit_s:g} s"
    code = "killed" if returncode is None else f"exit code {returncode} ({_EXIT_NAMES.get(returncode, '?')})"
    if plans:
        if returncode == SUCCESS:
            return PlanStatus.SOLVED, ""
        return PlanStatus.SOLVED, (
            f"{alias} stopped at the {limit_kind} time limit of {time_limit_s:g} s ({code}); returning the "
            f"best of {len(plans)} plan(s), cost {plans[-1][1]}. To look for cheaper plans, {raise_hint}."
        )
    if returncode in (TRANSLATE_UNSOLVABLE, SEARCH_UNSOLVABLE, SEARCH_UNSOLVABLE_WITHIN_BOUND):
        return PlanStatus.UNSOLVABLE, (
            f"Fast Downward proved the task unsolvable ({code}): no operator sequence reaches the goal from "
            "the initial state. Check the goal facts, the initial state and the operators' preconditions."
        )
    if returncode == SEARCH_UNSOLVED_INCOMPLETE:
        return PlanStatus.UNSOLVABLE, (
            f"{alias} exhausted its search space without finding a plan ({code}); its searches are "
            "complete, so the goal is unreachable from the initial state. Check the goal facts, the initial "
            "state and the operators' preconditions."
        )
    if hit_deadline or returncode in (SEARCH_OUT_OF_TIME, TRANSLATE_OUT_OF_TIME, *_KILLED_BY_LIMIT):
        return PlanStatus.TIMEOUT, (
            f"no plan found within the {limit_kind} time limit of {time_limit_s:g} s ({alias}, {code}). "
            f"Fix: {raise_hint}, or try alias 'lama-first', or make the task smaller."
        )
    if returncode in (TRANSLATE_OUT_OF_MEMORY, SEARCH_OUT_OF_MEMORY, SEARCH_OUT_OF_MEMORY_AND_TIME):
        return PlanStatus.ERROR, (
            f"Fast Downward ran out of memory ({code}). Fix: raise memory_limit_mb of FastDownward(...), "
            "or make the task smaller."
        )
    if returncode == SUCCESS:
        return PlanStatus.ERROR, f"Fast Downward exited 0 but wrote no complete plan file.\n{_tail(stdout, stderr)}"
    return PlanStatus.ERROR, (
        f"Fast Downward failed ({code}). Its output ends with:\n{_tail(stdout, stderr)}\n"
        f"Exit codes 30-37 mean bad input or a crash: {input_hint}."
    )
