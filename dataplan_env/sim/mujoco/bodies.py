"""Heights of places and shapes of items for the MuJoCo scene, read from ``assets/bodies.toml``.

The 2-D household description gives footprints; this adds what a 3-D body needs.  Units: metres [m],
kilograms [kg].  Shapes use MuJoCo half-sizes.
"""

from __future__ import annotations

import tomllib
from dataclasses import dataclass
from functools import lru_cache
from typing import Any

from dataplan_env import paths
from dataplan_env.household import Item, Place

SHAPES = ("box", "cylinder", "sphere")


@dataclass(frozen=True)
class PlaceShape:
    """``height`` [m] of the top; ``open`` = hollow and open-topped, items on the floor at ``interior_z``."""

    height: float
    open: bool
    interior_z: float  # [m] where items rest (top for a solid place)


@dataclass(frozen=True)
class ItemShape:
    shape: str
    size: tuple[float, ...]  # MuJoCo half-sizes [m]
    mass: float  # [kg]

    @property
    def half_height(self) -> float:
        """[m] from the centre to the bottom."""
        return self.size[0] if self.shape == "sphere" else self.size[-1]

    @property
    def radius(self) -> float:
        """[m] horizontal extent (bounding circle)."""
        if self.shape == "box":
            return float((self.size[0] ** 2 + self.size[1] ** 2) ** 0.5)
        return self.size[0]


@lru_cache(maxsize=1)
def _table() -> dict[str, Any]:
    with open(paths.assets_dir() / "bodies.toml", "rb") as f:
        return tomllib.load(f)


def place_shape(place: Place) -> PlaceShape:
    """The 3-D shape of ``place`` (its kind's entry, else the default)."""
    table = _table()["places"]
    entry = {**table["default"], **table.get(place.kind, {})}
    height = float(entry["height"])
    hollow = bool(entry.get("open", False))
    interior = height * float(entry.get("interior", 1.0)) if hollow else height
    return PlaceShape(height, hollow, interior)


def item_shape(item: Item) -> ItemShape:
    """Shape, half-sizes and mass of an object (by type) or a container (by kind)."""
    table = _table()
    group, key = ("containers", item.kind or "") if item.type == "container" else ("items", item.type)
    entry = table[group].get(key, table[group]["default"])
    shape = str(entry["shape"])
    if shape not in SHAPES:
        raise ValueError(f"bodies.toml: [{group}.{key}] shape '{shape}' is not one of {', '.join(SHAPES)}")
    size = tuple(float(v) for v in entry["size"])
    need = {"box": 3, "cylinder": 2, "sphere": 1}[shape]
    if len(size) != need or min(size) <= 0:
        raise ValueError(f"bodies.toml: [{group}.{key}] a {shape} needs {need} positive half-sizes, got {size}")
    return ItemShape(shape, size, float(entry.get("mass", 0.2)))
