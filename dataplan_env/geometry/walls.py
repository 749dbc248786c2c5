"""Walls of a :class:`FloorPlan`: every room edge once, minus the door gaps (metres)."""

from __future__ import annotations

import itertools
from collections.abc import Hashable
from dataclasses import dataclass
from functools import lru_cache
from typing import Protocol

from dataplan_env.geometry.primitives import _TOL, Door, Rect, Room

Point = tuple[float, float]
Segment = tuple[Point, Point]


class RoomsAndDoors(Hashable, Protocol):
    """What the walls need of a :class:`~dataplan_env.geometry.shapes.FloorPlan` (which validates its
    doors with :func:`walls`, so this module cannot import it)."""

    @property
    def rooms(self) -> tuple[Room, ...]: ...

    @property
    def doors(self) -> tuple[Door, ...]: ...

    def room(self, name: str) -> Room: ...


@dataclass(frozen=True)
class Wall:
    """A straight wall piece from ``start`` to ``end`` [m] (axis-aligned, ``start`` < ``end``).

    ``rooms`` holds one name for an outer wall and two for a wall between rooms.  ``door_at_start`` /
    ``door_at_end`` tell whether that end borders a door gap (the wall is not extended into the gap).
    """

    start: Point
    end: Point
    rooms: tuple[str, ...]
    door_at_start: bool = False
    door_at_end: bool = False

    @property
    def label(self) -> str:
        """e.g. ``wall between 'kitchen' and 'livingroom'`` or ``outer wall of 'kitchen'``."""
        if len(self.rooms) == 2:
            return f"wall between '{self.rooms[0]}' and '{self.rooms[1]}'"
        return f"outer wall of '{self.rooms[0]}'"

    @property
    def length(self) -> float:
        """Length [m]."""
        return abs(self.end[0] - self.start[0]) + abs(self.end[1] - self.start[1])


def _shared_edge(a: Rect, b: Rect) -> tuple[str, float, float, float] | None:
    """``(orientation, coordinate, lo, hi)`` of the edge two rectangles share, or None.

    ``orientation`` is ``"v"`` for a wall on ``x = coordinate`` spanning ``y`` in ``[lo, hi]`` and
    ``"h"`` for ``y = coordinate`` spanning ``x``.
    """
    for ax_lo, ax_hi, bx_lo, bx_hi, lo_a, hi_a, lo_b, hi_b, kind in (
        (a.xmin, a.xmax, b.xmin, b.xmax, a.ymin, a.ymax, b.ymin, b.ymax, "v"),
        (a.ymin, a.ymax, b.ymin, b.ymax, a.xmin, a.xmax, b.xmin, b.xmax, "h"),
    ):
        for c_a, c_b in ((ax_hi, bx_lo), (ax_lo, bx_hi)):
            if abs(c_a - c_b) <= _TOL:
                lo, hi = max(lo_a, lo_b), min(hi_a, hi_b)
                if hi - lo > _TOL:
                    return (kind, c_a, lo, hi)
    return None


def _door_gap(plan: RoomsAndDoors, door: Door) -> tuple[str, float, float, float]:
    """``(orientation, coordinate, lo, hi)`` of the gap a door cuts; ValueError if misplaced."""
    a, b = (plan.room(n) for n in door.between)
    edge = _shared_edge(a.bounds, b.bounds)
    if edge is None:
        raise ValueError(
            f"{door.label}: rooms '{a.name}' and '{b.name}' share no wall, so no door can join them; "
            "fix 'between' or the room bounds"
        )
    kind, c, lo, hi = edge
    cx, cy = door.center
    along, across = (cy, cx) if kind == "v" else (cx, cy)
    axis, other = ("x", "y") if kind == "v" else ("y", "x")
    wall_txt = f"the wall between '{a.name}' and '{b.name}' ({axis} = {c:g}, {other} in [{lo:g}, {hi:g}])"
    if abs(across - c) > 1e-6:
        raise ValueError(f"{door.label}: the centre is not on {wall_txt}; set its {axis} to {c:g}")
    g_lo, g_hi = along - door.width / 2, along + door.width / 2
    if g_lo < lo - 1e-6 or g_hi > hi + 1e-6:
        raise ValueError(
            f"{door.label}: the {door.width:g} m gap [{g_lo:g}, {g_hi:g}] runs past the end of {wall_txt}; "
            "narrow the door or move its centre"
        )
    return (kind, c, g_lo, g_hi)


@lru_cache(maxsize=64)
def walls(plan: RoomsAndDoors) -> tuple[Wall, ...]:
    """All wall pieces of ``plan`` with the rooms they separate (each shared edge once).

    Raises ValueError when a door is not on an edge shared by exactly its two rooms, or when doors overlap.
    """
    # lines[(kind, coordinate)] -> list of (lo, hi, room name)
    lines: dict[tuple[str, float], list[tuple[float, float, str]]] = {}
    for room in plan.rooms:
        b = room.bounds
        for key, lo, hi in (
            (("h", b.ymin), b.xmin, b.xmax),
            (("h", b.ymax), b.xmin, b.xmax),
            (("v", b.xmin), b.ymin, b.ymax),
            (("v", b.xmax), b.ymin, b.ymax),
        ):
            k = (key[0], round(key[1], 9))
            lines.setdefault(k, []).append((lo, hi, room.name))
    gaps: dict[tuple[str, float], list[tuple[float, float, Door]]] = {}
    for door in plan.doors:
        kind, c, lo, hi = _door_gap(plan, door)
        k = (kind, round(c, 9))
        for o_lo, o_hi, other in gaps.get(k, []):
            if lo < o_hi - _TOL and o_lo < hi - _TOL:
                raise ValueError(f"{door.label} overlaps {other.label}; move or narrow one of them")
        gaps.setdefault(k, []).append((lo, hi, door))

    order = {r.name: i for i, r in enumerate(plan.rooms)}
    out: list[Wall] = []
    for (kind, c), edges in sorted(lines.items()):
        line_gaps = gaps.get((kind, c), [])
        cuts = sorted({v for lo, hi, _ in edges for v in (lo, hi)} | {v for lo, hi, _ in line_gaps for v in (lo, hi)})
        pieces: list[tuple[float, float, tuple[str, ...]]] = []
        for u, v in itertools.pairwise(cuts):
            if v - u <= _TOL:
                continue
            mid = (u + v) / 2
            rooms = tuple(sorted({n for lo, hi, n in edges if lo - _TOL <= mid <= hi + _TOL}, key=lambda n: order[n]))
            gap = next((d for lo, hi, d in line_gaps if lo < mid < hi), None)
            if gap is not None:
                if set(rooms) != set(gap.between):
                    raise ValueError(
                        f"{gap.label}: the gap lies on an edge of {', '.join(repr(r) for r in rooms)}, "
                        f"not on an edge shared by exactly '{gap.between[0]}' and '{gap.between[1]}'"
                    )
                continue
            if rooms:
                pieces.append((u, v, rooms))
        gap_ends = [v for lo, hi, _ in line_gaps for v in (lo, hi)]
        merged: list[list] = []
        for u, v, rooms in pieces:
            if merged and abs(merged[-1][1] - u) <= _TOL and merged[-1][2] == rooms:
                merged[-1][1] = v
            else:
                merged.append([u, v, rooms])
        for u, v, rooms in merged:
            start, end = ((c, u), (c, v)) if kind == "v" else ((u, c), (v, c))
            out.append(Wall(start, end, rooms,
                            door_at_start=any(abs(u - g) <= _TOL for g in gap_ends),
                            door_at_end=any(abs(v - g) <= _TOL for g in gap_ends)))
    return tuple(out)


def wall_segments(plan: RoomsAndDoors) -> list[Segment]:
    """All room-rectangle edges as segments ``((x0, y0), (x1, y1))`` [m], minus the door gaps.

    Each shared edge appears once, the outer boundary is included, and collinear touching pieces are
    merged.  Raises ValueError naming the door and rooms when a door is not on an edge shared by
    exactly its two rooms.
    """
    segs: list[list[float]] = []
    for w in walls(plan):
        (x0, y0), (x1, y1) = w.start, w.end
        if segs:
            px0, py0, px1, py1 = segs[-1]
            same_line = (x0 == x1 == px0 == px1) or (y0 == y1 == py0 == py1)
            if same_line and abs(px1 - x0) + abs(py1 - y0) <= _TOL:
                segs[-1][2:] = [x1, y1]
                continue
        segs.append([x0, y0, x1, y1])
    return [((a, b), (c, d)) for a, b, c, d in segs]
