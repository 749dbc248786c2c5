"""Plain, frozen floor-plan shapes (metres), independent of the household loader.

Coordinates are in metres [m] in the floor frame: the floor is ``[0, size[0]] x [0, size[1]]``,
``+x`` is east and ``+y`` is north.  Constructors coerce sequences to tuples of floats, so values read
straight from TOML (lists) are accepted and the objects stay hashable.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from dataplan_env.names import did_you_mean

_TOL = 1e-9  # [m] geometric tolerance for "lies on" / "touches" tests


def _pair(value: Any, what: str) -> tuple[float, float]:
    try:
        a, b = value
        return (float(a), float(b))
    except (TypeError, ValueError):
        raise ValueError(f"{what} must be a pair of numbers [m], got {value!r}") from None




@dataclass(frozen=True)
class Rect:
    """Axis-aligned rectangle ``[xmin, xmax] x [ymin, ymax]`` [m]."""

    xmin: float
    ymin: float
    xmax: float
    ymax: float

    def __post_init__(self) -> None:
        for f in ("xmin", "ymin", "xmax", "ymax"):
            object.__setattr__(self, f, float(getattr(self, f)))
        if not (self.xmin < self.xmax and self.ymin < self.ymax):
            raise ValueError(
                f"Rect({self.xmin}, {self.ymin}, {self.xmax}, {self.ymax}) is empty: "
                "need xmin < xmax and ymin < ymax (order is xmin, ymin, xmax, ymax)"
            )

    @property
    def width(self) -> float:
        """Extent along x [m]."""
        return self.xmax - self.xmin

    @property
    def height(self) -> float:
        """Extent along y [m]."""
        return self.ymax - self.ymin

    @property
    def area(self) -> float:
        """Area [m^2]."""
        return self.width * self.height

    def contains(self, x: float, y: float, tol: float = _TOL) -> bool:
        """True if ``(x, y)`` [m] lies in the closed rectangle (grown by ``tol`` [m])."""
        return self.xmin - tol <= x <= self.xmax + tol and self.ymin - tol <= y <= self.ymax + tol

    def overlap_area(self, other: Rect) -> float:
        """Area [m^2] of the intersection with ``other`` (0 when they only touch)."""
        w = min(self.xmax, other.xmax) - max(self.xmin, other.xmin)
        h = min(self.ymax, other.ymax) - max(self.ymin, other.ymin)
        return w * h if w > 0 and h > 0 else 0.0


@dataclass(frozen=True)
class Room:
    """A named axis-aligned room; rooms of a :class:`FloorPlan` tile its floor."""

    name: str
    bounds: Rect

    def __post_init__(self) -> None:
        if not isinstance(self.bounds, Rect):
            object.__setattr__(self, "bounds", Rect(*self.bounds))


@dataclass(frozen=True)
class Door:
    """A gap of ``width`` [m] centred at ``center`` [m] in the wall shared by the two rooms ``between``."""

    between: tuple[str, str]
    center: tuple[float, float]
    width: float

    def __post_init__(self) -> None:
        between = tuple(str(r) for r in self.between)
        if len(between) != 2 or between[0] == between[1]:
            raise ValueError(f"door at {self.center}: 'between' must name two different rooms, got {between}")
        object.__setattr__(self, "between", between)
        object.__setattr__(self, "center", _pair(self.center, f"door {between} center"))
        object.__setattr__(self, "width", float(self.width))
        if not self.width > 0:
            raise ValueError(f"{self.label}: width must be > 0 m, got {self.width}")

    @property
    def label(self) -> str:
        """Human-readable name, e.g. ``door kitchen-livingroom at (4.0, 6.2)``."""
        return f"door {self.between[0]}-{self.between[1]} at ({self.center[0]:g}, {self.center[1]:g})"


@dataclass(frozen=True)
class Box:
    """A named axis-aligned obstacle: ``center`` [m], ``size`` = (width along x, depth along y) [m]."""

    name: str
    center: tuple[float, float]
    size: tuple[float, float]

    def __post_init__(self) -> None:
        object.__setattr__(self, "center", _pair(self.center, f"obstacle '{self.name}' center"))
        object.__setattr__(self, "size", _pair(self.size, f"obstacle '{self.name}' size"))
        if not (self.size[0] > 0 and self.size[1] > 0):
            raise ValueError(f"obstacle '{self.name}': size must be positive [m], got {self.size}")

    @property
    def rect(self) -> Rect:
        """The footprint as a :class:`Rect` [m]."""
        (cx, cy), (w, d) = self.center, self.size
        return Rect(cx - w / 2, cy - d / 2, cx + w / 2, cy + d / 2)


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
        from dataplan_env.geometry.walls import walls  # here: walls imports this module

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
