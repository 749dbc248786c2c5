"""Action durations per actor and speed setting: the costs the planner minimises and the env's clock.

``duration(action)`` [s] follows ``assets/costs.toml``: travel is path length / speed, every other
action is a base time per actor scaled by the object factors (fragile, heavy), the action priority
(fetching is the robot's job) and, for cleaning, the room area.  Fast Downward gets integer tenths
of a second (:meth:`CostModel.tenths`); every ground action's tenths and seconds are tabled once in
:mod:`dataplan_env.symbolic.durations`, which the env, the planner and the benchmarks read.
"""

from __future__ import annotations

import tomllib
from collections.abc import Mapping
from dataclasses import dataclass
from functools import lru_cache
from typing import Any

from dataplan_env import paths
from dataplan_env.constants import DEFAULT_SETTING, SETTINGS
from dataplan_env.household import Household, HouseholdError
from dataplan_env.names import did_you_mean


@lru_cache(maxsize=1)
def cost_factors() -> dict[str, Any]:
    with open(paths.assets_dir() / "costs.toml", "rb") as f:
        return tomllib.load(f)


def check_setting(setting: str) -> str:
    if setting not in SETTINGS:
        raise HouseholdError(f"unknown speed setting '{setting}'.{did_you_mean(setting, SETTINGS)}")
    return setting


@dataclass(frozen=True)
class CostModel:
    """Durations for one household and speed setting.

    ``distances[actor][(from, to)]`` are path lengths [m] between places for that actor's radius.
    """

    household: Household
    setting: str
    distances: Mapping[str, Mapping[tuple[str, str], float]]

    def __post_init__(self) -> None:
        check_setting(self.setting)

    def speed(self, actor: str) -> float:
        """[m/s]"""
        return float(cost_factors()["speed"][self.setting][actor])

    def travel_time(self, actor: str, origin: str, target: str) -> float:
        """[s]"""
        if origin == target:
            return 0.0
        return max(self.distances[actor][(origin, target)] / self.speed(actor), 0.5)

    def base_time(self, schema: str, actor: str) -> float:
        """[s]; raises when the actor cannot do the action at all."""
        try:
            return float(cost_factors()["base"][schema][actor])
        except KeyError:
            raise KeyError(f"no duration for '{schema}' by {actor} in costs.toml") from None

    def duration(self, schema: str, args: tuple[str, ...]) -> float:
        """Duration [s] of a ground action ``schema args`` (``args[0]`` is the actor)."""
        actor = args[0]
        if schema == "move":
            return self.travel_time(actor, args[1], args[2])
        factors = cost_factors()
        seconds = self.base_time(schema, actor)
        subject = args[1]
        # not household.item(): its miss builds a did-you-mean message, 0.2 s over a grounding's places
        item = next((i for i in self.household.items if i.name == subject), None)
        if item is not None and schema in factors["handling"]["actions"]:
            if "fragile" in item.props:
                seconds *= float(factors["fragile"][actor])
            if "heavy" in item.props:
                seconds *= float(factors["heavy"][actor])
        if schema in factors["priority"]["actions"]:
            seconds *= float(factors["priority"][actor])
        if schema in factors["cleaning"]["actions"]:
            room = next(r for r in self.household.rooms if r.name == subject)
            x0, y0, x1, y1 = room.bounds
            seconds *= (x1 - x0) * (y1 - y0) / float(factors["cleaning"]["reference_area"])
        return seconds

    def tenths(self, schema: str, args: tuple[str, ...]) -> int:
        """Integer cost for Fast Downward: the duration in tenths of a second, at least 1 (the env's clock
        runs on the same numbers, ``tenths / 10`` [s], through :mod:`dataplan_env.symbolic.durations`)."""
        return max(1, round(self.duration(schema, args) * 10))


def cost_model_for(household: Household, setting: str = DEFAULT_SETTING, seed: int = 0) -> CostModel:
    """The cost model with travel distances from the household geometry (OMPL, cached on disk)."""
    from dataplan_env.layout import travel_distances

    return CostModel(household, check_setting(setting), travel_distances(household, seed))
