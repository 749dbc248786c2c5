"""Frozen floor-plan primitives (metres): rectangles, rooms, doors and boxes.

Coordinates are in metres [m] in the floor frame (``+x`` east, ``+y`` north).  Constructors coerce
sequences to tuples of floats, so values read straight from TOML (lists) are accepted and the objects
stay hashable.  :mod:`dataplan_env.geometry.walls` and :mod:`dataplan_env.geometry.shapes` build on them.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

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
