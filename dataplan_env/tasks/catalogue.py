"""The task catalogue: 16 families, their instances in a household, and stable instance ids.

An instance id is the family id followed by its parameters, ``"prepare_food/breakfast/boiled_eggs"``;
the first instance listed for a family is its default.  Which instances a household offers follows
from what it contains (a dish needs its ingredients, a drink its bottle or machine).
"""

from __future__ import annotations

import tomllib
from dataclasses import dataclass
from functools import lru_cache
from typing import Any

from dataplan_env import paths
from dataplan_env.household import Household, HouseholdError
from dataplan_env.names import did_you_mean


class TaskError(HouseholdError):
    """A task name or parameter is unknown, or the household cannot pose that task."""


@dataclass(frozen=True, order=True)
class TaskInstance:
    """One concrete task: ``family`` id, full ``params`` and the stable ``instance`` id.

    ``given`` holds the parameters a free-text request stated explicitly ("" where it did not);
    scoring compares tasks on family plus the parameters both sides stated.
    """

    instance: str
    family: str
    params: tuple[str, ...]
    title: str
    given: tuple[str, ...] = ()

    def __str__(self) -> str:
        return self.title


@lru_cache(maxsize=1)
def task_data() -> dict[str, Any]:
    with open(paths.assets_dir() / "tasks.toml", "rb") as f:
        return tomllib.load(f)


def family_ids() -> tuple[str, ...]:
    return tuple(task_data()["families"])


def family_title(family: str) -> str:
    return task_data()["families"][family]["title"]


def _title(family: str, params: tuple[str, ...]) -> str:
    words = [p.replace("_", " ") for p in params]
    return family_title(family) + (f" ({', '.join(words)})" if words else "")


def make_instance(family: str, params: tuple[str, ...] = ()) -> TaskInstance:
    return TaskInstance("/".join((family, *params)), family, params, _title(family, params), params)


# What a dish's method needs besides its ingredients: a vessel kind, and places with these flags.
_VESSEL = {"boil": "pot", "fry": "pan", "bake": "tray", "slice": "bowl", "cereal": "bowl", "toast": None,
           "heat": "plate"}
_APPLIANCES = {"bake": ("oven",), "toast": ("toaster",), "slice": ("worksurface",), "heat": ("microwave",)}
_ALSO_NEEDS = {"peeled": ("worksurface",), "drained": ("sink",)}


def available_dishes(household: Household) -> list[str]:
    """Dishes the household has every ingredient, vessel and appliance for."""
    names = set(household.item_names) - set(household.initial.leftover)
    kinds = {c.kind for c in household.containers()}
    out = []
    for dish, spec in task_data()["dishes"].items():
        need = _VESSEL[spec["method"]]
        flags = _APPLIANCES.get(spec["method"], ()) + tuple(f for a in spec.get("also", ())
                                                           for f in _ALSO_NEEDS[a])
        if (set(spec["ingredients"]) <= names and (need is None or need in kinds)
                and all(household.places_with(f) for f in flags)):
            out.append(dish)
    return out


def available_drinks(household: Household) -> list[str]:
    out = []
    for drink in task_data()["values"]["drink"]:
        if drink not in household.item_names:
            continue
        item = household.item(drink)
        if "brewable" in item.props and not household.places_with("coffee-machine"):
            continue
        if "steepable" in item.props and not household.containers("kettle"):
            continue
        out.append(drink)
    return out


def cleaning_methods(household: Household, room: str) -> list[str]:
    """The cleaning methods (``[methods]`` in tasks.toml) the household can apply to ``room``."""
    out = []
    for method, spec in task_data()["methods"].items():
        if "tool" in spec and not any(spec["tool"] in i.props for i in household.items):
            continue
        if "place" in spec and not any(p.kind == spec["place"] for p in household.places_in(room)):
            continue
        out.append(method)
    return out


def instances(household: Household) -> list[TaskInstance]:
    """Every task instance the household offers, each family's default first."""
    data = task_data()
    out: list[TaskInstance] = []
    for family in data["families"]:
        if family in ("prepare_food", "serve_food"):
            dishes = available_dishes(household)
            out += [make_instance(family, (data["dishes"][d]["meal"], d)) for d in dishes]
        elif family == "serve_drink":
            out += [make_instance(family, (d,)) for d in available_drinks(household)]
        elif family == "prepare_clothes":
            out += [make_instance(family, (o,)) for o in data["values"]["outfit"]
                    if f"{o}_clothes" in household.item_names]
        elif family == "clean_room":
            rooms = list(household.initial.dirty_rooms) + [r for r in household.room_names
                                                           if r not in household.initial.dirty_rooms]
            out += [make_instance(family, (r, m)) for r in rooms for m in cleaning_methods(household, r)]
        elif family == "extinguish_fire":
            if household.initial.fire_hazard:
                out.append(make_instance(family))
        else:
            out.append(make_instance(family))
    return out


def default_instance(household: Household, family: str) -> TaskInstance:
    for inst in instances(household):
        if inst.family == family:
            return inst
    raise TaskError(f"{household.name} offers no instance of '{family}'")


def instance_by_id(household: Household, instance: str) -> TaskInstance:
    """Look up an instance id (``"serve_drink/juice"``) or a bare family id (its default)."""
    offered = instances(household)
    for inst in offered:
        if inst.instance == instance:
            return inst
    if instance in family_ids():
        return default_instance(household, instance)
    raise TaskError(f"{household.name} has no task '{instance}'.{did_you_mean(instance, [i.instance for i in offered])}")
