"""The household model: frozen dataclasses for a house and the vocabulary its files may use.

A :class:`Household` is a frozen description of a house: rooms and doors (the floor plan), immobile
receptacles (places) with poses, mobile receptacles (containers), objects, the initial situation and
where each actor starts.  :mod:`dataplan_env.household.loader` builds one from a TOML file.
"""

from __future__ import annotations

import hashlib
from collections.abc import Mapping
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path
from typing import Any

from dataplan_env.names import did_you_mean

ACTORS = ("robot", "human")
FACINGS = ("north", "south", "east", "west")
ITEM_TYPES = (
    "food", "fruit", "vegetable", "drink", "clothes", "electronics", "medicine", "tool", "decoration",
    "stationery", "plant",
)
OBJECT_PROPS = (
    "boilable", "fryable", "toastable", "bakeable", "sliceable", "peelable", "rinsable", "pourable", "brewable",
    "steepable", "candle", "fragile", "heavy", "fixed", "vacuum-cleaner", "mop-tool", "broom", "cloth", "duster",
    "extinguisher", "lighter", "cling-film",
)
ROOM_NAMES = ("kitchen", "livingroom", "bathroom", "storeroom")


class HouseholdError(ValueError):
    """A household file is malformed; the message names the entry and the valid choices."""


@dataclass(frozen=True)
class Room:
    name: str
    bounds: tuple[float, float, float, float]  # xmin, ymin, xmax, ymax [m]


@dataclass(frozen=True)
class Door:
    between: tuple[str, str]
    center: tuple[float, float]  # [m]
    width: float  # [m]


@dataclass(frozen=True)
class Place:
    """An immobile receptacle (furniture or appliance)."""

    name: str
    kind: str
    room: str
    center: tuple[float, float]  # [m]
    size: tuple[float, float]  # width along x, depth along y [m]
    facing: str
    openable: bool
    appliance: bool
    flags: tuple[str, ...]
    accepts: tuple[str, ...]


@dataclass(frozen=True)
class Obstacle:
    name: str
    room: str
    center: tuple[float, float]
    size: tuple[float, float]


@dataclass(frozen=True)
class Item:
    """A mobile thing: an object (``type`` is an item type) or a container (``type == "container"``)."""

    name: str
    type: str
    kind: str | None  # container kind (plate, pot, ...) or None for objects
    on: str | None  # initial place
    inside: str | None  # initial container
    props: tuple[str, ...]
    holds: tuple[str, ...] = ()  # containers: item types they can hold
    flags: tuple[str, ...] = ()  # containers: tableware, drinkware, pot, pan, tray

    @property
    def pickable(self) -> bool:
        return "fixed" not in self.props


@dataclass(frozen=True)
class Initial:
    dirty: tuple[str, ...] = ()
    uncharged: tuple[str, ...] = ()
    leftover: tuple[str, ...] = ()
    remaining: tuple[str, ...] = ()
    dusty: tuple[str, ...] = ()
    dirty_rooms: tuple[str, ...] = ()
    fire_hazard: str | None = None
    decorations: Mapping[str, str] = field(default_factory=dict)


@dataclass(frozen=True)
class ActorSpec:
    name: str
    start: str  # place name
    radius: float  # [m]


@dataclass(frozen=True)
class Household:
    name: str
    description: str
    size: tuple[float, float]
    rooms: tuple[Room, ...]
    doors: tuple[Door, ...]
    places: tuple[Place, ...]
    obstacles: tuple[Obstacle, ...]
    items: tuple[Item, ...]
    initial: Initial
    actors: Mapping[str, ActorSpec]
    routines: tuple[Mapping[str, Any], ...] = ()
    scenarios: tuple[Mapping[str, Any], ...] = ()
    source: Path | None = None

    @cached_property
    def fingerprint(self) -> str:
        """A digest of everything that shapes geometry, grounding and costs (not the name, description,
        routines or scenarios): two households plan and move alike iff their fingerprints match."""
        content = (self.size, self.rooms, self.doors, self.places, self.obstacles, self.items, self.initial,
                   sorted(self.actors.items()))
        return hashlib.sha256(repr(content).encode()).hexdigest()[:16]

    def place(self, name: str) -> Place:
        for p in self.places:
            if p.name == name:
                return p
        raise HouseholdError(f"{self.name}: unknown place '{name}'.{did_you_mean(name, self.place_names)}")

    def item(self, name: str) -> Item:
        for i in self.items:
            if i.name == name:
                return i
        raise HouseholdError(f"{self.name}: unknown object '{name}'.{did_you_mean(name, self.item_names)}")

    @property
    def place_names(self) -> tuple[str, ...]:
        return tuple(p.name for p in self.places)

    @property
    def item_names(self) -> tuple[str, ...]:
        return tuple(i.name for i in self.items)

    @property
    def room_names(self) -> tuple[str, ...]:
        return tuple(r.name for r in self.rooms)

    def places_in(self, room: str) -> tuple[Place, ...]:
        return tuple(p for p in self.places if p.room == room)

    def containers(self, kind: str | None = None) -> tuple[Item, ...]:
        return tuple(i for i in self.items if i.type == "container" and (kind is None or i.kind == kind))

    def places_with(self, flag: str) -> tuple[Place, ...]:
        return tuple(p for p in self.places if flag in p.flags)
