"""The floor plan (metres), independent of the household loader: rooms, doors, boxes and walls.

Coordinates are in metres [m] in the floor frame: the floor is ``[0, size[0]] x [0, size[1]]``,
``+x`` is east and ``+y`` is north.  Constructors coerce sequences to tuples of floats, so values read
straight from TOML (lists) are accepted and the objects stay hashable.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from dataplan_env.geometry.primitives import Box, Door, Rect, Room, _pair
from dataplan_env.geometry.walls import walls
from dataplan_env.names import did_you_mean


@dataclass(frozen=True)
class FloorPlan:
    """Floor ``size`` [m], rooms that tile it, doors, obstacle boxes and the wall thickness [m].

    Walls are centred on the room edges (half the thickness on each side).  Construction validates
    the rooms (inside the floor, no overlaps, tiling), unique names and the doors (each on an edge
    shared by exactly its two rooms, no overlaps); errors name the offending entry and the fix.
    """

    size: tuple[float, float]
    rooms: tuple[Room, ...]
    doors: tuple[Door, ...] = ()
    obstacles: tuple[Box, ...] = ()
    wall_thickness: float = 0.1

    def __post_init__(self) -> None:
        object.__setattr__(self, "size", _pair(self.size, "floor size"))
        object.__setattr__(self, "rooms", tuple(self.rooms))
        object.__setattr__(self, "doors", tuple(self.doors))
        object.__setattr__(self, "obstacles", tuple(self.obstacles))
        object.__setattr__(self, "wall_thickness", float(self.wall_thickness))
        w, h = self.size
        if not (w > 0 and h > 0):
            raise ValueError(f"floor size must be positive [m], got {self.size}")
        if self.wall_thickness < 0:
            raise ValueError(f"wall_thickness must be >= 0 m, got {self.wall_thickness}")
        if not self.rooms:
            raise ValueError("a floor plan needs at least one room")
        names = [r.name for r in self.rooms]
        dup = sorted({n for n in names if names.count(n) > 1})
        if dup:
            raise ValueError(f"room names must be unique; repeated: {', '.join(dup)}")
        floor = Rect(0.0, 0.0, w, h)
        for r in self.rooms:
            b = r.bounds
            if not (floor.contains(b.xmin, b.ymin) and floor.contains(b.xmax, b.ymax)):
                raise ValueError(
                    f"room '{r.name}' bounds ({b.xmin:g}, {b.ymin:g}, {b.xmax:g}, {b.ymax:g}) leave the floor "
                    f"[0, {w:g}] x [0, {h:g}] m; shrink the room or enlarge the floor"
                )
        for i, first in enumerate(self.rooms):
            for second in self.rooms[i + 1:]:
                if first.bounds.overlap_area(second.bounds) > 1e-9:
                    raise ValueError(f"rooms '{first.name}' and '{second.name}' overlap; rooms must tile the floor")
        covered = sum(r.bounds.area for r in self.rooms)
        if abs(covered - w * h) > 1e-6 * max(1.0, w * h):
            raise ValueError(
                f"rooms cover {covered:g} m^2 of the {w * h:g} m^2 floor; rooms must tile the floor "
                "(add a room for the gap or fix the bounds)"
            )
        known = set(names)
        for d in self.doors:
            for rn in d.between:
                if rn not in known:
                    raise ValueError(f"{d.label}: unknown room '{rn}'.{did_you_mean(rn, known, 'Known rooms')}")
        onames = [o.name for o in self.obstacles]
        dup = sorted({n for n in onames if onames.count(n) > 1})
        if dup:
            raise ValueError(f"obstacle names must be unique; repeated: {', '.join(dup)}")
        walls(self)  # validates the doors: each on an edge shared by exactly its two rooms

    def __hash__(self) -> int:  # cached: plans key the collision-model caches on every query
        h = self.__dict__.get("_hash")
        if h is None:
            h = hash((self.size, self.rooms, self.doors, self.obstacles, self.wall_thickness))
            object.__setattr__(self, "_hash", h)
        return h

    def room(self, name: str) -> Room:
        """The room called ``name`` (ValueError with the known names otherwise)."""
        for r in self.rooms:
            if r.name == name:
                return r
        raise ValueError(f"unknown room '{name}'.{did_you_mean(name, (r.name for r in self.rooms), 'Known rooms')}")

    def room_at(self, x: float, y: float) -> str | None:
        """Name of the room containing ``(x, y)`` [m] (first match on a shared edge), or None."""
        for r in self.rooms:
            if r.bounds.contains(x, y):
                return r.name
        return None

    def to_dict(self) -> dict[str, Any]:
        """A JSON-serialisable canonical description (used for cache keys)."""
        return {
            "size": list(self.size),
            "wall_thickness": self.wall_thickness,
            "rooms": [[r.name, [r.bounds.xmin, r.bounds.ymin, r.bounds.xmax, r.bounds.ymax]] for r in self.rooms],
            "doors": [[list(d.between), list(d.center), d.width] for d in self.doors],
            "obstacles": [[o.name, list(o.center), list(o.size)] for o in self.obstacles],
        }


FACINGS = ("north", "south", "east", "west")


def approach_point(
    center: tuple[float, float],
    size: tuple[float, float],
    facing: str,
    radius: float,
    margin: float = 0.1,
) -> tuple[float, float]:
    """Where a disc actor of ``radius`` [m] stands to use a place.

    The place is the footprint ``center`` [m], ``size`` = (width along x, depth along y) [m]; the actor
    stands centred in front of the ``facing`` side (``north`` = +y), ``margin`` [m] clear of it, i.e.
    its centre is ``radius + margin`` from that side.
    """
    if facing not in FACINGS:
        raise ValueError(f"facing must be one of {', '.join(FACINGS)}, got {facing!r}")
    if radius < 0 or margin < 0:
        raise ValueError(f"radius and margin must be >= 0 m, got radius={radius}, margin={margin}")
    (cx, cy), (w, d) = _pair(center, "center"), _pair(size, "size")
    off = radius + margin
    if facing == "north":
        return (cx, cy + d / 2 + off)
    if facing == "south":
        return (cx, cy - d / 2 - off)
    if facing == "east":
        return (cx + w / 2 + off, cy)
    return (cx - w / 2 - off, cy)
