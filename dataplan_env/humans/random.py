"""The random human: uniform over the actions its mask allows (``wait`` included), seeded."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    from dataplan_env.env.view import EnvView


class RandomHuman:
    name = "random"

    def __init__(self) -> None:
        self._rng = np.random.default_rng(0)

    def reset(self, rng: np.random.Generator, env_view: EnvView) -> None:
        self._rng = rng

    def act(self, observation: dict[str, np.ndarray], info: dict[str, Any]) -> int:
        legal = np.flatnonzero(observation["action_mask"])
        return int(legal[self._rng.integers(len(legal))])
