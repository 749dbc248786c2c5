"""Households as data: the model (:mod:`.model`) and the validating loader (:mod:`.loader`)."""

from dataplan_env.household.loader import load_household, parse_household
from dataplan_env.household.model import (
    ACTORS,
    FACINGS,
    ITEM_TYPES,
    OBJECT_PROPS,
    ROOM_NAMES,
    ActorSpec,
    Door,
    Household,
    HouseholdError,
    Initial,
    Item,
    Obstacle,
    Place,
    Room,
)

__all__ = ["ACTORS", "FACINGS", "ITEM_TYPES", "OBJECT_PROPS", "ROOM_NAMES", "ActorSpec", "Door", "Household",
           "HouseholdError", "Initial", "Item", "Obstacle", "Place", "Room", "load_household", "parse_household"]
