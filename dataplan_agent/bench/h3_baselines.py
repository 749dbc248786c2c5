"""H3's baseline without collaboration (the paper's): each task to one actor, each actor planned alone with
its own actions, the two plans run in parallel; and the single-actor baseline beside it.

The own plans come from the same cost-aware sub-searches, with the same keys, as the makespan
objective's assignment candidates (:mod:`dataplan_agent.planning.assignments`,
:mod:`dataplan_agent.planning.subplans`): anytime LAMA on the durations with a CPU-time budget, the
strongest fair baseline.  The joint plan of the same unit reads them from that cache (they are planned
once), so with ``objective="makespan"`` it is never longer than the best assignment.

See :mod:`dataplan_agent.bench.h3` for how the cells become ``trials.csv`` rows.
"""

from __future__ import annotations

import time
from typing import Any

from dataplan_env.constants import ACTORS

__all__ = ["Baselines", "baseline_cells"]

Share = dict[str, tuple[str, ...]]


class Baselines:
    """Each actor's own plans (per start room and task subset) and the assignments built from them."""

    def __init__(self, household: Any, unit: Any, goal: Any) -> None:
        """``unit``: an H3 work unit (its ``setting`` and its ``config``'s time limit are used)."""
        from dataplan_agent.planning import default_planner, durations_table, grounding
        from dataplan_agent.planning.subplans import SubPlanner

        self.household, self.unit, self.goal = household, unit, goal
        self.g = grounding(household, ACTORS)
        self.durations = durations_table(household, ACTORS, unit.setting)
        config = unit.config  # the same time limit and budget as the joint plan's, so the cache keys agree
        self.sub = SubPlanner(household, unit.setting, default_planner(), config.time_limit_s, config.sub_budget_s,
                              alias=config.alias)
        self.planning_s = 0.0

    def fluents(self, rooms: dict[str, str]) -> frozenset[str]:
        """The initial state with each actor at the first place of its start room (the goal's incidents too)."""
        from dataplan_env.symbolic.facts import initial_fluents

        starts = {a: self.household.places_in(rooms[a])[0].name for a in ACTORS}
        return initial_fluents(self.household, ACTORS, starts) | frozenset(self.goal.incidents)

    def own_plans(self, rooms: dict[str, str], shares: list[Share]) -> list[tuple[Share, dict[str, Any] | None]]:
        """Each share with both actors' own plans (action names), the missing ones searched at once."""
        from dataplan_agent.planning.assignments import own_plans

        t0 = time.perf_counter()
        found = own_plans(self.sub, self.fluents(rooms), self.goal, shares)
        self.planning_s += time.perf_counter() - t0
        return found

    def parallel(self, rooms: dict[str, str], plans: dict[str, Any] | None) -> tuple[float, float] | None:
        """(makespan, cost) [s] of the two own plans run in parallel (the better of the two orders that
        replay, as the joint planner's candidates), or None if they cannot both run."""
        from dataplan_agent.planning.assignments import merged
        from dataplan_agent.planning.schedule import schedule
        from dataplan_env.symbolic.replay import replay

        if plans is None:
            return None
        init = self.g.state_of(self.fluents(rooms))
        goal_ids = tuple(self.g.index[f] for f in self.goal.facts)
        best: tuple[float, float] | None = None
        for _order, steps in merged({a: tuple(self.g.action(n) for n in plans[a]) for a in ACTORS}):
            if replay(self.g, init, steps, goal_ids).valid:
                durations = self.durations.seconds_of(steps)
                found = (round(schedule(steps, durations, self.g.is_place).makespan, 1), round(sum(durations), 1))
                best = found if best is None or found < best else best
        return best


def _label(share: Share) -> str:
    return "; ".join(f"{a}: {', '.join(share[a]) or '-'}" for a in ACTORS)


def baseline_cells(base: Baselines, rooms: dict[str, str], goal: tuple[str, ...]) -> dict[str, Any]:
    """The paper's baseline (best and fixed assignment) and the single-actor one for one start pair."""
    from dataplan_agent.planning.assignments import assignments

    fixed_share = {"human": goal[0::2], "robot": goal[1::2]}
    shares = assignments(goal)  # every assignment: H3's baseline is not pruned, whatever the task count
    results = [(share, base.parallel(rooms, plans)) for share, plans in base.own_plans(rooms, [*shares, fixed_share])]
    fixed = results.pop()[1]
    feasible = [(s, r) for s, r in results if r is not None]
    best = min(feasible, key=lambda sr: sr[1][0]) if feasible else None
    singles = [(a, r) for s, r in feasible for a in ACTORS if len(s[a]) == len(goal)]
    single = min(singles, key=lambda ar: ar[1][0]) if singles else None
    cheapest = min((r[1] for _, r in feasible), default=None)
    return {"best_assignment": _label(best[0]) if best else "",
            "best_makespan_s": best[1][0] if best else None, "best_cost_s": best[1][1] if best else None,
            "fixed_assignment": _label(fixed_share), "fixed_makespan_s": fixed[0] if fixed else None,
            "fixed_cost_s": fixed[1] if fixed else None, "single_actor": single[0] if single else "",
            "single_makespan_s": single[1][0] if single else None,
            "single_cost_s": single[1][1] if single else None, "min_cost_s": cheapest}
