"""The plan-following human: executes its part of the shared joint plan, in order.

Each step starts once every one of its predecessors (the partial order of
:func:`dataplan_agent.planning.schedule.partial_order`, carried in :class:`~dataplan_env.plan_channel.PlanStep`)
has ended, and once the env allows it (its mask).  Steps end when the env reports an ``end`` event
for them.  With both actors following the plan this way the episode's timeline is the plan's
earliest-start schedule.

Deviations (the paper's failed pick-ups), all seeded:

* ``skip_pickups=k`` / ``skip_pickup_prob=p``: the human skips its first ``k`` planned pick-ups (or
  each with probability ``p``) and carries on with its next step; the robot never sees the skipped
  step end, so an open-loop robot waiting on it stalls (a monitoring robot replans).
* The env's outcome model (``make(..., pickup_failures=k)`` or ``pickup_failure_prob``) makes a
  pick-up take its time without effect; the human then tries again (``retry_failed_pickups=True``,
  the default) or gives the step up.
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import TYPE_CHECKING, Any

import numpy as np

from dataplan_env.env.events import ActionEnded, Event, PickupFailed, events_of
from dataplan_env.plan_channel import PlanStep, SharedPlan
from dataplan_env.symbolic.pickups import is_pickup

if TYPE_CHECKING:
    from dataplan_env.env.view import EnvView


class PlanTracker:
    """Which steps of a shared plan have ended, and which of ``actor``'s steps comes next."""

    def __init__(self, plan: SharedPlan, actor: str):
        self.plan, self.actor = plan, actor
        self.mine = plan.for_actor(actor)
        self.ended: set[int] = set()
        self.given_up: set[int] = set()  # own steps skipped or abandoned (count as done for own ordering)
        self.running: PlanStep | None = None
        self.failed: PlanStep | None = None  # own step whose pick-up just failed
        self._pos = 0
        self._open = {a: [s for s in plan.steps if s.actor == a] for a in {s.actor for s in plan.steps}}

    def observe(self, events: Iterable[Event]) -> None:
        """Update from one cycle's events (:func:`~dataplan_env.env.events.events_of` an info)."""
        for ev in events:
            if isinstance(ev, ActionEnded):
                self._ended(ev.actor, ev.action)
            elif isinstance(ev, PickupFailed) and ev.actor == self.actor and self.running is not None \
                    and self.running.action == ev.action:
                self.failed, self.running = self.running, None

    def _ended(self, actor: str, action: str) -> None:
        step: PlanStep | None
        if actor == self.actor and self.running is not None and self.running.action == action:
            step, self.running = self.running, None
        else:
            step = next((s for s in self._open.get(actor, ()) if s.action == action), None)
            if step is None:
                return
        self.ended.add(step.index)
        self._open[actor].remove(step)

    def next_step(self) -> PlanStep | None:
        while self._pos < len(self.mine) and (self.mine[self._pos].index in self.ended
                                              or self.mine[self._pos].index in self.given_up):
            self._pos += 1
        return self.mine[self._pos] if self._pos < len(self.mine) else None

    def ready(self, step: PlanStep) -> bool:
        return all(p in self.ended or p in self.given_up for p in step.predecessors)

    def start(self, step: PlanStep) -> None:
        self.running, self.failed = step, None

    def give_up(self, step: PlanStep) -> None:
        self.given_up.add(step.index)
        if self.failed is step:
            self.failed = None

    @property
    def finished(self) -> bool:
        return self.next_step() is None and self.running is None


class PlanFollowingHuman:
    """Follows ``env_view.shared_plan`` (or a fixed ``plan``) for the agent it is reset for."""

    name = "plan-following"
    _view: EnvView  # set by reset

    def __init__(self, *, skip_pickups: int = 0, skip_pickup_prob: float = 0.0,
                 retry_failed_pickups: bool = True, plan: SharedPlan | None = None):
        if not isinstance(skip_pickups, int) or skip_pickups < 0:
            raise ValueError(f"skip_pickups must be an integer >= 0, got {skip_pickups!r}")
        if not 0.0 <= skip_pickup_prob <= 1.0:
            raise ValueError(f"skip_pickup_prob must be in [0, 1], got {skip_pickup_prob!r}")
        self.skip_pickups, self.skip_pickup_prob = skip_pickups, skip_pickup_prob
        self.retry_failed_pickups = retry_failed_pickups
        self.fixed_plan = plan
        self.skipped: list[str] = []  # planned pick-ups this human skipped, in order
        self._rng = np.random.default_rng(0)
        self.tracker: PlanTracker | None = None

    def reset(self, rng: np.random.Generator, env_view: EnvView) -> None:
        self._rng, self._view = rng, env_view
        self.tracker = None
        self.skipped = []
        self._skips_left = self.skip_pickups
        self._decided: set[int] = set()
        self._cycle = -1

    def _plan(self) -> SharedPlan | None:
        return self.fixed_plan if self.fixed_plan is not None else self._view.shared_plan

    def sync(self, info: dict[str, Any]) -> PlanTracker | None:
        """Follow the plan published now (a new revision restarts the tracker) and take this cycle's
        events in (once per cycle); the tracker, or None while no plan is published."""
        plan = self._plan()
        if plan is None:
            return None
        if self.tracker is None or self.tracker.plan is not plan:
            self.tracker = PlanTracker(plan, self._view.agent)  # a new revision: follow it from its start
            # the plan was made from the state these events led to: they are not progress on it
            self._cycle = info["cycle"]
        if info["cycle"] != self._cycle:
            self._cycle = info["cycle"]
            self.tracker.observe(events_of(info))
        return self.tracker

    def act(self, observation: dict[str, np.ndarray], info: dict[str, Any]) -> int:
        tracker = self.sync(info)
        if tracker is None or info["current_actions"][self._view.agent] is not None:
            return 0
        return self.choose(observation, tracker)

    def choose(self, observation: dict[str, np.ndarray], tracker: PlanTracker) -> int:
        """The next step of the plan when it may start now (its predecessors ended, the mask allows it), else 0."""
        if tracker.failed is not None and not self.retry_failed_pickups:
            tracker.give_up(tracker.failed)
        mask = observation["action_mask"]
        while (step := tracker.next_step()) is not None:
            if not tracker.ready(step):
                return 0
            if is_pickup(step.action) and self._skip(step):
                tracker.give_up(step)
                self.skipped.append(step.action)
                continue
            k = step.action_index if step.action_index is not None else self._view.action_index(step.action)
            if mask[k]:
                tracker.start(step)
                return k
            return 0
        return 0

    def _skip(self, step: PlanStep) -> bool:
        if step.index in self._decided:
            return False
        self._decided.add(step.index)
        if self._skips_left > 0:
            self._skips_left -= 1
            return True
        return self.skip_pickup_prob > 0.0 and bool(self._rng.random() < self.skip_pickup_prob)
