"""Plan-space local search on a two-actor plan's schedule: move steps between the actors and reorder them.

The makespan objective's candidates (:mod:`~dataplan_agent.planning.candidates`) give each actor whole
tasks or goal literals; work sharing at the level of single steps (the fast robot fetches the pot and
fills it, the human boils, the robot drains and serves) is what this module adds, in the spirit of LPG's
action-graph local search (Gerevini & Serina), as the project's own code on top of Fast Downward's plans:

* A plan becomes one **queue per actor** of its non-move steps ("what to do", without the walking and
  with the hand counts left open: :func:`_key`).
* :func:`realize` turns two queues back into a sequential plan: the actors' next steps are interleaved
  by earliest start (the env's interference rule, as :func:`~dataplan_agent.planning.schedule.schedule`
  orders them), each preceded by the direct ``move`` to where it must be done and grounded with the
  hand counts of the moment; ``None`` when neither actor can go on or the goal is not reached.
* :func:`improve` is first-improvement hill climbing over two moves, each on a *run* of one actor's
  queue (one or two steps, or up to :data:`MAX_RUN` steps that leave its hands as they found them, e.g.
  pick the pot, fill it, put it on the stove): **hand over** the run to the other actor (its own
  variant of each step, at any position of its queue) and **reorder** the run within its actor's
  queue.  A move is kept when the realized plan's makespan is shorter (equal and cheaper: kept too).
  Runs of the actor whose last step ends last are tried first.  The search stops at a local optimum or
  when its CPU-time budget is spent.

Every returned plan is re-validated by the caller (replay on the env's semantics, the same schedule).
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass

from dataplan_env.constants import ACTORS
from dataplan_env.symbolic.durations import Durations
from dataplan_env.symbolic.facts import HANDS
from dataplan_env.symbolic.ground import GroundAction, Grounding
from dataplan_env.symbolic.interference import Footprint, footprint, overlap_forbidden
from dataplan_env.symbolic.replay import applicable, apply

__all__ = ["IMPROVE_BUDGET_S", "MAX_RUN", "Improved", "improve", "realize"]

IMPROVE_BUDGET_S = 0.15
"""CPU seconds of local search per improved plan (the main process's own time, not Fast Downward's)."""
MAX_RUN = 8
"""Longest run of steps moved at once (longer than two only when it leaves the actor's hands as found)."""

Key = tuple[str, ...]
"""A step without its actor's hand counts: (schema, actor, other arguments with each count as ``*``)."""
Queues = dict[str, tuple[Key, ...]]


def _key(action: GroundAction) -> Key:
    return (action.schema, *("*" if x in HANDS else x for x in action.args))


def _other(actor: str) -> str:
    return ACTORS[1 - ACTORS.index(actor)]


def _free_hands(g: Grounding, facts: Sequence[int]) -> int:
    """The free-hand count a set of ``(hands-free actor hN)`` facts names (0 if none)."""
    return sum(int(atom[2][1:]) for f in facts if (atom := g.atoms[f])[0] == "hands-free" and atom[2] in HANDS)


class _Index:
    """The grounding's actions by key, its moves, each action's place, footprint and duration (built once)."""

    def __init__(self, g: Grounding, durations: Durations) -> None:
        self.variants: dict[Key, list[GroundAction]] = {}
        self.moves: dict[tuple[str, str, str], GroundAction] = {}
        self.place: dict[Key, str | None] = {}
        self.hands: dict[Key, int] = {}  # change of the actor's free hands
        for a in g.actions:
            if a.schema == "move":
                self.moves[a.args] = a
                continue
            k = _key(a)
            if k not in self.variants:
                self.variants[k] = []
                at = [g.atoms[f] for f in a.pre_pos if g.atoms[f][:2] == ("at", a.actor)]
                self.place[k] = at[0][2] if at else None
                self.hands[k] = _free_hands(g, a.add) - _free_hands(g, a.delete)
            self.variants[k].append(a)
        self.g, self.durations = g, durations
        self._fp: dict[str, Footprint] = {}
        self._sec: dict[str, float] = {}
        self.locations = {(atom[1], f) for f, atom in enumerate(g.atoms) if atom[0] == "at" and atom[1] in ACTORS}

    def footprint(self, a: GroundAction) -> Footprint:
        fp = self._fp.get(a.name)
        if fp is None:
            fp = self._fp[a.name] = footprint(a, self.g.is_place)
        return fp

    def seconds(self, a: GroundAction) -> float:
        s = self._sec.get(a.name)
        if s is None:
            s = self._sec[a.name] = self.durations.seconds[self.durations.index(a)]
        return s

    def swapped(self, k: Key) -> Key | None:
        """The other actor's version of a step, or ``None`` if it has no such action."""
        other = (k[0], _other(k[1]), *k[2:])
        return other if other in self.variants else None


_INDEXES: dict[tuple[int, int], _Index] = {}


def _index(g: Grounding, durations: Durations) -> _Index:
    key = (id(g), id(durations))
    found = _INDEXES.get(key)
    if found is None or found.g is not g or found.durations is not durations:
        found = _INDEXES[key] = _Index(g, durations)
    return found


def queues_of(steps: Sequence[GroundAction]) -> Queues:
    return {a: tuple(_key(s) for s in steps if s.actor == a and s.schema != "move") for a in ACTORS}


@dataclass(frozen=True)
class Improved:
    steps: tuple[GroundAction, ...]
    makespan: float
    cost: float
    moves: int  # accepted local-search moves
    evaluated: int  # plans realized


def realize(ix: _Index, queues: Queues, init: frozenset[int], goal: Sequence[int], cutoff: float = float("inf")
            ) -> tuple[tuple[GroundAction, ...], float, float] | None:
    """(steps, makespan, cost) of the queues interleaved by earliest start with direct moves inserted,
    or ``None`` if stuck, the goal is unmet or a step would end after ``cutoff``."""
    state = init
    loc = {a: ix.g.atoms[f][2] for a, f in ix.locations if f in init}
    pos = dict.fromkeys(ACTORS, 0)
    free = dict.fromkeys(ACTORS, 0.0)
    done: dict[str, list[tuple[Footprint, float]]] = {a: [] for a in ACTORS}  # each actor's chosen steps
    out: list[GroundAction] = []
    cost = 0.0
    total = sum(len(q) for q in queues.values())
    placed = 0
    while placed < total:
        best = None
        for rank, a in enumerate(ACTORS):
            if pos[a] >= len(queues[a]):
                continue
            k = queues[a][pos[a]]
            need, t, st, walk = ix.place.get(k), free[a], state, None
            if k not in ix.variants:
                return None
            if need is not None and need != loc.get(a):
                walk = ix.moves.get((a, loc.get(a, ""), need))
                if walk is None:
                    return None
                st = apply(walk, state)
                t += ix.seconds(walk)
            step = next((v for v in ix.variants[k] if applicable(v, st)), None)
            if step is None:
                continue
            fp = ix.footprint(step)
            start = max([t, *(end for other, end in done[_other(a)] if end > t and overlap_forbidden(other, fp))])
            if best is None or (start, rank) < best[0]:
                best = ((start, rank), a, walk, step, fp)
        if best is None:
            return None
        (start, _rank), a, walk, step, fp = best
        if walk is not None:
            w0 = free[a]
            done[a].append((ix.footprint(walk), w0 + ix.seconds(walk)))
            out.append(walk)
            cost += ix.seconds(walk)
            state = apply(walk, state)
            loc[a] = walk.args[2]
        end = start + ix.seconds(step)
        if end > cutoff:
            return None
        done[a].append((fp, end))
        free[a] = end
        out.append(step)
        cost += ix.seconds(step)
        state = apply(step, state)
        pos[a] += 1
        placed += 1
    if not all(f in state for f in goal):
        return None
    return tuple(out), max(free.values()), cost


def _runs(ix: _Index, queue: tuple[Key, ...]) -> list[tuple[int, int]]:
    """(start, length) of the runs that may move together (module docstring)."""
    out = []
    for i in range(len(queue)):
        hands = 0
        for n in range(1, min(MAX_RUN, len(queue) - i) + 1):
            hands += ix.hands[queue[i + n - 1]]
            if n <= 2 or hands == 0:
                out.append((i, n))
    return out


def _neighbours(ix: _Index, q: Queues, first: str):  # type: ignore[no-untyped-def]
    """Every hand-over and reorder of a run, those of actor ``first`` first (a generator of queues)."""
    for a in (first, _other(first)):
        b = _other(a)
        mine = q[a]
        for i, n in _runs(ix, mine):
            run, rest = mine[i:i + n], mine[:i] + mine[i + n:]
            given = [ix.swapped(k) for k in run]
            if all(k is not None for k in given):
                theirs = q[b]
                for j in range(len(theirs) + 1):
                    yield {a: rest, b: theirs[:j] + tuple(given) + theirs[j:]}  # type: ignore[arg-type]
            for j in range(len(rest) + 1):
                if j != i:
                    yield {a: rest[:j] + run + rest[j:], b: q[b]}


def improve(g: Grounding, durations: Durations, init: frozenset[int], goal: Sequence[int],
            steps: Sequence[GroundAction], budget_s: float = IMPROVE_BUDGET_S) -> Improved | None:
    """The local search from ``steps`` (a valid plan); ``None`` if it found nothing shorter."""
    deadline = time.process_time() + budget_s
    ix = _index(g, durations)
    q = queues_of(steps)
    found = realize(ix, q, init, goal)
    if found is None:
        return None
    current, span, cost = found
    start_span = span
    moves = evaluated = 0
    improved = True
    while improved and time.process_time() < deadline:
        improved = False
        last = max(ACTORS, key=lambda a: _last_end(ix, current, a))
        for cand in _neighbours(ix, q, last):
            if time.process_time() >= deadline:
                break
            evaluated += 1
            got = realize(ix, cand, init, goal, cutoff=span + 1e-6)
            if got is None:
                continue
            if got[1] < span - 0.05 or (got[1] <= span + 1e-6 and got[2] < cost - 0.05):
                q, (current, span, cost) = cand, got
                moves += 1
                improved = True
                break
    if span >= start_span - 0.05:
        return None
    return Improved(current, span, cost, moves, evaluated)


def _last_end(ix: _Index, steps: Sequence[GroundAction], actor: str) -> float:
    """How long ``actor``'s steps take back to back (a cheap proxy for who ends last)."""
    return sum(ix.seconds(s) for s in steps if s.actor == actor)
