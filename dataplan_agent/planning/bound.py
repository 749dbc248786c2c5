"""Admissible lower bounds on a two-actor plan's makespan (how far from optimal is a plan?).

* temporal h^max (:func:`ready_times`, Haslum & Geffner 2001) of the goal over both actors' ground actions: a
  fact true at the start is ready at 0, an action can start when its last positive precondition is
  ready and makes its effects ready ``duration`` later, the goal is ready when its last literal is.
  Every schedule the env runs obeys these times (a step starts after the steps that establish its
  preconditions have ended), but the relaxation lets one actor be in several places at once.
* :func:`landmark_jobs` and :func:`job_bound`: each actor does one thing at a time.  The goal literals
  not true at the start, and back-chained the facts that every achiever of one of them needs, are
  disjunctive action landmarks (every plan has one of their achievers); those with pairwise disjoint
  achiever sets are *jobs* with, per actor, the shortest achiever's duration, the earliest h^max start
  (release) and the least time that must follow (tail: the achievers of what it enables).  For every
  assignment of the jobs to the actors, each actor's jobs obey the single-machine bound with release
  dates and tails; the makespan is at least the least, over the assignments, of the busier actor's
  bound (e.g. wash two dishes, 30 s each for the robot and 40 s for the human, and wipe a room, 60 s
  for the robot and 75 s for the human: whoever wipes, at least 75 s plus the releases).
* :func:`lower_bound`: both (the larger one is the bound).

Walks count only between the places where one actor's jobs must be done (a job done at one of several
places counts none); the locks and the hands are ignored, so the bound is loose where an actor's
fetching dominates; it is a bound for ``benchmarks/makespan_bound.py`` and the tests, not a heuristic.
"""

from __future__ import annotations

import heapq
from collections import defaultdict
from collections.abc import Iterable, Sequence
from itertools import product
from typing import NamedTuple

from dataplan_env.constants import ACTORS
from dataplan_env.symbolic.ground import Grounding

__all__ = ["MAX_JOBS", "Job", "job_bound", "landmark_jobs", "lower_bound", "ready_times", "travel_times"]

MAX_JOBS = 10
"""At most this many landmark jobs enter the assignment bound (2^n assignments; fewer jobs: still a bound)."""


def ready_times(g: Grounding, seconds: Sequence[float], init: Iterable[int]) -> dict[int, float]:
    """Each fact's temporal h^max time from ``init`` (absent: unreachable)."""
    init = list(init)
    ready = dict.fromkeys(init, 0.0)
    waiting = [len(set(a.pre_pos)) for a in g.actions]
    users: defaultdict[int, list[int]] = defaultdict(list)
    for i, a in enumerate(g.actions):
        for f in set(a.pre_pos):
            users[f].append(i)
    start = [0.0] * len(g.actions)
    heap = [(0.0, f) for f in init]
    heapq.heapify(heap)
    done: set[int] = set()

    def fire(i: int, at: float) -> None:
        end = at + seconds[i]
        for f in g.actions[i].add:
            if end < ready.get(f, float("inf")):
                ready[f] = end
                heapq.heappush(heap, (end, f))

    for i, n in enumerate(waiting):
        if n == 0:
            fire(i, 0.0)
    while heap:
        t, f = heapq.heappop(heap)
        if f in done or t > ready.get(f, float("inf")):
            continue
        done.add(f)
        for i in users[f]:
            start[i] = max(start[i], t)
            waiting[i] -= 1
            if waiting[i] == 0:
                fire(i, start[i])
    return ready


class Job(NamedTuple):
    """A disjunctive action landmark: every plan has one of its actions (per actor: shortest duration,
    earliest start, and the least time that must follow its end before the goal holds)."""

    fact: str
    seconds: dict[str, float]  # actor -> the shortest achiever's duration (absent: the actor has none)
    release: dict[str, float]  # actor -> the earliest h^max start of one of its achievers
    tail: float
    place: dict[str, str | None]  # actor -> where all its achievers are done (None: at several places)


def landmark_jobs(g: Grounding, seconds: Sequence[float], init: frozenset[int], goal: Iterable[int],
                  ready: dict[int, float]) -> list[Job]:
    """The goal literals not true at the start, each with its achievers (the reachable actions that add it),
    and back-chained the facts every achiever of a landmark needs (not true at the start); only jobs
    whose achiever sets are pairwise disjoint, so that no plan step counts for two."""
    adders: defaultdict[int, list[int]] = defaultdict(list)
    for i, a in enumerate(g.actions):
        if all(f in ready for f in a.pre_pos):
            for f in a.add:
                adders[f].append(i)
    used: set[int] = set()
    jobs: list[Job] = []
    todo = [(f, 0.0) for f in goal if f not in init]
    seen: set[int] = set()
    while todo:
        f, tail = todo.pop(0)
        if f in seen:
            continue
        seen.add(f)
        ach = adders.get(f, [])
        if not ach:
            return []  # unreachable: no bound from landmarks
        if used.isdisjoint(ach):
            used.update(ach)
            per: dict[str, float] = {}
            rel: dict[str, float] = {}
            where: dict[str, set[str | None]] = defaultdict(set)
            for i in ach:
                a = g.actions[i]
                start = max((ready[x] for x in a.pre_pos), default=0.0)
                per[a.actor] = min(per.get(a.actor, float("inf")), seconds[i])
                rel[a.actor] = min(rel.get(a.actor, float("inf")), start)
                at = [g.atoms[x][2] for x in a.pre_pos if g.atoms[x][:2] == ("at", a.actor)]
                where[a.actor].add(at[0] if len(at) == 1 else None)
            place = {a: next(iter(ps)) if len(ps) == 1 else None for a, ps in where.items()}
            jobs.append(Job(g.facts[f], per, rel, tail, place))
        common = set.intersection(*(set(g.actions[i].pre_pos) for i in ach)) - set(init)
        shortest = min(seconds[i] for i in ach)
        todo += [(x, tail + shortest) for x in sorted(common)]
    return jobs


Travel = dict[tuple[str, str], float]
"""(origin, target) -> one actor's shortest walk [s] through its ``move`` actions (a metric)."""


def travel_times(g: Grounding, seconds: Sequence[float], actor: str) -> Travel:
    """Shortest walks between every two places for ``actor`` (Floyd-Warshall over its moves: the
    triangle inequality then holds, which :func:`_one_actor` needs)."""
    d: Travel = {}
    for n, a in enumerate(g.actions):
        if a.schema == "move" and a.actor == actor:
            key = (a.args[1], a.args[2])
            d[key] = min(d.get(key, float("inf")), seconds[n])
    places = sorted({p for pair in d for p in pair})
    for via in places:
        for src in places:
            first = d.get((src, via))
            if first is None:
                continue
            for dst in places:
                second = d.get((via, dst))
                if second is not None and src != dst and first + second < d.get((src, dst), float("inf")):
                    d[src, dst] = first + second
    return d


def _walks(places: set[str], travel: Travel) -> float:
    """Least walking between the first visits of ``places`` (any order, from any of them): each place but
    the first is entered from another one, no faster than the nearest of them (so: the sum of those
    entries minus the largest)."""
    if len(places) < 2:
        return 0.0
    entries = [min(travel.get((q, p), float("inf")) for q in places if q != p) for p in places]
    return sum(entries) - max(entries)


def _one_actor(jobs: list[tuple[float, float, float, str | None]], travel: Travel | None = None) -> float:
    """Single-machine bound with release dates and tails, walks included: the largest (least release +
    total duration + the walks between the jobs' places + least tail) over the job sets {release >= r,
    tail >= q}; ``jobs``: (duration, release, tail, place or None)."""
    best = 0.0
    for r in {j[1] for j in jobs}:
        for q in {j[2] for j in jobs}:
            chosen = [j for j in jobs if j[1] >= r and j[2] >= q]
            if chosen:
                walks = _walks({j[3] for j in chosen if j[3] is not None}, travel) if travel else 0.0
                best = max(best, r + sum(j[0] for j in chosen) + walks + q)
    return best


def job_bound(jobs: list[Job], travel: dict[str, Travel] | None = None) -> float:
    """The least, over the assignments of the jobs to the actors, of the busier actor's
    :func:`_one_actor` bound (each actor does one thing at a time; ``travel``: each actor's walks)."""
    best = float("inf")
    for owners in product(ACTORS, repeat=len(jobs)):
        if any(a not in j.seconds for a, j in zip(owners, jobs, strict=True)):
            continue
        worst = max(_one_actor([(j.seconds[a], j.release[a], j.tail, j.place.get(a))
                                for o, j in zip(owners, jobs, strict=True) if o == a],
                               travel[a] if travel else None) for a in ACTORS)
        best = min(best, worst)
    return best


def lower_bound(g: Grounding, seconds: Sequence[float], init: frozenset[int], goal: Sequence[int]
                ) -> tuple[float, float]:
    """(temporal h^max, the landmark-job bound) of ``goal`` from ``init``: both admissible; take the max."""
    ready = ready_times(g, seconds, init)
    h = max((ready.get(f, float("inf")) for f in goal), default=0.0)
    jobs = landmark_jobs(g, seconds, init, goal, ready)
    travel = {a: travel_times(g, seconds, a) for a in ACTORS}
    return h, job_bound(jobs[:MAX_JOBS], travel) if jobs else 0.0
