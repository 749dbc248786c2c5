"""The learning options of the Gymnasium robot env: what varies across seeds, the goal encoding, the reward.

:class:`Variety` says what each ``reset`` samples (a goal from a list, start places, a pick-up failure
probability); :class:`GoalEncoding` turns a goal into the multi-hot vector a flat observation carries.
Both are built and validated once, where the env is made, so a wrong value fails before training starts.
"""

from __future__ import annotations

import numbers
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from dataplan_env.constants import ACTORS
from dataplan_env.env.config import OptionError
from dataplan_env.household import Household
from dataplan_env.names import did_you_mean

OBSERVATIONS = ("dict", "flat")
"""``observation="dict"``: the AEC's ``{"observation", "action_mask"}``; ``"flat"``: one Box, the AEC
observation followed by the goal's multi-hot (the mask comes from ``action_masks()``)."""
REWARDS = ("sparse", "shaped")
"""``reward="sparse"``: the paper's (+1 per task done, -time_cost per second); ``"shaped"``: plus
``shaping * (progress after - progress before)`` of :meth:`Episode.goal_progress` (potential-based)."""


def choice(value: str, name: str, valid: Sequence[str]) -> str:
    if value not in valid:
        raise OptionError(f"{name} must be one of {', '.join(valid)}, got {value!r}.{did_you_mean(str(value), valid)}")
    return value


@dataclass(frozen=True)
class Variety:
    """What ``reset`` draws from the env's generator (each ``None``: the env's fixed value)."""

    goals: tuple[tuple[str, ...], ...] | None = None  # each goal a tuple of task ids
    starts: Mapping[str, tuple[str, ...]] | None = None  # actor -> places one is drawn from
    pickup_failure_probs: tuple[float, ...] | None = None

    @classmethod
    def build(cls, household: Household, goals: Any, starts: Any, probs: Any) -> Variety:
        from dataplan_env.tasks import instance_by_id

        parsed_goals = None
        if goals is not None:
            if isinstance(goals, str) or not isinstance(goals, Sequence) or not goals:
                raise OptionError(f"goals must be a non-empty list of goals (a task id or a list of them), "
                                  f"got {goals!r}")
            parsed_goals = tuple((g,) if isinstance(g, str) else tuple(g) for g in goals)
            for goal in parsed_goals:
                for task in goal:
                    instance_by_id(household, task)  # raises with the valid task ids
        parsed_starts = None
        if starts is not None:
            if not isinstance(starts, Mapping):
                raise OptionError(f"start_places must map an actor to a list of places, got {starts!r}")
            parsed_starts = {}
            for actor, places in starts.items():
                if actor not in ACTORS:
                    raise OptionError(f"start_places: unknown actor {actor!r}.{did_you_mean(str(actor), ACTORS)}")
                places = household.place_names if places == "all" else places
                if isinstance(places, str) or not isinstance(places, Sequence) or not places:
                    raise OptionError(f"start_places[{actor!r}] must be a non-empty list of places or 'all', "
                                      f"got {places!r}")
                for place in places:
                    household.place(place)  # raises with the valid place names
                parsed_starts[actor] = tuple(places)
        parsed_probs = None
        if probs is not None:
            if isinstance(probs, str) or not isinstance(probs, Sequence) or not probs or not all(
                    isinstance(p, numbers.Real) and not isinstance(p, bool) and 0.0 <= float(p) <= 1.0
                    for p in probs):
                raise OptionError(f"pickup_failure_probs must be a non-empty list of probabilities in [0, 1], "
                                  f"got {probs!r}")
            parsed_probs = tuple(float(p) for p in probs)
        return cls(parsed_goals, parsed_starts, parsed_probs)

    def draw(self, rng: np.random.Generator) -> dict[str, Any]:
        """The make() keywords of one episode (only those that vary)."""
        drawn: dict[str, Any] = {}
        if self.goals is not None:
            drawn["tasks"] = self.goals[int(rng.integers(len(self.goals)))]
        if self.starts is not None:
            drawn["starts"] = {a: places[int(rng.integers(len(places)))] for a, places in self.starts.items()}
        if self.pickup_failure_probs is not None:
            probs = self.pickup_failure_probs
            drawn["pickup_failure_prob"] = probs[int(rng.integers(len(probs)))]
        return drawn


class GoalEncoding:
    """A goal as a multi-hot vector over the household's task instances (in ``dataplan tasks`` order)."""

    def __init__(self, household: Household):
        from dataplan_env.tasks.catalogue import instances

        self.tasks = tuple(i.instance for i in instances(household))
        self._slot = {t: k for k, t in enumerate(self.tasks)}
        self._household = household

    @property
    def size(self) -> int:
        return len(self.tasks)

    def encode(self, goal: Sequence[str]) -> np.ndarray:
        from dataplan_env.tasks import instance_by_id

        vector = np.zeros(self.size, dtype=np.float32)
        for task in goal:
            vector[self._slot[instance_by_id(self._household, task).instance]] = 1.0
        return vector
