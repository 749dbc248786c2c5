"""Load and validate ``assets/households/<name>.toml`` into a :class:`~.model.Household`.

Loading checks every cross-reference and the floor plan; an error names the offending entry and
lists the valid choices, so a typo in a household file is a one-line fix.
"""

from __future__ import annotations

import tomllib
from collections.abc import Mapping
from functools import lru_cache
from pathlib import Path
from typing import Any

from dataplan_env import paths
from dataplan_env.constants import ACTORS
from dataplan_env.geometry import wall_segments
from dataplan_env.household.floor import floor_plan
from dataplan_env.household.model import (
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
from dataplan_env.household.reader import Reader
from dataplan_env.household.scenarios import with_scenarios
from dataplan_env.names import did_you_mean


@lru_cache(maxsize=1)
def _kinds() -> dict[str, Any]:
    with open(paths.assets_dir() / "kinds.toml", "rb") as f:
        return tomllib.load(f)


_KEYS = {
    "top level": ("name", "description", "floor", "rooms", "doors", "places", "obstacles", "containers",
                  "objects", "initial", "actors", "routines", "scenarios"),
    "floor": ("size",),
    "rooms": ("name", "bounds"),
    "doors": ("between", "center", "width"),
    "places": ("name", "kind", "room", "center", "size", "facing", "accepts"),
    "obstacles": ("name", "room", "center", "size"),
    "containers": ("name", "kind", "on", "props"),
    "objects": ("name", "type", "on", "in", "props"),
    "initial": ("dirty", "uncharged", "leftover", "remaining", "dusty", "dirty_rooms", "fire_hazard",
                "decorations"),
    "actor": ("start", "radius"),
}


def load_household(name_or_path: str | Path) -> Household:
    """Load and validate a household by name (``"household-1"``) or by path to a TOML file."""
    if not isinstance(name_or_path, str | Path):
        raise HouseholdError(f"a household is a name or the path of a .toml file, got {type(name_or_path).__name__}")
    path = Path(name_or_path)
    if path.suffix != ".toml":
        if path.exists() and str(name_or_path) not in paths.household_names():
            raise HouseholdError(f"household path {path} is not a .toml file; give a household file "
                                 f"(<name>.toml) or one of: {', '.join(paths.household_names())}")
        if str(name_or_path) not in paths.household_names():
            raise HouseholdError(
                f"unknown household '{name_or_path}'.{did_you_mean(str(name_or_path), paths.household_names())}"
            )
        path = paths.household_path(str(name_or_path))
    return _load_cached(path.resolve(), path.stat().st_mtime_ns if path.exists() else 0)


MAX_FILE_BYTES = 4_000_000
"""The largest household file read [bytes] (the bundled ones are about 30 kB)."""


@lru_cache(maxsize=16)
def _load_cached(path: Path, _mtime: int) -> Household:
    if not path.exists():
        raise HouseholdError(f"household file {path} does not exist")
    if not path.is_file():
        raise HouseholdError(f"household file {path} is not a file")
    try:
        if path.stat().st_size > MAX_FILE_BYTES:
            raise HouseholdError(f"{path.name}: {path.stat().st_size} bytes, more than the limit of "
                                 f"{MAX_FILE_BYTES} for a household file")
        with open(path, "rb") as f:
            data = tomllib.load(f)
    except tomllib.TOMLDecodeError as exc:
        raise HouseholdError(f"{path.name}: not valid TOML: {exc}") from None
    except UnicodeDecodeError as exc:
        raise HouseholdError(f"{path.name}: not UTF-8 text (byte {exc.start}); save the file as UTF-8") from None
    except OSError as exc:
        raise HouseholdError(f"household file {path} cannot be read: {exc.strerror or exc}") from None
    return parse_household(data, source=path.name, path=path)


def parse_household(data: Mapping[str, Any], source: str = "<household>", path: Path | None = None) -> Household:
    """Build a :class:`Household` from parsed TOML data, validating every field and reference.

    Raises:
        HouseholdError: one line naming ``source``, the table or entry and the field (types, finite
            numbers, references, the size limits of :data:`~.reader.LIMITS`).
    """
    r = Reader(source)
    r.table(data, "top level", _KEYS["top level"])
    tables = {t: r.entries(data, t, _KEYS[t], required=t not in ("obstacles",))
              for t in ("rooms", "doors", "places", "obstacles", "containers", "objects")}
    if len(tables["containers"]) + len(tables["objects"]) > r.limits.items:
        raise r.fail("[[objects]] and [[containers]]", f"{len(tables['containers']) + len(tables['objects'])} "
                     f"items, more than the limit of {r.limits.items} (dataplan_env.household.LIMITS.items)")
    name = r.text(data, "name", "top level")
    floor = r.table(r.get(data, "floor", "top level", dict), "[floor]", _KEYS["floor"])
    size = r.pair(floor, "size", "[floor]")
    if size[0] <= 0 or size[1] <= 0:
        raise r.fail("[floor]", f"'size' must be positive, got {list(size)}")
    rooms = _rooms(r, tables["rooms"])
    room_names = [rm.name for rm in rooms]
    doors = _doors(r, tables["doors"], room_names)
    places = _places(r, tables["places"], room_names)
    obstacles = [Obstacle(r.text(t, "name", f"obstacles[{n}]"),
                          r.choice(r.text(t, "room", f"obstacles[{n}]"), room_names, f"obstacles[{n}]", "room"),
                          r.pair(t, "center", f"obstacles[{n}]"), r.pair(t, "size", f"obstacles[{n}]"))
                 for n, t in enumerate(tables["obstacles"])]
    items = _items(r, tables["containers"], tables["objects"])
    _check_names(r, room_names, [p.name for p in places], [i.name for i in items], [o.name for o in obstacles])
    _check_item_places(r, places, items)
    initial = _initial(r, r.table(data.get("initial", {}), "[initial]", _KEYS["initial"]), rooms, places, items)
    household = Household(
        name=name, description=r.text(data, "description", "top level", ""), size=size, rooms=tuple(rooms),
        doors=tuple(doors), places=tuple(places), obstacles=tuple(obstacles), items=tuple(items),
        initial=initial, actors=_actors(r, data, [p.name for p in places]), source=path,
    )
    _check_layout(household, r)
    return with_scenarios(household, data, r)


def _rooms(r: Reader, tables: list[Mapping[str, Any]]) -> list[Room]:
    rooms = []
    for n, t in enumerate(tables):
        where = f"rooms[{n}]"
        rname = r.choice(r.text(t, "name", where), ROOM_NAMES, where, "room")
        b = r.numbers(t, "bounds", where, 4, "[xmin, ymin, xmax, ymax]")
        if not (b[0] < b[2] and b[1] < b[3]):
            raise r.fail(where, f"'bounds' must be [xmin, ymin, xmax, ymax] with min < max, got {list(b)}")
        rooms.append(Room(rname, (b[0], b[1], b[2], b[3])))
    room_names = [rm.name for rm in rooms]
    if sorted(room_names) != sorted(ROOM_NAMES):
        raise r.fail("rooms", f"a household has exactly the rooms {', '.join(ROOM_NAMES)}; got {room_names}")
    return rooms


def _doors(r: Reader, tables: list[Mapping[str, Any]], room_names: list[str]) -> list[Door]:
    doors = []
    for n, t in enumerate(tables):
        where = f"doors[{n}]"
        between = r.names(t, "between", where)
        if len(between) != 2 or between[0] == between[1]:
            raise r.fail(where, "'between' must name two different rooms")
        for rm in between:
            r.choice(rm, room_names, where, "room")
        width = r.number(t, "width", where)
        if width <= 0:
            raise r.fail(where, f"'width' must be positive, got {width} m")
        doors.append(Door((between[0], between[1]), r.pair(t, "center", where), width))
    return doors


def _places(r: Reader, tables: list[Mapping[str, Any]], room_names: list[str]) -> list[Place]:
    kinds = _kinds()
    places: list[Place] = []
    for n, t in enumerate(tables):
        pname = r.text(t, "name", f"places[{n}]")
        where = f"places[{n}] '{pname}'"
        kind = r.choice(r.text(t, "kind", where), kinds["places"], where, "place kind")
        spec = kinds["places"][kind]
        places.append(Place(
            name=pname, kind=kind,
            room=r.choice(r.text(t, "room", where), room_names, where, "room"),
            center=r.pair(t, "center", where), size=r.pair(t, "size", where),
            facing=r.choice(r.text(t, "facing", where), FACINGS, where, "facing"),
            openable=bool(spec.get("openable", False)), appliance=bool(spec.get("appliance", False)),
            flags=tuple(spec.get("flags", ())),
            accepts=r.choices(t, "accepts", (*ITEM_TYPES, "container", *kinds["containers"]), where,
                              "item type or container kind", default=spec.get("accepts", ())),
        ))
    return places


def _items(r: Reader, containers: list[Mapping[str, Any]], objects: list[Mapping[str, Any]]) -> list[Item]:
    kinds = _kinds()
    items: list[Item] = []
    for n, t in enumerate(containers):
        cname = r.text(t, "name", f"containers[{n}]")
        where = f"containers[{n}] '{cname}'"
        kind = r.choice(r.text(t, "kind", where), kinds["containers"], where, "container kind")
        spec = kinds["containers"][kind]
        props = r.choices(t, "props", OBJECT_PROPS, where, "property")
        items.append(Item(cname, "container", kind, r.text(t, "on", where), None, props,
                          tuple(spec.get("holds", ())), tuple(spec.get("flags", ()))))
    for n, t in enumerate(objects):
        oname = r.text(t, "name", f"objects[{n}]")
        where = f"objects[{n}] '{oname}'"
        otype = r.choice(r.text(t, "type", where), ITEM_TYPES, where, "object type")
        props = r.choices(t, "props", OBJECT_PROPS, where, "property")
        on, inside = r.text(t, "on", where, None), r.text(t, "in", where, None)
        if (on is None) == (inside is None):
            raise r.fail(where, "give exactly one of 'on = \"<place>\"' or 'in = \"<container>\"'")
        items.append(Item(oname, otype, None, on, inside, props))
    return items


def _check_names(r: Reader, *groups: list[str]) -> None:
    """Every name is unique across the whole house: names are the join key for PDDL and MuJoCo."""
    seen: dict[str, str] = {}
    for kind_name, group in zip(("room", "place", "item", "obstacle"), groups, strict=True):
        for nm in group:
            if nm in seen:
                raise r.fail(f"{kind_name} '{nm}'", f"name already used by a {seen[nm]}; names must be unique")
            if not nm or not nm.replace("_", "").isalnum() or not nm.isascii() or nm != nm.lower():
                raise r.fail(f"{kind_name} '{nm}'", "names are lower_case_with_underscores (ASCII letters, "
                                                    "digits and '_')")
            seen[nm] = kind_name


def _check_item_places(r: Reader, places: list[Place], items: list[Item]) -> None:
    place_by_name = {p.name: p for p in places}
    item_by_name = {i.name: i for i in items}
    containers = [i.name for i in items if i.type == "container"]
    for it in items:
        where = f"{'containers' if it.type == 'container' else 'objects'} '{it.name}'"
        if it.on is not None:
            r.choice(it.on, place_by_name, where, "place")
            if not place_by_name[it.on].takes(it):
                raise r.fail(where, f"'{it.on}' does not accept {it.type} items (it accepts: "
                                    f"{', '.join(place_by_name[it.on].accepts) or 'nothing'})")
        if it.inside is not None:
            r.choice(it.inside, containers, where, "container")
            holder = item_by_name[it.inside]
            if not it.fits_in(holder):
                raise r.fail(where, f"container '{holder.name}' cannot hold {it.type} items "
                                    f"(it holds: {', '.join(holder.holds)})")
            if holder.inside is not None:
                raise r.fail(where, f"container '{holder.name}' is itself inside a container")


def _decorations(r: Reader, ini: Mapping[str, Any], places: list[Place], items: list[Item]) -> dict[str, str]:
    where = "[initial] decorations"
    table = ini.get("decorations", {})
    if not isinstance(table, dict):
        raise r.fail(where, "must be a table { decoration = \"place\" }")
    place_by_name = {p.name: p for p in places}
    item_by_name = {i.name: i for i in items}
    # decorations, and vases (containers) to arrange the flowers in
    decorable = [i.name for i in items if i.type == "decoration" or "vase" in i.flags]
    for deco in table:
        r.choice(deco, decorable, where, "decoration")
        target = r.text(table, deco, where)
        r.choice(target, place_by_name, where, "place")
        if not place_by_name[target].takes(item_by_name[deco]):
            what = "decorations" if item_by_name[deco].type == "decoration" else "vases (containers)"
            raise r.fail(where, f"'{target}' does not accept {what}")
    return dict(table)


def _initial(r: Reader, ini: Mapping[str, Any], rooms: list[Room], places: list[Place],
             items: list[Item]) -> Initial:
    def names(key: str, valid: list[str], what: str) -> tuple[str, ...]:
        return r.choices(ini, key, valid, f"[initial] {key}", what)

    cleanables = [i.name for i in items if i.type == "clothes" or "tableware" in i.flags]
    foods = [i.name for i in items if i.type in ("food", "fruit", "vegetable")]
    fire = r.text(ini, "fire_hazard", "[initial]", None)
    initial = Initial(
        dirty=names("dirty", cleanables, "dish or clothes"),
        uncharged=names("uncharged", [i.name for i in items if i.type == "electronics"], "electronic device"),
        leftover=names("leftover", foods, "food item"),
        remaining=names("remaining", foods, "food item"),
        dusty=names("dusty", [i.name for i in items], "object"),
        dirty_rooms=names("dirty_rooms", [rm.name for rm in rooms], "room"),
        fire_hazard=None if fire is None else r.choice(fire, [p.name for p in places], "[initial] fire_hazard",
                                                       "place"),
        decorations=_decorations(r, ini, places, items),
    )
    if initial.remaining and not any("food" in p.accepts and p.openable for p in places):
        raise r.fail("[initial] remaining", "needs a fridge (an openable place accepting food)")
    return initial


def _actors(r: Reader, data: Mapping[str, Any], place_names: list[str]) -> dict[str, ActorSpec]:
    actors = {}
    actor_tables = r.table(r.get(data, "actors", "top level", dict), "[actors]")
    for extra in set(actor_tables) - set(ACTORS):
        raise r.fail("[actors]", f"unknown actor '{extra}'.{did_you_mean(str(extra), ACTORS)}")
    for aname in ACTORS:
        if aname not in actor_tables:
            raise r.fail("[actors]", f"missing [actors.{aname}]; both 'robot' and 'human' are required")
        where = f"[actors.{aname}]"
        t = r.table(actor_tables[aname], where, _KEYS["actor"])
        radius = r.number(t, "radius", where)
        if not 0.05 <= radius <= 0.6:
            raise r.fail(where, f"radius {radius} m out of range [0.05, 0.6]")
        actors[aname] = ActorSpec(aname, r.choice(r.text(t, "start", where), place_names, where, "place"), radius)
    return actors


def _check_layout(h: Household, r: Reader) -> None:
    """Furniture inside its room and not overlapping; doors on the wall their two rooms share."""
    bounds = {rm.name: rm.bounds for rm in h.rooms}
    boxes = [(p.name, p.room, p.center, p.size) for p in h.places]
    boxes += [(o.name, o.room, o.center, o.size) for o in h.obstacles]
    rects: list[tuple[str, tuple[float, float, float, float]]] = []
    for name, room, (cx, cy), (w, d) in boxes:
        if w <= 0 or d <= 0:
            raise r.fail(f"'{name}'", f"size must be positive, got {w} x {d} m")
        x0, y0, x1, y1 = cx - w / 2, cy - d / 2, cx + w / 2, cy + d / 2
        rx0, ry0, rx1, ry1 = bounds[room]
        if x0 < rx0 - 1e-6 or y0 < ry0 - 1e-6 or x1 > rx1 + 1e-6 or y1 > ry1 + 1e-6:
            raise r.fail(f"'{name}'", f"footprint [{x0:.2f}, {y0:.2f}, {x1:.2f}, {y1:.2f}] is not inside "
                                      f"room '{room}' {list(bounds[room])}")
        for other, (a0, b0, a1, b1) in rects:
            if x0 < a1 - 1e-6 and a0 < x1 - 1e-6 and y0 < b1 - 1e-6 and b0 < y1 - 1e-6:
                raise r.fail(f"'{name}'", f"footprint overlaps '{other}'; move one of them")
        rects.append((name, (x0, y0, x1, y1)))
    try:
        wall_segments(floor_plan(h))
    except ValueError as exc:
        raise r.fail("floor plan", str(exc)) from None
