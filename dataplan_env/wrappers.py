"""Other APIs over the household env: PettingZoo's parallel API and a single-agent Gymnasium robot env.

* :func:`parallel_env`: exact, because the AEC env changes state only at the end of a cycle (both
  agents choose from the state at the start of the cycle; see :mod:`dataplan_env.env.episode`).
* :class:`HouseholdRobotEnv`: the robot's view, with a human model inside that acts every cycle;
  registered as ``dataplan_env/HouseholdRobot-v0`` when this module is imported.  Its observation is
  the AEC observation ``{"observation", "action_mask"}``; masked-out actions become ``wait``
  (``illegal_action="wait"``), so unmasked samplers (Gymnasium's ``check_env``) work.
"""

from __future__ import annotations

from typing import Any

import gymnasium
import numpy as np
from pettingzoo.utils.conversions import aec_to_parallel

from dataplan_env.env.registry import make, make_raw
from dataplan_env.env.runner import policy_rngs
from dataplan_env.plan_channel import SharedPlan
from dataplan_env.policy import Policy

ROBOT_ENV_ID = "dataplan_env/HouseholdRobot-v0"


def env(**kwargs: Any) -> Any:
    """PettingZoo's module convention: ``household-v0`` as an order-enforced AEC env."""
    return make("household-v0", **kwargs)


def parallel_env(env_id: str = "household-v0", **kwargs: Any) -> Any:
    """The parallel API: ``step({"robot": a, "human": b})`` runs one cycle."""
    return aec_to_parallel(make(env_id, **kwargs))


class HouseholdRobotEnv(gymnasium.Env):
    """Single-agent robot env: ``step(robot_action)`` runs one cycle with the human model choosing too.

    ``human`` is a registered name or a model object; the robot's plan, if any, reaches a
    plan-following human through ``env.unwrapped.publish_plan(shared_plan)``.
    """

    metadata: dict[str, Any] = {"render_modes": ["rgb_array", "ansi"], "render_fps": 4}  # noqa: RUF012 - Env declares it

    def __init__(self, env_id: str = "household-v0", human: str | Policy = "plan-following",
                 render_mode: str | None = None, **kwargs: Any):
        kwargs.setdefault("illegal_action", "wait")
        self.aec = make_raw(env_id, human=human, render_mode=render_mode, **kwargs)
        assert self.aec.human_model is not None  # make_raw always makes one
        self.human: Policy = self.aec.human_model
        self.render_mode = render_mode
        self.observation_space = self.aec.observation_space("robot")
        self.action_space = self.aec.action_space("robot")
        self._human_view = self.aec.view("human")

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None
              ) -> tuple[dict[str, np.ndarray], dict[str, Any]]:
        super().reset(seed=seed)
        episode_seed = seed if seed is not None else int(self.np_random.integers(2**63 - 1))
        self.aec.reset(seed=episode_seed)
        self.human.reset(policy_rngs(episode_seed)["human"], self._human_view)
        return self.aec.observe("robot"), self.aec.infos["robot"]

    def step(self, action: Any) -> tuple[dict[str, np.ndarray], float, bool, bool, dict[str, Any]]:
        aec = self.aec
        aec.step(action)
        aec.step(int(self.human.act(aec.observe("human"), aec.infos["human"])))
        return (aec.observe("robot"), float(aec.rewards["robot"]), aec.terminations["robot"],
                aec.truncations["robot"], aec.infos["robot"])

    def render(self) -> np.ndarray | str | None:
        return self.aec.render()

    def close(self) -> None:
        self.aec.close()

    def publish_plan(self, plan: SharedPlan) -> None:
        self.aec.publish_plan(plan)

    def action_index(self, name: str) -> int:
        return self.aec.action_index("robot", name)

    def action_name(self, index: int) -> str:
        return self.aec.action_name("robot", index)


def register() -> None:
    """Register ``dataplan_env/HouseholdRobot-v0`` with Gymnasium (idempotent)."""
    if ROBOT_ENV_ID not in gymnasium.registry:
        gymnasium.register(id=ROBOT_ENV_ID, entry_point="dataplan_env.wrappers:HouseholdRobotEnv")


register()
