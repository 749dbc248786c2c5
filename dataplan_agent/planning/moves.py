"""The local search's neighbourhood: the moves of :mod:`~dataplan_agent.planning.improve` on step queues.

Each move works on a *run* of one actor's queue (:mod:`~dataplan_agent.planning.realize`): one or two
steps, or up to :data:`MAX_RUN` steps that leave its hands as they found them (pick the pot, fill it, put
it on the stove), or a **closed run** that uses an item the actor holds at the end, closed by putting it
down where the run ends (fetch the cloth, moisten it, wipe, put it down); or on an item's **chain**: the
steps of one actor from taking hold of an item to letting go of it, with other steps in between (pick
the pot, [peel the potato], fill the pot, put it down), so that the fetching and carrying of one item goes
to the other actor while the steps in between stay.  The moves: **hand over** the run or chain to the
other actor (its own variant of each step, at any position of its queue), **reorder** it within its
actor's queue, and **put down** an item held to the end, so that its hands are free for a hand-over.
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence

from dataplan_agent.planning.realize import Key, Queues, StepIndex, other_actor
from dataplan_env.constants import ACTORS

__all__ = ["CHAINS", "MAX_RUN", "chains", "closed_runs", "held_items", "neighbours"]

MAX_RUN = 8
"""Longest run of steps moved at once (longer than two only when it leaves the actor's hands as found)."""
CHAINS = True
"""Whether items' chains are moves too (off: the runs and closed runs only, as before)."""


def _runs(ix: StepIndex, queue: tuple[Key, ...]) -> list[tuple[int, int]]:
    """(start, length) of the runs that may move together (module docstring)."""
    out = []
    for i in range(len(queue)):
        hands = 0
        for n in range(1, min(MAX_RUN, len(queue) - i) + 1):
            hands += ix.hands(queue[i + n - 1])
            if n <= 2 or hands == 0:
                out.append((i, n))
    return out


def closed_runs(ix: StepIndex, queue: tuple[Key, ...], actor: str, held: Sequence[str]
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


def _put_downs(ix: StepIndex, queue: tuple[Key, ...], actor: str, held: Sequence[str]) -> Iterator[tuple[Key, ...]]:
    """``queue`` with a ``place`` of an item the actor still holds at the end, after any step from its
    last use on, where that step is done (no extra walk): its hands are then free for other work."""
    for item in held:
        last = max((i for i, k in enumerate(queue) if item in k[2:]), default=-1)
        for i in range(max(last, 0), len(queue)):
            where = ix.of(queue[i])
            key = ("place", actor, item, where[0], "*", "*") if where is not None and where[0] else None
            if key is not None and ix.of(key) is not None:
                yield queue[:i + 1] + (key,) + queue[i + 1:]


def chains(ix: StepIndex, queue: tuple[Key, ...]) -> list[tuple[int, ...]]:
    """The positions of each item's chain in ``queue``: a step that takes hold of the item (its subject,
    fewer hands free), the later steps naming it, up to the first that lets go of it; only chains with
    other steps in between (a contiguous one is a run)."""
    out = []
    for i, k in enumerate(queue):
        if len(k) < 3 or ix.hands(k) >= 0:
            continue
        item, chain = k[2], [i]
        for j in range(i + 1, len(queue)):
            if item in queue[j][2:]:
                chain.append(j)
                if queue[j][2] == item and ix.hands(queue[j]) > 0:
                    break
        else:
            continue  # held to the end: the put-downs and closed runs cover it
        if chain[-1] - i + 1 > len(chain):
            out.append(tuple(chain))
    return out


def _pieces(ix: StepIndex, queue: tuple[Key, ...], actor: str, held: Sequence[str]
            ) -> Iterator[tuple[tuple[Key, ...], tuple[Key, ...], int]]:
    """(piece, the queue without it, where it was) for every chain, run and closed run of ``queue``; the
    chains first: they are few, and the first-improvement climb often runs out of budget before it has
    tried every run (thousands of neighbours)."""
    if CHAINS:
        for chain in chains(ix, queue):
            inside = set(chain)
            yield (tuple(queue[i] for i in chain), tuple(k for i, k in enumerate(queue) if i not in inside), -1)
    for i, n in _runs(ix, queue):
        yield queue[i:i + n], queue[:i] + queue[i + n:], i
    for i, n, run in closed_runs(ix, queue, actor, held):
        yield run, queue[:i] + queue[i + n:], -1  # -1: never the queue as it was


def neighbours(ix: StepIndex, q: Queues, first: str, held: dict[str, list[str]]) -> Iterator[tuple[bool, Queues]]:
    """Every hand-over and reorder of a run, closed run or chain, those of actor ``first`` first, then the
    put-downs (each with whether it is a put-down: one is kept when it does not lengthen the schedule, so
    that a later hand-over can use the freed hands)."""
    for a in (first, other_actor(first)):
        b = other_actor(a)
        for piece, rest, was in _pieces(ix, q[a], a, held[a]):
            given = [ix.swapped(k) for k in piece]
            if all(k is not None for k in given):
                theirs = q[b]
                for j in range(len(theirs) + 1):
                    yield False, {a: rest, b: theirs[:j] + tuple(k for k in given if k is not None) + theirs[j:]}
            for j in range(len(rest) + 1):
                if j != was:
                    yield False, {a: rest[:j] + piece + rest[j:], b: q[b]}
    for a in ACTORS:
        for queue in _put_downs(ix, q[a], a, held[a]):
            yield True, {a: queue, other_actor(a): q[other_actor(a)]}


def held_items(ix: StepIndex, end: frozenset[int]) -> dict[str, list[str]]:
    """The items each actor holds in the end state ``end``."""
    atoms = ix.g.atoms
    return {a: sorted(atoms[f][2] for f in end if atoms[f][:2] == ("holding", a)) for a in ACTORS}
