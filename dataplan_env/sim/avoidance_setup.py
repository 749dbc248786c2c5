"""The :class:`~dataplan_env.sim.avoidance.Avoidance` of a household: its paths, OMPL planners and slots.

:func:`avoidance_for` builds the avoidance an env's ``avoidance=`` option asks for, with the household's
travel paths (:func:`household_paths`, also the actors' moves in both executors), the robot's detours
around a standing human and its routes between any two free points (OMPL, :mod:`dataplan_env.geometry`),
a straight-line check, and the robot's standing slots.  Units: metres [m].
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from dataplan_env.sim.avoidance import Avoidance
from dataplan_env.sim.keep_distance import Detour, Discs, Point, Route, Straight

if TYPE_CHECKING:
    from dataplan_env.household import Household

__all__ = ["avoidance_for", "detour_planner", "household_paths", "route_planner", "straight_checker"]


_PATHS: dict[tuple[str, str], dict[str, dict[tuple[str, str], tuple[Point, ...]]]] = {}


def household_paths(household: Household, seed: int = 0) -> dict[str, dict[tuple[str, str], tuple[Point, ...]]]:
    """``{actor: {(from, to): polyline}}`` between approach points: the paths behind the travel costs."""
    from dataplan_env import geometry
    from dataplan_env.layout import approach_points, floor_plan

    key = (household.fingerprint, str(seed))
    if key not in _PATHS:
        plan = floor_plan(household)
        _PATHS[key] = {
            actor: geometry.travel_paths(plan, approach_points(household, spec.radius, actor), spec.radius, seed,
                                         what="approach point of place")
            for actor, spec in household.actors.items()}
    return _PATHS[key]


def avoidance_for(household: Household, mode: bool | str, clearance: float) -> Avoidance:
    """The :class:`Avoidance` of an env's ``avoidance=`` option: True (the robot keeps its distance:
    slots chosen away from the human, detours around a standing human), ``"watch"`` or False
    (separations recorded, no adapting)."""
    radii = {a: spec.radius for a, spec in household.actors.items()}
    if mode is not True:
        return Avoidance(False, clearance, radii=radii)
    from dataplan_env.household.standing import slot_options

    return Avoidance(True, clearance, radii=radii, detour=detour_planner(household),
                     slots=slot_options(household, clearance), route=route_planner(household),
                     straight=straight_checker(household), walks=household_paths(household)["human"])


def detour_planner(household: Household, seed: int = 0) -> Detour:
    """OMPL paths for the robot that keep its centre out of keep-out discs (a standing human)."""
    from dataplan_env import geometry
    from dataplan_env.layout import floor_plan

    plan = floor_plan(household)
    radius = household.actors["robot"].radius

    def plan_around(start: Point, goal: Point, discs: Discs) -> tuple[Point, ...] | None:
        found = geometry.plan_path_around(plan, start, goal, radius, discs, seed)
        return None if found is None else found.points

    return plan_around


_ROUTES: dict[tuple[str, int], dict[tuple[float, ...], tuple[Point, ...] | None]] = {}


def route_planner(household: Household, seed: int = 0) -> Route:
    """Collision-free robot paths between any two free points, cached per pair of points: the corner
    roadmap's taut route (deterministic, whatever the process planned before), OMPL only where it has none."""
    from dataplan_env import geometry
    from dataplan_env.layout import floor_plan

    plan = floor_plan(household)
    radius = household.actors["robot"].radius
    memo = _ROUTES.setdefault((household.fingerprint, seed), {})
    if len(_ROUTES) > 8:
        _ROUTES.pop(next(iter(_ROUTES)))

    def route(start: Point, goal: Point) -> tuple[Point, ...] | None:
        key = (*start, *goal)  # exact: a rounded key would hand a route planned from a neighbouring point
        if key not in memo:  # to whichever query came second, so results would depend on the order of trials
            if len(memo) > 4096:
                memo.clear()
            try:
                memo[key] = geometry.plan_path(plan, start, goal, radius, seed, time_limit_s=0.05, restarts=0).points
            except (geometry.NoPathError, geometry.BlockedPointError):
                memo[key] = None
        return memo[key]

    return route


def straight_checker(household: Household) -> Straight:
    """Whether the robot's disc can go straight from one point to another (walls and furniture)."""
    from dataplan_env.geometry.collision import collision_model
    from dataplan_env.layout import floor_plan

    model = collision_model(floor_plan(household), household.actors["robot"].radius + 1e-3)
    return lambda a, b: model.point_free(*b) and model.segment_free(a[0], a[1], b[0], b[1])
