"""Evidence that the robot's anticipated tasks were wrong, from what it observes (pure functions).

The robot's info lists the goal tasks completed so far (``info["completed_tasks"]``) and the true facts.
Two observations show an anticipation was wrong:

* a *surprise*: the human completed a goal task the robot did not anticipate;
* a *miss*: an anticipated task's goal literals (as the robot's plan posed them) all hold, yet the task
  is not among the completed goal tasks, so it was not one of the human's.

:func:`alternatives` proposes, for each missed task, its variants: the same family with one parameter
changed, the last one first (vacuuming the kitchen instead of mopping it, then mopping the kitchen instead of
the bathroom; juice instead of coffee; another breakfast dish), which the re-anticipation tries first: a miss
usually gets the task right and one detail wrong. :func:`holding_literals` tells whether a completed task
still holds. :func:`state_after` is the state the
running actions will leave, which a replan that cannot wait for both actors to be idle starts from.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from typing import TYPE_CHECKING, Any

from dataplan_env.constants import ACTORS
from dataplan_env.household import Household
from dataplan_env.tasks import Goal

if TYPE_CHECKING:
    from dataplan_env.humans.plan_following import PlanTracker

__all__ = ["alternatives", "holding_literals", "misses", "plan_done", "state_after", "surprises"]


def surprises(completed: Iterable[str], before: Iterable[str], anticipated: Iterable[str]) -> tuple[str, ...]:
    """Goal tasks completed since ``before`` that were not anticipated (sorted)."""
    return tuple(sorted(set(completed) - set(before) - set(anticipated)))


def misses(plan: Any, facts: Iterable[str], completed: Iterable[str]) -> tuple[str, ...]:
    """Anticipated tasks of ``plan`` whose goal literals all hold but that did not count as completed."""
    if plan is None or not getattr(plan, "solved", False):
        return ()
    true, done = set(facts), set(completed)
    return tuple(task for task, literals in plan.goal.per_task
                 if task not in done and literals and all(lit in true for lit in literals))


def plan_done(current: dict[str, str | None], robot: PlanTracker | None, human: PlanTracker | None) -> bool:
    """Nothing runs and both actors' parts of the plan (``PlanTracker``s; ``human`` may be ``None``) ended."""
    return (current.get("robot") is None and current.get("human") is None and robot is not None
            and robot.finished and (human is None or human.finished))


def alternatives(household: Household, missed: Sequence[str], excluded: Iterable[str]) -> tuple[str, ...]:
    """For each missed task, its variants: per parameter (the last first), the first offered instance of the
    same family that differs from it in that parameter only (the method, then the room; the dish, then the
    meal; the drink)."""
    from dataplan_env.tasks.catalogue import instances

    skip = set(excluded) | set(missed)
    offered = [i for i in instances(household) if i.instance not in skip]
    out: list[str] = []
    for task in missed:
        family, *params = task.split("/")
        for position in reversed(range(len(params))):
            for candidate in offered:
                other = candidate.params
                if candidate.family == family and len(other) == len(params) and other[position] != params[position] \
                        and all(a == b for n, (a, b) in enumerate(zip(other, params, strict=True)) if n != position) \
                        and candidate.instance not in out:
                    out.append(candidate.instance)
                    break
    return tuple(out)


def holding_literals(household: Household, task: str, facts: frozenset[str],
                     known: Mapping[str, tuple[str, ...]]) -> tuple[str, ...] | None:
    """The literals by which ``task`` holds in ``facts``: those it was planned with (``known``) if they all
    hold, else any way of meeting it posed afresh (another plate, the dishes dirty now); None if none holds.
    A task the house cannot pose afresh (its bowl is the one holding the dish) counts as holding: ``()``."""
    from dataplan_env.tasks import goal_for
    from dataplan_env.tasks.catalogue import instance_by_id

    if task in known and all(lit in facts for lit in known[task]):
        return known[task]
    try:
        goal = goal_for(household, [instance_by_id(household, task)], facts)
    except ValueError:  # cannot tell: never redo a task on a guess
        return ()
    return next((option for option in goal.accepted_for(task) if all(lit in facts for lit in option)), None)


def state_after(household: Household, fluents: Iterable[str], running: Iterable[str | None]) -> frozenset[str]:
    """``fluents`` with the effects of the ``running`` ground actions applied (delete, then add, as in PDDL).

    A running pick-up may still fail (then it has no effect); the monitor sees that and replans again.
    """
    from dataplan_env.symbolic.ground import grounding_of

    grounding = grounding_of(household, ACTORS)
    state = set(fluents)
    for name in running:
        if name:
            action = grounding.action(name)
            state -= {grounding.facts[i] for i in action.delete}
            state |= {grounding.facts[i] for i in action.add}
    return frozenset(state)


def kept_goal(literals: Mapping[str, tuple[str, ...]], tasks: Sequence[str]) -> Goal | None:
    """The goal of a replan for tasks already planned: the literals they were first planned with (a goal
    computed afresh from a later state may pick another glass than the one the task is judged by).
    ``None`` when a task is new (then the goal is computed from the state)."""
    if not tasks or any(t not in literals for t in tasks):
        return None
    facts = tuple(dict.fromkeys(f for t in tasks for f in literals[t]))
    return Goal(facts, (), tuple((t, literals[t]) for t in tasks))
