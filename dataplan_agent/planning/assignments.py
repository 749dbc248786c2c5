"""Task assignments: each task to one actor, each actor planned alone, the two plans run at once.

This is the paper's baseline without collaboration ("plans were generated separately for the human and
the agent with the corresponding domain description only containing the human-specific and the
agent-specific actions") and, for ``objective="makespan"``, a family of candidates of the joint plan:
a planner allowed to do what the baseline does then never returns a longer schedule than it.

* :func:`assignments`: every map of the tasks to the two actors, "one actor does all" included
  (``2^k``) for up to :data:`ALL_ASSIGNMENTS_UP_TO` tasks; with more tasks (the planner's pruning;
  H3's baseline always tries all) the two "one actor does all" and the :data:`KEEP_RANKED` others
  whose one-task plans balance the actors' busy time best (each task's own plan by each actor, ``2k``
  searches, ranks them; the searches for subsets of one task are then already done); the makespan
  objective adds back every pruned assignment whose own plans are already known (cached), so with H3's
  baseline it is never longer than the best assignment, whatever the task count.
* :func:`own_plans`: each actor's plan alone for its share, from the same initial state, by the
  cost-aware sub-search (:mod:`~dataplan_agent.planning.subplans`, searched once, two at a time).
* :func:`merged`: the two plans as one sequential joint plan, in both orders (``robot's first``,
  ``human's first``): the schedule (:mod:`~dataplan_agent.planning.schedule`) lets each actor's steps
  wait only for the other's steps they interfere with.
* :func:`merge_by_time`: a plan-space improvement of the partial order (the reordering move of
  LPG-style local search, here greedy): the per-actor step sequences of any joint plan interleaved
  by earliest start time, so an actor waits for a shared object only when the other gets there first.
  The interleaving is replayed before it is used; one that gets stuck is dropped.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Mapping, Sequence
from itertools import product

from dataplan_agent.planning.subplans import Names, Request, SubPlanner
from dataplan_env.constants import ACTORS
from dataplan_env.symbolic.ground import GroundAction, Grounding
from dataplan_env.symbolic.interference import Footprint, footprint, overlap_forbidden
from dataplan_env.symbolic.replay import applicable, apply, replay
from dataplan_env.tasks import Goal

__all__ = ["ALL_ASSIGNMENTS_UP_TO", "KEEP_RANKED", "Share", "assignments", "handoff_firsts",
           "handoffs", "label", "merge_by_time", "merged", "own_plans", "share_literals"]

ALL_ASSIGNMENTS_UP_TO = 3
"""Up to this many tasks every assignment is tried (3 tasks: 8 assignments, 14 own-actor searches; 4 tasks
would be 16 and 30)."""
KEEP_RANKED = 4
"""With more tasks, how many assignments with work for both actors are tried besides "one actor does
all": those whose one-task plans (``2k`` searches, the first round) balance the actors' busy time best."""

Share = dict[str, tuple[str, ...]]
"""actor -> the task instances it does (in the goal's order)."""


def share_literals(goal: Goal, tasks: Sequence[str]) -> tuple[str, ...]:
    """The goal literals of ``tasks``, deduplicated in task order (the one form both callers use)."""
    per_task = dict(goal.per_task)
    return tuple(dict.fromkeys(f for t in tasks for f in per_task.get(t, ())))


def _every(tasks: Sequence[str]) -> Iterator[Share]:
    for owners in product(ACTORS, repeat=len(tasks)):
        yield {a: tuple(t for t, o in zip(tasks, owners, strict=True) if o == a) for a in ACTORS}


def assignments(tasks: Sequence[str], task_seconds: Callable[[str, str], float | None] | None = None
                ) -> list[Share]:
    """The assignments to try (see the module docstring); ``task_seconds(actor, task)`` ranks them when
    there are more than :data:`ALL_ASSIGNMENTS_UP_TO` tasks (``None``: that actor cannot do it alone)."""
    every = list(_every(tasks))
    if len(tasks) <= ALL_ASSIGNMENTS_UP_TO or task_seconds is None:
        return every
    secs = {(a, t): task_seconds(a, t) for a in ACTORS for t in tasks}

    def busiest(share: Share) -> float:
        loads = [sum(secs[a, t] or float("inf") for t in share[a]) for a in ACTORS]
        return max(loads)

    ranked = sorted((s for s in every if all(s[a] for a in ACTORS)), key=busiest)[:KEEP_RANKED]
    alone = [s for s in every if not all(s[a] for a in ACTORS)]
    return alone + ranked


def label(share: Share) -> str:
    return "; ".join(f"{a}: {', '.join(share[a]) or '-'}" for a in ACTORS)


def own_plans(sub: SubPlanner, fluents: frozenset[str], goal: Goal, shares: Sequence[Share]
              ) -> list[tuple[Share, dict[str, Names] | None]]:
    """Each share with both actors' own plans (``None`` if one actor cannot do its part alone)."""
    def req(actor: str, tasks: tuple[str, ...]) -> Request:
        return sub.request((actor,), fluents, share_literals(goal, tasks))

    found = sub.plan_many([req(a, s[a]) for s in shares for a in ACTORS if s[a]])
    out: list[tuple[Share, dict[str, Names] | None]] = []
    for s in shares:
        plans = {a: found[req(a, s[a])] if s[a] else () for a in ACTORS}
        out.append((s, None if any(p is None for p in plans.values()) else
                    {a: p for a, p in plans.items() if p is not None}))
    return out


def merged(plans: Mapping[str, Sequence[GroundAction]]) -> list[tuple[str, tuple[GroundAction, ...]]]:
    """The two own plans as one sequence, in both orders (one order when an actor has nothing to do)."""
    if not plans[ACTORS[0]] or not plans[ACTORS[1]]:
        return [("", tuple(plans[ACTORS[0]]) + tuple(plans[ACTORS[1]]))]
    return [(f"{first}'s plan first", tuple(plans[first]) + tuple(plans[second]))
            for first, second in (ACTORS, ACTORS[::-1])]


def merge_by_time(steps: Sequence[GroundAction], init: frozenset[int], seconds: Sequence[float],
                  is_place: Callable[[str], bool]) -> tuple[GroundAction, ...] | None:
    """``steps`` re-interleaved by earliest start, each actor's own order kept; ``None`` if stuck.

    At each point the next step of each actor that is applicable in the current state is a choice; the
    one that could start first (after its actor's previous step and every chosen step it interferes
    with, by the env's rule) goes next (ties: the robot).  ``seconds``: each step's duration."""
    queues = {a: [(s, d) for s, d in zip(steps, seconds, strict=True) if s.actor == a] for a in ACTORS}
    pos = dict.fromkeys(ACTORS, 0)
    free = dict.fromkeys(ACTORS, 0.0)
    chosen: list[tuple[Footprint, float]] = []  # (footprint, end) of each step chosen so far
    state = init
    out: list[GroundAction] = []
    while len(out) < len(steps):
        options = []
        for rank, a in enumerate(ACTORS):
            if pos[a] < len(queues[a]):
                step, dur = queues[a][pos[a]]
                if applicable(step, state):
                    fp = footprint(step, is_place)
                    start = max([free[a], *(end for other, end in chosen if overlap_forbidden(other, fp))])
                    options.append((start, rank, a, step, fp, dur))
        if not options:
            return None
        start, _rank, a, step, fp, dur = min(options, key=lambda o: (o[0], o[1]))
        chosen.append((fp, start + dur))
        free[a] = start + dur
        pos[a] += 1
        state = apply(step, state)
        out.append(step)
    return tuple(out)


HANDOFF_BUDGET_S = 0.02
"""CPU seconds of anytime improvement for a handoff's sub-searches (the assignments' get
:data:`~dataplan_agent.planning.subplans.SUB_BUDGET_S`): handoffs are many and only an extra."""


def handoff_firsts(goal: Goal, share: Share) -> list[tuple[str, tuple[str, ...]]]:
    """(first actor, the literals it achieves) of the handoffs around the assignment ``share``: each actor
    first with its share's literals, one literal fewer, or one of the other's more (the local-search
    move "one goal literal to the other actor"), in goal order; ``2 + 2L`` at most for ``L`` literals."""
    out: dict[tuple[str, tuple[str, ...]], None] = {}
    for a in ACTORS:
        mine = set(share_literals(goal, share[a]))
        variants = [mine] + [mine - {f} for f in goal.facts if f in mine] + [mine | {f} for f in goal.facts
                                                                               if f not in mine]
        for v in variants:
            if v and len(v) < len(goal.facts):
                out[(a, tuple(f for f in goal.facts if f in v))] = None
    return list(out)


def handoffs(sub: SubPlanner, g: Grounding, init: frozenset[int], fluents: frozenset[str], goal: Goal,
             share: Share, seconds_of: Callable[[Sequence[GroundAction]], float], bound: float = float("inf"),
             ) -> list[tuple[str, tuple[GroundAction, ...]]]:
    """Work shared inside a task: one actor alone achieves some of the goal's literals (around the best
    assignment ``share``: :func:`handoff_firsts`), the other, alone, everything else from the state the
    first one leaves (its steps wait only for the first's steps they interfere with).  Two rounds of
    sub-searches (the second needs the first's end states); a first part whose own duration
    (``seconds_of``) is not below ``bound`` (the best makespan so far) cannot give a shorter schedule and
    gets no second search."""
    firsts = handoff_firsts(goal, share)
    found = sub.plan_many([sub.request((a,), fluents, s) for a, s in firsts])
    seconds = []
    for a, s in firsts:
        names = found[sub.request((a,), fluents, s)]
        if not names:
            continue
        steps = tuple(g.action(n) for n in names)
        check = replay(g, init, steps)
        if check.valid and seconds_of(steps) < bound:
            other = ACTORS[1 - ACTORS.index(a)]
            end = frozenset(g.facts[f] for f in check.final_state)
            seconds.append((a, s, other, steps, sub.request((other,), end, goal.facts)))
    done = sub.plan_many([r for *_rest, r in seconds])
    return [(f"handoff {a} does {', '.join(s)}, then {other} the rest", steps + tuple(g.action(n) for n in names))
            for a, s, other, steps, r in seconds if (names := done[r]) is not None]
