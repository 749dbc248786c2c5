"""Both agents with the same spaces, for multi-agent learning libraries: :func:`padded_parallel_env`.

PettingZoo's parallel API over ``household-v0`` where the robot and the human share one observation
space and one action space (SuperSuit's ``pettingzoo_env_to_vec_env_v1`` and parameter-sharing MARL
code need that):

* observation: a Box, ``[AEC observation | goal multi-hot | agent one-hot (robot, human)]``;
* action: ``Discrete(max(n_robot, n_human))``; an agent's padded indices (and any masked-out action) are
  ``wait``; ``infos[agent]["action_mask"]`` is the padded int8 mask (PettingZoo's convention for a
  mask beside a Box observation).

The human is an agent here (no human model inside); ``human=`` is not accepted.
"""

from __future__ import annotations

from typing import Any, ClassVar

import numpy as np
from gymnasium import spaces
from pettingzoo import ParallelEnv

from dataplan_env.constants import ACTORS
from dataplan_env.env.registry import make_raw
from dataplan_env.learning import GoalEncoding


def padded_parallel_env(env_id: str = "household-v0", **kwargs: Any) -> PaddedParallelEnv:
    """``household-v0`` (or ``env_id``) with shared, padded spaces; keywords as :func:`dataplan_env.make`."""
    return PaddedParallelEnv(env_id, **kwargs)


class PaddedParallelEnv(ParallelEnv):
    metadata: ClassVar[dict[str, Any]] = {"render_modes": ["rgb_array", "ansi"], "name": "household_padded_v0",
                                          "render_fps": 4}

    def __init__(self, env_id: str = "household-v0", **kwargs: Any):
        if "human" in kwargs:
            raise ValueError("padded_parallel_env drives both agents; drop human= (it sets the human model of "
                             "the single-agent env)")
        kwargs.setdefault("illegal_action", "wait")
        self.aec = make_raw(env_id, **kwargs)
        self.render_mode = self.aec.render_mode
        self.possible_agents = list(ACTORS)
        self.agents: list[str] = []
        self._counts = {a: int(self.aec.action_space(a).n) for a in ACTORS}
        self._n = max(self._counts.values())
        encoding = GoalEncoding(self.aec.episode.base_household)
        self._goal = encoding.encode(self.aec.config.tasks)
        self._ids = {a: np.eye(len(ACTORS), dtype=np.float32)[k] for k, a in enumerate(ACTORS)}
        size = self.aec.episode.observer.obs_size + encoding.size + len(ACTORS)
        self._obs_space = spaces.Box(0.0, 1.0, (size,), dtype=np.float32)
        self._act_space = spaces.Discrete(self._n)

    def observation_space(self, agent: str) -> spaces.Box:
        return self._obs_space

    def action_space(self, agent: str) -> spaces.Discrete:
        return self._act_space

    def reset(self, seed: int | None = None, options: dict[str, Any] | None = None
              ) -> tuple[dict[str, np.ndarray], dict[str, dict[str, Any]]]:
        self.aec.reset(seed=seed)
        self.agents = list(ACTORS)
        return {a: self._observe(a) for a in self.agents}, {a: self._info(a) for a in self.agents}

    def step(self, actions: dict[str, Any]) -> tuple[dict[str, np.ndarray], dict[str, float], dict[str, bool],
                                                     dict[str, bool], dict[str, dict[str, Any]]]:
        aec = self.aec
        for agent in ACTORS:
            k = int(actions.get(agent, 0))
            if not 0 <= k < self._n:
                raise ValueError(f"{agent}: action {k} is not in Discrete({self._n})")
            aec.step(k if k < self._counts[agent] else 0)  # a padded index is a wait
        obs = {a: self._observe(a) for a in ACTORS}
        rewards = {a: float(aec.rewards[a]) for a in ACTORS}
        terms = {a: bool(aec.terminations[a]) for a in ACTORS}
        truncs = {a: bool(aec.truncations[a]) for a in ACTORS}
        infos = {a: self._info(a) for a in ACTORS}
        if any(terms.values()) or any(truncs.values()):
            self.agents = []
        return obs, rewards, terms, truncs, infos

    def _observe(self, agent: str) -> np.ndarray:
        return np.concatenate([self.aec.observe(agent)["observation"], self._goal, self._ids[agent]])

    def _info(self, agent: str) -> dict[str, Any]:
        mask = np.zeros(self._n, dtype=np.int8)
        mask[: self._counts[agent]] = self.aec.episode.mask(agent)
        return {**self.aec.infos[agent], "action_mask": mask}

    def action_masks(self, agent: str) -> np.ndarray:
        """``agent``'s padded mask as a bool array."""
        return self._info(agent)["action_mask"].astype(bool)

    def state(self) -> np.ndarray:
        return self.aec.state()

    @property
    def state_space(self) -> spaces.Box:
        return self.aec.state_space

    def render(self) -> Any:
        return self.aec.render()

    def close(self) -> None:
        self.aec.close()
