"""The idle human: always waits (the robot works alone)."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    from dataplan_env.env.view import EnvView


class IdleHuman:
    name = "idle"

    def reset(self, rng: np.random.Generator, env_view: EnvView) -> None:
        pass

    def act(self, observation: dict[str, np.ndarray], info: dict[str, Any]) -> int:
        return 0
