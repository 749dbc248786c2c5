"""The open-loop plan-executing robot: plan jointly once at reset, publish the plan, execute its part.

At ``reset`` the robot calls :func:`dataplan_agent.planning.plan_joint` for its ``tasks`` from the
env's current state, publishes the joint plan as a :class:`~dataplan_env.plan_channel.SharedPlan`
(the expected human actions) and then executes its own steps in order, each once all its
predecessors have ended.  There is no monitoring: when the human deviates (a skipped pick-up, an
interrupt) the robot keeps waiting for the step it expects.  That is what the monitoring and
replanning policy improves on.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from dataplan_agent.fast_downward.aliases import POLICY_BUDGET_S
from dataplan_agent.fast_downward.driver import Alias
from dataplan_env.constants import ACTORS
from dataplan_env.humans.plan_following import PlanFollowingHuman, PlanTracker

if TYPE_CHECKING:
    from dataplan_env.env.view import EnvView


class OpenLoopRobot:
    """A policy for the ``"robot"`` agent (the protocol of :mod:`dataplan_env.humans.base`).

    ``planner`` replaces :func:`~dataplan_agent.planning.plan_joint` (same keywords, returns an object
    with ``solved`` and ``shared_plan()``); ``plan_kwargs`` go to it as well.
    """

    name = "open-loop"

    def __init__(self, tasks: Sequence[str], *, actors: Sequence[str] = ACTORS,
                 alias: Alias = "lama", time_limit_s: float = 10.0, budget_s: float = POLICY_BUDGET_S,
                 planner: Callable[..., Any] | None = None, **plan_kwargs: Any):
        if isinstance(tasks, str) or not tasks:
            raise ValueError(f"tasks must be a non-empty list of task ids, got {tasks!r}")
        self.tasks = tuple(tasks)
        self.actors = tuple(actors)
        self.alias, self.time_limit_s, self.budget_s = alias, time_limit_s, budget_s
        self._planner = planner
        self.plan_kwargs = plan_kwargs  # more plan_joint keywords, e.g. objective="makespan"
        self.plan: Any = None  # the last JointPlan
        self._follower: PlanFollowingHuman | None = None

    def reset(self, rng: np.random.Generator, env_view: EnvView) -> None:
        from dataplan_agent.planning import plan_joint

        planner = self._planner or plan_joint
        self.plan = planner(env_view.household, self.tasks, actors=self.actors, setting=env_view.setting,
                            state=env_view.fluents(), alias=self.alias, time_limit_s=self.time_limit_s,
                            budget_s=self.budget_s, budget_clock="cpu", **self.plan_kwargs)
        self._follower = None
        if self.plan.solved:
            shared = self.plan.shared_plan()
            if "human" in self.actors:
                env_view.publish_plan(shared)
            # the robot's own part is followed exactly like a plan-following human follows the human part
            self._follower = PlanFollowingHuman(plan=shared, retry_failed_pickups=False)
            self._follower.reset(rng, env_view)

    @property
    def tracker(self) -> PlanTracker | None:
        return None if self._follower is None else self._follower.tracker

    def act(self, observation: dict[str, np.ndarray], info: dict[str, Any]) -> int:
        return 0 if self._follower is None else self._follower.act(observation, info)
