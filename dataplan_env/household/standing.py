"""Separate standing slots for two bodies: where the robot stands so that it keeps its distance.

By default both actors stand centred in front of a place (their approach points differ only by their
radii, 0.05 m), so a hand-over at the countertop or two people at the sink put the two centres 5 cm
apart.  :func:`spaced` gives the robot a slot of its own at every place: the nearest free point
along the place's front (sideways, and up to 0.5 m further out) that is at least ``clearance`` [m]
from the human's standing point there, preferring points that are also that far from the human's
standing points at the other places.  The human keeps its standing points (and so its travel times);
the robot's travel distances and paths are computed for the new points like any others.

A place whose front has no such point (a narrow niche) keeps the robot's default point; it is listed
in :func:`crowded_places`, and the interference rule (:mod:`dataplan_env.symbolic.interference`) keeps
the two actors from working there at the same time.  Units: metres [m].
"""

from __future__ import annotations

import dataclasses
import math

from dataplan_env import geometry
from dataplan_env.household.floor import approach_points, floor_plan
from dataplan_env.household.model import Household

__all__ = ["MARGIN", "crowded_places", "robot_slots", "slot_options", "spaced"]

MARGIN = 0.05  # [m] a slot is at least clearance + MARGIN from the human's point
_STEP = 0.05  # [m] candidate spacing along the front
_REACH = 0.6  # [m] how far past the end of a place's front a slot may lie (the arm still reaches)
_OUT = (0.0, 0.1, 0.2, 0.3, 0.4, 0.5)  # [m] extra distance from the front

_AXES = {"north": ((1.0, 0.0), (0.0, 1.0)), "south": ((1.0, 0.0), (0.0, -1.0)),
         "east": ((0.0, 1.0), (1.0, 0.0)), "west": ((0.0, 1.0), (-1.0, 0.0))}  # (along the front, outwards)


def _candidates(household: Household, clearance: float
                ) -> dict[str, list[tuple[tuple[int, float], tuple[float, float]]]]:
    """Per place whose default robot point is too close to the human's: every free point along its
    front far enough from the human's point there, with its score (human points of other places
    nearby, distance from the default point), best first."""
    if not (math.isfinite(clearance) and clearance > 0):
        raise ValueError(f"clearance must be a positive distance [m], got {clearance!r}")
    robot, human = household.actors["robot"], household.actors["human"]
    plan = floor_plan(household)
    r_pts = approach_points(household, robot.radius)
    h_pts = approach_points(household, human.radius, "human")
    need = clearance + MARGIN
    out: dict[str, list[tuple[tuple[int, float], tuple[float, float]]]] = {}
    for p in household.places:
        home, mate = r_pts[p.name], h_pts[p.name]
        if math.dist(home, mate) >= need:
            continue
        (ax, ay), (nx, ny) = _AXES[p.facing]
        half = (p.size[0] if ax else p.size[1]) / 2 + _REACH
        steps = int(half / _STEP)
        found = []
        for k in range(-steps, steps + 1):
            for extra in _OUT:
                x = round(home[0] + k * _STEP * ax + extra * nx, 3)
                y = round(home[1] + k * _STEP * ay + extra * ny, 3)
                if math.dist((x, y), mate) < need or not geometry.is_free(plan, x, y, robot.radius + 0.005):
                    continue
                near_others = sum(math.dist((x, y), h) < need for q, h in h_pts.items() if q != p.name)
                found.append(((near_others, round(abs(k * _STEP) + extra, 6)), (x, y)))
        out[p.name] = sorted(found)
    return out


def robot_slots(household: Household, clearance: float) -> dict[str, tuple[float, float]]:
    """``{place: (x, y)}`` for the places where the robot's default point is closer than ``clearance`` [m]
    to the human's and a free point far enough exists (see the module docstring)."""
    return {p: found[0][1] for p, found in _candidates(household, clearance).items() if found}


def slot_options(household: Household, clearance: float, spread: float = 0.5, most: int = 4
                 ) -> dict[str, tuple[tuple[float, float], ...]]:
    """Per place, the robot's standing slot (first) and up to ``most - 1`` alternatives, each at least
    ``spread`` [m] from the others and ``clearance`` [m] from the human's point there: where the
    robot stands instead when the human is near its slot (:mod:`dataplan_env.sim.avoidance`)."""
    slots = approach_points(household, household.actors["robot"].radius, "robot")
    candidates = _candidates(dataclasses.replace(household, stands={}), clearance)
    out: dict[str, tuple[tuple[float, float], ...]] = {}
    for p in household.places:
        chosen = [slots[p.name]]
        for _, pt in sorted(candidates.get(p.name, ()), key=lambda c: math.dist(c[1], slots[p.name])):
            if len(chosen) >= most:
                break
            if all(math.dist(pt, c) >= spread for c in chosen):
                chosen.append(pt)
        out[p.name] = tuple(chosen)
    return out


def spaced(household: Household, clearance: float) -> Household:
    """``household`` with the robot's standing slots of :func:`robot_slots` (a new fingerprint: its own
    distances, grounding and cost tables)."""
    slots = robot_slots(household, clearance)
    stands = {**household.stands, "robot": {**household.stands.get("robot", {}), **slots}}
    return dataclasses.replace(household, stands=stands, spacing=float(clearance))


def crowded_places(household: Household, clearance: float) -> tuple[str, ...]:
    """Places where the two actors' standing points are closer than ``clearance`` [m]."""
    r = approach_points(household, household.actors["robot"].radius, "robot")
    h = approach_points(household, household.actors["human"].radius, "human")
    return tuple(p.name for p in household.places if math.dist(r[p.name], h[p.name]) < clearance)
