"""The human-side outcome model: which of the human's pick-up attempts fail (decided when they start)."""

from __future__ import annotations

import numpy as np

from dataplan_env.sim.base import Outcome


class PickupOutcomes:
    """The human's first ``scheduled`` pick-up attempts fail, and those numbered in ``at`` (1 = the first),
    then each fails with ``probability`` (drawn from the episode's generator, so the seed decides)."""

    def __init__(self, scheduled: int, probability: float, at: tuple[int, ...] = ()):
        self.scheduled, self.probability, self.at = scheduled, probability, frozenset(at)
        self.left = scheduled
        self.attempts = 0

    def reset(self) -> None:
        self.left, self.attempts = self.scheduled, 0

    def draw(self, rng: np.random.Generator) -> Outcome:
        """The intended outcome of one human pick-up attempt."""
        self.attempts += 1
        if self.left > 0:
            self.left -= 1
            return Outcome.PICKUP_FAILED
        if self.attempts in self.at:
            return Outcome.PICKUP_FAILED
        if self.probability > 0.0 and rng.random() < self.probability:
            return Outcome.PICKUP_FAILED
        return Outcome.DONE
