"""The household model: frozen dataclasses for a house and the vocabulary its files may use.

A :class:`Household` is a frozen description of a house: rooms and doors (the floor plan), immobile
receptacles (places) with poses, mobile receptacles (containers), objects, the initial situation and
where each actor starts.  :mod:`dataplan_env.household.loader` builds one from a TOML file.
"""

from __future__ import annotations

import hashlib
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path
from typing import Any

from dataplan_env.errors import BadInputError
from dataplan_env.names import did_you_mean

FACINGS = ("north", "south", "east", "west")
ITEM_TYPES = (
    "food", "fruit", "vegetable", "drink", "clothes", "electronics", "medicine", "tool", "decoration",
    "stationery", "plant",
)
OBJECT_PROPS = (
    "boilable", "fryable", "toastable", "bakeable", "sliceable", "peelable", "rinsable", "pourable", "brewable",
    "steepable", "candle", "fragile", "heavy", "large", "fixed", "vacuum-cleaner", "mop-tool", "broom", "cloth", "duster",
    "extinguisher", "lighter", "cling-film",
)
ROOM_NAMES = ("kitchen", "livingroom", "bathroom", "storeroom")
SCENARIO_KINDS = ("anticipation", "preference-change")
SITUATION_KEYS = ("dirty", "uncharged", "leftover", "dirty_rooms", "unavailable")
"""The keys a scenario's ``situation`` table may use."""


class HouseholdError(BadInputError, ValueError):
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
    accepts: tuple[str, ...]  # item types, "container", or container kinds (laundry_basket)

    def takes(self, item: Item) -> bool:
        """Whether ``item`` can be put on this place (its type, or a container's kind, is accepted)."""
        return item.type in self.accepts or (item.kind is not None and item.kind in self.accepts)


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
    holds: tuple[str, ...] = ()  # containers: item types and container kinds they can hold
    flags: tuple[str, ...] = ()  # containers: tableware, drinkware, pot, pan, tray

    @property
    def pickable(self) -> bool:
        return "fixed" not in self.props

    @property
    def two_handed(self) -> bool:
        """Heavy or large things (the tray, the laundry basket, the vacuum cleaner) take both hands."""
        return "heavy" in self.props or "large" in self.props

    def fits_in(self, container: Item) -> bool:
        """Whether this item can go into ``container`` (its type, or its container kind, is held)."""
        return self.name != container.name and (
            self.type in container.holds or (self.kind is not None and self.kind in container.holds))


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
class Situation:
    """Validated situation facts of a scenario (object and room names of one household).

    See :mod:`dataplan_env.situation` for what each key means and the functions that apply it.
    """

    dirty: tuple[str, ...] = ()
    uncharged: tuple[str, ...] = ()
    leftover: tuple[str, ...] = ()
    dirty_rooms: tuple[str, ...] = ()
    unavailable: tuple[str, ...] = ()

    @classmethod
    def from_mapping(
        cls, data: Mapping[str, Any] | Situation | None, household: Household, where: str = "situation",
        source: str | None = None,
    ) -> Situation:
        """Read and validate a ``situation`` table; errors name the key or name and list valid choices.

        ``source`` starts every error message (default: the household's name).
        """
        prefix = source or household.name
        if data is None:
            return cls()
        if isinstance(data, Situation):
            data = {key: getattr(data, key) for key in SITUATION_KEYS}
        if not isinstance(data, Mapping):
            raise HouseholdError(f"{prefix}: {where} must be a table, got {data!r}")
        for key in data:
            if key not in SITUATION_KEYS:
                raise HouseholdError(
                    f"{prefix}: {where}: unknown key '{key}'.{did_you_mean(str(key), SITUATION_KEYS)}"
                )
        valid = _situation_names(household)
        values: dict[str, tuple[str, ...]] = {}
        for key in SITUATION_KEYS:
            raw = data.get(key, ())
            if isinstance(raw, str | bytes) or not isinstance(raw, Iterable):
                raise HouseholdError(f"{prefix}: {where}: '{key}' must be a list of names, got {raw!r}")
            names = tuple(raw)
            for name in names:
                if not isinstance(name, str) or name not in valid[key]:
                    raise HouseholdError(
                        f"{prefix}: {where}: '{key}' names {name!r}.{did_you_mean(str(name), valid[key])}"
                    )
            values[key] = names
        return cls(**values)

    @property
    def empty(self) -> bool:
        """True when the situation adds nothing."""
        return not any(getattr(self, key) for key in SITUATION_KEYS)

    def as_dict(self) -> dict[str, list[str]]:
        """The non-empty keys as a JSON-friendly dict."""
        return {key: list(getattr(self, key)) for key in SITUATION_KEYS if getattr(self, key)}


def _situation_names(household: Household) -> dict[str, list[str]]:
    """The names each situation key may use in ``household``."""
    items = household.items
    return {
        "dirty": [i.name for i in items if i.type == "clothes" or "tableware" in i.flags],
        "uncharged": [i.name for i in items if i.type == "electronics"],
        "leftover": [i.name for i in items if i.type in ("food", "fruit", "vegetable")],
        "dirty_rooms": list(household.room_names),
        "unavailable": list(household.item_names),
    }


@dataclass(frozen=True)
class Routine:
    """A prior observation of the user's task pattern (few-shot context for anticipation)."""

    id: str
    time_of_day: str  # "HH:MM"
    description: str
    tasks: tuple[str, ...]  # task instance ids, in order


@dataclass(frozen=True)
class Scenario:
    """One ``[[scenarios]]`` entry, validated by the loader.

    ``kind = "anticipation"``: the user has just done ``just_done`` at ``time_of_day``; ``situation``
    holds extra facts and ``expected`` the authored next tasks.  ``kind = "preference-change"``: at
    ``time_of_day`` the user says ``utterance`` during scenario ``after`` (its predecessor, see
    :meth:`Household.predecessor`) and the true tasks become ``expected``.
    """

    id: str
    kind: str  # one of SCENARIO_KINDS
    time_of_day: str  # "HH:MM"
    expected: tuple[str, ...] = ()  # task instance ids
    expected_source: str = ""
    description: str = ""
    just_done: tuple[str, ...] = ()
    requirements: tuple[str, ...] = ()
    situation: Situation = field(default_factory=Situation)
    after: str | None = None  # preference changes: the anticipation scenario interrupted
    utterance: str | None = None  # preference changes: what the user says

    @property
    def minutes(self) -> int:
        """``time_of_day`` as minutes after midnight."""
        hours, minutes = self.time_of_day.split(":")
        return int(hours) * 60 + int(minutes)

    def as_dict(self) -> dict[str, Any]:
        """The scenario as a JSON-friendly dict of the fields its kind uses."""
        out: dict[str, Any] = {"id": self.id, "kind": self.kind, "time_of_day": self.time_of_day}
        if self.kind == "preference-change":
            out |= {"after": self.after, "utterance": self.utterance}
        else:
            out |= {"just_done": list(self.just_done), "description": self.description,
                    "requirements": list(self.requirements), "situation": self.situation.as_dict()}
        return out | {"expected": list(self.expected), "expected_source": self.expected_source}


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
    routines: tuple[Routine, ...] = ()
    scenarios: tuple[Scenario, ...] = ()
    source: Path | None = None
    # {actor: {place: (x, y)}} standing points that replace the default approach points [m]
    # (:func:`dataplan_env.household.standing.spaced`: separate standing slots for two bodies)
    stands: Mapping[str, Mapping[str, tuple[float, float]]] = field(default_factory=dict)
    spacing: float = 0.0  # [m] the clearance two bodies keep (slots, places as resources); 0: none

    @cached_property
    def fingerprint(self) -> str:
        """A digest of everything that shapes geometry, grounding and costs (not the name, description,
        routines or scenarios): two households plan and move alike iff their fingerprints match."""
        content: tuple[object, ...] = (self.size, self.rooms, self.doors, self.places, self.obstacles, self.items,
                                       self.initial, sorted(self.actors.items()))
        if self.stands or self.spacing:  # only when set: households without slots keep their digests (and caches)
            content += (sorted((a, sorted(m.items())) for a, m in self.stands.items()), self.spacing)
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

    def scenario(self, scenario_id: str) -> Scenario:
        """The scenario with this id; an unknown id lists the valid ones."""
        for s in self.scenarios:
            if s.id == scenario_id:
                return s
        if not self.scenarios:
            raise HouseholdError(f"{self.name} defines no [[scenarios]]; pass tasks=[...] instead")
        ids = [s.id for s in self.scenarios]
        raise HouseholdError(f"{self.name} has no scenario '{scenario_id}'.{did_you_mean(str(scenario_id), ids)}")

    def scenarios_of(self, kind: str | None = None) -> tuple[Scenario, ...]:
        """The scenarios of one ``kind`` (``anticipation`` / ``preference-change``), or all."""
        return tuple(s for s in self.scenarios if kind is None or s.kind == kind)

    def predecessor(self, scenario_id: str) -> Scenario | None:
        """The anticipation scenario a preference change follows (``None`` for an anticipation scenario).

        The one place that resolves ``after``: an episode or a prompt of a preference change starts in
        its predecessor's situation, and the change's utterance comes later.
        """
        s = self.scenario(scenario_id)
        return None if s.after is None else self.scenario(s.after)

    def opening_scenario(self, scenario_id: str) -> Scenario:
        """The anticipation scenario an episode of ``scenario_id`` starts in: its predecessor, or itself."""
        return self.predecessor(scenario_id) or self.scenario(scenario_id)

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
