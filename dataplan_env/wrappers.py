"""Other APIs over the household env: PettingZoo's parallel API and a single-agent Gymnasium robot env.

* :func:`parallel_env`: exact, because the AEC env changes state only at the end of a cycle (both
  agents choose from the state at the start of the cycle; see :mod:`dataplan_env.env.episode`).
  :func:`dataplan_env.padded.padded_parallel_env` gives both agents the same spaces (for MARL libraries).
* :class:`HouseholdRobotEnv`: the robot's view, with a human model inside that acts every cycle;
  registered as the ids of :data:`~dataplan_env.env.registry.GYM_IDS` by ``import dataplan_env``.
  Masked-out actions become ``wait`` (``illegal_action="wait"``), so unmasked samplers (Gymnasium's
  ``check_env``) work; ``action_masks()`` gives the mask to maskable learners (sb3-contrib's MaskablePPO).
  The learning options (``observation``, ``reward``, ``goals``, ``start_places``,
  ``pickup_failure_probs``, ``skip_busy``) are described in :mod:`dataplan_env.learning` and the README.
"""

from __future__ import annotations

from typing import Any

import gymnasium
import numpy as np
from gymnasium import spaces
from pettingzoo.utils.conversions import aec_to_parallel

from dataplan_env.env.config import OptionError
from dataplan_env.env.registry import make, make_raw, register_gymnasium
from dataplan_env.env.runner import policy_rngs
from dataplan_env.humans.base import make_human
from dataplan_env.learning import OBSERVATIONS, REWARDS, GoalEncoding, Variety, choice
from dataplan_env.plan_channel import SharedPlan
from dataplan_env.policy import Policy

ROBOT_ENV_ID = "dataplan_env/HouseholdRobot-v0"
DEFAULT_HUMAN = "collaborative"
"""The human model of :class:`HouseholdRobotEnv` when ``human=`` is not given: it follows a published plan
and otherwise plans and does its own tasks, so a robot that publishes none (a learned one) still has a
working partner."""


def env(**kwargs: Any) -> Any:
    """PettingZoo's module convention: ``household-v0`` as an order-enforced AEC env."""
    return make("household-v0", **kwargs)


def parallel_env(env_id: str = "household-v0", **kwargs: Any) -> Any:
    """The parallel API: ``step({"robot": a, "human": b})`` runs one cycle."""
    return aec_to_parallel(make(env_id, **kwargs))


class HouseholdRobotEnv(gymnasium.Env):
    """Single-agent robot env: ``step(robot_action)`` runs one cycle with the human model choosing too.

    ``human`` is a registered name or a model object (default :data:`DEFAULT_HUMAN`, ``"collaborative"``);
    the robot's plan, if any, reaches it through ``env.unwrapped.publish_plan(shared_plan)``.  Learning options:

    * ``observation``: ``"dict"`` (default, ``{"observation", "action_mask"}``) or ``"flat"`` (a Box:
      the AEC observation, then the multi-hot of the episode's goal tasks over ``goal_tasks``).
    * ``reward``: ``"sparse"`` (default, the paper's) or ``"shaped"`` (plus ``shaping`` times the change
      of :meth:`~dataplan_env.env.episode.Episode.goal_progress`, a potential: the best policy is the same).
    * ``goals`` (a list of goals, each a task id or a list of them), ``start_places`` (``{actor: [places]}``
      or ``{actor: "all"}``), ``pickup_failure_probs`` (a list): one of each drawn per ``reset``.
    * ``skip_busy``: one step runs cycles until the robot has a choice (its only legal action is ``wait``
      while its action runs), so a step is one decision.
    """

    metadata: dict[str, Any] = {"render_modes": ["rgb_array", "ansi"], "render_fps": 4}  # noqa: RUF012 - Env declares it

    def __init__(self, env_id: str = "household-v0", human: str | Policy = DEFAULT_HUMAN,
                 render_mode: str | None = None, *, observation: str = "dict", reward: str = "sparse",
                 shaping: float = 1.0, goals: Any = None, start_places: Any = None,
                 pickup_failure_probs: Any = None, skip_busy: bool = False, **kwargs: Any):
        kwargs.setdefault("illegal_action", "wait")
        self.observation_kind = choice(observation, "observation", OBSERVATIONS)
        self.reward_kind = choice(reward, "reward", REWARDS)
        self.shaping, self.skip_busy = float(shaping), bool(skip_busy)
        self.human: Policy = make_human(human)
        self.render_mode = render_mode
        self._env_id, self._kwargs = env_id, kwargs
        self._cache: dict[Any, Any] = {}
        self.aec = self._inner({})
        household = self.aec.episode.base_household
        if goals is not None and "tasks" in kwargs:
            raise OptionError("give tasks=... (one goal) or goals=... (a list drawn from), not both")
        self.variety = Variety.build(household, goals, start_places, pickup_failure_probs)
        self.goal_encoding = GoalEncoding(household)
        self.goal_tasks = self.goal_encoding.tasks
        self._goal = self.goal_encoding.encode(self.aec.config.tasks)
        self.action_space = self.aec.action_space("robot")
        inner = self.aec.observation_space("robot")
        self._obs_size = inner["observation"].shape[0]
        self.observation_space = inner if self.observation_kind == "dict" else spaces.Box(
            0.0, 1.0, (self._obs_size + self.goal_encoding.size,), dtype=np.float32)

    def _inner(self, drawn: dict[str, Any]) -> Any:
        """The AEC env of one drawn configuration (made once, then reused)."""
        key = tuple(sorted((k, repr(v)) for k, v in drawn.items()))
        if key not in self._cache:
            kwargs = {**self._kwargs, **drawn}
            if "starts" in drawn:
                kwargs["starts"] = {**self._kwargs.get("starts", {}), **drawn["starts"]}
            aec = make_raw(self._env_id, human=self.human, render_mode=self.render_mode, **kwargs)
            first = next(iter(self._cache.values()), aec)
            if aec.observation_space("robot") != first.observation_space("robot"):
                raise OptionError(f"the drawn configuration {drawn} changes the observation space; vary only "
                                 "tasks, start places and failure probabilities within one household")
            self._cache[key] = aec
        return self._cache[key]

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None
              ) -> tuple[Any, dict[str, Any]]:
        super().reset(seed=seed)
        drawn = self.variety.draw(self.np_random)
        self.aec = self._inner(drawn)
        self._goal = self.goal_encoding.encode(self.aec.config.tasks)
        episode_seed = seed if seed is not None else int(self.np_random.integers(2**63 - 1))
        self.aec.reset(seed=episode_seed)
        self.human.reset(policy_rngs(episode_seed)["human"], self.aec.view("human"))
        self._progress = self.aec.episode.goal_progress()
        return self._observe(), dict(self.aec.infos["robot"])

    def step(self, action: Any) -> tuple[Any, float, bool, bool, dict[str, Any]]:
        aec = self.aec
        total = self._cycle(action)
        while self.skip_busy and not (aec.terminations["robot"] or aec.truncations["robot"]) \
                and int(aec.episode.mask("robot").sum()) == 1:
            total += self._cycle(0)
        if self.reward_kind == "shaped":
            progress = aec.episode.goal_progress()
            total += self.shaping * (progress - self._progress)
            self._progress = progress
        return (self._observe(), total, aec.terminations["robot"], aec.truncations["robot"],
                dict(aec.infos["robot"]))

    def _cycle(self, action: Any) -> float:
        aec = self.aec
        aec.step(action)
        aec.step(int(self.human.act(aec.observe("human"), aec.infos["human"])))
        return float(aec.rewards["robot"])

    def _observe(self) -> Any:
        observed = self.aec.observe("robot")
        if self.observation_kind == "dict":
            return observed
        return np.concatenate([observed["observation"], self._goal])

    def action_masks(self) -> np.ndarray:
        """The robot's legal actions now, as a bool array (index 0 = wait; sb3-contrib's convention)."""
        return self.aec.episode.mask("robot").astype(bool)

    def render(self) -> np.ndarray | str | None:
        return self.aec.render()

    def close(self) -> None:
        for aec in self._cache.values():
            aec.close()

    def publish_plan(self, plan: SharedPlan) -> None:
        self.aec.publish_plan(plan)

    def action_index(self, name: str) -> int:
        return self.aec.action_index("robot", name)

    def action_name(self, index: int) -> str:
        return self.aec.action_name("robot", index)


register_gymnasium()
