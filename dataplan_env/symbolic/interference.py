"""When two actions may not overlap in time: the one rule the planner's schedules and the env share.

Effects apply when an action ends and the objects it touches stay locked while it runs, so two
actions of different actors may run at the same time only if neither changes a fact the other needs
or changes, and they touch no common lockable object.  :func:`interferes` is that rule;
:func:`dataplan_agent.planning.schedule.partial_order` orders interfering plan steps by it, the env's
``conflict`` check uses it as is, and the env's action masks use :class:`InterferenceIndex`, the same
rule precomputed per fact and object (``tests/test_interference.py`` checks they agree).

Contents move with their container: an item ``(in i c)`` has no place of its own, so an action that
picks up, fills or carries ``c`` and one that takes ``i`` out (which needs ``(on c p)``) read or write a
common fact and never overlap.  The hand counts (``h0 h1 h2``) are arguments but not objects anyone
locks: each actor has its own ``(hands-free a n)`` facts.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING, NamedTuple

from dataplan_env.symbolic.facts import HANDS
from dataplan_env.symbolic.ground import GroundAction

if TYPE_CHECKING:  # numpy is imported where the index is built: planning schedules never need it
    import numpy as np


def lockable_objects(action: GroundAction, is_place: Callable[[str], bool]) -> frozenset[str]:
    """Its arguments except the actor, places, rooms and hand counts: items, containers, tools (locked while
    it runs)."""
    return frozenset(a for a in action.args[1:] if not is_place(a) and a not in HANDS)


def reads(action: GroundAction) -> frozenset[int]:
    """Fact ids the action's preconditions mention (positive or negative)."""
    return frozenset(action.pre_pos) | frozenset(action.pre_neg)


def writes(action: GroundAction) -> frozenset[int]:
    """Fact ids the action's effects change."""
    return frozenset(action.add) | frozenset(action.delete)


class Footprint(NamedTuple):
    """What an action reads, writes and locks (fact ids, fact ids, object names)."""

    reads: frozenset[int]
    writes: frozenset[int]
    locks: frozenset[str]


def footprint(action: GroundAction, is_place: Callable[[str], bool]) -> Footprint:
    return Footprint(reads(action), writes(action), lockable_objects(action, is_place))


def overlap_forbidden(a: Footprint, b: Footprint) -> bool:
    """The rule itself: one changes what the other needs or changes, or both lock a common object."""
    return bool(a.writes & (b.reads | b.writes) or b.writes & a.reads or a.locks & b.locks)


def interferes(a: GroundAction, b: GroundAction, is_place: Callable[[str], bool]) -> bool:
    """Whether ``a`` and ``b`` (of different actors) may not run at the same time."""
    return overlap_forbidden(footprint(a, is_place), footprint(b, is_place))


class InterferenceIndex:
    """:func:`interferes` for one action against all ``actions`` at once, through per-fact and
    per-object tables (the env asks it every cycle, so it must not loop over every pair)."""

    def __init__(self, actions: Sequence[GroundAction], n_facts: int, is_place: Callable[[str], bool]):
        self._actions = actions
        self._is_place = is_place
        self._readers = _buckets(((f, n) for n, a in enumerate(actions) for f in reads(a)), n_facts)
        self._writers = _buckets(((f, n) for n, a in enumerate(actions) for f in writes(a)), n_facts)
        objects = sorted({o for a in actions for o in lockable_objects(a, is_place)})
        self.object_id = {o: k for k, o in enumerate(objects)}
        self._lockers = _buckets(((self.object_id[o], n) for n, a in enumerate(actions)
                                  for o in lockable_objects(a, is_place)), len(objects))

    def interfering(self, i: int) -> np.ndarray:
        """Sorted indices of every action that interferes with action ``i`` (``i`` itself included)."""
        import numpy as np

        a = self._actions[i]
        parts = [self._writers[f] for f in reads(a) | writes(a)]
        parts += [self._readers[f] for f in writes(a)]
        parts += [self._lockers[self.object_id[o]] for o in lockable_objects(a, self._is_place)]
        hit = np.zeros(len(self._actions), dtype=bool)
        for part in parts:
            hit[part] = True
        return np.flatnonzero(hit)


def _buckets(pairs: object, n: int) -> tuple[np.ndarray, ...]:
    import numpy as np

    lists: list[list[int]] = [[] for _ in range(n)]
    for key, value in pairs:  # type: ignore[attr-defined]
        lists[key].append(value)
    return tuple(np.asarray(sorted(set(v)), dtype=np.intp) for v in lists)
