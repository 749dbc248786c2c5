"""The idle human: always waits (the robot works alone)."""

from __future__ import annotations

from typing import Any

import numpy as np


class IdleHuman:
    name = "idle"

    def reset(self, rng: np.random.Generator, env_view: Any) -> None:
        pass

    def act(self, observation: dict[str, np.ndarray], info: dict[str, Any]) -> int:
        return 0
