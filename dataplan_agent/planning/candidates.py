"""Candidate plans besides the joint search: chained one-task plans, task assignments, per-actor cost weights.

Each function takes a ``solve(actors, fluents, literals, weights)`` callable (:class:`SubSolver`, made
by :func:`~dataplan_agent.planning.plan_joint`) that returns a replayed, redundancy-free plan as ground
actions of the *joint* grounding, or ``None``; the functions only decide which sub-problems to pose
and how to glue the answers, so they hold no planner state.  Costs are in tenths of a second.

* :func:`chained`: the tasks one at a time in the given order, each from the previous plan's end
  state, each for its own literals plus those of the tasks before it (a finished task is not undone);
  this is the paper's "one task at a time" baseline and a valid joint plan, so the joint objective can
  never return a costlier one.
* :func:`makespan_candidates` (``objective="makespan"``): every task assignment, each actor planned
  alone from the same state (:mod:`~dataplan_agent.planning.assignments`, H3's baseline), and joint
  plans under per-actor cost weights (the robot's or the human's durations scaled up, so the search
  hands work to the other actor, inside one task too); their sub-searches are cost-aware and run two
  at a time (:class:`~dataplan_agent.planning.subplans.SubPlanner`), not through ``solve``.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass

from dataplan_agent.fast_downward.driver import FastDownward
from dataplan_agent.planning.assignments import (
    ALL_ASSIGNMENTS_UP_TO,
    assignments,
    label,
    merged,
    own_plans,
    share_literals,
)
from dataplan_agent.planning.durations import costed_operators, durations_table, weighted_operators
from dataplan_agent.planning.search import search
from dataplan_agent.planning.subplans import SubPlanner, restrict_to
from dataplan_env.constants import ACTORS
from dataplan_env.household import Household
from dataplan_env.symbolic.ground import GroundAction, Grounding, grounding_of
from dataplan_env.symbolic.replay import eliminate_redundant, replay
from dataplan_env.symbolic.task import GroundTask
from dataplan_env.tasks import Goal, TaskInstance

__all__ = ["WEIGHTS", "Candidate", "Solve", "SubSolver", "chained", "makespan_candidates", "restrict_to"]

Solve = Callable[[tuple[str, ...], frozenset[str], tuple[str, ...], tuple[float, float] | None],
                 tuple[tuple[GroundAction, ...], frozenset[str]] | None]
"""(actors, fluents, goal literals, (robot, human) cost weights or None) -> (steps, end fluents) or None."""

WEIGHTS: tuple[tuple[float, float], ...] = ((1.0, 2.0), (2.0, 1.0))
"""(robot, human) cost multipliers of the makespan objective's weighted joint plans: the search then hands
work, inside a task too, to the actor whose costs are not scaled up."""

Candidate = tuple[str, tuple[GroundAction, ...]]


def chained(solve: Solve, actors: tuple[str, ...], instances: Sequence[TaskInstance], goal: Goal,
            fluents: frozenset[str]) -> Candidate | None:
    """The one-task plans chained in task order (see the module docstring), or ``None`` if one fails."""
    literals = dict(goal.per_task)
    if len(instances) < 2 or any(t.instance not in literals for t in instances):
        return None
    steps: list[GroundAction] = []
    done: list[str] = []
    state = fluents
    for t in instances:
        done.append(t.instance)
        wanted = tuple(dict.fromkeys(f for d in done for f in literals[d]))
        found = solve(actors, state, wanted, None)
        if found is None:
            return None
        part, state = found
        steps += part
    return "the one-task plans chained in task order", tuple(steps)


def makespan_candidates(sub: SubPlanner, g: Grounding, tasks: Sequence[str], goal: Goal, fluents: frozenset[str],
                        weights: Sequence[tuple[float, float]] = WEIGHTS) -> list[Candidate]:
    """The task assignments (each actor alone, both orders) and the weighted joint plans, as joint-grounding
    actions; every sub-search is cost-aware and posed at once, so two run at a time (module docstring)."""
    wanted = [sub.request(ACTORS, fluents, goal.facts, w) for w in weights]
    task_seconds = None
    if len(tasks) > ALL_ASSIGNMENTS_UP_TO:  # rank the assignments by each actor's one-task plans
        table = durations_table(sub.household, ACTORS, sub.setting)
        alone = {(a, t): sub.request((a,), fluents, share_literals(goal, (t,))) for a in ACTORS for t in tasks}
        found = sub.plan_many(list(alone.values()))

        def task_seconds(actor: str, task: str) -> float | None:
            names = found[alone[actor, task]]
            return None if names is None else table.tenths_of([g.action(n) for n in names]) / 10

    shares = assignments(tasks, task_seconds)
    sub.plan_many(wanted + [sub.request((a,), fluents, share_literals(goal, s[a])) for s in shares
                            for a in ACTORS if s[a]])  # all at once (cached), then read back below
    out: list[Candidate] = []
    for share, plans in own_plans(sub, fluents, goal, shares):
        if plans is not None:
            actions = {a: tuple(g.action(n) for n in plans[a]) for a in ACTORS}
            for order, steps in merged(actions):
                out.append((f"assignment {label(share)}" + (f" ({order})" if order else ""), steps))
    for w, r in zip(weights, wanted, strict=True):
        names = sub.plan_many([r])[r]
        if names is not None:
            out.append((f"joint plan with costs weighted robot x{w[0]:g}, human x{w[1]:g}",
                        tuple(g.action(n) for n in names)))
    return out


@dataclass(frozen=True)
class SubSolver:
    """:data:`Solve` for one :func:`~dataplan_agent.planning.plan_joint` call; times count from ``t_search``."""

    household: Household
    g: Grounding  # the joint call's grounding: sub-plans come back as its actions
    planner: FastDownward
    setting: str
    encoding: str
    time_limit_s: float
    t_search: float
    focus: bool = False  # focus the sub-searches as the joint one (the anytime default)

    def in_time(self) -> bool:
        return time.perf_counter() - self.t_search < self.time_limit_s

    def __call__(self, who: tuple[str, ...], facts: frozenset[str], literals: tuple[str, ...],
                 weights: tuple[float, float] | None) -> tuple[tuple[GroundAction, ...], frozenset[str]] | None:
        """A lama-first plan for a sub-problem, as joint-grounding actions, and its end fluents."""
        household, g, setting, time_limit_s = self.household, self.g, self.setting, self.time_limit_s
        sub_ops = costed_operators(household, who, setting) if weights is None else \
            weighted_operators(household, who, setting, weights)
        gw = grounding_of(household, who)
        if any(f not in gw.index for f in literals) or time.perf_counter() - self.t_search > time_limit_s:
            return None
        sub = GroundTask(gw.facts, gw.state_of(restrict_to(facts, who)), tuple(gw.index[f] for f in literals), (),
                         sub_ops)
        if all(f in sub.init for f in sub.goal_pos):
            return (), facts
        result, steps, _ = search(household, gw, sub, durations_table(household, who, setting), self.planner,
                                  alias="lama-first",
                                  time_limit_s=max(0.1, time_limit_s - (time.perf_counter() - self.t_search)),
                                  budget_s=None, encoding=self.encoding, focus=self.focus)
        if not result.solved:
            return None
        steps = tuple(g.action(a.name) for a in eliminate_redundant(sub.init, steps, sub.goal_pos))
        start = g.state_of(facts)
        check = replay(g, start, steps, tuple(g.index[f] for f in literals))
        return (steps, frozenset(g.facts[f] for f in check.final_state)) if check.valid else None
