"""Collision avoidance between the actors from path geometry, shared by both executors.

Both actors travel along the polylines their travel costs came from
(:func:`dataplan_env.geometry.travel_paths`), at constant speed over the action's duration.  The robot
watches the human's current motion: while the human is moving and the predicted separation over the
next ``lookahead_s`` (the robot continuing along its path, the human along its current and remaining
path segments) drops below ``clearance``, the robot stops and waits; it continues once the prediction
is clear again (the human has passed) or the human stands still.  Its move then ends later by the time it
waited.  The human never yields (the robot is the one that adapts).

The schedule is computed on a 0.1 s grid (the planner's time resolution), so yields are whole tenths
and both :class:`~dataplan_env.sim.symbolic.SymbolicExecutor` and the MuJoCo executor, driving the same
:class:`Avoidance`, report identical ends, yields and separations.  Units: metres [m], seconds [s].
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

from dataplan_env.constants import DEFAULT_CLEARANCE
from dataplan_env.sim.motion import BasePath

if TYPE_CHECKING:
    from dataplan_env.household import Household

TICK = 0.1  # [s] grid of the avoidance schedule
DEFAULT_LOOKAHEAD = 1.5  # [s]
MAX_YIELD_S = 120.0  # [s] a single move never waits longer (then it continues regardless)

Point = tuple[float, float]


@dataclass
class Travel:
    """An actor at ``place`` or moving along ``path`` from ``start`` [s] for ``duration`` [s]."""

    path: BasePath | None
    start: float
    duration: float
    rest: Point  # where it stands when not moving (the end of the path)
    pauses: list[tuple[int, int]] = field(default_factory=list)  # robot: paused tick intervals [a, b)

    def moving(self, t: float) -> bool:
        return self.path is not None and self.start - 1e-9 <= t < self.start + self.duration + self.paused() * TICK

    def paused(self, upto_tick: int | None = None) -> int:
        """Ticks paused (before ``upto_tick`` if given)."""
        if upto_tick is None:
            return sum(b - a for a, b in self.pauses)
        return sum(max(0, min(b, upto_tick) - a) for a, b in self.pauses if a < upto_tick)

    def progress_time(self, t: float) -> float:
        """Time spent actually moving by ``t`` [s] (``t`` minus the pauses before it)."""
        tk = t / TICK
        lost = sum(max(0.0, min(b, tk) - a) for a, b in self.pauses if a < tk) * TICK
        return min(max(t - self.start - lost, 0.0), self.duration)

    def position(self, t: float) -> Point:
        if self.path is None or self.duration <= 0:
            return self.rest
        x, y, _ = self.path.at(self.progress_time(t) / self.duration)
        return (x, y)


class Avoidance:
    """The actors' base positions over time and the robot's yields (see the module docstring)."""

    def __init__(self, enabled: bool = False, clearance: float = DEFAULT_CLEARANCE,
                 lookahead_s: float = DEFAULT_LOOKAHEAD) -> None:
        if not (isinstance(clearance, int | float) and math.isfinite(clearance) and clearance > 0):
            raise ValueError(f"clearance must be a positive distance [m], got {clearance!r}")
        if not (isinstance(lookahead_s, int | float) and math.isfinite(lookahead_s) and lookahead_s > 0):
            raise ValueError(f"lookahead must be a positive time [s], got {lookahead_s!r}")
        self.enabled = bool(enabled)
        self.clearance = float(clearance)
        self.lookahead_s = float(lookahead_s)
        self.travel: dict[str, Travel] = {}
        self._checked_tick = 0
        self.min_separation = math.inf
        self.robot_yield_s = 0.0

    def reset(self, positions: Mapping[str, Point]) -> None:
        self.travel = {a: Travel(None, 0.0, 0.0, (float(p[0]), float(p[1]))) for a, p in positions.items()}
        self._checked_tick = 0
        self.min_separation = math.inf
        self.robot_yield_s = 0.0
        self._sample(0.0)

    def start(self, actor: str, t: float, path: BasePath | None, duration: float) -> None:
        """``actor`` starts an action at ``t``: a move along ``path`` or (``path`` None) standing still."""
        here = self.travel[actor].position(t)
        rest = (path.points[-1][0], path.points[-1][1]) if path is not None else here
        self.travel[actor] = Travel(path, float(t), float(duration), rest)
        if self.enabled:
            self._schedule(t)

    def end_of(self, actor: str, nominal_end: float) -> float:
        """The end of ``actor``'s action [s]: nominal plus the robot's waiting."""
        tr = self.travel.get(actor)
        if tr is None or tr.path is None or actor != "robot":
            return nominal_end
        return nominal_end + tr.paused() * TICK

    def _schedule(self, t0: float) -> None:
        """Recompute the robot's pauses from ``t0`` on, given both actors' current motions."""
        robot, human = self.travel.get("robot"), self.travel.get("human")
        if robot is None or human is None or robot.path is None:
            return
        k0 = math.ceil(t0 / TICK - 1e-9)
        robot.pauses = [(a, min(b, k0)) for a, b in robot.pauses if a < k0]
        steps = round(self.lookahead_s / TICK)
        k, waited = k0, 0
        while True:
            t = k * TICK
            if robot.progress_time(t) >= robot.duration - 1e-9 or not human.moving(t):
                break
            if waited * TICK >= MAX_YIELD_S:
                break
            if self._conflict(robot, human, t, steps):
                robot.pauses.append((k, k + 1))
                waited += 1
            k += 1
        merged: list[tuple[int, int]] = []
        for a, b in robot.pauses:
            if merged and merged[-1][1] == a:
                merged[-1] = (merged[-1][0], b)
            elif b > a:
                merged.append((a, b))
        robot.pauses = merged

    def _conflict(self, robot: Travel, human: Travel, t: float, steps: int) -> bool:
        """Would the robot, moving on from ``t``, come closer than the clearance to the human?"""
        assert robot.path is not None
        tau = robot.progress_time(t)
        for j in range(steps + 1):
            dt = j * TICK
            rt = min(tau + dt, robot.duration)
            rx, ry, _ = robot.path.at(rt / robot.duration if robot.duration > 0 else 1.0)
            hx, hy = human.position(t + dt)
            if math.hypot(rx - hx, ry - hy) < self.clearance:
                return True
        return False

    def advance(self, t: float) -> None:
        """Record separations up to ``t`` [s] (on the tick grid)."""
        end = math.floor(t / TICK + 1e-9)
        for k in range(self._checked_tick + 1, end + 1):
            self._sample(k * TICK)
        self._checked_tick = max(self._checked_tick, end)

    def _sample(self, t: float) -> None:
        if "robot" in self.travel and "human" in self.travel:
            (rx, ry), (hx, hy) = self.travel["robot"].position(t), self.travel["human"].position(t)
            self.min_separation = min(self.min_separation, math.hypot(rx - hx, ry - hy))

    def finish(self, actor: str) -> float:
        """``actor``'s action ended: the robot's waiting in it is added to the yield total; returns it [s]."""
        tr = self.travel.get(actor)
        if tr is None or tr.path is None:
            return 0.0
        waited = tr.paused() * TICK if actor == "robot" else 0.0
        self.robot_yield_s += waited
        end = tr.start + tr.duration + waited
        self.travel[actor] = Travel(None, end, 0.0, tr.rest)
        return waited

    def stats(self) -> dict[str, float]:
        return {"min_separation": round(self.min_separation, 4) if math.isfinite(self.min_separation) else math.inf,
                "robot_yield_s": round(self.robot_yield_s, 6)}

    def position(self, actor: str, t: float) -> Point:
        return self.travel[actor].position(t)

    def progress(self, actor: str, t: float) -> float:
        """Fraction of ``actor``'s current path covered at ``t``."""
        tr = self.travel[actor]
        return 1.0 if tr.duration <= 0 else tr.progress_time(t) / tr.duration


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
