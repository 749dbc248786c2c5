"""Plan-space local search on a two-actor plan's schedule: move steps between the actors and reorder them.

The makespan objective's candidates (:mod:`~dataplan_agent.planning.candidates`) give each actor whole
tasks or goal literals; work sharing at the level of single steps (the fast robot fetches the pot and
fills it, the human boils, the robot drains and serves) is what this module adds, in the spirit of LPG's
action-graph local search (Gerevini & Serina), as the project's own code on top of Fast Downward's plans.
A plan becomes one queue of steps per actor and is realized again as a sequential plan
(:mod:`~dataplan_agent.planning.realize`); the moves (hand over, reorder, put down: runs of steps and
items' chains) are :mod:`~dataplan_agent.planning.moves`.

:func:`improve` is iterated local search (Lourenço, Martin & Stützle): first-improvement hill climbing
keeps a move when the realized plan's makespan is shorter (equal and cheaper: kept too; moves of the
actor whose last step ends last first) and stops at a local optimum; then a seeded random **kick**
(:data:`KICK_MOVES` realizable moves that may lengthen the plan up to :data:`KICK_SLACK`) from the best
plan so far and climbing again, until :data:`ILS_ROUNDS` kicks in a row found nothing better or the
CPU-time budget is spent.  The same seed gives the same plan when the budget is not what stops it.

Every returned plan is re-validated by the caller (replay on the env's semantics, the same schedule).
"""

from __future__ import annotations

import random
import time
from collections.abc import Sequence
from dataclasses import dataclass
from typing import NamedTuple

from dataplan_agent.planning.moves import held_items, neighbours
from dataplan_agent.planning.realize import Queues, StepIndex, index_of, queues_of, realize
from dataplan_env.constants import ACTORS
from dataplan_env.symbolic.durations import Durations
from dataplan_env.symbolic.ground import GroundAction, Grounding

__all__ = ["IMPROVE_BUDGET_S", "Improved", "improve"]

IMPROVE_BUDGET_S = 0.05
"""CPU seconds of local search per plan call (the main process's own time, not Fast Downward's); the
iterated search uses all of it where the hill climbing alone stopped early (median 0.03 s), so the
product's 2-task call stays near 0.8-0.9 s wall (0.15 s: 1.0-1.2 s at load 2); H3 gives it 0.5 s."""
ILS_ROUNDS = 8
"""Iterated local search: stop after this many kicks in a row that led to nothing better."""
KICK_MOVES = 2
"""Random hand-overs or reorders per kick."""
KICK_SLACK = 1.3
"""A kick may lengthen the makespan up to this factor (a worse plan is the way out of a local optimum)."""
KICK_TRIES = 30
"""Random neighbours drawn per kick move before giving up (most unrealizable ones fail fast)."""
CLOCK_EVERY = 16
"""The CPU clock is read once per this many realized plans (a read costs about as much as a realize)."""


@dataclass(frozen=True)
class Improved:
    steps: tuple[GroundAction, ...]
    makespan: float
    cost: float
    moves: int  # accepted local-search moves
    evaluated: int  # plans realized


class _Point(NamedTuple):
    """A point of the search: the queues and their realized plan."""

    q: Queues
    steps: tuple[GroundAction, ...]
    span: float
    cost: float
    end: frozenset[int]


def _better(a: _Point, b: _Point) -> bool:
    return a.span < b.span - 0.05 or (a.span <= b.span + 1e-6 and a.cost < b.cost - 0.05)


def _climb(ix: StepIndex, p: _Point, init: frozenset[int], goal: Sequence[int], deadline: float
           ) -> tuple[_Point, int, int]:
    """First-improvement hill climbing from ``p`` to a local optimum (or the deadline): (it, moves, evaluated)."""
    moves = evaluated = 0
    improved = True
    while improved and time.process_time() < deadline:
        improved = False
        last = max(ACTORS, key=lambda a: _last_end(ix, p.steps, a))
        for put_down, cand in neighbours(ix, p.q, last, held_items(ix, p.end)):
            if evaluated % CLOCK_EVERY == 0 and time.process_time() >= deadline:
                break
            evaluated += 1
            got = realize(ix, cand, init, goal, cutoff=p.span + 1e-6)
            if got is None:
                continue
            new = _Point(cand, *got)
            if _better(new, p) or (put_down and new.span <= p.span + 1e-6):
                p = new
                moves += 1
                improved = True
                break
    return p, moves, evaluated


def _kick(ix: StepIndex, p: _Point, init: frozenset[int], goal: Sequence[int], rng: random.Random,
          deadline: float) -> tuple[_Point | None, int]:
    """``p`` after :data:`KICK_MOVES` random hand-overs or reorders, each realizable and at most
    :data:`KICK_SLACK` times the start's makespan long (a perturbation of iterated local search);
    (``None`` if none was found within :data:`KICK_TRIES` draws, plans realized)."""
    evaluated = 0
    cutoff = KICK_SLACK * p.span
    for _ in range(KICK_MOVES):
        options = [cand for put_down, cand in neighbours(ix, p.q, ACTORS[0], held_items(ix, p.end)) if not put_down]
        for _try in range(KICK_TRIES):
            if not options or time.process_time() >= deadline:
                return None, evaluated
            cand = options.pop(rng.randrange(len(options)))
            evaluated += 1
            got = realize(ix, cand, init, goal, cutoff=cutoff)
            if got is not None:
                p = _Point(cand, *got)
                break
        else:
            return None, evaluated
    return p, evaluated


def improve(g: Grounding, durations: Durations, init: frozenset[int], goal: Sequence[int],
            steps: Sequence[GroundAction], budget_s: float = IMPROVE_BUDGET_S, bound: float = float("inf"),
            deadline: float | None = None, seed: int = 0, rounds: int = ILS_ROUNDS) -> Improved | None:
    """Iterated local search from ``steps`` (a valid plan) until ``deadline`` (``time.process_time``;
    default ``budget_s`` from now) or ``rounds`` perturbations in a row that found nothing better: hill
    climbing to a local optimum (:func:`_climb`), then from the best plan so far a seeded random kick
    (:func:`_kick`) and climbing again.  ``None`` if nothing is shorter than ``bound`` (default: the start).
    The same ``seed`` gives the same result when the deadline is not reached."""
    deadline = time.process_time() + budget_s if deadline is None else deadline
    ix = index_of(g, durations)
    q = queues_of(steps)
    found = realize(ix, q, init, goal)
    if found is None:
        return None
    bound = min(bound, found[1])
    best, moves, evaluated = _climb(ix, _Point(q, *found), init, goal, deadline)
    rng = random.Random(seed)
    idle = 0
    while idle < rounds and time.process_time() < deadline:
        kicked, n = _kick(ix, best, init, goal, rng, deadline)
        evaluated += n
        if kicked is None:
            break
        got, m, n = _climb(ix, kicked, init, goal, deadline)
        evaluated += n
        if _better(got, best):
            best, moves, idle = got, moves + m + KICK_MOVES, 0
        else:
            idle += 1
    if best.span >= bound - 0.05:
        return None
    return Improved(best.steps, best.span, best.cost, moves, evaluated)


def _last_end(ix: StepIndex, steps: Sequence[GroundAction], actor: str) -> float:
    """How long ``actor``'s steps take back to back (a cheap proxy for who ends last)."""
    seconds, index = ix.durations.seconds, ix.durations.index
    return sum(seconds[index(s)] for s in steps if s.actor == actor)
