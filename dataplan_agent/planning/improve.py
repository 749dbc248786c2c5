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
* :func:`improve` is iterated local search (Lourenço, Martin & Stützle) over two moves, each on a *run*
  of one actor's queue (one or two steps, or up to :data:`MAX_RUN` steps that leave its hands as they
  found them, e.g. pick the pot, fill it, put it on the stove; or a run that uses an item the actor holds
  at the end, closed by putting it down where the run ends: fetch the cloth, moisten it, wipe, put it
  down): **hand over** the run to the other actor (its own variant of each step, at any position of its
  queue) and **reorder** the run within its actor's queue (and **put down** an item held to the end, so
  that its hands are free for a hand-over).  First-improvement hill climbing keeps a
  move when the realized plan's makespan is shorter (equal and cheaper: kept too; runs of the actor
  whose last step ends last first) and stops at a local optimum; then a seeded random **kick** (two
  realizable moves that may lengthen the plan up to :data:`KICK_SLACK`) from the best plan so far and
  climbing again, until :data:`ILS_ROUNDS` kicks in a row found nothing better or the CPU-time budget
  is spent.  The same seed gives the same plan when the budget is not what stops it.

Every returned plan is re-validated by the caller (replay on the env's semantics, the same schedule).
"""

from __future__ import annotations

import random
import time
from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from typing import NamedTuple

from dataplan_env.constants import ACTORS
from dataplan_env.symbolic.durations import Durations
from dataplan_env.symbolic.facts import HANDS
from dataplan_env.symbolic.ground import GroundAction, Grounding
from dataplan_env.symbolic.interference import Footprint, footprint, overlap_forbidden

__all__ = ["IMPROVE_BUDGET_S", "MAX_RUN", "Improved", "improve", "index_of", "queues_of", "realize"]

IMPROVE_BUDGET_S = 0.05
"""CPU seconds of local search per plan call (the main process's own time, not Fast Downward's); the
iterated search uses all of it where the hill climbing alone stopped early (median 0.03 s), so the
product's 2-task call stays near 0.8-0.9 s wall (0.15 s: 1.0-1.2 s at load 2); H3 gives it 0.5 s."""
MAX_RUN = 8
"""Longest run of steps moved at once (longer than two only when it leaves the actor's hands as found)."""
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


class _Variant(NamedTuple):
    """One ground action with what :func:`realize` checks and applies, as sets (built once per action)."""

    action: GroundAction
    needs: frozenset[int]  # positive preconditions except the actor's own place
    forbids: frozenset[int]
    add: frozenset[int]
    delete: frozenset[int]
    seconds: float
    footprint: Footprint


class _Index:
    """The grounding's actions by key, its moves, each key's place and hand change (built once, lazily)."""

    def __init__(self, g: Grounding, durations: Durations) -> None:
        self.g, self.durations = g, durations
        self._actions: dict[Key, list[GroundAction]] = {}
        self.moves: dict[tuple[str, str, str], _Variant] = {}
        self._moves: dict[tuple[str, ...], GroundAction] = {}
        for a in g.actions:
            if a.schema == "move":
                self._moves[a.args] = a
            else:
                self._actions.setdefault(_key(a), []).append(a)
        self._variants: dict[Key, tuple[str | None, int, tuple[_Variant, ...]]] = {}
        atoms = g.atoms
        self.locations = {(atom[1], f) for f, atom in enumerate(atoms) if atom[0] == "at" and atom[1] in ACTORS}

    def _variant(self, a: GroundAction, skip: frozenset[int] = frozenset()) -> _Variant:
        return _Variant(a, frozenset(a.pre_pos) - skip, frozenset(a.pre_neg), frozenset(a.add), frozenset(a.delete),
                        self.durations.seconds[self.durations.index(a)], footprint(a, self.g.is_place))

    def of(self, k: Key) -> tuple[str | None, int, tuple[_Variant, ...]] | None:
        """(the place the actor must be at, the change of its free hands, the ground variants) of a key."""
        found = self._variants.get(k)
        if found is None:
            actions = self._actions.get(k)
            if actions is None:
                return None
            g, a = self.g, actions[0]
            at = [f for f in a.pre_pos if g.atoms[f][:2] == ("at", a.actor)]
            place = g.atoms[at[0]][2] if at else None
            hands = _free_hands(g, a.add) - _free_hands(g, a.delete)
            found = self._variants[k] = (place, hands, tuple(self._variant(v, frozenset(at)) for v in actions))
        return found

    def move(self, actor: str, origin: str, target: str) -> _Variant | None:
        key = (actor, origin, target)
        found = self.moves.get(key)
        if found is None:
            action = self._moves.get(key)
            if action is None:
                return None
            found = self.moves[key] = self._variant(action)
        return found

    def hands(self, k: Key) -> int:
        found = self.of(k)
        return found[1] if found is not None else 0

    def swapped(self, k: Key) -> Key | None:
        """The other actor's version of a step, or ``None`` if it has no such action."""
        other = (k[0], _other(k[1]), *k[2:])
        return other if other in self._actions else None


_INDEXES: dict[tuple[int, int], _Index] = {}


def index_of(g: Grounding, durations: Durations) -> _Index:
    """The index of ``g`` and its durations (built once per process)."""
    key = (id(g), id(durations))
    found = _INDEXES.get(key)
    if found is None:  # the index holds g and durations, so their ids stay theirs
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
            ) -> tuple[tuple[GroundAction, ...], float, float, frozenset[int]] | None:
    """(steps, makespan, cost, end state) of the queues interleaved by earliest start with direct moves inserted,
    or ``None`` if stuck, the goal is unmet or a step would end after ``cutoff``."""
    state = set(init)
    loc = {a: ix.g.atoms[f][2] for a, f in ix.locations if f in init}
    pos = dict.fromkeys(ACTORS, 0)
    free = dict.fromkeys(ACTORS, 0.0)
    done: dict[str, list[tuple[Footprint, float]]] = {a: [] for a in ACTORS}  # each actor's chosen steps
    out: list[GroundAction] = []
    cost = 0.0
    total = sum(len(q) for q in queues.values())
    for _ in range(total):
        best = None
        for rank, a in enumerate(ACTORS):
            if pos[a] >= len(queues[a]):
                continue
            entry = ix.of(queues[a][pos[a]])
            if entry is None:
                return None
            need, _hands, variants = entry
            t, walk = free[a], None
            if need is not None and need != loc.get(a):
                walk = ix.move(a, loc[a], need) if a in loc else None
                if walk is None:
                    return None
                t += walk.seconds
            step = next((v for v in variants if v.needs <= state and not v.forbids & state), None)
            if step is None:
                continue
            fp = step.footprint
            start = max([t, *(end for other, end in done[_other(a)] if end > t and overlap_forbidden(other, fp))])
            if best is None or (start, rank) < best[0]:
                best = ((start, rank), a, walk, step)
        if best is None:
            return None
        (start, _rank), a, walk, step = best
        end = start + step.seconds
        if end > cutoff:
            return None
        for v, v_end in ((walk, free[a] + walk.seconds if walk else 0.0), (step, end)):
            if v is not None:
                done[a].append((v.footprint, v_end))
                out.append(v.action)
                cost += v.seconds
                state -= v.delete
                state |= v.add
        if walk is not None:
            loc[a] = walk.action.args[2]
        free[a] = end
        pos[a] += 1
    if not all(f in state for f in goal):
        return None
    return tuple(out), max(free.values()), cost, frozenset(state)


def _runs(ix: _Index, queue: tuple[Key, ...]) -> list[tuple[int, int]]:
    """(start, length) of the runs that may move together (module docstring)."""
    out = []
    for i in range(len(queue)):
        hands = 0
        for n in range(1, min(MAX_RUN, len(queue) - i) + 1):
            hands += ix.hands(queue[i + n - 1])
            if n <= 2 or hands == 0:
                out.append((i, n))
    return out


def _closed_runs(ix: _Index, queue: tuple[Key, ...], actor: str, held: Sequence[str]
                 ) -> Iterator[tuple[int, int, tuple[Key, ...]]]:
    """The runs that use an item the actor holds at the end, and no step outside them does, with a
    ``place`` of it where the run ends: (start, length, the run so closed), e.g. fetch the cloth, moisten
    it, wipe, put it down (then the run leaves the hands as found and may go first or to the other actor)."""
    if not held:
        return
    for i in range(len(queue)):
        for n in range(3, min(MAX_RUN, len(queue) - i) + 1):
            run, rest = queue[i:i + n], queue[:i] + queue[i + n:]
            items = [x for x in held if any(x in k[2:] for k in run) and not any(x in k[2:] for k in rest)]
            where = ix.of(run[-1])
            if not items or where is None or not where[0]:
                continue
            places = [("place", actor, x, where[0], "*", "*") for x in items]
            if all(ix.of(k) is not None for k in places):
                yield i, n, run + tuple(places)


def _put_downs(ix: _Index, queue: tuple[Key, ...], actor: str, held: Sequence[str]) -> Iterator[tuple[Key, ...]]:
    """``queue`` with a ``place`` of an item the actor still holds at the end, after any step from its
    last use on, where that step is done (no extra walk): its hands are then free for other work."""
    for item in held:
        last = max((i for i, k in enumerate(queue) if item in k[2:]), default=-1)
        for i in range(max(last, 0), len(queue)):
            where = ix.of(queue[i])
            key = ("place", actor, item, where[0], "*", "*") if where is not None and where[0] else None
            if key is not None and ix.of(key) is not None:
                yield queue[:i + 1] + (key,) + queue[i + 1:]


def _neighbours(ix: _Index, q: Queues, first: str, held: dict[str, list[str]]) -> Iterator[tuple[bool, Queues]]:
    """Every hand-over and reorder of a run, those of actor ``first`` first, then the put-downs (each with
    whether it is a put-down: one is kept when it does not lengthen the schedule, so that a later
    hand-over can use the freed hands)."""
    for a in (first, _other(first)):
        b = _other(a)
        mine = q[a]
        closed = list(_closed_runs(ix, mine, a, held[a]))
        for i, n, run in [(i, n, mine[i:i + n]) for i, n in _runs(ix, mine)] + closed:
            rest = mine[:i] + mine[i + n:]
            given = [ix.swapped(k) for k in run]
            if all(k is not None for k in given):
                theirs = q[b]
                for j in range(len(theirs) + 1):
                    yield False, {a: rest, b: theirs[:j] + tuple(k for k in given if k is not None) + theirs[j:]}
            for j in range(len(rest) + 1):
                if j != i or len(run) > n:
                    yield False, {a: rest[:j] + run + rest[j:], b: q[b]}
    for a in ACTORS:
        for queue in _put_downs(ix, q[a], a, held[a]):
            yield True, {a: queue, _other(a): q[_other(a)]}


class _Point(NamedTuple):
    """A point of the search: the queues and their realized plan."""

    q: Queues
    steps: tuple[GroundAction, ...]
    span: float
    cost: float
    end: frozenset[int]


def _better(a: _Point, b: _Point) -> bool:
    return a.span < b.span - 0.05 or (a.span <= b.span + 1e-6 and a.cost < b.cost - 0.05)


def _held(ix: _Index, end: frozenset[int]) -> dict[str, list[str]]:
    atoms = ix.g.atoms
    return {a: sorted(atoms[f][2] for f in end if atoms[f][:2] == ("holding", a)) for a in ACTORS}


def _climb(ix: _Index, p: _Point, init: frozenset[int], goal: Sequence[int], deadline: float
           ) -> tuple[_Point, int, int]:
    """First-improvement hill climbing from ``p`` to a local optimum (or the deadline): (it, moves, evaluated)."""
    moves = evaluated = 0
    improved = True
    while improved and time.process_time() < deadline:
        improved = False
        last = max(ACTORS, key=lambda a: _last_end(ix, p.steps, a))
        for put_down, cand in _neighbours(ix, p.q, last, _held(ix, p.end)):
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


def _kick(ix: _Index, p: _Point, init: frozenset[int], goal: Sequence[int], rng: random.Random,
          deadline: float) -> tuple[_Point | None, int]:
    """``p`` after :data:`KICK_MOVES` random hand-overs or reorders, each realizable and at most
    :data:`KICK_SLACK` times the start's makespan long (a perturbation of iterated local search);
    (``None`` if none was found within :data:`KICK_TRIES` draws, plans realized)."""
    evaluated = 0
    cutoff = KICK_SLACK * p.span
    for _ in range(KICK_MOVES):
        options = [cand for put_down, cand in _neighbours(ix, p.q, ACTORS[0], _held(ix, p.end)) if not put_down]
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


def _last_end(ix: _Index, steps: Sequence[GroundAction], actor: str) -> float:
    """How long ``actor``'s steps take back to back (a cheap proxy for who ends last)."""
    seconds, index = ix.durations.seconds, ix.durations.index
    return sum(seconds[index(s)] for s in steps if s.actor == actor)
