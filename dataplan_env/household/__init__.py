"""Households as data: the model (:mod:`.model`), the validation layer (:mod:`.reader`) and the
validating loader (:mod:`.loader`, :mod:`.scenarios`)."""

from dataplan_env.household.loader import load_household, parse_household
from dataplan_env.household.model import (
    ACTORS,
    FACINGS,
    ITEM_TYPES,
    OBJECT_PROPS,
    ROOM_NAMES,
    SCENARIO_KINDS,
    SITUATION_KEYS,
    ActorSpec,
    Door,
    Household,
    HouseholdError,
    Initial,
    Item,
    Obstacle,
    Place,
    Room,
    Routine,
    Scenario,
    Situation,
)
from dataplan_env.household.reader import LIMITS, HouseholdLimits

__all__ = ["ACTORS", "FACINGS", "ITEM_TYPES", "LIMITS", "OBJECT_PROPS", "ROOM_NAMES", "SCENARIO_KINDS",
           "SITUATION_KEYS", "ActorSpec", "Door", "Household", "HouseholdError", "HouseholdLimits", "Initial",
           "Item", "Obstacle", "Place", "Room", "Routine", "Scenario", "Situation", "load_household",
           "parse_household"]
