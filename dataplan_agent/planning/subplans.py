"""Cost-aware sub-searches, each searched once per process, two at a time: one actor's own plans.

A sub-plan is a plan for some actors (one actor alone, with its own actions only) from a state to some
goal literals.  The makespan objective of
:func:`~dataplan_agent.planning.plan_joint` and H3's baseline without collaboration
(:mod:`dataplan_agent.bench.h3_baselines`) both pose them, and both get them from here, so the
baseline's own-actor plans *are* the joint planner's assignment candidates (planned once, not twice).

* **Cost-aware**: anytime LAMA (``alias="lama"``, whose later iterations search on the action costs,
  i.e. the durations) with a budget in the search's *CPU* seconds (:data:`SUB_BUDGET_S`), so a loaded
  machine changes the plans less than a wall-clock budget would; the cheapest of its plans after
  redundant steps are removed is kept.  ``lama-first`` ignores costs (``cost_type=one``): its plans
  detour (a baseline planned with it is easy to beat); it is used only when the caller asks for it
  (``alias="lama-first"``, the project's bit-for-bit reproducible choice).
* **Once**: results are cached by everything they depend on: (household, setting, actors, the actors'
  part of the state, the literals, the budget, the time limit, the encoding).
* **Two at a time**: each search is a Fast Downward process; :meth:`SubPlanner.plan_many` runs the
  missing ones from a pool of :data:`WORKERS` threads, each waiting on its process (the translator's
  mutex groups and the planning-state file are prepared first, in the calling thread).
"""

from __future__ import annotations

import os
from collections.abc import Iterable, Sequence
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from typing import NamedTuple

from dataplan_agent.fast_downward.driver import Alias, FastDownward
from dataplan_agent.planning import state as plan_state
from dataplan_agent.planning.durations import costed_operators, durations_table
from dataplan_agent.planning.search import invariants, search
from dataplan_env.constants import ACTORS
from dataplan_env.household import Household
from dataplan_env.symbolic.facts import split_fact
from dataplan_env.symbolic.ground import grounding_of
from dataplan_env.symbolic.replay import eliminate_redundant
from dataplan_env.symbolic.task import GroundTask

__all__ = ["SUB_BUDGET_S", "WORKERS", "Request", "SubPlanner", "clear_subplans", "restrict_to"]

SUB_BUDGET_S = 0.05
"""CPU seconds each sub-search's anytime LAMA may spend improving its first plan (it keeps searching up
to the time limit if it has none).  On 12 one-task goals x both actors (household-1, load ~5 on 2 cores)
the summed cost of the own plans was 34690 / 31926 / 31228 / 31193 tenths with 0.02 / 0.05 / 0.1 / 0.3 s,
at a median 0.08 / 0.14 / 0.32 / 0.77 s wall per search; H3 gives its baseline more
(:attr:`~dataplan_agent.bench.h3.H3Config.sub_budget_s`)."""

WORKERS = max(1, min(2, os.cpu_count() or 1))
"""Sub-searches run at once (each a Fast Downward process; the machine this was tuned on has 2 cores)."""


class Request(NamedTuple):
    """One sub-problem: plan for ``actors`` from ``fluents`` to ``literals``."""

    actors: tuple[str, ...]
    fluents: frozenset[str]  # already restricted to ``actors`` (see :func:`restrict_to`)
    literals: tuple[str, ...]


Names = tuple[str, ...]
_FOUND: dict[tuple[object, ...], Names | None] = {}


def clear_subplans() -> None:
    """Forget every cached sub-plan (tests; a benchmark that wants fresh searches)."""
    _FOUND.clear()


def restrict_to(state: Iterable[str], actors: tuple[str, ...]) -> frozenset[str]:
    """Drop facts about an actor that is not part of this plan."""
    absent = set(ACTORS) - set(actors)
    return frozenset(f for f in state if not absent & set(split_fact(f)[1:]))


@dataclass(frozen=True)
class SubPlanner:
    """Sub-plans for one household and setting; the plans come back as ground action names."""

    household: Household
    setting: str
    planner: FastDownward
    time_limit_s: float = 10.0
    budget_s: float = SUB_BUDGET_S
    encoding: str = "multi-valued"
    alias: Alias = "lama"  # "lama-first": one greedy, cost-blind search, for bit-for-bit reproducible runs

    def request(self, actors: tuple[str, ...], fluents: frozenset[str], literals: Sequence[str]) -> Request:
        """A request with the state restricted to ``actors`` and the literals deduplicated in order."""
        return Request(actors, restrict_to(fluents, actors), tuple(dict.fromkeys(literals)))

    def _key(self, r: Request) -> tuple[object, ...]:
        return (self.household.fingerprint, self.setting, r.actors, r.fluents, r.literals, self.budget_s,
                self.time_limit_s, self.encoding, self.alias)

    def cached(self, r: Request) -> tuple[bool, Names | None]:
        """(whether ``r`` was searched in this process, its plan or ``None`` if it has none)."""
        key = self._key(r)
        return (key in _FOUND), _FOUND.get(key)

    def plan_many(self, requests: Sequence[Request]) -> dict[Request, Names | None]:
        """Each request's cheapest plan (action names) or ``None``; missing ones searched ``WORKERS`` at a time."""
        todo = list(dict.fromkeys(r for r in requests if self._key(r) not in _FOUND))
        for actors in dict.fromkeys(r.actors for r in todo):
            self._prepare(actors)
        if len(todo) == 1 or WORKERS == 1:
            for r in todo:
                _FOUND[self._key(r)] = self._search(r)
        elif todo:
            with ThreadPoolExecutor(max_workers=WORKERS, thread_name_prefix="dataplan-subplan") as pool:
                for r, found in zip(todo, pool.map(self._search, todo), strict=True):
                    _FOUND[self._key(r)] = found
        return {r: _FOUND[self._key(r)] for r in requests}

    def _prepare(self, actors: tuple[str, ...]) -> None:
        """Grounding, costs, mutex groups and the planning-state file of ``actors``, once, in this thread."""
        ops = costed_operators(self.household, actors, self.setting)
        if self.encoding == "multi-valued":
            g = grounding_of(self.household, actors)
            invariants(self.household, g, ops, durations_table(self.household, actors, self.setting))
            plan_state.store(self.household, actors, self.setting, ops)

    def _search(self, r: Request) -> Names | None:
        household, setting = self.household, self.setting
        g = grounding_of(household, r.actors)
        if any(f not in g.index for f in r.literals):
            return None  # no action of these actors ever makes a literal true
        ops = costed_operators(household, r.actors, setting)
        task = GroundTask(g.facts, g.state_of(r.fluents), tuple(g.index[f] for f in r.literals), (), ops)
        if all(f in task.init for f in task.goal_pos):
            return ()
        table = durations_table(household, r.actors, setting)
        result, steps, _ = search(household, g, task, table, self.planner, alias=self.alias,
                                  time_limit_s=self.time_limit_s, budget_s=self.budget_s, encoding=self.encoding,
                                  budget_clock="cpu", focus=True)
        if not result.solved:
            return None
        plans = [steps] + [tuple(g.action(n) for n in names) for names, _cost in result.earlier]
        cleaned = [eliminate_redundant(task.init, p, task.goal_pos) for p in plans]
        cheapest = min(cleaned, key=lambda p: (table.tenths_of(p), len(p)))
        return tuple(a.name for a in cheapest)
