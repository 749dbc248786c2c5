"""Lift a sequential joint plan to a partial order and schedule both actors at once.

Two steps are ordered when they interfere: one changes a fact the other needs or changes, they touch
the same object (the env locks objects while an action runs), or the same actor does both.  Steps
that do not interfere commute, so any schedule that respects this order reaches the same state as
the sequential plan; the earliest-start schedule gives the makespan.  The env's plan-following
actors wait for exactly these predecessors, so the env reproduces this schedule.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

from dataplan_env.symbolic.ground import GroundAction
from dataplan_env.symbolic.interference import footprint, overlap_forbidden

if TYPE_CHECKING:
    from dataplan_env.household import Household


@dataclass(frozen=True)
class ScheduledStep:
    index: int  # position in the sequential plan
    action: GroundAction
    start: float  # [s]
    duration: float  # [s]
    predecessors: tuple[int, ...]

    @property
    def end(self) -> float:
        return self.start + self.duration

    @property
    def actor(self) -> str:
        return self.action.actor


@dataclass(frozen=True)
class Schedule:
    steps: tuple[ScheduledStep, ...]

    @property
    def makespan(self) -> float:
        """[s] time at which the last step ends."""
        return max((s.end for s in self.steps), default=0.0)

    @property
    def sum_of_durations(self) -> float:
        return sum(s.duration for s in self.steps)

    def for_actor(self, actor: str) -> tuple[ScheduledStep, ...]:
        return tuple(s for s in self.steps if s.actor == actor)


def partial_order(steps: Sequence[GroundAction], is_place: Callable[[str], bool]) -> list[tuple[int, ...]]:
    """Direct predecessors of each step (a transitively redundant superset is fine): the earlier steps
    of the same actor and those that :func:`~dataplan_env.symbolic.interference.interferes` with it."""
    prints = [footprint(a, is_place) for a in steps]
    return [tuple(i for i in range(j) if steps[i].actor == b.actor or overlap_forbidden(prints[i], prints[j]))
            for j, b in enumerate(steps)]


def schedule(steps: Sequence[GroundAction], durations: Sequence[float],
             is_place: Callable[[str], bool], household: Household | None = None) -> Schedule:
    """Earliest start times: each step starts when all its predecessors have ended.  With a
    ``household`` whose robot keeps its distance (``spacing > 0``) the presence edges are added (the
    waiting human kept off where the robot works, :mod:`dataplan_env.symbolic.presence`), which may
    reorder commuting steps: the schedule's steps are then in that order."""
    preds = partial_order(steps, is_place)
    if household is not None and household.spacing > 0:
        from dataplan_env.symbolic.presence import keep_apart

        steps, durations, preds = keep_apart(household, steps, durations, preds)
    ends: list[float] = []
    out = []
    for j, (action, dur) in enumerate(zip(steps, durations, strict=True)):
        start = max((ends[i] for i in preds[j]), default=0.0)
        ends.append(start + dur)
        out.append(ScheduledStep(j, action, start, dur, preds[j]))
    return Schedule(tuple(out))
