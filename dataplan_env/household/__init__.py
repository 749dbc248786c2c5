"""Households as data: the model (:mod:`.model`), the validation layer (:mod:`.reader`) and the
validating loader (:mod:`.loader`, :mod:`.scenarios`)."""

from os import PathLike
from pathlib import Path

from dataplan_env.constants import ACTORS
from dataplan_env.household.loader import load_household, parse_household
from dataplan_env.household.model import (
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
           "parse_household", "resolve_household"]


def resolve_household(spec: "Household | str | PathLike[str]") -> Household:
    """A :class:`Household` value as is, else the bundled household of that name or the file at that path.

    Resolve once at the edge (``make``, a command, a benchmark) and hand the value on.
    """
    if isinstance(spec, Household):
        return spec
    if not isinstance(spec, str | PathLike):
        raise TypeError(f"a household is a name, a path to a .toml file or a Household, got {type(spec).__name__}")
    return load_household(spec if isinstance(spec, str) else Path(spec))
