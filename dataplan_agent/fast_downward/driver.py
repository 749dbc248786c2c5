"""Run Fast Downward as a separate process: the ``downward`` search binary on SAS text, or the driver on PDDL.

Fast Downward is GPL-3.0 and this project is MIT, so Fast Downward is only ever *executed* (its CLI),
never imported: the install is found with :func:`importlib.util.find_spec`, which locates the
``up_fast_downward`` package without running its ``__init__`` (which would also fail, as it imports
``unified_planning``).

Two routes, both returning a :class:`~dataplan_agent.fast_downward.result.PlanResult` and never raising for
planner outcomes:

* :meth:`FastDownward.plan_task` / :meth:`FastDownward.plan_sas`: our own SAS text
  (:func:`~dataplan_agent.fast_downward.sas.write_sas`) piped into ``builds/release/bin/downward`` with the
  search options that the driver aliases expand to (copied below as CLI strings).  About 10 ms per
  call for small tasks, versus ~0.1 s for the driver (Python start-up + translator).
  Time limit: **wall clock**, sub-second precision.  At the deadline the search gets ``SIGXCPU``, which
  it handles like its own CPU-time limit (exit code 23, plans already written are kept); if it has not
  exited one second later it is killed.  A CPU-time rlimit of ``ceil(limit) + 1`` s backs this up in
  case this process dies.
* :meth:`FastDownward.plan_pddl`: the official driver (``fast-downward.py``, run with
  ``sys.executable``) in two calls, ``--translate`` then ``--search``, each timed separately (wall
  clock, each including the driver's ~50 ms Python start-up).  Time limit: the driver's **CPU-time**
  limit per component, rounded *up* to whole seconds (the driver only accepts whole seconds), plus a
  wall-clock backstop of ``ceil(limit) + 5`` s per component.

Results are cached in memory (LRU keyed by a SHA-256 of route, input text, alias and time limit); only
``solved`` and ``unsolvable`` results are cached, since timeouts and errors may be transient.  A cache
hit returns the very same :class:`PlanResult` object, timings included.  See :meth:`FastDownward.clear_cache`.
"""

from __future__ import annotations

import hashlib
import math
import os
import shutil
import signal
import sys
import threading
import time
from collections import OrderedDict
from collections.abc import Callable
from dataclasses import replace
from pathlib import Path
from typing import Literal, NamedTuple

from dataplan_agent.fast_downward.aliases import ALIASES, LAMA_FIRST_OPTIONS, LAMA_OPTIONS
from dataplan_agent.fast_downward.anytime import first_solution_s, run_anytime
from dataplan_agent.fast_downward.install import (
    PIP_INSTALL_HINT,
    ROOT_ENV_VAR,
    FastDownwardInstall,
    FastDownwardNotFoundError,
    locate_fast_downward,
)
from dataplan_agent.fast_downward.outcomes import DEADLINE_SIGNAL, SUCCESS, classify, collect_plans
from dataplan_agent.fast_downward.process import ProcessRun, limit_resources, run_process
from dataplan_agent.fast_downward.result import PlanResult, PlanStatus
from dataplan_agent.fast_downward.sas import unreachable_goals, write_sas
from dataplan_agent.fast_downward.workdir import work_dir
from dataplan_env.symbolic.task import GroundTask

__all__ = [
    "ALIASES",
    "LAMA_FIRST_OPTIONS",
    "LAMA_OPTIONS",
    "PIP_INSTALL_HINT",
    "ROOT_ENV_VAR",
    "Alias",
    "CacheInfo",
    "FastDownward",
    "FastDownwardInstall",
    "FastDownwardNotFoundError",
    "locate_fast_downward",
]

Alias = Literal["lama-first", "lama"]


_PDDL_BACKSTOP_S = 5.0  # wall-clock slack over the driver's own CPU limit (seconds)
_SAS_HINT = "check the SAS text (for a GroundTask, the grounding that write_sas encoded)"
_PDDL_HINT = "check the domain and problem PDDL (pass save_dir to keep translate.log and search.log)"


class CacheInfo(NamedTuple):
    """Cache statistics of a :class:`FastDownward` instance."""

    hits: int
    misses: int
    size: int
    maxsize: int


def _cache_key(*parts: str) -> str:
    h = hashlib.sha256()
    for part in parts:
        data = part.encode()
        h.update(len(data).to_bytes(8, "little"))
        h.update(data)
    return h.hexdigest()


def _check_args(alias: str, time_limit_s: float) -> None:
    if alias not in ALIASES:
        raise ValueError(f"unknown alias {alias!r}; use one of {sorted(ALIASES)}")
    if not (isinstance(time_limit_s, (int, float)) and math.isfinite(time_limit_s) and 0 < time_limit_s <= 86_400):
        raise ValueError(f"time_limit_s must be a positive number of seconds up to 86400 (a day), got {time_limit_s!r}")


class FastDownward:
    """Fast Downward behind a small, cached API.  Thread-safe; each call uses its own temp directory.

    Args:
        install: where Fast Downward is; default :func:`locate_fast_downward` (raises if missing).
        cache_size: max number of cached results (LRU); ``0`` disables the cache.
        memory_limit_mb: address-space limit for the search (and translator), MiB; ``None`` for none.
    """

    def __init__(
        self,
        install: FastDownwardInstall | None = None,
        *,
        cache_size: int = 256,
        memory_limit_mb: int | None = 4096,
    ) -> None:
        self.install = install if install is not None else locate_fast_downward()
        self.memory_limit_mb = memory_limit_mb
        self._cache: OrderedDict[str, PlanResult] = OrderedDict()
        self._cache_size = cache_size
        self._lock = threading.Lock()
        self._hits = 0
        self._misses = 0
        self._running: dict[int, int] = {}  # pid (= process group) of each search running now -> its thread

    def stop_searches_of(self, thread: threading.Thread) -> None:
        """SIGKILL the searches this instance runs for ``thread`` (e.g. a background search whose caller
        was interrupted); those calls then return an error result."""
        with self._lock:
            pids = [pid for pid, ident in self._running.items() if ident == thread.ident]
        for pid in pids:
            try:
                os.killpg(pid, signal.SIGKILL)
            except (ProcessLookupError, PermissionError):
                pass

    def _track(self, pids: list[int]) -> Callable[[int], None]:
        def started(pid: int) -> None:
            pids.append(pid)
            with self._lock:
                self._running[pid] = threading.get_ident()
        return started

    # --- cache ------------------------------------------------------------------------------------
    def clear_cache(self) -> None:
        """Drop all cached results and reset the hit/miss counters."""
        with self._lock:
            self._cache.clear()
            self._hits = self._misses = 0

    def cache_info(self) -> CacheInfo:
        """Hits, misses, current and maximum size of the result cache."""
        with self._lock:
            return CacheInfo(self._hits, self._misses, len(self._cache), self._cache_size)

    def _cache_get(self, key: str) -> PlanResult | None:
        with self._lock:
            result = self._cache.get(key)
            if result is None:
                self._misses += 1
            else:
                self._hits += 1
                self._cache.move_to_end(key)
            return result

    def _cache_put(self, key: str, result: PlanResult) -> None:
        if self._cache_size <= 0 or result.status not in (PlanStatus.SOLVED, PlanStatus.UNSOLVABLE):
            return
        with self._lock:
            self._cache[key] = result
            while len(self._cache) > self._cache_size:
                self._cache.popitem(last=False)

    # --- ground-task / SAS route ------------------------------------------------------------------
    def plan_task(self, task: GroundTask, alias: Alias = "lama-first", time_limit_s: float = 5.0) -> PlanResult:
        """Plan for a ground task: :func:`write_sas` + :meth:`plan_sas`.

        Goals that no operator can reach are reported as ``unsolvable`` without running the search.
        ``translate_s`` is the ``write_sas`` time; ``time_limit_s`` covers the search only (seconds).
        """
        _check_args(alias, time_limit_s)
        t0 = time.perf_counter()
        sas_text = write_sas(task)
        translate_s = time.perf_counter() - t0
        key = _cache_key("task", sas_text, alias, repr(float(time_limit_s)))
        cached = self._cache_get(key)
        if cached is not None:
            return cached
        missing = unreachable_goals(task)
        if missing:
            return PlanResult(
                PlanStatus.UNSOLVABLE, (), None, translate_s, 0.0, time.perf_counter() - t0,
                _count_operators(sas_text), alias,
                f"unsolvable: goal {', '.join(missing)} can never hold (false initially and no operator "
                "adds it, or true initially and none deletes it). Fix the goal, or add the missing "
                "operators/objects to the grounding.",
            )
        result = self._search(sas_text, alias, time_limit_s)
        result = replace(result, translate_s=translate_s, total_s=time.perf_counter() - t0)
        self._cache_put(key, result)
        return result

    def plan_sas(self, sas_text: str, alias: Alias = "lama-first", time_limit_s: float = 5.0,
                 budget_s: float | None = None, budget_clock: str = "wall") -> PlanResult:
        """Run the ``downward`` search binary on SAS text (format version 3) in a temp directory.

        Args:
            sas_text: the task, e.g. from :func:`~dataplan_agent.fast_downward.sas.write_sas`.
            alias: ``"lama-first"`` (first plan, fast) or ``"lama"`` (anytime: best plan found in time).
            time_limit_s: wall-clock limit for the search, seconds (see module docstring).
            budget_s: anytime ``lama`` only: stop improving once this many wall seconds have passed and
                a plan exists (it still searches up to ``time_limit_s`` for a first plan); ``None``
                runs until ``time_limit_s``.  See :mod:`dataplan_agent.fast_downward.anytime`.
            budget_clock: ``"wall"`` (default) or ``"cpu"`` (the search's CPU seconds, like the driver's limits).
        """
        _check_args(alias, time_limit_s)
        if budget_s is not None and not (math.isfinite(budget_s) and budget_s > 0):
            raise ValueError(f"budget_s must be a positive number of seconds or None, got {budget_s!r}")
        if budget_clock not in ("wall", "cpu"):
            raise ValueError(f"unknown budget_clock {budget_clock!r}; valid: wall, cpu")
        t0 = time.perf_counter()
        key = _cache_key("sas", sas_text, alias, repr(float(time_limit_s)), repr(budget_s), budget_clock)
        cached = self._cache_get(key)
        if cached is not None:
            return cached
        result = replace(self._search(sas_text, alias, time_limit_s, budget_s, budget_clock),
                         total_s=time.perf_counter() - t0)
        self._cache_put(key, result)
        return result

    def _search(self, sas_text: str, alias: str, time_limit_s: float, budget_s: float | None = None,
                budget_clock: str = "wall") -> PlanResult:
        t0 = time.perf_counter()
        work = work_dir()
        budget_stop = False
        pids: list[int] = []
        started = self._track(pids)
        try:
            cmd = [str(self.install.search_binary), *ALIASES[alias], "--internal-plan-file", "sas_plan"]
            cpu_s = math.ceil(time_limit_s) + 1
            if budget_s is not None and budget_s < time_limit_s:
                def start(pid: int) -> None:
                    limit_resources(pid, cpu_s, self.memory_limit_mb)
                    started(pid)

                done = run_anytime(cmd, work, sas_text, time_limit_s, budget_s, start, budget_clock)
                run = ProcessRun(done.returncode, done.stdout, done.stderr, done.seconds, done.hit_deadline)
                budget_stop = done.stopped_at_budget
            else:
                run = run_process(cmd, work, sas_text, time_limit_s, deadline_signal=DEADLINE_SIGNAL,
                                  cpu_limit_s=cpu_s, memory_limit_mb=self.memory_limit_mb, on_start=started)
            plans = collect_plans(work)
        except OSError as err:
            return PlanResult(PlanStatus.ERROR, (), None, 0.0, 0.0, time.perf_counter() - t0,
                              _count_operators(sas_text), alias,
                              f"could not run {self.install.search_binary}: {err}. Fix: {PIP_INSTALL_HINT}")
        finally:
            with self._lock:
                for pid in pids:
                    self._running.pop(pid, None)
            shutil.rmtree(work, ignore_errors=True)
        status, message = classify(run.returncode, run.hit_deadline, plans, run.stdout, run.stderr,
                                    time_limit_s, alias, "wall-clock", _SAS_HINT)
        if budget_stop and plans:
            message = ""  # stopping at the budget with a plan is the normal end of an anytime call
        steps, cost = plans[-1] if plans else ((), None)
        return PlanResult(status, steps, cost, 0.0, run.seconds, time.perf_counter() - t0,
                          _count_operators(sas_text), alias, message, run.returncode,
                          first_solution_s(run.stdout), plans[0][1] if plans else None, len(plans),
                          tuple(plans[:-1]))

    # --- PDDL route (official driver) ---------------------------------------------------------------
    def plan_pddl(
        self,
        domain_text: str,
        problem_text: str,
        alias: Alias = "lama-first",
        time_limit_s: float = 5.0,
        save_dir: str | os.PathLike[str] | None = None,
        translate_limit_s: float | None = None,
    ) -> PlanResult:
        """Plan for PDDL text through the official driver: ``--translate``, then ``--search``.

        ``translate_s`` and ``search_s`` are the wall-clock times of the two driver calls (each includes
        the driver's Python start-up).  ``time_limit_s`` is the driver's CPU-time limit for *each*
        component, rounded up to whole seconds; ``translate_limit_s`` overrides it for the translator
        (e.g. to give the search a short limit while the translator needs its ~1 s).

        Args:
            save_dir: if given, keep ``domain.pddl``, ``problem.pddl``, ``output.sas``, the plan files
                and the driver logs (``translate.log``, ``search.log``) there; such calls always run
                (they bypass the cache, so the files are written).
        """
        _check_args(alias, time_limit_s)
        t0 = time.perf_counter()
        key = _cache_key("pddl", domain_text, problem_text, alias, repr(float(time_limit_s)), repr(translate_limit_s))
        if save_dir is None:
            cached = self._cache_get(key)
            if cached is not None:
                return cached
        work = Path(save_dir) if save_dir is not None else work_dir()
        try:
            result = self._plan_pddl_in(work, domain_text, problem_text, alias, time_limit_s, save_dir is not None,
                                        time_limit_s if translate_limit_s is None else translate_limit_s)
        except OSError as err:
            result = PlanResult(PlanStatus.ERROR, (), None, 0.0, 0.0, 0.0, 0, alias,
                                f"could not run the Fast Downward driver {self.install.driver} in {work}: {err}. "
                                f"Fix: check that the directory is writable, or reinstall ({PIP_INSTALL_HINT}).")
        finally:
            if save_dir is None:
                shutil.rmtree(work, ignore_errors=True)
        result = replace(result, total_s=time.perf_counter() - t0)
        if save_dir is None:
            self._cache_put(key, result)
        return result

    def _plan_pddl_in(
        self, work: Path, domain_text: str, problem_text: str, alias: str, time_limit_s: float, keep_logs: bool,
        translate_limit_s: float,
    ) -> PlanResult:
        work.mkdir(parents=True, exist_ok=True)
        for stale in [*work.glob("sas_plan*"), work / "output.sas"]:
            stale.unlink(missing_ok=True)
        (work / "domain.pddl").write_text(domain_text)
        (work / "problem.pddl").write_text(problem_text)
        limit = f"{max(1, math.ceil(time_limit_s))}s"
        mem = [] if self.memory_limit_mb is None else [f"{self.memory_limit_mb}M"]
        driver = [sys.executable, str(self.install.driver)]
        backstop = max(1, math.ceil(time_limit_s)) + _PDDL_BACKSTOP_S

        tr_limit = max(1, math.ceil(translate_limit_s))
        translate_cmd = [*driver, "--translate-time-limit", f"{tr_limit}s",
                         *(["--translate-memory-limit", *mem] if mem else []),
                         "--sas-file", "output.sas", "--translate", "domain.pddl", "problem.pddl"]
        tr = run_process(translate_cmd, work, None, tr_limit + _PDDL_BACKSTOP_S, deadline_signal=None, cpu_limit_s=None)
        if keep_logs:
            (work / "translate.log").write_text(tr.stdout + tr.stderr)
        sas_path = work / "output.sas"
        n_ops = _count_operators(sas_path.read_text()) if sas_path.is_file() else 0
        if tr.returncode != SUCCESS or not sas_path.is_file():
            status, message = classify(tr.returncode, tr.hit_deadline, [], tr.stdout, tr.stderr,
                                        time_limit_s, alias, "CPU (translator)", _PDDL_HINT)
            if status is PlanStatus.ERROR:
                message = "translator: " + message
            return PlanResult(status, (), None, tr.seconds, 0.0, 0.0, n_ops, alias, message, tr.returncode)

        search_cmd = [*driver, "--search-time-limit", limit,
                      *(["--search-memory-limit", *mem] if mem else []),
                      "--plan-file", "sas_plan", "--alias", alias, "--search", "output.sas"]
        se = run_process(search_cmd, work, None, backstop, deadline_signal=None, cpu_limit_s=None)
        if keep_logs:
            (work / "search.log").write_text(se.stdout + se.stderr)
        plans = collect_plans(work)
        status, message = classify(se.returncode, se.hit_deadline, plans, se.stdout, se.stderr,
                                    time_limit_s, alias, "CPU", _PDDL_HINT)
        steps, cost = plans[-1] if plans else ((), None)
        return PlanResult(status, steps, cost, tr.seconds, se.seconds, 0.0, n_ops, alias, message, se.returncode,
                          first_solution_s(se.stdout), plans[0][1] if plans else None, len(plans))


def _count_operators(sas_text: str) -> int:
    """Number of operators in SAS text (the count line after ``end_goal``)."""
    idx = sas_text.find("end_goal\n")
    if idx < 0:
        return 0
    line = sas_text[idx + 9: sas_text.find("\n", idx + 9)]
    return int(line) if line.strip().isdigit() else 0
