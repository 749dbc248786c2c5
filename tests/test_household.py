"""Tests of the household files and their loader (dataplan_env.household).

The floor-plan checks are plain Python over the loaded :class:`Household` (no geometry module), so a
layout mistake in a household file shows up here with the offending entry named.
"""

from __future__ import annotations

import copy
import itertools
import re
import tomllib
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest

from dataplan_env import paths
from dataplan_env.household import (
    ITEM_TYPES,
    ROOM_NAMES,
    Household,
    HouseholdError,
    Routine,
    Scenario,
    Situation,
    load_household,
    parse_household,
)
from dataplan_env.situation import situated_household
from dataplan_env.tasks.catalogue import instances

HOUSEHOLDS = ("household-1", "household-2")
FRONT = 0.8  # [m] free floor needed in front of a place's facing side (robot radius 0.3 + margin)
DOOR_CLEARANCE = 0.6  # [m] kept free of furniture on both sides of a door gap (a robot's diameter)
EPS = 1e-9

Box = tuple[float, float, float, float]  # xmin, ymin, xmax, ymax [m]


def raw(name: str) -> dict[str, Any]:
    """The parsed TOML of a household file (a fresh copy each call, safe to mutate)."""
    with open(paths.household_path(name), "rb") as f:
        return tomllib.load(f)


@pytest.fixture(params=HOUSEHOLDS)
def house(request: pytest.FixtureRequest) -> Household:
    return load_household(request.param)


# ------------------------------------------------------------------------------------- geometry helpers
def footprint(center: tuple[float, float], size: tuple[float, float]) -> Box:
    (cx, cy), (w, d) = center, size
    return (cx - w / 2, cy - d / 2, cx + w / 2, cy + d / 2)


def front_strip(box: Box, facing: str, depth: float = FRONT) -> Box:
    """The strip of floor ``depth`` deep in front of the ``facing`` side of ``box``."""
    x0, y0, x1, y1 = box
    return {"north": (x0, y1, x1, y1 + depth), "south": (x0, y0 - depth, x1, y0),
            "east": (x1, y0, x1 + depth, y1), "west": (x0 - depth, y0, x0, y1)}[facing]


def overlap(a: Box, b: Box) -> float:
    """Area of the intersection (0 when the boxes only touch)."""
    w = min(a[2], b[2]) - max(a[0], b[0])
    h = min(a[3], b[3]) - max(a[1], b[1])
    return w * h if w > EPS and h > EPS else 0.0


def inside(a: Box, b: Box) -> bool:
    return a[0] >= b[0] - EPS and a[1] >= b[1] - EPS and a[2] <= b[2] + EPS and a[3] <= b[3] + EPS


def shared_edge(a: Box, b: Box) -> tuple[str, float, float, float] | None:
    """``("v", x, ylo, yhi)`` or ``("h", y, xlo, xhi)``: the wall two rooms share, or None."""
    for c_a, c_b in ((a[2], b[0]), (a[0], b[2])):
        if abs(c_a - c_b) <= EPS and min(a[3], b[3]) - max(a[1], b[1]) > EPS:
            return ("v", c_a, max(a[1], b[1]), min(a[3], b[3]))
    for c_a, c_b in ((a[3], b[1]), (a[1], b[3])):
        if abs(c_a - c_b) <= EPS and min(a[2], b[2]) - max(a[0], b[0]) > EPS:
            return ("h", c_a, max(a[0], b[0]), min(a[2], b[2]))
    return None


def solids(h: Household) -> dict[str, Box]:
    """Every footprint in the house: places and obstacles."""
    out = {p.name: footprint(p.center, p.size) for p in h.places}
    out.update({o.name: footprint(o.center, o.size) for o in h.obstacles})
    return out


def door_zone(h: Household, door: Any) -> Box:
    kind, c, _, _ = shared_edge(*(room_box(h, r) for r in door.between))  # type: ignore[misc]
    half = door.width / 2
    if kind == "v":
        return (c - DOOR_CLEARANCE, door.center[1] - half, c + DOOR_CLEARANCE, door.center[1] + half)
    return (door.center[0] - half, c - DOOR_CLEARANCE, door.center[0] + half, c + DOOR_CLEARANCE)


def room_box(h: Household, name: str) -> Box:
    return next(r.bounds for r in h.rooms if r.name == name)


# ------------------------------------------------------------------------------------------ loading
def test_both_households_are_listed_and_load() -> None:
    assert set(HOUSEHOLDS) <= set(paths.household_names())
    for name in HOUSEHOLDS:
        h = load_household(name)
        assert h.name == name
        assert h.source is not None and h.source.name == f"{name}.toml"
        assert load_household(h.source) == h  # by path as well as by name


def test_names_are_unique_and_lower_case(house: Household) -> None:
    names = ([r.name for r in house.rooms] + list(house.place_names) + list(house.item_names)
             + [o.name for o in house.obstacles])
    assert len(names) == len(set(names)), sorted(n for n in names if names.count(n) > 1)
    for n in names:
        assert re.fullmatch(r"[a-z][a-z0-9_]*", n), n


def test_every_reference_is_valid(house: Household) -> None:
    h = house
    rooms, places = set(h.room_names), {p.name: p for p in h.places}
    items = {i.name: i for i in h.items}
    assert sorted(rooms) == sorted(ROOM_NAMES)
    for d in h.doors:
        assert set(d.between) <= rooms and d.between[0] != d.between[1], d
    for p in h.places:
        assert p.room in rooms, p.name
    for o in h.obstacles:
        assert o.room in rooms, o.name
    for i in h.items:
        assert (i.on is None) != (i.inside is None), i.name
        if i.on is not None:
            assert i.on in places, (i.name, i.on)
            assert places[i.on].takes(i), f"{i.on} does not accept {i.name} ({i.type})"
        else:
            holder = items[i.inside]  # type: ignore[index]
            assert holder.type == "container" and holder.on is not None, (i.name, i.inside)
            assert i.fits_in(holder), (i.name, holder.name)
        assert i.type in (*ITEM_TYPES, "container"), i.name
    ini = h.initial
    for n in ini.dirty:
        assert items[n].type == "clothes" or "tableware" in items[n].flags, n
    for n in ini.uncharged:
        assert items[n].type == "electronics", n
    for n in ini.leftover + ini.remaining:
        assert items[n].type in ("food", "fruit", "vegetable"), n
    for n in ini.dusty:
        assert n in items, n
    assert set(ini.dirty_rooms) <= rooms
    assert ini.fire_hazard in places
    for deco, target in ini.decorations.items():  # decorations, and vases for the flowers
        assert items[deco].type == "decoration" or "vase" in items[deco].flags, deco
        assert items[deco].type in places[target].accepts, deco
    for actor in ("robot", "human"):
        assert h.actors[actor].start in places, actor
    assert h.actors["robot"].start != h.actors["human"].start


def test_household_2_differs_from_household_1() -> None:
    h1, h2 = load_household("household-1"), load_household("household-2")
    assert "immediate" in h2.description.lower() and "orderly" in h1.description.lower()
    assert h1.size != h2.size
    assert {r.name: r.bounds for r in h1.rooms} != {r.name: r.bounds for r in h2.rooms}
    assert "rice" in h1.item_names and "rice" not in h2.item_names
    for kind in ("drink", "clothes"):
        assert {i.name for i in h1.items if i.type == kind} != {i.name for i in h2.items if i.type == kind}
    assert set(h1.initial.dirty) != set(h2.initial.dirty)
    assert h1.initial.fire_hazard != h2.initial.fire_hazard
    assert h2.initial.fire_hazard in ("oven", "stove")
    assert dict(h1.initial.decorations) != dict(h2.initial.decorations)
    for actor in ("robot", "human"):
        assert h1.actors[actor].start != h2.actors[actor].start, actor


# ---------------------------------------------------------------------------------------- floor plan
def test_rooms_tile_the_floor(house: Household) -> None:
    w, h = house.size
    floor = (0.0, 0.0, w, h)
    for r in house.rooms:
        assert inside(r.bounds, floor), f"room {r.name} {r.bounds} leaves the floor {house.size}"
    for a, b in itertools.combinations(house.rooms, 2):
        assert overlap(a.bounds, b.bounds) == 0.0, f"rooms {a.name} and {b.name} overlap"
    area = sum((r.bounds[2] - r.bounds[0]) * (r.bounds[3] - r.bounds[1]) for r in house.rooms)
    assert area == pytest.approx(w * h), f"rooms cover {area} m^2 of the {w * h} m^2 floor"


def test_doors_are_on_the_wall_their_two_rooms_share(house: Household) -> None:
    radius = max(a.radius for a in house.actors.values())
    for d in house.doors:
        a, b = (room_box(house, r) for r in d.between)
        edge = shared_edge(a, b)
        assert edge is not None, f"door {d.between}: the rooms share no wall"
        kind, c, lo, hi = edge
        across, along = (d.center[0], d.center[1]) if kind == "v" else (d.center[1], d.center[0])
        assert across == pytest.approx(c), f"door {d.between} at {d.center} is not on the shared wall"
        assert lo + 0.1 <= along - d.width / 2 and along + d.width / 2 <= hi - 0.1, \
            f"door {d.between}: gap runs to the end of the shared wall [{lo}, {hi}]"
        assert 0.8 <= d.width <= 1.2 and d.width >= 2 * radius + 0.2, f"door {d.between} width {d.width}"
        # No third room touches the gap: the wall there separates exactly these two rooms.
        for x0, y0, x1, y1 in (r.bounds for r in house.rooms if r.name not in d.between):
            assert not (x0 - EPS <= d.center[0] <= x1 + EPS and y0 - EPS <= d.center[1] <= y1 + EPS), d
    # Every room can be reached from every other one through the doors.
    seen, todo = {"livingroom"}, ["livingroom"]
    while todo:
        here = todo.pop()
        for d in house.doors:
            if here in d.between:
                other = d.between[1] if d.between[0] == here else d.between[0]
                if other not in seen:
                    seen.add(other)
                    todo.append(other)
    assert seen == set(house.room_names)


def test_footprints_inside_their_rooms_and_apart(house: Household) -> None:
    for p in house.places:
        assert inside(footprint(p.center, p.size), room_box(house, p.room)), \
            f"place {p.name} {footprint(p.center, p.size)} is not inside {p.room} {room_box(house, p.room)}"
        assert p.size[0] > 0 and p.size[1] > 0, p.name
    for o in house.obstacles:
        assert inside(footprint(o.center, o.size), room_box(house, o.room)), o.name
    boxes = solids(house)
    clashes = [(a, b) for (a, ba), (b, bb) in itertools.combinations(boxes.items(), 2) if overlap(ba, bb) > 0]
    assert not clashes, f"overlapping footprints: {clashes}"


def test_furniture_keeps_doors_clear(house: Household) -> None:
    for d in house.doors:
        zone = door_zone(house, d)
        blocked = [n for n, b in solids(house).items() if overlap(b, zone) > 0]
        assert not blocked, f"door {d.between} at {d.center} is blocked by {blocked}"


def _front_problems(h: Household) -> list[str]:
    out = []
    boxes = solids(h)
    for p in h.places:
        strip = front_strip(footprint(p.center, p.size), p.facing)
        if not inside(strip, room_box(h, p.room)):
            out.append(f"{p.name}: the {FRONT} m in front of its {p.facing} side leaves {p.room}")
        out += [f"{p.name}: the floor in front of its {p.facing} side is taken by {n}"
                for n, b in boxes.items() if n != p.name and overlap(b, strip) > 0]
    return out


@pytest.mark.parametrize("name", [
    "household-1",
    "household-2",
])
def test_free_floor_in_front_of_every_place(name: str) -> None:
    assert _front_problems(load_household(name)) == []


# ----------------------------------------------------------------------------------- malformed files
def broken(mutate: Callable[[dict[str, Any]], Any], name: str = "household-1") -> str:
    """The HouseholdError message for a mutated copy of a household file."""
    data = copy.deepcopy(raw(name))
    mutate(data)
    with pytest.raises(HouseholdError) as info:
        parse_household(data, source="broken.toml")
    return str(info.value)


def _entry(data: dict[str, Any], table: str, name: str) -> dict[str, Any]:
    return next(t for t in data[table] if t["name"] == name)


def test_unknown_place_in_on() -> None:
    msg = broken(lambda d: _entry(d, "objects", "egg").update(on="fridgee"))
    assert "broken.toml" in msg and "'egg'" in msg and "unknown place 'fridgee'" in msg
    assert "Did you mean 'fridge'?" in msg and "Valid choices:" in msg and "dining_table" in msg


def test_unknown_container_in_in() -> None:
    msg = broken(lambda d: _entry(d, "objects", "pizza").update({"in": "plate_9"}))
    assert "'pizza'" in msg and "unknown container 'plate_9'" in msg and "plate_1" in msg


def test_unknown_place_kind() -> None:
    msg = broken(lambda d: _entry(d, "places", "fridge").update(kind="refrigerator"))
    assert "places[0] 'fridge'" in msg and "unknown place kind 'refrigerator'" in msg
    assert "Valid choices:" in msg and "dish_rack" in msg


def test_unknown_container_kind() -> None:
    msg = broken(lambda d: _entry(d, "containers", "plate_1").update(kind="saucer"))
    assert "'plate_1'" in msg and "unknown container kind 'saucer'" in msg and "bowl" in msg


def test_unknown_object_type_and_property() -> None:
    msg = broken(lambda d: _entry(d, "objects", "egg").update(type="meat"))
    assert "'egg'" in msg and "unknown object type 'meat'" in msg and "vegetable" in msg
    msg = broken(lambda d: _entry(d, "objects", "egg").update(props=["boilable", "boiling"]))
    assert "'egg'" in msg and "unknown property 'boiling'" in msg and "boilable" in msg


def test_unknown_room() -> None:
    msg = broken(lambda d: _entry(d, "places", "sofa").update(room="lounge"))
    assert "'sofa'" in msg and "unknown room 'lounge'" in msg and "livingroom" in msg
    msg = broken(lambda d: d["rooms"][0].update(name="garage"))
    assert "rooms[0]" in msg and "unknown room 'garage'" in msg and "kitchen" in msg
    msg = broken(lambda d: d["doors"][0].update(between=["kitchen", "hall"]))
    assert "doors[0]" in msg and "unknown room 'hall'" in msg and "livingroom" in msg


def test_place_that_does_not_accept_its_item() -> None:
    msg = broken(lambda d: _entry(d, "objects", "egg").update(on="sofa"))
    assert "'egg'" in msg and "'sofa' does not accept food items" in msg and "electronics" in msg
    msg = broken(lambda d: _entry(d, "containers", "plate_1").update(on="dustbin"))
    assert "'plate_1'" in msg and "accepts: nothing" in msg
    msg = broken(lambda d: _entry(d, "objects", "pizza").update({"in": "office_bag"}))
    assert "'pizza'" in msg and "cannot hold food" in msg and "stationery" in msg


def test_missing_actor() -> None:
    msg = broken(lambda d: d["actors"].pop("human"))
    assert "[actors]" in msg and "[actors.human]" in msg and "'robot' and 'human'" in msg
    msg = broken(lambda d: d["actors"]["robot"].update(start="garage"))
    assert "[actors.robot]" in msg and "unknown place 'garage'" in msg and "charging_point" in msg
    msg = broken(lambda d: d["actors"].update(dog={"start": "sofa", "radius": 0.2}))
    assert "unknown actor 'dog'" in msg and "human, robot" in msg


def test_bad_bounds() -> None:
    msg = broken(lambda d: d["rooms"][0].update(bounds=[4.0, 4.0, 0.0, 8.0]))
    assert "rooms[0]" in msg and "'bounds'" in msg and "min < max" in msg
    msg = broken(lambda d: d["rooms"][1].update(bounds=[4.0, 2.5, 10.0]))
    assert "rooms[1]" in msg and "[xmin, ymin, xmax, ymax]" in msg
    msg = broken(lambda d: d["floor"].update(size=[10.0]))
    assert "[floor]" in msg and "two numbers" in msg


def test_missing_room_and_missing_key() -> None:
    msg = broken(lambda d: d["rooms"].pop())
    assert "exactly the rooms" in msg and "storeroom" in msg
    msg = broken(lambda d: _entry(d, "places", "sink").pop("facing"))
    assert "'sink'" in msg and "missing key 'facing'" in msg
    msg = broken(lambda d: _entry(d, "places", "sink").update(facing="up"))
    assert "'sink'" in msg and "unknown facing 'up'" in msg and "north" in msg


def test_duplicate_name() -> None:
    def dup(d: dict[str, Any]) -> None:
        d["objects"].append(dict(_entry(d, "objects", "apple")))
    msg = broken(dup)
    assert "item 'apple'" in msg and "already used" in msg
    msg = broken(lambda d: _entry(d, "objects", "speaker").update(name="sofa"))
    assert "item 'sofa'" in msg and "already used by a place" in msg


def test_bad_initial_references() -> None:
    msg = broken(lambda d: d["initial"].update(dirty=["bowl_2", "sofa"]))
    assert "[initial] dirty" in msg and "unknown dish or clothes 'sofa'" in msg and "bowl_1" in msg
    msg = broken(lambda d: d["initial"].update(uncharged=["egg"]))
    assert "[initial] uncharged" in msg and "'egg'" in msg and "phone" in msg
    msg = broken(lambda d: d["initial"].update(dirty_rooms=["garage"]))
    assert "[initial] dirty_rooms" in msg and "kitchen" in msg
    msg = broken(lambda d: d["initial"].update(decorations={"candles": "sink"}))
    assert "[initial] decorations" in msg and "'sink' does not accept decorations" in msg


def test_invalid_toml_text(tmp_path: Path) -> None:
    bad = tmp_path / "household-9.toml"
    bad.write_text(paths.household_path("household-1").read_text() + "\n[[places]\nname = 'x'\n")
    with pytest.raises(HouseholdError, match=r"household-9\.toml: not valid TOML"):
        load_household(bad)


def test_missing_file_and_unknown_household_name(tmp_path: Path) -> None:
    with pytest.raises(HouseholdError, match="does not exist"):
        load_household(tmp_path / "nowhere.toml")
    with pytest.raises(HouseholdError) as info:
        load_household("household-3")
    msg = str(info.value)
    assert "unknown household 'household-3'" in msg
    assert "household-1" in msg and "household-2" in msg and "Valid choices:" in msg


def test_broken_copy_of_household_2_names_the_entry() -> None:
    msg = broken(lambda d: _entry(d, "objects", "curry").update({"in": "plate_1", "on": "sofa"}), "household-2")
    assert "'curry'" in msg and "exactly one of" in msg


# ----------------------------------------------------------------------------- routines and scenarios
def situated(h: Household, situation: Situation | dict[str, list[str]]) -> Household:
    """The household with a scenario's ``situation`` applied (what the scenario's tasks may assume)."""
    return situated_household(h, situation)


def offered(h: Household) -> set[str]:
    return {i.instance for i in instances(h)}


def test_situated_removes_dishes_without_ingredients() -> None:
    h1 = load_household("household-1")
    assert "prepare_food/lunch/rice" in offered(h1)
    assert "prepare_food/lunch/rice" not in offered(situated(h1, {"unavailable": ["rice"]}))
    assert "serve_food/dinner/pasta" not in offered(situated(h1, {"leftover": ["pasta"]}))


def test_routines(house: Household) -> None:
    ids = [r.id for r in house.routines]
    assert 2 <= len(ids) <= 3 and len(ids) == len(set(ids))
    valid = offered(house)
    for r in house.routines:
        assert isinstance(r, Routine), r
        assert re.fullmatch(r"[0-2]\d:[0-5]\d", r.time_of_day), r.id
        assert r.description.strip()
        assert len(r.tasks) >= 3 and len(set(r.tasks)) == len(r.tasks), r.id
        assert set(r.tasks) <= valid, (r.id, set(r.tasks) - valid)


def test_scenarios(house: Household) -> None:
    prefix = {"household-1": "h1-", "household-2": "h2-"}[house.name]
    scenarios = {s.id: s for s in house.scenarios}
    assert len(scenarios) == len(house.scenarios), "scenario ids must be unique"
    kinds = [s.kind for s in house.scenarios]
    assert kinds.count("anticipation") == 5 and kinds.count("preference-change") == 5
    for sid, s in scenarios.items():
        assert isinstance(s, Scenario) and sid.startswith(prefix), sid
        assert re.fullmatch(r"[0-2]\d:[0-5]\d", s.time_of_day), sid
        assert s.expected_source == "authored", sid
        assert len(s.expected) == 4 and len(set(s.expected)) == 4, sid
        base = house.predecessor(sid)
        if s.kind == "anticipation":
            assert base is None and s.after is None and s.utterance is None, sid
            assert s.requirements and all(isinstance(t, str) and t for t in s.requirements), sid
            assert s.description.strip(), sid
            assert len(s.just_done) == 1 and s.just_done[0] in offered(house), sid
            situation, just_done = s.situation, s.just_done[0]
        else:
            assert base is not None and base.id == s.after and base.kind == "anticipation", sid
            assert house.opening_scenario(sid) is base
            assert s.utterance and s.utterance.strip(), sid
            situation, just_done = base.situation, base.just_done[0]
        valid = offered(situated(house, situation))
        assert set(s.expected) <= valid, (sid, set(s.expected) - valid)
        assert just_done not in s.expected, (sid, "expects the task just done")


def test_every_anticipation_scenario_is_interrupted_once(house: Household) -> None:
    afters = [s.after for s in house.scenarios_of("preference-change")]
    anticipation = [s.id for s in house.scenarios_of("anticipation")]
    assert sorted(afters) == sorted(anticipation)  # type: ignore[type-var]


def test_paper_examples_are_included() -> None:
    text = {name: " ".join(str(v) for s in load_household(name).scenarios for v in s.as_dict().values()).lower()
            for name in HOUSEHOLDS}
    both = text["household-1"] + " " + text["household-2"]
    for phrase in ("guests are coming over", "i am working from home today", "the kitchen is very dirty",
                   "the office clothes are dirty", "rice is not available"):
        assert phrase in both, phrase
    for name in HOUSEHOLDS:
        assert "guests are coming over" in text[name] and "working from home" in text[name], name


def test_every_kind_accepts_and_holds_only_known_item_types_and_container_kinds() -> None:
    # kinds.toml's defaults are not checked by the loader; a typo ("plates") would silently match nothing
    from dataplan_env.household.model import ITEM_TYPES

    kinds = tomllib.loads((paths.assets_dir() / "kinds.toml").read_text())
    known = {*ITEM_TYPES, "container", *kinds["containers"]}
    for table in ("places", "containers"):
        for name, spec in kinds[table].items():
            for key in ("accepts", "holds"):
                unknown = set(spec.get(key, ())) - known
                assert not unknown, f"kinds.toml [{table}.{name}] {key}: unknown {sorted(unknown)}"
