"""Load and validate ``assets/households/<name>.toml`` into a :class:`~.model.Household`.

Loading checks every cross-reference and the floor plan; an error names the offending entry and
lists the valid choices, so a typo in a household file is a one-line fix.
"""

from __future__ import annotations

import tomllib
from collections.abc import Iterable, Mapping
from functools import lru_cache
from pathlib import Path
from typing import Any

from dataplan_env import paths
from dataplan_env.geometry import wall_segments
from dataplan_env.household.floor import floor_plan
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
from dataplan_env.names import did_you_mean


@lru_cache(maxsize=1)
def _kinds() -> dict[str, Any]:
    with open(paths.assets_dir() / "kinds.toml", "rb") as f:
        return tomllib.load(f)


_KEYS = {
    "top level": {"name", "description", "floor", "rooms", "doors", "places", "obstacles", "containers",
                  "objects", "initial", "actors", "routines", "scenarios"},
    "rooms": {"name", "bounds"},
    "doors": {"between", "center", "width"},
    "places": {"name", "kind", "room", "center", "size", "facing", "accepts"},
    "obstacles": {"name", "room", "center", "size"},
    "containers": {"name", "kind", "on", "props"},
    "objects": {"name", "type", "on", "in", "props"},
    "initial": {"dirty", "uncharged", "leftover", "remaining", "dusty", "dirty_rooms", "fire_hazard",
                "decorations"},
    "actor": {"start", "radius"},
}


class _Reader:
    """Reads one household table at a time and reports errors with the entry's location."""

    def __init__(self, source: str):
        self.source = source

    def keys(self, table: Any, kind: str, where: str) -> None:
        if not isinstance(table, dict):
            raise self.fail(where, f"must be a table, got {table!r}")
        for key in table:
            if key not in _KEYS[kind]:
                raise self.fail(where, f"unknown key '{key}'.{did_you_mean(key, _KEYS[kind])}")

    def fail(self, where: str, message: str) -> HouseholdError:
        return HouseholdError(f"{self.source}: {where}: {message}")

    def get(self, table: Mapping[str, Any], key: str, where: str, kind: type | tuple[type, ...],
            default: Any = ...) -> Any:
        if key not in table:
            if default is ...:
                raise self.fail(where, f"missing key '{key}'")
            return default
        value = table[key]
        if not isinstance(value, kind):
            names = kind.__name__ if isinstance(kind, type) else " or ".join(k.__name__ for k in kind)
            raise self.fail(where, f"'{key}' must be {names}, got {value!r}")
        return value

    def pair(self, table: Mapping[str, Any], key: str, where: str) -> tuple[float, float]:
        value = self.get(table, key, where, list)
        if len(value) != 2 or not all(isinstance(v, int | float) for v in value):
            raise self.fail(where, f"'{key}' must be two numbers [x, y], got {value!r}")
        return float(value[0]), float(value[1])

    def choice(self, value: str, valid: Iterable[str], where: str, what: str) -> str:
        valid = tuple(valid)
        if value not in valid:
            raise self.fail(where, f"unknown {what} '{value}'.{did_you_mean(value, valid)}")
        return value


def load_household(name_or_path: str | Path) -> Household:
    """Load and validate a household by name (``"household-1"``) or by path to a TOML file."""
    path = Path(name_or_path)
    if path.suffix != ".toml":
        if str(name_or_path) not in paths.household_names():
            raise HouseholdError(
                f"unknown household '{name_or_path}'.{did_you_mean(str(name_or_path), paths.household_names())}"
            )
        path = paths.household_path(str(name_or_path))
    return _load_cached(path.resolve(), path.stat().st_mtime_ns if path.exists() else 0)


@lru_cache(maxsize=16)
def _load_cached(path: Path, _mtime: int) -> Household:
    if not path.exists():
        raise HouseholdError(f"household file {path} does not exist")
    try:
        with open(path, "rb") as f:
            data = tomllib.load(f)
    except tomllib.TOMLDecodeError as exc:
        raise HouseholdError(f"{path.name}: not valid TOML: {exc}") from None
    return parse_household(data, source=path.name, path=path)


def parse_household(data: Mapping[str, Any], source: str = "<household>", path: Path | None = None) -> Household:
    """Build a :class:`Household` from parsed TOML data, validating every reference."""
    r = _Reader(source)
    kinds = _kinds()
    r.keys(data, "top level", "top level")
    for table in ("rooms", "doors", "places", "obstacles", "containers", "objects"):
        for n, entry in enumerate(data.get(table, [])):
            r.keys(entry, table, f"{table}[{n}]")
    r.keys(data.get("initial", {}), "initial", "[initial]")
    name = r.get(data, "name", "top level", str)
    size = r.pair(r.get(data, "floor", "top level", dict), "size", "[floor]")

    rooms = []
    for n, t in enumerate(r.get(data, "rooms", "top level", list)):
        where = f"rooms[{n}]"
        rname = r.choice(r.get(t, "name", where, str), ROOM_NAMES, where, "room")
        b = r.get(t, "bounds", where, list)
        if len(b) != 4 or not all(isinstance(v, int | float) for v in b) or not (b[0] < b[2] and b[1] < b[3]):
            raise r.fail(where, f"'bounds' must be [xmin, ymin, xmax, ymax] with min < max, got {b!r}")
        rooms.append(Room(rname, tuple(float(v) for v in b)))  # type: ignore[arg-type]
    room_names = [rm.name for rm in rooms]
    if sorted(room_names) != sorted(ROOM_NAMES):
        raise r.fail("rooms", f"a household has exactly the rooms {', '.join(ROOM_NAMES)}; got {room_names}")

    doors = []
    for n, t in enumerate(r.get(data, "doors", "top level", list)):
        where = f"doors[{n}]"
        between = r.get(t, "between", where, list)
        if len(between) != 2 or between[0] == between[1]:
            raise r.fail(where, "'between' must name two different rooms")
        for rm in between:
            r.choice(rm, room_names, where, "room")
        doors.append(Door((between[0], between[1]), r.pair(t, "center", where),
                          float(r.get(t, "width", where, (int, float)))))

    places: list[Place] = []
    for n, t in enumerate(r.get(data, "places", "top level", list)):
        where = f"places[{n}]"
        pname = r.get(t, "name", where, str)
        where = f"places[{n}] '{pname}'"
        kind = r.choice(r.get(t, "kind", where, str), kinds["places"], where, "place kind")
        spec = kinds["places"][kind]
        places.append(Place(
            name=pname, kind=kind,
            room=r.choice(r.get(t, "room", where, str), room_names, where, "room"),
            center=r.pair(t, "center", where), size=r.pair(t, "size", where),
            facing=r.choice(r.get(t, "facing", where, str), FACINGS, where, "facing"),
            openable=bool(spec.get("openable", False)), appliance=bool(spec.get("appliance", False)),
            flags=tuple(spec.get("flags", ())), accepts=tuple(t.get("accepts", spec.get("accepts", ()))),
        ))
    place_names = [p.name for p in places]

    obstacles = []
    for n, t in enumerate(data.get("obstacles", [])):
        where = f"obstacles[{n}]"
        obstacles.append(Obstacle(r.get(t, "name", where, str),
                                  r.choice(r.get(t, "room", where, str), room_names, where, "room"),
                                  r.pair(t, "center", where), r.pair(t, "size", where)))

    items: list[Item] = []
    for n, t in enumerate(r.get(data, "containers", "top level", list)):
        where = f"containers[{n}]"
        cname = r.get(t, "name", where, str)
        where = f"containers[{n}] '{cname}'"
        kind = r.choice(r.get(t, "kind", where, str), kinds["containers"], where, "container kind")
        spec = kinds["containers"][kind]
        props = tuple(r.choice(p, OBJECT_PROPS, where, "property") for p in t.get("props", ()))
        items.append(Item(cname, "container", kind, r.get(t, "on", where, str), None, props,
                          tuple(spec.get("holds", ())), tuple(spec.get("flags", ()))))
    for n, t in enumerate(r.get(data, "objects", "top level", list)):
        where = f"objects[{n}]"
        oname = r.get(t, "name", where, str)
        where = f"objects[{n}] '{oname}'"
        otype = r.choice(r.get(t, "type", where, str), ITEM_TYPES, where, "object type")
        props = tuple(r.choice(p, OBJECT_PROPS, where, "property") for p in t.get("props", ()))
        on, inside = t.get("on"), t.get("in")
        if (on is None) == (inside is None):
            raise r.fail(where, "give exactly one of 'on = \"<place>\"' or 'in = \"<container>\"'")
        items.append(Item(oname, otype, None, on, inside, props))

    # Every name is unique across the whole house: names are the join key for PDDL and MuJoCo.
    seen: dict[str, str] = {}
    for kind_name, group in (("room", room_names), ("place", place_names),
                             ("item", [i.name for i in items]), ("obstacle", [o.name for o in obstacles])):
        for nm in group:
            if nm in seen:
                raise r.fail(f"{kind_name} '{nm}'", f"name already used by a {seen[nm]}; names must be unique")
            if not nm.replace("_", "").isalnum() or nm != nm.lower():
                raise r.fail(f"{kind_name} '{nm}'", "names are lower_case_with_underscores")
            seen[nm] = kind_name

    place_by_name = {p.name: p for p in places}
    item_by_name = {i.name: i for i in items}
    containers = [i.name for i in items if i.type == "container"]
    for it in items:
        where = f"{'containers' if it.type == 'container' else 'objects'} '{it.name}'"
        if it.on is not None:
            r.choice(it.on, place_names, where, "place")
            if it.type not in place_by_name[it.on].accepts:
                raise r.fail(where, f"'{it.on}' does not accept {it.type} items (it accepts: "
                                    f"{', '.join(place_by_name[it.on].accepts) or 'nothing'})")
        if it.inside is not None:
            r.choice(it.inside, containers, where, "container")
            holder = item_by_name[it.inside]
            if it.type not in holder.holds:
                raise r.fail(where, f"container '{holder.name}' cannot hold {it.type} items "
                                    f"(it holds: {', '.join(holder.holds)})")
            if holder.inside is not None:
                raise r.fail(where, f"container '{holder.name}' is itself inside a container")

    ini = data.get("initial", {})
    item_names = list(item_by_name)

    def names(key: str, valid: Iterable[str], what: str) -> tuple[str, ...]:
        return tuple(r.choice(v, valid, f"[initial] {key}", what) for v in ini.get(key, ()))

    cleanables = [i.name for i in items if i.type == "clothes" or "tableware" in i.flags]
    foods = [i.name for i in items if i.type in ("food", "fruit", "vegetable")]
    devices = [i.name for i in items if i.type == "electronics"]
    fire = ini.get("fire_hazard")
    if not isinstance(ini.get("decorations", {}), dict):
        raise r.fail("[initial] decorations", "must be a table { decoration = \"place\" }")
    decorations = dict(ini.get("decorations", {}))
    for deco, target in decorations.items():
        # decorations, and vases (containers) to arrange the flowers in
        r.choice(deco, [i.name for i in items if i.type == "decoration" or "vase" in i.flags],
                 "[initial] decorations", "decoration")
        r.choice(target, place_names, "[initial] decorations", "place")
        if item_by_name[deco].type not in place_by_name[target].accepts:
            what = "decorations" if item_by_name[deco].type == "decoration" else "vases (containers)"
            raise r.fail("[initial] decorations", f"'{target}' does not accept {what}")
    initial = Initial(
        dirty=names("dirty", cleanables, "dish or clothes"),
        uncharged=names("uncharged", devices, "electronic device"),
        leftover=names("leftover", foods, "food item"),
        remaining=names("remaining", foods, "food item"),
        dusty=names("dusty", item_names, "object"),
        dirty_rooms=names("dirty_rooms", room_names, "room"),
        fire_hazard=None if fire is None else r.choice(fire, place_names, "[initial] fire_hazard", "place"),
        decorations=decorations,
    )
    fridge_ok = [p for p in places if "food" in p.accepts and p.openable]
    if initial.remaining and not fridge_ok:
        raise r.fail("[initial] remaining", "needs a fridge (an openable place accepting food)")

    actors = {}
    actor_tables = r.get(data, "actors", "top level", dict)
    for aname in ACTORS:
        if aname not in actor_tables:
            raise r.fail("[actors]", f"missing [actors.{aname}]; both 'robot' and 'human' are required")
        t = actor_tables[aname]
        where = f"[actors.{aname}]"
        r.keys(t, "actor", where)
        radius = float(r.get(t, "radius", where, (int, float)))
        if not 0.05 <= radius <= 0.6:
            raise r.fail(where, f"radius {radius} m out of range [0.05, 0.6]")
        actors[aname] = ActorSpec(aname, r.choice(r.get(t, "start", where, str), place_names, where, "place"),
                                  radius)
    for extra in set(actor_tables) - set(ACTORS):
        raise r.fail("[actors]", f"unknown actor '{extra}'.{did_you_mean(extra, ACTORS)}")

    household = Household(
        name=name, description=str(data.get("description", "")), size=size, rooms=tuple(rooms),
        doors=tuple(doors), places=tuple(places), obstacles=tuple(obstacles), items=tuple(items),
        initial=initial, actors=actors, routines=tuple(data.get("routines", ())),
        scenarios=tuple(data.get("scenarios", ())), source=path,
    )
    _check_layout(household, r)
    return household


def _check_layout(h: Household, r: _Reader) -> None:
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
