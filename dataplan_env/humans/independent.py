"""The independent human: plans its own current tasks alone and executes the plan, ignoring the robot.

The planner is a callable ``(household, fluents, task_ids, actor) -> list[str]`` (ground action
names, empty when it finds nothing).  The default is ``dataplan_agent.planning:plan_single_actor``,
resolved when the model is constructed (the env itself never imports ``dataplan_agent``).  The human
replans when its true tasks change (a preference interrupt), when its next action cannot start, or
when its plan runs out before the tasks are done; it replans at most once per distinct state.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from dataplan_env.env.events import ActionEnded, PickupFailed, events_of
from dataplan_env.household import Household

if TYPE_CHECKING:
    from dataplan_env.env.view import EnvView

Planner = Callable[[Household, Sequence[str], Sequence[str], str], list[str]]  # (house, facts, tasks, actor)
DEFAULT_PLANNER = "dataplan_agent.planning:plan_single_actor"


def load_planner(spec: str = DEFAULT_PLANNER) -> Planner:
    module, name = spec.split(":")
    try:
        return getattr(importlib.import_module(module), name)
    except (ImportError, AttributeError) as exc:
        raise ImportError(f"the independent human needs a planner; could not load '{spec}' ({exc}). "
                          "Install the full package (pip install dataplan) or pass planner=...") from exc


class IndependentHuman:
    name = "independent"

    def __init__(self, planner: Planner | str | None = None, *, setting: str | None = None):
        self._default = not callable(planner)
        self.planner: Planner = load_planner(planner or DEFAULT_PLANNER) if not callable(planner) else planner
        self.setting = setting  # speed setting for the default planner (default: the env's)
        self.plans_made = 0

    def reset(self, rng: np.random.Generator, env_view: EnvView) -> None:
        self._view = env_view
        self._plan: list[str] = []
        self._tasks: tuple[str, ...] | None = None
        self._planned_for: tuple[tuple[str, ...], tuple[str, ...]] | None = None
        self._running: str | None = None
        self._cycle = -1
        self.plans_made = 0

    def _replan(self, info: dict[str, Any], todo: Sequence[str] | None = None) -> None:
        tasks = info["tasks"] if todo is None else tuple(todo)
        key = (info["facts"], tasks)
        if key == self._planned_for:
            return  # nothing changed since the last attempt
        self._planned_for = key
        self._tasks = tasks
        if todo is None:
            todo = [t for t in tasks if t not in info["completed_tasks"]] or list(tasks)
        args = (self._view.household, info["facts"], list(todo), self._view.agent)
        if self._default:
            plan = self.planner(*args, setting=self.setting or self._view.setting)  # type: ignore[call-arg]
        else:
            plan = self.planner(*args)
        self._plan = list(plan)
        self.plans_made += 1

    def observe(self, info: dict[str, Any]) -> None:
        """Take this cycle's events in (once per cycle): the own running action ended or failed."""
        if info["cycle"] == self._cycle:
            return
        self._cycle = info["cycle"]
        agent = self._view.agent
        for ev in events_of(info):
            if isinstance(ev, ActionEnded | PickupFailed) and ev.actor == agent and ev.action == self._running:
                if isinstance(ev, ActionEnded) and self._plan and self._plan[0] == self._running:
                    self._plan.pop(0)
                self._running = None

    def choose(self, observation: dict[str, np.ndarray], info: dict[str, Any],
               todo: Sequence[str] | None = None) -> int:
        """The next action of a plan for ``todo`` (default: the true tasks not yet completed), replanned when
        the tasks change, the plan runs out or its next action cannot start; 0 (wait) while busy."""
        if info["current_actions"][self._view.agent] is not None:
            return 0
        tasks = info["tasks"] if todo is None else tuple(todo)
        if tasks != self._tasks or not self._plan:
            self._replan(info, todo)
        mask = observation["action_mask"]
        for attempt in range(2):
            if not self._plan:
                return 0
            k = self._view.action_index(self._plan[0])
            if mask[k]:
                self._running = self._plan[0]
                return k
            if attempt == 0:
                self._replan(info, todo)
        return 0

    def act(self, observation: dict[str, np.ndarray], info: dict[str, Any]) -> int:
        self.observe(info)
        return self.choose(observation, info)
