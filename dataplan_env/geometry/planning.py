"""Collision-free paths for a disc actor: straight line when possible, else OMPL RRTConnect.

Pipeline of :func:`plan_path` (all lengths in metres [m], times in seconds [s]):

1. Both ends must be free (:class:`BlockedPointError` names what blocks them otherwise).
2. If the straight segment is collision-free (exact analytic test) it is the answer.
3. Otherwise candidates are collected and the shortest wins:

   - ``restarts`` seeded OMPL RRTConnect runs in a 2-D ``RealVectorStateSpace`` with a state validity
     checker and an exact (analytic, swept-disc) motion validator, each followed by OMPL's
     ``PathSimplifier.simplifyMax``; a run that fails within ``time_limit_s`` is retried once with
     ``retry_time_limit_s`` before it counts as failed;
   - the shortest route over a deterministic roadmap of points around the obstacle corners
     (:class:`~dataplan_env.geometry.refine.CornerHubs`), which covers routes that RRTConnect's
     sampling bias rarely produces (e.g. round the narrow side of a table).

   Every candidate gets a cheap tightening pass to rank them, and the winner is fully tightened
   (:func:`~dataplan_env.geometry.refine.tighten`: greedy shortcuts plus pulling vertices towards the
   chord of their neighbours, i.e. taut around corners).  On household-1 the resulting lengths are
   within 3 cm (0.5 %) of an exact visibility-graph shortest path, 2 mm on average.
4. :class:`NoPathError` if no candidate exists.

Planning uses ``radius + CLEARANCE`` so that returned paths are free for ``radius`` with a margin
against rounding.  OMPL's RNG is seeded from ``seed`` before each attempt, but OMPL takes a seed only
before its first random number in a process; later attempts draw from one shared sequence, so an
RRTConnect result depends on what the process planned before (and on the load, where a time limit
ends it).  The travel distances are computed once and cached; the keep-distance detours
(:func:`plan_path_around`) and routes (``restarts=0``) use OMPL only where no deterministic way exists.
"""

from __future__ import annotations

import hashlib
import itertools
import math
from dataclasses import dataclass
from functools import lru_cache
from typing import Any

from dataplan_env.errors import BadInputError
from dataplan_env.geometry.collision import CollisionModel, collision_model
from dataplan_env.geometry.refine import SCREEN_ROUNDS, corner_hubs, polyline_length, tighten
from dataplan_env.geometry.shapes import FloorPlan

Point = tuple[float, float]

CLEARANCE = 1e-3  # [m] extra radius used while planning (robustness against rounding)
MOTION_RESOLUTION = 1e-3  # fraction of the space extent; only used by OMPL utilities that sample motions
DEFAULT_TIME_LIMIT_S = 1.0  # [s] per RRTConnect attempt
RETRY_FACTOR = 5.0  # the retry gets this many times the first limit
DEFAULT_RESTARTS = 2  # independent RRTConnect seeds per blocked pair; the shortest path wins
RING_POINTS = 16  # via points on a ring round each keep-out disc (the deterministic detour's candidates)
RING_MARGIN = 0.02  # [m] how far outside a keep-out disc its ring of via points lies
DETOUR_ITERATIONS = 8000  # RRTConnect iterations of a detour search (a failing one takes about 30-50 ms)


class BlockedPointError(BadInputError, ValueError):
    """A query point is not free for the actor's radius; the message names the blockers and the fix."""


class NoPathError(BadInputError, RuntimeError):
    """No collision-free path was found within the time limits; the message suggests fixes."""


@dataclass(frozen=True)
class Path:
    """A collision-free polyline ``points`` [m] from start to goal and its ``length`` [m]."""

    points: tuple[Point, ...]
    length: float

    @property
    def segments(self) -> list[tuple[Point, Point]]:
        """Consecutive point pairs."""
        return list(itertools.pairwise(self.points))


def derive_seed(*parts: object) -> int:
    """A stable seed in ``[1, 2**31 - 1]`` from arbitrary parts (same parts, same seed, any process)."""
    h = hashlib.sha256("\x1f".join(repr(p) for p in parts).encode()).digest()
    return int.from_bytes(h[:8], "big") % (2**31 - 1) + 1


def check_point(plan: FloorPlan, point: Point, radius: float, name: str, what: str = "point") -> None:
    """Raise :class:`BlockedPointError` unless a disc of ``radius`` [m] at ``point`` [m] is free."""
    model = collision_model(plan, float(radius))
    x, y = float(point[0]), float(point[1])
    if model.point_free(x, y):
        return
    why = ", ".join(model.blockers(x, y)) or "an obstacle"
    raise BlockedPointError(
        f"{what} '{name}' at ({x:.3f}, {y:.3f}) is blocked by {why} for an actor of radius {radius:g} m; "
        "move it (for a place: its centre, size or facing) or shrink the obstacle or the radius"
    )


def _ompl() -> tuple[Any, Any, Any]:
    from ompl import base as ob
    from ompl import geometric as og
    from ompl import util as ou

    return ob, og, ou


@lru_cache(maxsize=1)
def _motion_validator_class() -> type:
    ob = _ompl()[0]

    class ExactMotionValidator(ob.MotionValidator):  # type: ignore[name-defined,misc]  # OMPL base class
        """Analytic swept-disc test of a straight motion (no sampling, so no resolution to tune)."""

        def __init__(self, si: Any, model: CollisionModel) -> None:
            super().__init__(si)
            self._segment_free = model.segment_free

        def checkMotion(self, s1: Any, s2: Any) -> bool:
            return self._segment_free(s1[0], s1[1], s2[0], s2[1])

    return ExactMotionValidator


def _ompl_path(model: CollisionModel, start: Point, goal: Point, seed: int, time_limit_s: float,
               iterations: int | None = None) -> list[Point] | None:
    """One seeded RRTConnect run plus ``simplifyMax``; None if no exact solution within the limit.

    With ``iterations`` the run stops after that many planner iterations (``time_limit_s`` is then only a
    safety bound), so its result does not depend on how loaded the machine is."""
    ob, og, ou = _ompl()
    level = ou.getLogLevel()
    ou.setLogLevel(ou.LogLevel.LOG_NONE)  # a re-seed (ignored after the first) logs an error; ours are raised
    try:
        ou.RNG.setSeed(seed)
        space = ob.RealVectorStateSpace(2)
        bounds = ob.RealVectorBounds(2)
        bounds.setLow(0, 0.0)
        bounds.setHigh(0, model.width)
        bounds.setLow(1, 0.0)
        bounds.setHigh(1, model.height)
        space.setBounds(bounds)
        si = ob.SpaceInformation(space)
        free = model.point_free
        si.setStateValidityChecker(lambda s: free(s[0], s[1]))
        si.setStateValidityCheckingResolution(MOTION_RESOLUTION)
        validator = _motion_validator_class()(si, model)
        si.setMotionValidator(validator)
        si.setup()
        ss = og.SimpleSetup(si)
        s, g = si.allocState(), si.allocState()
        s[0], s[1] = start
        g[0], g[1] = goal
        ss.setStartAndGoalStates(s, g)
        ss.setPlanner(og.RRTConnect(si))
        if iterations is None:
            status = ss.solve(time_limit_s)
        else:
            left = [iterations]

            def spent() -> bool:
                left[0] -= 1
                return left[0] < 0

            status = ss.solve(ob.plannerOrTerminationCondition(ob.PlannerTerminationCondition(spent),
                                                               ob.timedPlannerTerminationCondition(time_limit_s)))
        if status.getStatus() != ob.PlannerStatus.PlannerStatusType.EXACT_SOLUTION:
            return None
        path = ss.getSolutionPath()
        og.PathSimplifier(si).simplifyMax(path)
        pts = [(float(q[0]), float(q[1])) for q in path.getStates()]
        del path, ss, validator, si, space
    finally:
        ou.setLogLevel(level)
    pts[0], pts[-1] = start, goal
    return pts


def plan_path(
    plan: FloorPlan,
    start: Point,
    goal: Point,
    radius: float,
    seed: int,
    time_limit_s: float = DEFAULT_TIME_LIMIT_S,
    retry_time_limit_s: float | None = None,
    restarts: int = DEFAULT_RESTARTS,
) -> Path:
    """A short collision-free path for a disc of ``radius`` [m] from ``start`` to ``goal`` [m].

    The straight segment when it is free (exact); otherwise the shortest of ``restarts`` seeded
    RRTConnect runs (each limited to ``time_limit_s`` [s]; a failed run is retried once with
    ``retry_time_limit_s`` [s], default ``RETRY_FACTOR`` x ``time_limit_s``) and the corner-roadmap
    route, after OMPL simplification and tightening (see the module docstring).  The same ``seed``
    gives the same path in the same process history (see the module docstring); ``restarts=0`` takes the
    corner roadmap's route alone when there is one (one RRTConnect run otherwise), which does not depend
    on what OMPL sampled before.  Raises :class:`BlockedPointError` if an end is not free and
    :class:`NoPathError` if no path is found.
    """
    start = (float(start[0]), float(start[1]))
    goal = (float(goal[0]), float(goal[1]))
    check_point(plan, start, radius, "start")
    check_point(plan, goal, radius, "goal")
    model = collision_model(plan, float(radius) + CLEARANCE)
    if not (model.point_free(*start) and model.point_free(*goal)):
        model = collision_model(plan, float(radius))  # an end sits within CLEARANCE of a wall: plan exactly

    def ok(p: Point, q: Point) -> bool:
        return model.segment_free(p[0], p[1], q[0], q[1])

    if ok(start, goal):
        return Path((start, goal), math.dist(start, goal))
    retry = RETRY_FACTOR * time_limit_s if retry_time_limit_s is None else retry_time_limit_s
    best = corner_hubs(plan, model.radius).path(start, goal)
    if best is not None:
        best = tighten(best, ok, rounds=SCREEN_ROUNDS)
    best_len = math.inf if best is None else polyline_length(best)
    for k in range(restarts if best is not None else max(1, restarts)):  # 0: the roadmap's route if any
        pts = _ompl_path(model, start, goal, derive_seed(seed, k), time_limit_s)
        if pts is None:
            pts = _ompl_path(model, start, goal, derive_seed(seed, k, "retry"), retry)
        if pts is None:
            continue
        pts = tighten(pts, ok, rounds=SCREEN_ROUNDS)  # cheap: enough to rank the candidates
        length = polyline_length(pts)
        if length < best_len - 1e-12:
            best, best_len = pts, length
    if best is not None:
        best = tighten(best, ok)
        best_len = polyline_length(best)
    if best is None:
        narrow = [d.label + f" ({d.width:g} m)" for d in plan.doors if d.width < 2 * radius + 2 * CLEARANCE]
        hint = f" Doors too narrow for this actor: {', '.join(narrow)}." if narrow else ""
        raise NoPathError(
            f"no collision-free path for an actor of radius {radius:g} m from ({start[0]:.3f}, {start[1]:.3f}) "
            f"to ({goal[0]:.3f}, {goal[1]:.3f}) within {time_limit_s:g} s + a {retry:g} s retry of RRTConnect."
            f"{hint} Widen a door or gap, move the points or furniture, shrink the radius, or raise "
            "time_limit_s if a passage is merely narrow."
        )
    return Path(tuple(best), best_len)


class _AroundDiscs:
    """A collision model plus round keep-out discs (centre, radius) [m], for :func:`plan_path_around`."""

    def __init__(self, model: CollisionModel, discs: tuple[tuple[Point, float], ...]) -> None:
        self._model, self.discs = model, discs
        self.width, self.height, self.radius = model.width, model.height, model.radius

    def point_free(self, x: float, y: float) -> bool:
        return self._model.point_free(x, y) and all(math.hypot(x - c[0], y - c[1]) >= r for c, r in self.discs)

    def segment_free(self, x0: float, y0: float, x1: float, y1: float) -> bool:
        if not self._model.segment_free(x0, y0, x1, y1):
            return False
        dx, dy = x1 - x0, y1 - y0
        n2 = dx * dx + dy * dy
        for (cx, cy), r in self.discs:
            u = 0.0 if n2 < 1e-18 else min(max(((cx - x0) * dx + (cy - y0) * dy) / n2, 0.0), 1.0)
            if math.hypot(x0 + u * dx - cx, y0 + u * dy - cy) < r:
                return False
        return True


def _ring_detour(model: _AroundDiscs, start: Point, goal: Point) -> list[Point] | None:
    """The shortest path start -> one or two via points -> goal, the via points on rings just outside the
    keep-out discs (and clear of the walls), every segment free; None if no such path exists.

    Deterministic, so a detour does not depend on what OMPL sampled earlier in the process (OMPL's
    global seed can be set only before its first random number; later runs draw from a shared sequence).
    """
    ring: list[Point] = []
    for (cx, cy), r in model.discs:
        rho = (r + RING_MARGIN) / math.cos(math.pi / RING_POINTS)  # the polygon's edges stay outside the disc
        for k in range(RING_POINTS):
            angle = 2 * math.pi * k / RING_POINTS
            q = (cx + rho * math.cos(angle), cy + rho * math.sin(angle))
            if model.point_free(*q):
                ring.append(q)
    free = model.segment_free
    best: list[Point] | None = None
    best_len = math.inf
    from_start = [q for q in ring if free(start[0], start[1], q[0], q[1])]
    to_goal = {q for q in ring if free(q[0], q[1], goal[0], goal[1])}
    for a in from_start:
        head = math.dist(start, a)
        if a in to_goal and head + math.dist(a, goal) < best_len:
            best, best_len = [start, a, goal], head + math.dist(a, goal)  # one via point
        for b in to_goal:
            length = head + math.dist(a, b) + math.dist(b, goal)
            if length < best_len and a != b and free(a[0], a[1], b[0], b[1]):
                best, best_len = [start, a, b, goal], length
    return best


def plan_path_around(plan: FloorPlan, start: Point, goal: Point, radius: float,
                     discs: tuple[tuple[Point, float], ...], seed: int, iterations: int = DETOUR_ITERATIONS,
                     time_limit_s: float = 5.0) -> Path | None:
    """A collision-free path for a disc of ``radius`` [m] that also keeps its centre out of ``discs``
    ((centre, radius) [m]: a standing person to walk around), then tightened: the straight line if it is
    free, else the shortest way through one or two points round the discs (:func:`_ring_detour`), else
    one seeded RRTConnect run; None when there is none within ``iterations`` planner iterations (or an
    end is not free).

    The run is bounded by iterations, not time: the keep-distance rule calls this at every tick of a
    move, and both executors (and a loaded machine) must get the same detours.  ``time_limit_s`` [s] is
    only a safety bound, far above what the iterations take (about 50 ms for a search that fails)."""
    model = _AroundDiscs(collision_model(plan, float(radius) + CLEARANCE), discs)
    if not (model.point_free(*start) and model.point_free(*goal)):
        return None

    def ok(p: Point, q: Point) -> bool:
        return model.segment_free(p[0], p[1], q[0], q[1])

    pts = [start, goal] if ok(start, goal) else _ring_detour(model, start, goal)
    if pts is None:  # a detour round the corners too: OMPL (seeded, but see _ring_detour)
        pts = _ompl_path(model, start, goal, seed, time_limit_s, iterations)  # type: ignore[arg-type]
    if pts is None:
        return None
    pts = tighten(pts, ok)
    return Path(tuple(pts), polyline_length(pts))
