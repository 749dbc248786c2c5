"""The household's floor plan for the geometry module, and per-actor travel distances between places.

Actors stand at a place's approach point (in front of its ``facing`` side, clear by their radius);
travel distances are OMPL path lengths between approach points, cached on disk by the geometry module.
"""

from __future__ import annotations

from functools import lru_cache

from dataplan_env import geometry
from dataplan_env.household import Household, load_household


def floor_plan(household: Household) -> geometry.FloorPlan:
    rooms = tuple(geometry.Room(r.name, geometry.Rect(*r.bounds)) for r in household.rooms)
    doors = tuple(geometry.Door(d.between, d.center, d.width) for d in household.doors)
    boxes = tuple(geometry.Box(p.name, p.center, p.size) for p in household.places)
    boxes += tuple(geometry.Box(o.name, o.center, o.size) for o in household.obstacles)
    return geometry.FloorPlan(household.size, rooms, doors, boxes)


def approach_points(household: Household, radius: float) -> dict[str, tuple[float, float]]:
    """Where an actor of ``radius`` [m] stands to use each place [m]."""
    return {p.name: geometry.approach_point(p.center, p.size, p.facing, radius) for p in household.places}


@lru_cache(maxsize=32)
def _distances(household_name: str, actor: str, seed: int) -> dict[tuple[str, str], float]:
    household = load_household(household_name)
    radius = household.actors[actor].radius
    return geometry.travel_distances(floor_plan(household), approach_points(household, radius), radius, seed,
                                     what="approach point of place")


def travel_distances(household: Household, seed: int = 0) -> dict[str, dict[tuple[str, str], float]]:
    """``{actor: {(from, to): metres}}`` for both actors (computed once per household, then cached)."""
    return {actor: _distances(household.name, actor, seed) for actor in household.actors}
