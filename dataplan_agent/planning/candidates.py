"""Candidate plans besides the joint search: chained one-task plans, task assignments, handoffs.

:func:`chained` takes a ``solve(actors, fluents, literals)`` callable (:class:`SubSolver`, made
by :func:`~dataplan_agent.planning.plan_joint`) that returns a replayed, redundancy-free plan as ground
actions of the *joint* grounding, or ``None``; the functions only decide which sub-problems to pose
and how to glue the answers, so they hold no planner state.  Costs are in tenths of a second.

* :func:`chained`: the tasks one at a time in the given order, each from the previous plan's end
  state, each for its own literals plus those of the tasks before it (a finished task is not undone);
  this is the paper's "one task at a time" baseline and a valid joint plan, so the joint objective can
  never return a costlier one.
* :func:`makespan_candidates` (``objective="makespan"``): every task assignment, each actor planned
  alone from the same state (:mod:`~dataplan_agent.planning.assignments`, H3's baseline), and the
  handoffs (one actor achieves some goal literals, the other the rest from there: work shared inside
  a task); their sub-searches are cost-aware and run two at a time
  (:class:`~dataplan_agent.planning.subplans.SubPlanner`), not through ``solve``.  Joint plans under
  per-actor cost weights were candidates too until they won none of 80 H3 trials (two full-task
  searches per call).
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace

from dataplan_agent.fast_downward.driver import FastDownward
from dataplan_agent.planning.assignments import (
    ALL_ASSIGNMENTS_UP_TO,
    HANDOFF_BUDGET_S,
    Share,
    assignments,
    handoffs,
    label,
    merged,
    own_plans,
    share_literals,
)
from dataplan_agent.planning.durations import costed_operators, durations_table
from dataplan_agent.planning.schedule import schedule
from dataplan_agent.planning.search import search
from dataplan_agent.planning.subplans import SubPlanner, restrict_to
from dataplan_env.constants import ACTORS
from dataplan_env.household import Household
from dataplan_env.symbolic.ground import GroundAction, Grounding, grounding_of
from dataplan_env.symbolic.replay import eliminate_redundant, replay
from dataplan_env.symbolic.task import GroundTask
from dataplan_env.tasks import Goal, TaskInstance

__all__ = ["Candidate", "Solve", "SubSolver", "chained", "makespan_candidates", "restrict_to"]

Solve = Callable[[tuple[str, ...], frozenset[str], tuple[str, ...]],
                 tuple[tuple[GroundAction, ...], frozenset[str]] | None]
"""(actors, fluents, goal literals) -> (steps, end fluents) or None."""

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
        found = solve(actors, state, wanted)
        if found is None:
            return None
        part, state = found
        steps += part
    return "the one-task plans chained in task order", tuple(steps)


def makespan_candidates(sub: SubPlanner, g: Grounding, tasks: Sequence[str], goal: Goal, fluents: frozenset[str],
                        handoff: bool = True) -> list[Candidate]:
    """The task assignments (each actor alone, both orders) and the handoffs, as joint-grounding actions;
    the sub-searches are cost-aware and posed a round at a time, so two run at once (module docstring)."""
    table = durations_table(sub.household, ACTORS, sub.setting)
    task_seconds = None
    if len(tasks) > ALL_ASSIGNMENTS_UP_TO:  # rank the assignments by each actor's one-task plans
        alone = {(a, t): sub.request((a,), fluents, share_literals(goal, (t,))) for a in ACTORS for t in tasks}
        everything = [sub.request((a,), fluents, share_literals(goal, tasks)) for a in ACTORS]
        found = sub.plan_many([*alone.values(), *everything])  # the first round, two at a time

        def task_seconds(actor: str, task: str) -> float | None:
            names = found[alone[actor, task]]
            return None if names is None else table.tenths_of([g.action(n) for n in names]) / 10

    shares = assignments(tasks, task_seconds)
    if task_seconds is not None:  # pruned: the other assignments are still free where their plans are known
        known = [s for s in assignments(tasks) if s not in shares and all(
            sub.cached(sub.request((a,), fluents, share_literals(goal, s[a])))[0] for a in ACTORS if s[a])]
        shares += known  # e.g. H3's baseline planned them all: its joint plan is then never longer
    out: list[Candidate] = []
    init, goal_ids = g.state_of(fluents), tuple(g.index[f] for f in goal.facts)
    best: tuple[float, Share] | None = None
    for share, plans in own_plans(sub, fluents, goal, shares):
        if plans is not None:
            actions = {a: tuple(g.action(n) for n in plans[a]) for a in ACTORS}
            for order, steps in merged(actions):
                out.append((f"assignment {label(share)}" + (f" ({order})" if order else ""), steps))
                if replay(g, init, steps, goal_ids).valid:
                    span = schedule(steps, table.seconds_of(steps), g.is_place).makespan
                    best = (span, share) if best is None or span < best[0] else best
    if handoff and best is not None:
        quick = replace(sub, budget_s=HANDOFF_BUDGET_S)
        out += handoffs(quick, g, init, fluents, goal, best[1], lambda steps: sum(table.seconds_of(steps)), best[0])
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

    def __call__(self, who: tuple[str, ...], facts: frozenset[str], literals: tuple[str, ...]
                 ) -> tuple[tuple[GroundAction, ...], frozenset[str]] | None:
        """A lama-first plan for a sub-problem, as joint-grounding actions, and its end fluents."""
        household, g, setting, time_limit_s = self.household, self.g, self.setting, self.time_limit_s
        sub_ops = costed_operators(household, who, setting)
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
