"""The household's floor plan for the geometry module, and where actors stand to use each place."""

from __future__ import annotations

from dataplan_env import geometry
from dataplan_env.household.model import Household


def floor_plan(household: Household) -> geometry.FloorPlan:
    """Rooms, doors, and every place and obstacle as a box [m]."""
    rooms = tuple(geometry.Room(r.name, geometry.Rect(*r.bounds)) for r in household.rooms)
    doors = tuple(geometry.Door(d.between, d.center, d.width) for d in household.doors)
    boxes = tuple(geometry.Box(p.name, p.center, p.size) for p in household.places)
    boxes += tuple(geometry.Box(o.name, o.center, o.size) for o in household.obstacles)
    return geometry.FloorPlan(household.size, rooms, doors, boxes)


def approach_points(household: Household, radius: float, actor: str | None = None) -> dict[str, tuple[float, float]]:
    """Where an actor of ``radius`` [m] stands to use each place [m]: centred in front of its ``facing``
    side, unless the household gives ``actor`` a standing slot of its own there (``household.stands``)."""
    own = household.stands.get(actor, {}) if actor is not None else {}
    return {p.name: own.get(p.name) or geometry.approach_point(p.center, p.size, p.facing, radius)
            for p in household.places}
