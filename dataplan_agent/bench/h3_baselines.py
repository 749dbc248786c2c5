"""H3's baseline without collaboration (the paper's): each task to one actor, each actor planned alone with
its own actions, the two plans run in parallel; and the single-actor baseline beside it.

See :mod:`dataplan_agent.bench.h3` for how the cells become ``trials.csv`` rows.
"""

from __future__ import annotations

import time
from collections.abc import Iterator
from itertools import product
from typing import Any

from dataplan_env.constants import ACTORS

__all__ = ["Baselines", "baseline_cells"]


class Baselines:
    """Each actor's own plans (per start room and task subset) and the assignments built from them."""

    def __init__(self, household: Any, unit: Any, goal: Any) -> None:
        """``unit``: an H3 work unit (its ``setting`` and its ``config``'s alias and time limit are used)."""
        from dataplan_agent.planning import durations_table, grounding

        self.household, self.unit, self.goal = household, unit, goal
        self.literals = dict(goal.per_task)
        self.g = grounding(household, ACTORS)
        self.durations = durations_table(household, ACTORS, unit.setting)
        self.cache: dict[tuple[str, str, tuple[str, ...]], tuple[Any, ...] | None] = {}
        self.planning_s = 0.0

    def own_plan(self, actor: str, room: str, tasks: tuple[str, ...]) -> tuple[Any, ...] | None:
        """``actor``'s plan alone (its actions only) from its start in ``room`` for ``tasks``' literals."""
        key = (actor, room, tasks)
        if key not in self.cache:
            if not tasks:
                self.cache[key] = ()
            else:
                lits = tuple(dict.fromkeys(f for t in tasks for f in self.literals[t]))
                names = _own_plan_names(self, actor, room, tasks, lits)
                self.cache[key] = None if names is None else tuple(self.g.action(n) for n in names)
        return self.cache[key]

    def parallel(self, rooms: dict[str, str], share: dict[str, tuple[str, ...]]
                 ) -> tuple[float, float] | None:
        """(makespan, cost) [s] of the two own plans run in parallel, or None if they cannot both run."""
        from dataplan_agent.planning.schedule import schedule
        from dataplan_env.symbolic.facts import initial_fluents
        from dataplan_env.symbolic.replay import replay

        robot, human = (self.own_plan(a, rooms[a], share[a]) for a in ACTORS)
        if robot is None or human is None:
            return None
        plans = {"robot": robot, "human": human}
        starts = {a: self.household.places_in(rooms[a])[0].name for a in rooms}
        init = self.g.state_of(initial_fluents(self.household, ACTORS, starts)
                               | set(self.goal.incidents))
        goal_ids = tuple(self.g.index[f] for f in self.goal.facts)
        for first, second in (ACTORS, ACTORS[::-1]):
            steps = plans[first] + plans[second]
            if replay(self.g, init, steps, goal_ids).valid:
                durations = self.durations.seconds_of(steps)
                return round(schedule(steps, durations, self.g.is_place).makespan, 1), round(sum(durations), 1)
        return None


_OWN_PLANS: dict[tuple[Any, ...], tuple[str, ...] | None] = {}
"""Own plans by everything they depend on, shared by the units one process runs: a task drawn for
several goals is planned once per actor, start room and setting (the rows do not change)."""


def _own_plan_names(base: Baselines, actor: str, room: str, tasks: tuple[str, ...], lits: tuple[str, ...]
                    ) -> tuple[str, ...] | None:
    from dataplan_agent.planning import plan_joint
    from dataplan_env.tasks import Goal

    config = base.unit.config
    key = (base.household.fingerprint, base.unit.setting, actor, room, tasks, lits, base.goal.incidents,
           config.alias, config.time_limit_s)
    if key not in _OWN_PLANS:
        goal = Goal(lits, base.goal.incidents, tuple((t, base.literals[t]) for t in tasks))
        t0 = time.perf_counter()
        plan = plan_joint(base.household, tasks, actors=(actor,), setting=base.unit.setting,
                          starts={actor: base.household.places_in(room)[0].name}, goal=goal,
                          alias=config.alias, time_limit_s=config.time_limit_s)
        base.planning_s += time.perf_counter() - t0
        _OWN_PLANS[key] = tuple(s.action.name for s in plan.steps) if plan.solved else None
    return _OWN_PLANS[key]


def _assignments(goal: tuple[str, ...]) -> Iterator[dict[str, tuple[str, ...]]]:
    for owners in product(ACTORS, repeat=len(goal)):
        yield {a: tuple(t for t, o in zip(goal, owners, strict=True) if o == a) for a in ACTORS}


def _label(share: dict[str, tuple[str, ...]]) -> str:
    return "; ".join(f"{a}: {', '.join(share[a]) or '-'}" for a in ACTORS)


def baseline_cells(base: Baselines, rooms: dict[str, str], goal: tuple[str, ...]) -> dict[str, Any]:
    """The paper's baseline (best and fixed assignment) and the single-actor one for one start pair."""
    results = [(share, base.parallel(rooms, share)) for share in _assignments(goal)]
    feasible = [(s, r) for s, r in results if r is not None]
    best = min(feasible, key=lambda sr: sr[1][0]) if feasible else None
    fixed_share = {"human": goal[0::2], "robot": goal[1::2]}
    fixed = base.parallel(rooms, fixed_share)
    singles = [(a, r) for s, r in feasible for a in ACTORS if len(s[a]) == len(goal)]
    single = min(singles, key=lambda ar: ar[1][0]) if singles else None
    cheapest = min((r[1] for _, r in feasible), default=None)
    return {"best_assignment": _label(best[0]) if best else "",
            "best_makespan_s": best[1][0] if best else None, "best_cost_s": best[1][1] if best else None,
            "fixed_assignment": _label(fixed_share), "fixed_makespan_s": fixed[0] if fixed else None,
            "fixed_cost_s": fixed[1] if fixed else None, "single_actor": single[0] if single else "",
            "single_makespan_s": single[1][0] if single else None,
            "single_cost_s": single[1][1] if single else None, "min_cost_s": cheapest}
