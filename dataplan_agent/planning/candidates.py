"""Candidate plans besides the joint search: chained one-task plans, task splits, per-actor cost weights.

Each function takes a ``solve(actors, fluents, literals, weights)`` callable (:class:`SubSolver`, made
by :func:`~dataplan_agent.planning.plan_joint`) that returns a replayed, redundancy-free plan as ground
actions of the *joint* grounding, or ``None``; the functions only decide which sub-problems to pose
and how to glue the answers, so they hold no planner state.  Costs are in tenths of a second.

* :func:`chained`: the tasks one at a time in the given order, each from the previous plan's end
  state, each for its own literals plus those of the tasks before it (a finished task is not undone);
  this is the paper's "one task at a time" baseline and a valid joint plan, so the joint objective can
  never return a costlier one.
* :func:`splits`: every split of the tasks between the two actors, each actor planned alone (the
  second from the first's end state, both orders).
* :func:`weighted`: joint plans under per-actor cost weights (the robot's or the human's durations
  scaled up), so the search prefers to hand work to the other actor, including inside one task.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass

from dataplan_agent.fast_downward.driver import FastDownward
from dataplan_agent.planning.durations import costed_operators, durations_table, weighted_operators
from dataplan_agent.planning.search import search
from dataplan_env.constants import ACTORS
from dataplan_env.household import Household
from dataplan_env.symbolic.facts import split_fact
from dataplan_env.symbolic.ground import GroundAction, Grounding, grounding_of
from dataplan_env.symbolic.replay import eliminate_redundant, replay
from dataplan_env.symbolic.task import GroundTask
from dataplan_env.tasks import Goal, TaskInstance

__all__ = ["WEIGHTS", "Candidate", "Solve", "SubSolver", "chained", "restrict_to", "splits", "weighted"]

Solve = Callable[[tuple[str, ...], frozenset[str], tuple[str, ...], tuple[float, float] | None],
                 tuple[tuple[GroundAction, ...], frozenset[str]] | None]
"""(actors, fluents, goal literals, (robot, human) cost weights or None) -> (steps, end fluents) or None."""

WEIGHTS: tuple[tuple[float, float], ...] = ((1.0, 2.0), (2.0, 1.0), (1.0, 4.0), (4.0, 1.0))
"""(robot, human) cost multipliers tried by :func:`weighted`."""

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


def splits(solve: Solve, instances: Sequence[TaskInstance], goal: Goal, fluents: frozenset[str],
           in_time: Callable[[], bool]) -> list[Candidate]:
    """Plans that give each actor a share of the tasks (both orders); stops when ``in_time()`` is false."""
    per_task = dict(goal.per_task)
    out: list[Candidate] = []
    n = len(instances)
    for mask in range(1, 2 ** n - 1):  # every split with work for both actors
        share = {"human": [t for i, t in enumerate(instances) if mask >> i & 1],
                 "robot": [t for i, t in enumerate(instances) if not mask >> i & 1]}
        for first, second in (ACTORS, ACTORS[::-1]):
            if not in_time():
                return out
            lits = tuple(dict.fromkeys(f for t in share[first] for f in per_task.get(t.instance, ())))
            one = solve((first,), fluents, lits, None)
            if one is None:
                continue
            two = solve((second,), one[1], goal.facts, None)
            if two is None:
                continue
            label = "; ".join(f"{a}: {', '.join(t.instance for t in share[a])}" for a in ACTORS)
            out.append((f"split {label} ({first} planned first)", one[0] + two[0]))
    return out


def weighted(solve: Solve, goal: Goal, fluents: frozenset[str], in_time: Callable[[], bool],
             weights: Sequence[tuple[float, float]] = WEIGHTS) -> list[Candidate]:
    """Joint plans under each (robot, human) cost weighting; stops when ``in_time()`` is false."""
    out: list[Candidate] = []
    for w in weights:
        if not in_time():
            break
        found = solve(ACTORS, fluents, goal.facts, w)
        if found is not None:
            out.append((f"joint plan with costs weighted robot x{w[0]:g}, human x{w[1]:g}", found[0]))
    return out


def restrict_to(state: Iterable[str], actors: tuple[str, ...]) -> frozenset[str]:
    """Drop facts about an actor that is not part of this plan."""
    absent = set(ACTORS) - set(actors)
    return frozenset(f for f in state if not absent & set(split_fact(f)[1:]))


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
