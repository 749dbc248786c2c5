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

Two bodies need room: when the robot keeps its distance (``make(..., avoidance=True)``),
:func:`spacing_locks` adds places as resources to the locks (a robot working where the human works
close by), in the same index; the joint plan also keeps the human's *waiting* there apart from the
robot's work (:mod:`dataplan_env.symbolic.presence`, the same pairs: :func:`linked_places`).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Sequence
from itertools import chain
from typing import TYPE_CHECKING, NamedTuple

from dataplan_env.constants import ACTORS
from dataplan_env.symbolic.facts import HANDS
from dataplan_env.symbolic.ground import GroundAction

if TYPE_CHECKING:  # numpy is imported where the index is built: planning schedules never need it
    import numpy as np

    from dataplan_env.household import Household


def lockable_objects(action: GroundAction, is_place: Callable[[str], bool]) -> frozenset[str]:
    """Its arguments except the actor, places, rooms and hand counts: items, containers, tools (locked while
    it runs)."""
    return frozenset(a for a in action.args[1:] if not is_place(a) and a not in HANDS)


def lockable_sets(actions: Sequence[GroundAction], is_place: Callable[[str], bool],
                  names: Iterable[str]) -> list[frozenset[str]]:
    """:func:`lockable_objects` of every action, asking ``is_place`` once per object name (``names``:
    every object of the grounding)."""
    shared = {o for o in names if is_place(o)} | set(HANDS)
    return [frozenset(x for x in a.args[1:] if x not in shared) for a in actions]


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
    per-object tables (the env asks it every cycle, so it must not loop over every pair).

    Each *key* is a fact's writers, a fact's readers or an object's lockers; an action *probes* the
    writers of every fact it reads or writes, the readers of every fact it writes and the lockers of
    every object it locks, and interferes with exactly the union of the users of its probes.  Users
    are kept as packed bit rows per column range (one range per actor), built once per grounding.
    """

    def __init__(self, actions: Sequence[GroundAction], n_facts: int, is_place: Callable[[str], bool],
                 locks: Sequence[frozenset[str]] | None = None):
        import numpy as np

        n = self._n_actions = len(actions)
        locks = [lockable_objects(a, is_place) for a in actions] if locks is None else locks
        objects = sorted({o for held in locks for o in held})
        self.object_id = {o: k for k, o in enumerate(objects)}
        self._n_keys = 2 * n_facts + len(objects)

        def pairs(per_action: Sequence[Sequence[int]], key_base: int) -> tuple[np.ndarray, np.ndarray]:
            sizes = np.fromiter(map(len, per_action), dtype=np.intp, count=n)
            keys = np.fromiter(chain.from_iterable(per_action), dtype=np.intp, count=int(sizes.sum()))
            return keys + key_base, np.repeat(np.arange(n, dtype=np.intp), sizes)

        read_f, read_a = pairs([a.pre_pos + a.pre_neg for a in actions], 0)
        write_f, write_a = pairs([a.add + a.delete for a in actions], 0)
        lock_k, lock_a = pairs([[self.object_id[o] for o in held] for held in locks], 2 * n_facts)
        # users: writers of f (key f), readers of f (key n_facts + f), lockers of o (key 2 n_facts + o)
        self._user_key = np.concatenate((write_f, read_f + n_facts, lock_k))
        self._user_action = np.concatenate((write_a, read_a, lock_a))
        # probes: the writers of what it reads or writes, the readers of what it writes, its objects' lockers
        probe_key = np.concatenate((read_f, write_f, write_f + n_facts, lock_k))
        probe_action = np.concatenate((read_a, write_a, write_a, lock_a))
        order = np.argsort(probe_action, kind="stable")
        self._probe = probe_key[order]
        self._probe_start = np.searchsorted(probe_action[order], np.arange(n + 1))
        self._tables: dict[tuple[int, int], np.ndarray] = {}

    def probes(self, i: int) -> np.ndarray:
        """Key rows action ``i`` probes."""
        return self._probe[self._probe_start[i]: self._probe_start[i + 1]]

    def table(self, lo: int, n: int) -> np.ndarray:
        """Users of every key among actions ``lo .. lo + n - 1``, as packed bit rows (built once)."""
        import numpy as np

        found = self._tables.get((lo, n))
        if found is None:
            inside = (self._user_action >= lo) & (self._user_action < lo + n)
            users = np.zeros((self._n_keys, n), dtype=bool)
            users[self._user_key[inside], self._user_action[inside] - lo] = True
            found = np.packbits(users, axis=1)
            self._tables[(lo, n)] = found
        return found

    def blocked(self, i: int, lo: int, n: int) -> np.ndarray:
        """Bool per action ``lo .. lo + n - 1``: whether it interferes with action ``i``."""
        import numpy as np

        rows = self.table(lo, n)[self.probes(i)]
        return np.unpackbits(np.bitwise_or.reduce(rows, axis=0), count=n).view(bool)

    def interfering(self, i: int) -> np.ndarray:
        """Sorted indices of every action that interferes with action ``i`` (``i`` itself included)."""
        import numpy as np

        return np.flatnonzero(self.blocked(i, 0, self._n_actions))


def linked_places(household: Household, clearance: float) -> dict[str, frozenset[str]]:
    """Per place ``q`` of the human, the places ``p`` whose robot standing point is within ``clearance`` [m]
    of the human's at ``q`` (places the two bodies cannot use at once); places with none are left out.
    Standing points are the household's (the robot's own slots when it has them,
    :mod:`dataplan_env.household.standing`)."""
    from dataplan_env.layout import approach_points

    stand = {a: approach_points(household, household.actors[a].radius, a) for a in ACTORS}
    out = {q: frozenset(p for p, rp in stand["robot"].items() if math.dist(rp, hq) < clearance)
           for q, hq in stand["human"].items()}
    return {q: near for q, near in out.items() if near}


def spacing_locks(household: Household, actions: Sequence[GroundAction], clearance: float) -> list[frozenset[str]]:
    """Places as resources for two bodies: extra lock tokens per action, so that :func:`overlap_forbidden`
    keeps apart (never overlapping in time) a robot working at a place and the human working at one
    whose standing point is within ``clearance`` [m] of the robot's slot there.  The human's move *to*
    such a place holds its tokens too (the human would stand there, next to the working robot, the
    human never yields; household-2's counter line, where a sink point is 0.16 m from the dish rack's
    robot slot).  Walking past is left to the robot's avoidance (:mod:`dataplan_env.sim.avoidance`:
    a working robot pauses and steps off the human's way, a walking robot waits for or walks around a
    working human), which holds it up only while the two are close; a lock on every move would hold the
    walker for the worker's whole action (measured: 1.5-1.7x the makespan of some two-task goals), and
    the robot's own moves hold none (it waits off a working human's place by itself).

    A token names one such pair (``"@robot:p|human:q"``): both actions hold it, so the lock rule forbids
    exactly these overlaps.  Standing points are the household's (the robot's own slots when it has
    them, :mod:`dataplan_env.household.standing`).
    """
    at: dict[str, dict[str, set[str]]] = {a: {} for a in ACTORS}  # worker's tokens per place
    for q, near in linked_places(household, clearance).items():
        for p in near:
            at["robot"].setdefault(p, set()).add(f"@robot:{p}|human:{q}")
            at["human"].setdefault(q, set()).add(f"@robot:{p}|human:{q}")

    def tokens(actor: str, places: Iterable[str]) -> frozenset[str]:
        return frozenset(t for x in places if x in at[actor] for t in at[actor][x])

    return [(tokens("human", action.args[2:3]) if action.actor == "human" else frozenset())
            if action.schema == "move" else tokens(action.actor, action.args[1:]) for action in actions]
