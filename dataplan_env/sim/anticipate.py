"""The human's next walk, read off the published joint plan: what the robot reserves before it starts.

The plan-following human does what the robot's shared plan says (:mod:`dataplan_env.plan_channel`), so
the robot knows where the human walks next before the human sets off.  :class:`PlanWatch` follows the
plan as both actors start and end its steps, and :meth:`PlanWatch.next_walk` gives the human's next
``move`` step with the earliest time it can start: after the human's current action, the in-place steps
between (their planned durations) and the robot steps it waits for.  A walk that waits for a robot
step not yet started is not foreseeable (``None``): the robot's own action gates it.
Units: seconds [s].
"""

from __future__ import annotations

import math
from typing import NamedTuple

from dataplan_env.plan_channel import PlanStep, SharedPlan


class NextWalk(NamedTuple):
    origin: str  # place the human walks from
    to: str  # place it walks to
    earliest: float  # [s] the earliest it can set off
    duration: float  # [s] the plan's duration of the walk


class PlanWatch:
    """Which steps of the latest published plan have started and ended (both actors)."""

    def __init__(self) -> None:
        self.publish(None)

    def publish(self, plan: SharedPlan | None) -> None:
        """A new revision: followed from its start (it was planned from the state at publication)."""
        self._steps: tuple[PlanStep, ...] = plan.steps if plan is not None else ()
        self._started: set[int] = set()
        self._ended: set[int] = set()
        self._running: dict[str, int] = {}

    @property
    def knows(self) -> bool:
        """Whether a plan with steps is being followed."""
        return bool(self._steps)

    def started(self, actor: str, action: str | None) -> None:
        """``actor`` started ``action`` (a ground action name; None: unnamed, not a step of the plan)."""
        step = next((s for s in self._steps if s.actor == actor and s.action == action
                     and s.index not in self._started), None)
        if step is not None:
            self._started.add(step.index)
            self._running[actor] = step.index
        else:
            self._running.pop(actor, None)

    def ended(self, actor: str) -> None:
        index = self._running.pop(actor, None)
        if index is not None:
            self._ended.add(index)

    def next_route(self) -> tuple[str, str] | None:
        """Where the human walks next by the plan, whenever it sets off: (from, to) of its first move not
        yet started (None: no walk left)."""
        step = next((s for s in self._steps if s.actor == "human" and s.index not in self._started
                     and s.schema == "move"), None)
        if step is None:
            return None
        _, origin, to = step.action.split(" ")[1:4]
        return origin, to

    def next_walk(self, t: float, human_free: float, robot_free: float, robot_moving: bool = False
                  ) -> NextWalk | None:
        """The human's next planned walk, if its start can be foreseen at ``t`` [s]: ``human_free`` is
        when the human's current action ends, ``robot_free`` when the robot's does.  A walk that waits
        for the robot's running move is not foreseen either: the robot would wait off the walk for a
        human who waits for it to arrive."""
        earliest = max(t, human_free)
        before: set[int] = set()  # the human's steps before the walk (they end before it starts)
        for step in self._steps:
            if step.actor != "human" or step.index in self._started:
                continue
            for p in step.predecessors:
                if p in self._ended or p in before or p == self._running.get("human"):
                    continue
                if p != self._running.get("robot") or robot_moving:
                    return None  # waits for a step not yet running (or for the robot's move): not foreseen
                earliest = max(earliest, robot_free)
            if step.schema == "move":
                _, origin, to = step.action.split(" ")[1:4]
                return NextWalk(origin, to, earliest, step.duration) if math.isfinite(earliest) else None
            earliest += step.duration
            before.add(step.index)
        return None
