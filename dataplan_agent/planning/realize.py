"""Step queues of a two-actor plan and their realization as a sequential plan (for the local search).

* A plan becomes one **queue per actor** of its non-move steps ("what to do", without the walking and
  with the hand counts left open: :func:`step_key`).
* :func:`realize` turns two queues back into a sequential plan: the actors' next steps are interleaved
  by earliest start (the env's interference rule, as :func:`~dataplan_agent.planning.schedule.schedule`
  orders them), each preceded by the direct ``move`` to where it must be done and grounded with the
  hand counts of the moment; ``None`` when neither actor can go on or the goal is not reached.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import NamedTuple

from dataplan_env.constants import ACTORS
from dataplan_env.symbolic.durations import Durations
from dataplan_env.symbolic.facts import HANDS
from dataplan_env.symbolic.ground import GroundAction, Grounding
from dataplan_env.symbolic.interference import Footprint, footprint, overlap_forbidden

__all__ = ["Key", "Queues", "StepIndex", "index_of", "other_actor", "queues_of", "realize", "step_key"]

Key = tuple[str, ...]
"""A step without its actor's hand counts: (schema, actor, other arguments with each count as ``*``)."""
Queues = dict[str, tuple[Key, ...]]


def step_key(action: GroundAction) -> Key:
    return (action.schema, *("*" if x in HANDS else x for x in action.args))


def other_actor(actor: str) -> str:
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


class StepIndex:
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
                self._actions.setdefault(step_key(a), []).append(a)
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
        other = (k[0], other_actor(k[1]), *k[2:])
        return other if other in self._actions else None


_INDEXES: dict[tuple[int, int], StepIndex] = {}


def index_of(g: Grounding, durations: Durations) -> StepIndex:
    """The index of ``g`` and its durations (built once per process)."""
    key = (id(g), id(durations))
    found = _INDEXES.get(key)
    if found is None:  # the index holds g and durations, so their ids stay theirs
        found = _INDEXES[key] = StepIndex(g, durations)
    return found


def queues_of(steps: Sequence[GroundAction]) -> Queues:
    return {a: tuple(step_key(s) for s in steps if s.actor == a and s.schema != "move") for a in ACTORS}


def realize(ix: StepIndex, queues: Queues, init: frozenset[int], goal: Sequence[int], cutoff: float = float("inf")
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
            start = max([t, *(end for other, end in done[other_actor(a)] if end > t and overlap_forbidden(other, fp))])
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

