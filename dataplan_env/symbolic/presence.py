"""Presence edges: the joint plan keeps a *waiting* human off the places where the robot works.

:func:`~dataplan_env.symbolic.interference.spacing_locks` keep a robot working at a place apart from
the human *working* at (or walking to) a place whose standing point is within the clearance of the
robot's slot there.  Between its walk to a place and its next step there, or after its last step, the
human *stands* there too, and nothing kept the robot from working next to it then (the human waiting
at the stove for the robot's eggs, 0.18 m from the robot's fridge slot).  The plan-following human
starts a step only when the step's published ``predecessors`` have ended
(:mod:`dataplan_env.humans.plan_following`), so the plan can keep it away:

For each *stay* of the human at a place ``q`` (from its move there, or its start, to its next move, or
the end of the plan) and each *stay* of the robot with work at a place linked to ``q``
(:func:`~dataplan_env.symbolic.interference.linked_places`) that the plan's order does not already keep
apart, one edge is added, whichever gives the shorter earliest-start schedule: the robot's move away
becomes a predecessor of the human's move to ``q`` (the human sets off once the robot has left; when
the human's steps at ``q`` need the robot's work, the eggs, it would have waited anyway), or the
human's move away a predecessor of the robot's move there (the robot comes once the human has left).
An idle human at the end of its plan has no departure: its last arrival waits for the robot to leave.
When both edges would close a cycle (the human waits at ``q`` for a robot step that needs something
the human does there) each of the robot's steps there goes outside the human's stay if it can; else
the robot's avoidance copes.  A robot *walk* past the human's point at ``q`` (its path within the
clearance, :func:`passed_places`) goes before the arrival or after the departure only where that costs
at most :data:`FREE_S` of makespan.

Edges only add order to the interference partial order, so any sequence that respects the result is
a reordering of commuting steps of the plan: it reaches the same state (the tests replay it).
:func:`keep_apart` returns that sequence (the earliest steps first, the plan's own order kept where
the edges allow) with each step's predecessors, for :func:`dataplan_agent.planning.schedule.schedule`.
"""

from __future__ import annotations

import heapq
from collections.abc import Sequence
from typing import TYPE_CHECKING, NamedTuple

from dataplan_env.symbolic.ground import GroundAction
from dataplan_env.symbolic.interference import linked_places

if TYPE_CHECKING:
    from dataplan_env.household import Household

__all__ = ["FREE_S", "Stay", "keep_apart", "passed_places", "presence_edges", "stays"]

FREE_S = 0.5  # [s] a robot walk past a standing human is reordered only when that costs at most this


class Stay(NamedTuple):
    """An actor at ``place`` from its move ``arrive`` there (None: where it starts) until its next move
    ``leave`` (None: to the end of the plan), with its steps ``work`` there; indices into the plan."""

    place: str
    arrive: int | None
    leave: int | None
    work: tuple[int, ...]


def stays(steps: Sequence[GroundAction], actor: str) -> list[Stay]:
    """``actor``'s stays, in order (none when it never walks: its place is not in the plan)."""
    moves = [k for k, a in enumerate(steps) if a.actor == actor and a.schema == "move"]
    if not moves:
        return []
    bounds = [(steps[moves[0]].args[1], None, moves[0])] + [
        (steps[k].args[2], k, moves[n + 1] if n + 1 < len(moves) else None) for n, k in enumerate(moves)]
    out = []
    for place, arrive, leave in bounds:
        lo, hi = -1 if arrive is None else arrive, len(steps) if leave is None else leave
        out.append(Stay(place, arrive, leave, tuple(k for k in range(lo + 1, hi) if steps[k].actor == actor)))
    return out


def _ancestors(preds: Sequence[Sequence[int]]) -> list[int]:
    """Per step, the bit set of every step that must end before it starts (preds point backwards)."""
    anc: list[int] = []
    for ps in preds:
        bits = 0
        for i in ps:
            bits |= anc[i] | 1 << i
        anc.append(bits)
    return anc


def _ends(durations: Sequence[float], preds: Sequence[set[int]], topo: Sequence[int]) -> list[float]:
    """Each step's end in the earliest-start schedule [s]."""
    ends = [0.0] * len(durations)
    for j in topo:
        ends[j] = max((ends[i] for i in preds[j]), default=0.0) + durations[j]
    return ends


def _makespan(durations: Sequence[float], preds: Sequence[set[int]], topo: Sequence[int]) -> float:
    return max(_ends(durations, preds, topo), default=0.0)


def _topological(preds: Sequence[set[int]]) -> list[int]:
    """A topological order, the lowest plan index first among the ready steps (the plan's own order
    wherever the added edges allow it)."""
    waiting = [len(ps) for ps in preds]
    after: list[list[int]] = [[] for _ in preds]
    for j, ps in enumerate(preds):
        for i in ps:
            after[i].append(j)
    ready = [j for j, w in enumerate(waiting) if w == 0]
    heapq.heapify(ready)
    out = []
    while ready:
        i = heapq.heappop(ready)
        out.append(i)
        for j in after[i]:
            waiting[j] -= 1
            if waiting[j] == 0:
                heapq.heappush(ready, j)
    if len(out) != len(preds):
        raise AssertionError("presence edges closed a cycle")  # _add never adds one
    return out


def presence_edges(household: Household, steps: Sequence[GroundAction], durations: Sequence[float],
                   preds: Sequence[Sequence[int]]) -> list[tuple[int, int]]:
    """The added edges ``(before, after)`` (plan indices) for ``household.spacing`` as the clearance."""
    linked = linked_places(household, household.spacing)
    working = [r for r in stays(steps, "robot") if r.work]
    order = [set(ps) for ps in preds]
    anc = _ancestors(preds)
    added: list[tuple[int, int]] = []

    def ordered(a: int | None, b: int | None) -> bool:  # a ends before b starts, by the order so far
        return a is not None and b is not None and bool(anc[b] >> a & 1)

    def possible(*edges: tuple[int | None, int | None]) -> list[tuple[int, int]]:  # those closing no cycle
        return [(a, b) for a, b in edges if a is not None and b is not None and a != b and not anc[a] >> b & 1]

    def span(edge: tuple[int, int]) -> float:
        trial = [set(ps) for ps in order]
        trial[edge[1]].add(edge[0])
        return _makespan(durations, trial, _topological(trial))

    def add(options: list[tuple[int, int]]) -> None:  # the one giving the shorter schedule
        a, b = min(options, key=span) if len(options) > 1 else options[0]
        order[b].add(a)
        gain = anc[a] | 1 << a
        for x in range(len(steps)):  # every step that b precedes inherits a's ancestors
            if x == b or anc[x] >> b & 1:
                anc[x] |= gain
        added.append((a, b))

    for first, last, near in _presences(steps, linked):
        for r in working:
            if r.place not in near or ordered(r.leave, first) or ordered(last, r.arrive):
                continue  # not linked, or the robot has left before the human comes (or the reverse)
            options = possible((r.leave, first), (last, r.arrive))
            if options:
                add(options)
                continue
            for i in r.work:  # the stays cannot be kept apart: at least the robot's steps outside the human's
                if not (ordered(i, first) or ordered(last, i)):
                    weaker = possible((i, first), (last, i))
                    if weaker:
                        add(weaker)
    passing = passed_places(household, household.spacing)
    now: float | None = None  # the makespan with the edges so far (recomputed after an edge is added)
    for h in stays(steps, "human"):  # the robot's walks past where the human stands: where that costs nothing
        for m in (k for k, a in enumerate(steps) if a.actor == "robot" and a.schema == "move"):
            if h.place not in passing.get(steps[m].args[1:3], ()) or ordered(m, h.arrive) or ordered(h.leave, m):
                continue
            if now is None:
                now = _makespan(durations, order, _topological(order))
            free = [e for e in possible((m, h.arrive), (h.leave, m)) if span(e) <= now + FREE_S]
            if free:
                add(free)
                now = None
    return added


_PASSED: dict[tuple[str, float], dict[tuple[str, ...], frozenset[str]]] = {}  # per household fingerprint
_PASSED_MOST = 16


def passed_places(household: Household, clearance: float) -> dict[tuple[str, ...], frozenset[str]]:
    """Per walk of the robot between two places (its paths behind the travel costs), the places whose
    standing point for the human lies within ``clearance`` [m] of it.  Kept per household (0.4 s to
    compute for a household of 27 places, and every schedule with spacing on asks for it)."""
    key = (household.fingerprint, float(clearance))
    if key not in _PASSED:
        if len(_PASSED) >= _PASSED_MOST:
            _PASSED.pop(next(iter(_PASSED)))
        _PASSED[key] = _passed_places(household, clearance)
    return _PASSED[key]


def _passed_places(household: Household, clearance: float) -> dict[tuple[str, ...], frozenset[str]]:
    from dataplan_env.layout import approach_points
    from dataplan_env.sim.avoidance_setup import household_paths
    from dataplan_env.sim.keep_distance import polyline_gap

    points = approach_points(household, household.actors["human"].radius, "human")
    out: dict[tuple[str, ...], frozenset[str]] = {}
    for walk, path in household_paths(household)["robot"].items():
        near = frozenset(q for q, xy in points.items() if polyline_gap(xy, path) < clearance)
        if near:
            out[walk] = near
    return out


def _presences(steps: Sequence[GroundAction], linked: dict[str, frozenset[str]]
               ) -> list[tuple[int | None, int | None, frozenset[str]]]:
    """Where the human is, as (first step, last step, the robot places it rules out): each stay, from its
    arrival to its departure (None: the plan's start or end)."""
    return [(h.arrive, h.leave, linked.get(h.place, frozenset())) for h in stays(steps, "human")]


def keep_apart(household: Household, steps: Sequence[GroundAction], durations: Sequence[float],
               preds: Sequence[Sequence[int]]) -> tuple[list[GroundAction], list[float], list[tuple[int, ...]]]:
    """The plan reordered to respect its presence edges, its durations and each step's predecessors
    (in the new positions, each list sorted); unchanged when no edge is needed."""
    added = presence_edges(household, steps, durations, preds)
    if not added:
        return list(steps), list(durations), [tuple(ps) for ps in preds]
    order = [set(ps) for ps in preds]
    for a, b in added:
        order[b].add(a)
    topo = _topological(order)
    position = {old: new for new, old in enumerate(topo)}
    return ([steps[k] for k in topo], [durations[k] for k in topo],
            [tuple(sorted(position[i] for i in order[k])) for k in topo])
