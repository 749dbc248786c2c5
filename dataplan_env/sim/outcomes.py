"""Outcomes: which of the human's pick-up attempts fail (decided when they start), and the rule that
says whether an executor's reported outcome stands (:func:`outcome_disagrees`)."""

from __future__ import annotations

import numpy as np

from dataplan_env.errors import InternalError
from dataplan_env.sim.base import Outcome

FAILURE_SOURCES = ("episode", "physics")
"""Who decides an action's outcome: the episode's outcome model (the executor must act out exactly that)
or the executor (physics; its report stands)."""


class OutcomeMismatchError(InternalError, RuntimeError):
    """The executor reported a different outcome than the episode's outcome model intended."""


def outcome_disagrees(reported: Outcome, intended: Outcome, failure_source: str) -> bool:
    """The outcome rule: with ``failure_source="episode"`` an executor must report the intended outcome
    (anything else is a bug or an embodiment that could not act it out); with ``"physics"`` its report
    stands.  The episode and the MuJoCo executor both apply it."""
    return failure_source == "episode" and reported is not intended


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
