"""The paper's non-adaptive baseline of H4: a DaTAPlan robot that replans only once its plan is stuck or over."""

from __future__ import annotations

from typing import Any

import numpy as np

from dataplan_agent.anticipation.base import Anticipator
from dataplan_agent.policies.dataplan import DaTAPlanRobot
from dataplan_env.env.events import ActionStarted, events_of

__all__ = ["LateReplanningRobot"]


class LateReplanningRobot(DaTAPlanRobot):
    """The paper's non-adaptive agent: no monitoring; a new plan only once the current one is stuck or over.

    "Stuck or over" is observed, not predicted: a whole cycle in which both actors were idle and nothing
    started (the robot's plan waits for a human step that will not come, or both plans have ended with the
    goal unmet; had the goal been met the episode would have ended). It then replans like DaTAPlan, from
    the observed state, at most ``max_replans`` times.
    """

    def __init__(self, anticipator: Anticipator, *, max_replans: int = 20, **kwargs: Any) -> None:
        self.max_replans = max_replans
        super().__init__(anticipator, adapt=False, **kwargs)

    def _reset_state(self) -> None:
        super()._reset_state()
        self._idle_cycle: int | None = None
        self._late_replans = 0

    def act(self, observation: dict[str, np.ndarray], info: dict[str, Any]) -> int:
        current = info["current_actions"]
        idle = current["robot"] is None and current.get("human") is None
        started = any(isinstance(e, ActionStarted) for e in events_of(info))
        cycle = int(info["cycle"])
        if not idle or started:
            self._idle_cycle = None
        elif self._idle_cycle is None:
            self._idle_cycle = cycle
        elif cycle > self._idle_cycle and self._late_replans < self.max_replans:  # a whole idle cycle
            self._late_replans += 1
            self._idle_cycle = None
            self._pending = "plan_stuck"
        return super().act(observation, info)
