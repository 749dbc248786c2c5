"""Per-actor travel distances between the places of a household [m].

Actors stand at a place's approach point (:func:`~dataplan_env.household.floor.approach_points`);
distances are OMPL path lengths between approach points, stored on disk by the geometry module (keyed
by the floor-plan geometry, points, radius and seed) and kept in memory per process keyed by the
household's :attr:`~dataplan_env.household.Household.fingerprint`, the actor's radius and the seed:
never by the household's name, so your own file with any name, or a bundled name with moved
furniture, gets its own distances.
"""

from __future__ import annotations

from dataplan_env import geometry
from dataplan_env.household import Household
from dataplan_env.household.floor import approach_points, floor_plan

__all__ = ["approach_points", "floor_plan", "travel_distances"]

_MEMO: dict[tuple[str, float, int, str], dict[tuple[str, str], float]] = {}


def _distances(household: Household, radius: float, seed: int, actor: str) -> dict[tuple[str, str], float]:
    # the actor is part of the key only when it has standing slots of its own (household.stands)
    key = (household.fingerprint, float(radius), int(seed), actor if actor in household.stands else "")
    found = _MEMO.get(key)
    if found is None:
        found = geometry.travel_distances(floor_plan(household), approach_points(household, radius, actor), radius,
                                          seed, what="approach point of place")
        _MEMO[key] = found
    return found


def travel_distances(household: Household, seed: int = 0) -> dict[str, dict[tuple[str, str], float]]:
    """``{actor: {(from, to): metres}}`` for both actors (computed once per geometry, then cached)."""
    return {actor: _distances(household, spec.radius, seed, actor) for actor, spec in household.actors.items()}
