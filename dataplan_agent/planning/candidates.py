"""Candidate plans besides the joint search: chained one-task plans, task splits, per-actor cost weights.

Each function takes a ``solve(actors, fluents, literals, weights)`` callable (supplied by
:func:`~dataplan_agent.planning.plan_joint`) that returns a replayed, redundancy-free plan as ground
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

from collections.abc import Callable, Sequence

from dataplan_agent.planning.schedule import schedule
from dataplan_env.costs import CostModel
from dataplan_env.symbolic.ground import GroundAction, Grounding
from dataplan_env.tasks import Goal, TaskInstance

__all__ = ["WEIGHTS", "Solve", "chained", "remember_durations", "seconds_of", "span", "splits", "tenths",
           "weighted"]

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
        for first, second in (("robot", "human"), ("human", "robot")):
            if not in_time():
                return out
            lits = tuple(dict.fromkeys(f for t in share[first] for f in per_task.get(t.instance, ())))
            one = solve((first,), fluents, lits, None)
            if one is None:
                continue
            two = solve((second,), one[1], goal.facts, None)
            if two is None:
                continue
            label = "; ".join(f"{a}: {', '.join(t.instance for t in share[a])}" for a in ("robot", "human"))
            out.append((f"split {label} ({first} planned first)", one[0] + two[0]))
    return out


def weighted(solve: Solve, goal: Goal, fluents: frozenset[str], in_time: Callable[[], bool],
             weights: Sequence[tuple[float, float]] = WEIGHTS) -> list[Candidate]:
    """Joint plans under each (robot, human) cost weighting; stops when ``in_time()`` is false."""
    out: list[Candidate] = []
    for w in weights:
        if not in_time():
            break
        found = solve(("robot", "human"), fluents, goal.facts, w)
        if found is not None:
            out.append((f"joint plan with costs weighted robot x{w[0]:g}, human x{w[1]:g}", found[0]))
    return out


def seconds_of(steps: Sequence[GroundAction], model: CostModel) -> list[float]:
    """Each step's duration [s]: its integer cost / 10, from the costed operators (the model's ``seconds``)."""
    key = (model.household.fingerprint, model.setting)
    table = _DURATIONS.get(key)
    if table is None:
        table = _DURATIONS[key] = {}
    out = []
    for a in steps:
        d = table.get(a.name)
        if d is None:
            d = table[a.name] = model.seconds(a.schema, a.args)
        out.append(d)
    return out


_DURATIONS: dict[tuple[str, str], dict[str, float]] = {}


def remember_durations(model: CostModel, names: Sequence[str], costs: Sequence[int]) -> None:
    """Serve these actions' durations [s] (integer costs in tenths, as the model computes them) for
    :func:`seconds_of`, so a cost model whose distances were never looked up need not look them up."""
    table = _DURATIONS.setdefault((model.household.fingerprint, model.setting), {})
    table.update(zip(names, (c / 10 for c in costs)))


def span(steps: Sequence[GroundAction], model: CostModel, g: Grounding) -> float:
    return schedule(steps, seconds_of(steps, model), g.is_place).makespan


def tenths(steps: Sequence[GroundAction], model: CostModel) -> int:
    return round(sum(seconds_of(steps, model)) * 10)
