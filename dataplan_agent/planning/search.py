"""One search for a ground task: the multi-valued SAS encoding, Fast Downward, a replayed plan.

The mutex groups come from Fast Downward's translator, run once per (domain, household, actors) as a
separate process and cached on disk (:mod:`dataplan_agent.fast_downward.invariants`); each call only writes
the SAS text (a few ms) and runs the search binary.  If the translator cannot run, or a plan found on
the multi-valued encoding does not replay on the project's own semantics, the plain binary encoding
(:func:`~dataplan_agent.fast_downward.sas.write_sas`) is used instead.

The anytime search (``alias="lama"``) first runs on the multi-valued task focused on the items a
relaxed plan uses (:class:`~dataplan_agent.fast_downward.encoding.Focus`): two hands and carriers multiply
the operators on every item, most items play no part in a goal, and within its budget the anytime
search improves its plan further on the smaller task.  When the focused task has no plan (unsolvable,
or no plan in the time limit) the full task is searched.  :func:`~dataplan_agent.planning.plan_joint`
with ``lama`` focuses the one-actor sub-searches of its candidates too (they use ``lama-first``);
``plan_joint`` with ``lama-first`` (the reproducible choice of the golden episodes and benchmarks)
searches every task in full: its greedy first plan is not cheaper on the
focused one (on 8 seeded goals: 3 costlier by up to 31 %, 2 cheaper).
"""

from __future__ import annotations

import logging
import threading
import time
from collections.abc import Callable, Sequence
from dataclasses import replace

from dataplan_agent.fast_downward.driver import Alias, FastDownward
from dataplan_agent.fast_downward.encoding import Focus, usable_groups, write_sas_mv
from dataplan_agent.fast_downward.invariants import InvariantError, mutex_groups
from dataplan_agent.fast_downward.result import PlanResult
from dataplan_agent.fast_downward.sas import write_sas
from dataplan_agent.planning.problem import write_problem
from dataplan_env.household import Household
from dataplan_env.symbolic.durations import Durations
from dataplan_env.symbolic.facts import initial_fluents
from dataplan_env.symbolic.ground import GroundAction, Grounding
from dataplan_env.symbolic.ground_cache import cache_dir
from dataplan_env.symbolic.replay import replay
from dataplan_env.symbolic.task import GroundOperator, GroundTask

__all__ = ["ENCODINGS", "Invariants", "PendingSearch", "Searched", "invariants", "known_invariants",
           "remember_invariants", "search", "start_search", "unreachable_facts"]

log = logging.getLogger(__name__)

ENCODINGS = ("multi-valued", "binary")
Invariants = tuple[tuple[tuple[int, ...], ...], tuple[tuple[int, ...], ...], tuple[int, ...]]
"""(usable groups, mutexes, variable order) as fact ids."""

_INVARIANTS: dict[tuple[str, tuple[str, ...]], Invariants] = {}


def invariants(household: Household, g: Grounding, ops: tuple[GroundOperator, ...], durations: Durations) -> Invariants:
    """Usable mutex groups, all mutexes and the variable order of this household and actors, as fact ids."""
    key = (household.fingerprint, g.actors)
    if key in _INVARIANTS:
        return _INVARIANTS[key]
    init = initial_fluents(household, g.actors)

    def representative() -> str:
        state = g.state_of(init)
        target = next((g.facts[f] for a in g.actions for f in a.add if f not in state), None)
        return write_problem(g, init, [target] if target else [], durations)

    try:
        found = mutex_groups(g.domain_text, representative, household.fingerprint, g.actors, cache_dir())
    except InvariantError as err:
        log.warning("%s; planning with binary variables only", err)
        _INVARIANTS[key] = ((), (), ())
        return _INVARIANTS[key]
    ids = [tuple(g.index[a] for a in group if a in g.index) for group in found.groups]
    mutexes = tuple(m for m in (tuple(g.index[a] for a in mx if a in g.index) for mx in found.mutexes)
                    if len(m) >= 2)
    order = tuple(g.index[a] for a in found.order if a in g.index)
    _INVARIANTS[key] = (usable_groups(len(g.facts), ops, tuple(ids)), mutexes, order)
    return _INVARIANTS[key]


def known_invariants(household: Household, actors: tuple[str, ...]) -> Invariants | None:
    """The invariants :func:`invariants` found (or was given) in this process, else ``None``."""
    return _INVARIANTS.get((household.fingerprint, actors))


def remember_invariants(household: Household, actors: tuple[str, ...], found: Invariants) -> None:
    """Serve ``found`` (read from another cache of the same invariants) for this household and actors."""
    _INVARIANTS[(household.fingerprint, actors)] = found


def default_focus(alias: str, focus: bool | None) -> bool:
    """``focus`` as given, else focused for the anytime search only (see the module docstring)."""
    return alias == "lama" if focus is None else focus


_FALLBACK_MIN_S = 0.1  # [s] the least time worth giving the full task after a focused search without a plan

Searched = tuple[PlanResult, tuple[GroundAction, ...], float]
"""(result, its steps as ground actions of the grounding, SAS writing seconds)."""


def _sas_text(household: Household, g: Grounding, task: GroundTask, durations: Durations, encoding: str,
              focus: bool = True) -> tuple[str, float, bool]:
    """(SAS text, seconds to write it, whether it is focused on fewer items than the task has)."""
    if encoding not in ENCODINGS:
        raise ValueError(f"unknown encoding '{encoding}'; valid: {', '.join(ENCODINGS)}")
    t0 = time.perf_counter()
    focused = False
    if encoding == "multi-valued":
        groups, mutexes, order = invariants(household, g, task.operators, durations)
        on = Focus(frozenset(i.name for i in household.items), frozenset(g.actors)) if focus else None
        sas = write_sas_mv(task, groups, mutexes, order=order, focus=on)
        text, focused = sas.text, sas.focused
    else:
        text = write_sas(task)
    return text, time.perf_counter() - t0, focused


def _run(text: str, write_s: float, household: Household, g: Grounding, task: GroundTask, durations: Durations,
         planner: FastDownward, alias: Alias, time_limit_s: float, budget_s: float | None, encoding: str,
         budget_clock: str, focused: bool = False) -> Searched:
    budget = budget_s if alias == "lama" else None
    t0 = time.perf_counter()
    result = planner.plan_sas(text, alias=alias, time_limit_s=time_limit_s, budget_s=budget, budget_clock=budget_clock)
    if focused and not result.solved and result.status.value in ("unsolvable", "timeout"):
        # the full task gets what is left of the time limit and budget, and the timings count both searches
        spent = time.perf_counter() - t0
        left = time_limit_s - spent
        if left < _FALLBACK_MIN_S:
            return result, (), write_s
        log.info("no plan on the focused task (%s); searching the full task", result.status.value)
        full, more, _ = _sas_text(household, g, task, durations, encoding, focus=False)
        rest = None if budget_s is None else min(left, max(_FALLBACK_MIN_S, budget_s - spent))
        found, steps, written = _run(full, write_s + more, household, g, task, durations, planner, alias, left, rest,
                                     encoding, budget_clock)
        first = None if found.first_plan_s is None else spent + found.first_plan_s
        return replace(found, search_s=result.search_s + found.search_s, first_plan_s=first), steps, written
    steps = tuple(g.action(n) for n in result.steps) if result.solved else ()
    if result.solved and encoding == "multi-valued" and not replay(g, task.init, steps, task.goal_pos).valid:
        log.warning("a plan on the multi-valued encoding does not replay; replanning with binary variables")
        binary, steps, more = search(household, g, task, durations, planner, alias=alias,
                                     time_limit_s=time_limit_s, budget_s=budget_s, encoding="binary",
                                     budget_clock=budget_clock)
        return replace(binary, message=binary.message), steps, write_s + more
    return result, steps, write_s


def search(household: Household, g: Grounding, task: GroundTask, durations: Durations, planner: FastDownward, *,
           alias: Alias, time_limit_s: float, budget_s: float | None, encoding: str = "multi-valued",
           budget_clock: str = "wall", focus: bool | None = None) -> Searched:
    """Search ``task``; (result, its steps as ground actions, SAS writing seconds).

    ``budget_s`` applies to ``alias="lama"`` only (see :meth:`FastDownward.plan_sas`); ``focus`` (default:
    for ``alias="lama"``) searches the focused task first (see the module docstring).
    """
    focus = default_focus(alias, focus)
    text, write_s, focused = _sas_text(household, g, task, durations, encoding, focus=focus)
    return _run(text, write_s, household, g, task, durations, planner, alias, time_limit_s, budget_s, encoding,
                budget_clock, focused)


class PendingSearch:
    """A :func:`search` running in a background thread (the search itself is a separate process, so
    this process is free meanwhile, e.g. to plan other candidates on the second core)."""

    def __init__(self, run: Callable[[], Searched], planner: FastDownward) -> None:
        self._planner = planner
        self._found: list[Searched] = []
        self._error: list[BaseException] = []
        self._thread = threading.Thread(target=self._work, args=(run,), name="dataplan-search", daemon=True)
        self._thread.start()

    def _work(self, run: Callable[[], Searched]) -> None:
        try:
            self._found.append(run())
        except BaseException as err:  # noqa: BLE001 -- re-raised in the caller's thread by result()
            self._error.append(err)

    def cancel(self) -> None:
        """Stop the search now (the caller was interrupted): no search outlives the call that started it."""
        self._planner.stop_searches_of(self._thread)
        self._thread.join(timeout=5.0)

    def result(self) -> Searched:
        """Wait for the search; its (result, steps, SAS writing seconds), or the exception it raised."""
        self._thread.join()
        if self._error:
            raise self._error[0]
        return self._found[0]


def start_search(household: Household, g: Grounding, task: GroundTask, durations: Durations, planner: FastDownward, *,
                 alias: Alias, time_limit_s: float, budget_s: float | None, encoding: str = "multi-valued",
                 budget_clock: str = "wall", focus: bool | None = None) -> PendingSearch:
    """:func:`search`, with the SAS text written now and the search running in the background."""
    focus = default_focus(alias, focus)
    text, write_s, focused = _sas_text(household, g, task, durations, encoding, focus=focus)
    return PendingSearch(lambda: _run(text, write_s, household, g, task, durations, planner, alias, time_limit_s,
                                      budget_s, encoding, budget_clock, focused), planner)


def unreachable_facts(g: Grounding, init: frozenset[int], goal: Sequence[int]) -> list[str]:
    """Goal facts not reachable even ignoring deletes: why a goal is unsolvable for these actors."""
    reached = set(init)
    pending = list(g.actions)
    changed = True
    while changed:
        changed = False
        rest = []
        for a in pending:
            if all(f in reached for f in a.pre_pos):
                new = [f for f in a.add if f not in reached]
                if new:
                    reached.update(new)
                    changed = True
            else:
                rest.append(a)
        pending = rest
    return [g.facts[f] for f in goal if f not in reached]
