"""The scene part of an anticipation prompt: rooms, places, the objects on them and their states, and
the actors (where they are, what they hold), as JSON-ready values.  Items are placed by their outermost
container (containers nest and move with their contents)."""

from __future__ import annotations

import json
from typing import Any

from dataplan_env.household import Household
from dataplan_env.render import item_locations
from dataplan_env.symbolic.facts import fact, split_fact

__all__ = ["scene_description", "scene_json"]


def _item_states(household: Household, name: str, state: frozenset[str]) -> list[str]:
    item = household.item(name)
    ini = household.initial
    out = [
        p
        for p in ("dirty", "wet", "ironed", "boiled", "fried", "toasted", "baked", "sliced", "rinsed")
        if fact(p, name) in state
    ]
    if item.type == "electronics" and fact("charged", name) not in state:
        out.append("uncharged")
    if name in ini.dusty and fact("dusted", name) not in state:
        out.append("dusty")
    if name in ini.leftover and fact("disposed", name) not in state:
        out.append("leftover")
    fridge = [p.name for p in household.places if p.kind == "fridge"]
    if name in ini.remaining and not any(fact("on", name, f) in state for f in fridge):
        out.append("left out (belongs in the fridge)")
    out += [
        f"contains {split_fact(f)[1]}"
        for f in sorted(state)
        if f.startswith("(poured ") and split_fact(f)[2] == name
    ]
    return out


def scene_description(household: Household, fluents: frozenset[str]) -> dict[str, Any]:
    """The scene as a JSON-ready dict: rooms → places → objects → their states, plus the actors.

    ``{"rooms": {room: {"state": [...], "places": {place: {"state": [...], "objects": {obj: [...]}}}}},
    "actors": {actor: {"at": place, "holding": [...], "contents": {item: container}}}}`` ("contents":
    what is inside the containers the actor holds, only when there is any). Object states: dirty, wet, uncharged, dusty,
    leftover, cooked states, "contains <drink>", "in <container>"; room state: dirty (an initially dirty
    room not yet vacuumed or mopped), vacuumed, mopped; place state: on fire, switched on.
    """
    state = frozenset(fluents)
    where, carried = _locations(state)
    names = set(household.item_names)
    rooms: dict[str, Any] = {}
    for room in household.rooms:
        room_state = [s for s in ("vacuumed", "mopped") if fact(s, room.name) in state]
        if room.name in household.initial.dirty_rooms and not room_state:
            room_state = ["dirty"]
        places: dict[str, Any] = {}
        for place in household.places_in(room.name):
            place_state = [
                label
                for pred, label in (("on-fire", "on fire"), ("switched-on", "switched on"))
                if fact(pred, place.name) in state
            ]
            objects = {}
            for item in household.items:
                if item.name in names and where.get(item.name, ("", None))[0] == place.name:
                    states = _item_states(household, item.name, state)
                    inside = where[item.name][1]
                    objects[item.name] = ([f"in {inside}"] if inside else []) + states
            places[place.name] = {"state": place_state, "objects": objects}
        rooms[room.name] = {"state": room_state, "places": places}
    actors: dict[str, Any] = {}
    for f in sorted(state):
        parts = split_fact(f)
        if parts[0] == "at" and len(parts) == 3:
            actors.setdefault(parts[1], {"at": parts[2], "holding": []})
    for f in sorted(state):
        parts = split_fact(f)
        if parts[0] == "holding" and parts[1] in actors:
            actors[parts[1]]["holding"].append(parts[2])
    for name, (actor, container) in sorted(carried.items()):
        if actor in actors:  # inside something the actor holds: "contents": {item: its container}
            actors[actor].setdefault("contents", {})[name] = container
    return {"rooms": rooms, "actors": actors}


def _locations(state: frozenset[str]) -> tuple[dict[str, tuple[str, str | None]], dict[str, tuple[str, str]]]:
    """Where each item is: ``({item: (place, its container or None)}, {item: (actor, its container)})``.

    Containers nest (a plate in the tray) and move with their contents, so an item's place or holder is
    that of the outermost container; an item held directly is in neither map (see ``holding``).
    """
    located = item_locations(tuple(state))
    on, inside, held = ({i: w for i, (rel, w) in located.items() if rel == kind} for kind in ("on", "in", "holding"))
    where: dict[str, tuple[str, str | None]] = {item: (place, None) for item, place in on.items()}
    carried: dict[str, tuple[str, str]] = {}
    for item, container in inside.items():
        outer, seen = container, {item}
        while outer in inside and outer not in seen:  # a cycle cannot arise from the domain; guard anyway
            seen.add(outer)
            outer = inside[outer]
        if outer in on:
            where[item] = (on[outer], container)
        elif outer in held:
            carried[item] = (held[outer], container)
    return where, carried


def scene_json(household: Household, fluents: frozenset[str]) -> str:
    """:func:`scene_description` as one line of JSON (stable key order)."""
    return json.dumps(scene_description(household, fluents), ensure_ascii=False, separators=(", ", ": "))
