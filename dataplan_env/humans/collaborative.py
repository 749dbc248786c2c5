"""The collaborative human: follows the robot's published plan, and does its own tasks the plan leaves out.

Its *open* tasks are its true tasks that do not hold now; the published plan *covers* those it says it
achieves (:attr:`SharedPlan.tasks`; a plan that says nothing covers nothing).  While the plan covers at
least one open task and its part of the plan has steps left, it is a
:class:`~dataplan_env.humans.plan_following.PlanFollowingHuman` (the same steps, order, skips and retries).
Otherwise (its part is finished, the plan covers none of its open tasks, or no plan is published) it plans
its open tasks the plan does not cover alone, with the
:class:`~dataplan_env.humans.independent.IndependentHuman` machinery (the same planner loading and replanning
rules), and executes that plan.  A revision that covers an open task takes over again at the next idle moment.
A human does not help with a plan that is only for tasks it does not want.

So a task the robot did not anticipate still gets done (by the human), and a human who changed their mind
pursues the new tasks whatever the robot guessed; with a plan that covers every task it behaves exactly like
the plan-following human.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from dataplan_env.humans.independent import IndependentHuman, Planner
from dataplan_env.humans.plan_following import PlanFollowingHuman

if TYPE_CHECKING:
    from dataplan_env.env.view import EnvView


class CollaborativeHuman:
    """Plan-following while the plan covers an open task, then its uncovered tasks on its own (see the module
    docstring).

    Args:
        planner: the own-task planner, as for :class:`IndependentHuman` (default: the package's single-actor
            planner).
        setting: the speed setting the own planner plans with (default: the env's).
        **follow: ``skip_pickups``, ``skip_pickup_prob``, ``retry_failed_pickups`` of the plan-following part.
    """

    name = "collaborative"
    _view: EnvView  # set by reset

    def __init__(self, planner: Planner | str | None = None, *, setting: str | None = None, **follow: Any):
        self.follower = PlanFollowingHuman(**follow)
        self.own = IndependentHuman(planner, setting=setting)
        self.own_actions = 0  # actions started for uncovered tasks (not in the published plan)

    @property
    def skipped(self) -> list[str]:
        return self.follower.skipped

    @property
    def plans_made(self) -> int:
        return self.own.plans_made

    def reset(self, rng: np.random.Generator, env_view: EnvView) -> None:
        self._view = env_view
        self.follower.reset(rng, env_view)
        self.own.reset(rng, env_view)
        self.own_actions = 0

    def open_tasks(self, info: dict[str, Any]) -> tuple[list[str], list[str]]:
        """The true tasks that do not hold now: those the published plan covers, and the others."""
        plan = self._view.shared_plan
        covered = set(plan.tasks) if plan is not None else set()
        holding = set(self._view.tasks_holding())
        open_ = [t for t in info["tasks"] if t not in holding]
        return [t for t in open_ if t in covered], [t for t in open_ if t not in covered]

    def act(self, observation: dict[str, np.ndarray], info: dict[str, Any]) -> int:
        tracker = self.follower.sync(info)  # both parts see every cycle's events
        self.own.observe(info)
        if info["current_actions"][self._view.agent] is not None:
            return 0
        covered, todo = self.open_tasks(info)
        if tracker is not None and not tracker.finished and covered:
            return self.follower.choose(observation, tracker)
        if not todo:
            return 0
        k = self.own.choose(observation, info, todo)
        self.own_actions += k != 0
        return k
