"""Exact collision tests for a disc actor (radius [m]) against walls and obstacle boxes.

Every solid is an axis-aligned rectangle: wall pieces are thickened by ``wall_thickness / 2`` on each
side (and extended by the same amount at ends that do not border a door gap, which closes corners);
obstacle boxes are their footprints.  A disc of radius ``r`` centred at ``p`` is free when ``p`` is on
the floor and its distance to every solid is at least ``r``.  Segment tests are exact (analytic
segment-rectangle distance), not sampled.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

from dataplan_env.geometry.shapes import FloorPlan
from dataplan_env.geometry.walls import walls

_CELL = 0.25  # [m] grid cell of the point-query acceleration structure


@dataclass(frozen=True)
class Solid:
    """A named axis-aligned solid rectangle [m] that a disc actor must keep clear of."""

    label: str
    xmin: float
    ymin: float
    xmax: float
    ymax: float


@lru_cache(maxsize=64)
def solids(plan: FloorPlan) -> tuple[Solid, ...]:
    """Wall pieces (with thickness) followed by obstacle boxes, as :class:`Solid` rectangles [m]."""
    h = plan.wall_thickness / 2
    out: list[Solid] = []
    for w in walls(plan):
        (x0, y0), (x1, y1) = w.start, w.end
        s0 = 0.0 if w.door_at_start else h
        s1 = 0.0 if w.door_at_end else h
        if x0 == x1:  # vertical
            out.append(Solid(w.label, x0 - h, y0 - s0, x0 + h, y1 + s1))
        else:
            out.append(Solid(w.label, x0 - s0, y0 - h, x1 + s1, y0 + h))
    for b in plan.obstacles:
        r = b.rect
        out.append(Solid(f"'{b.name}'", r.xmin, r.ymin, r.xmax, r.ymax))
    return tuple(out)


def _rect_d2(x: float, y: float, a: float, b: float, c: float, d: float) -> float:
    """Squared distance [m^2] from (x, y) to the rectangle [a, c] x [b, d]."""
    dx = a - x if x < a else (x - c if x > c else 0.0)
    dy = b - y if y < b else (y - d if y > d else 0.0)
    return dx * dx + dy * dy


def _seg_point_d2(x0: float, y0: float, x1: float, y1: float, px: float, py: float) -> float:
    """Squared distance [m^2] from (px, py) to the segment (x0, y0)-(x1, y1)."""
    vx, vy = x1 - x0, y1 - y0
    L2 = vx * vx + vy * vy
    t = 0.0 if L2 == 0.0 else max(0.0, min(1.0, ((px - x0) * vx + (py - y0) * vy) / L2))
    ex, ey = x0 + t * vx - px, y0 + t * vy - py
    return ex * ex + ey * ey


def _seg_hits_rect(x0: float, y0: float, x1: float, y1: float, a: float, b: float, c: float, d: float) -> bool:
    """True if the segment meets the closed rectangle [a, c] x [b, d] (Liang-Barsky clipping)."""
    t0, t1 = 0.0, 1.0
    dx, dy = x1 - x0, y1 - y0
    for p, q in ((-dx, x0 - a), (dx, c - x0), (-dy, y0 - b), (dy, d - y0)):
        if p == 0.0:
            if q < 0.0:
                return False
        else:
            t = q / p
            if p < 0.0:
                if t > t1:
                    return False
                t0 = max(t0, t)
            else:
                if t < t0:
                    return False
                t1 = min(t1, t)
    return t0 <= t1


class CollisionModel:
    """Free-space queries for one floor plan and one disc radius ``radius`` [m].

    ``radius`` is the effective radius used for the tests (callers add any safety clearance).
    """

    def __init__(self, plan: FloorPlan, radius: float):
        if not (radius >= 0 and math.isfinite(radius)):
            raise ValueError(f"radius must be a finite number >= 0 m, got {radius}")
        self.plan = plan
        self.radius = float(radius)
        self.r2 = max(self.radius * self.radius, 1e-18)  # radius 0: a point inside a solid still collides
        self.solids = solids(plan)
        self.width, self.height = plan.size
        r = self.radius
        # Inflated bounding boxes (for cheap rejection) and a uniform grid for point queries.
        self._boxes = [(s.xmin, s.ymin, s.xmax, s.ymax) for s in self.solids]
        self._inflated = [(a - r, b - r, c + r, d + r) for a, b, c, d in self._boxes]
        self._nx = max(1, math.ceil(self.width / _CELL))
        self._ny = max(1, math.ceil(self.height / _CELL))
        grid: list[list[tuple[float, float, float, float]]] = [[] for _ in range(self._nx * self._ny)]
        for box, (a, b, c, d) in zip(self._boxes, self._inflated):
            i0, i1 = self._ix(a), self._ix(c)
            j0, j1 = self._iy(b), self._iy(d)
            for j in range(j0, j1 + 1):
                for i in range(i0, i1 + 1):
                    grid[j * self._nx + i].append(box)
        self._grid = [tuple(cell) for cell in grid]
        self._rows = [
            (ia, ib, ic, idd, a, b, c, d, (a + c) / 2, (b + d) / 2, math.hypot(c - a, d - b) / 2)
            for (ia, ib, ic, idd), (a, b, c, d) in zip(self._inflated, self._boxes, strict=True)
        ]

    def _ix(self, x: float) -> int:
        return min(self._nx - 1, max(0, int(x / _CELL)))

    def _iy(self, y: float) -> int:
        return min(self._ny - 1, max(0, int(y / _CELL)))

    def on_floor(self, x: float, y: float) -> bool:
        """True if (x, y) [m] lies on the floor rectangle."""
        return 0.0 <= x <= self.width and 0.0 <= y <= self.height

    def point_free(self, x: float, y: float) -> bool:
        """True if a disc centred at (x, y) [m] is on the floor and clear of every solid."""
        if not (0.0 <= x <= self.width and 0.0 <= y <= self.height):
            return False
        r2 = self.r2
        for a, b, c, d in self._grid[self._iy(y) * self._nx + self._ix(x)]:
            dx = a - x if x < a else (x - c if x > c else 0.0)
            if dx * dx >= r2:
                continue
            dy = b - y if y < b else (y - d if y > d else 0.0)
            if dx * dx + dy * dy < r2:
                return False
        return True

    def blockers(self, x: float, y: float) -> list[str]:
        """Labels of what keeps a disc at (x, y) [m] from being free (empty when free)."""
        out: list[str] = []
        if not self.on_floor(x, y):
            out.append(f"the floor edge (the floor is [0, {self.width:g}] x [0, {self.height:g}] m)")
        for s in self.solids:
            if _rect_d2(x, y, s.xmin, s.ymin, s.xmax, s.ymax) < self.r2 and s.label not in out:
                out.append(s.label)
        return out

    def segment_free(self, x0: float, y0: float, x1: float, y1: float) -> bool:
        """True if the disc swept along the straight segment (x0, y0)-(x1, y1) [m] stays free (exact).

        Exact because the distance between a segment and a disjoint rectangle is attained at a segment
        end (to the rectangle) or at a rectangle corner (to the segment).
        """
        if not (0.0 <= x0 <= self.width and 0.0 <= y0 <= self.height
                and 0.0 <= x1 <= self.width and 0.0 <= y1 <= self.height):
            return False  # the floor is convex, so both ends on it means the whole segment is
        r2, r = self.r2, self.radius
        sx0, sx1 = (x0, x1) if x0 <= x1 else (x1, x0)
        sy0, sy1 = (y0, y1) if y0 <= y1 else (y1, y0)
        vx, vy = x1 - x0, y1 - y0
        L2 = vx * vx + vy * vy
        inv_L2 = 1.0 / L2 if L2 > 0.0 else 0.0
        inv_L = math.sqrt(inv_L2)
        for ia, ib, ic, idd, a, b, c, d, mx, my, half_diag in self._rows:
            if ic < sx0 or ia > sx1 or idd < sy0 or ib > sy1:
                continue
            # the rectangle's circumcircle is farther than r from the segment's line: no contact
            if L2 > 0.0 and abs(vx * (my - y0) - vy * (mx - x0)) * inv_L > half_diag + r:
                continue
            for px, py in ((x0, y0), (x1, y1)):
                dx = a - px if px < a else (px - c if px > c else 0.0)
                dy = b - py if py < b else (py - d if py > d else 0.0)
                if dx * dx + dy * dy < r2:
                    return False
            if _seg_hits_rect(x0, y0, x1, y1, a, b, c, d):
                return False
            for px, py in ((a, b), (a, d), (c, b), (c, d)):
                t = ((px - x0) * vx + (py - y0) * vy) * inv_L2
                if t < 0.0:
                    t = 0.0
                elif t > 1.0:
                    t = 1.0
                ex, ey = x0 + t * vx - px, y0 + t * vy - py
                if ex * ex + ey * ey < r2:
                    return False
        return True


@lru_cache(maxsize=32)
def collision_model(plan: FloorPlan, radius: float) -> CollisionModel:
    """A cached :class:`CollisionModel` for ``plan`` and effective ``radius`` [m]."""
    return CollisionModel(plan, radius)


def is_free(plan: FloorPlan, x: float, y: float, radius: float) -> bool:
    """True if a disc of ``radius`` [m] centred at (x, y) [m] is inside the floor and clear of walls
    (with their thickness) and of all obstacle boxes."""
    return collision_model(plan, float(radius)).point_free(float(x), float(y))


def blockers(plan: FloorPlan, x: float, y: float, radius: float) -> list[str]:
    """What blocks a disc of ``radius`` [m] at (x, y) [m]: wall and obstacle labels (empty if free)."""
    return collision_model(plan, float(radius)).blockers(float(x), float(y))
