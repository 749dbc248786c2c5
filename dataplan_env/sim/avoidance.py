"""The robot keeps its distance from the human: its moves on a 0.1 s grid, shared by both executors.

Both actors travel along the polylines their travel costs came from
(:func:`dataplan_env.geometry.travel_paths`).  The human walks at constant speed over its action's
duration and never yields.  The robot's move is planned tick by tick against the human's predicted
motion (its current move, at its speed; a standing human stays where it is).  At every tick the robot
takes the first of these that keeps at least ``clearance`` [m] between the centres (plus
:data:`MARGIN`):

1. **forward** along its path, if moving on keeps the clearance over the next ``lookahead_s`` and
   the spot it reaches stays clear of the human's next :data:`RESERVE_S` of walking (it reserves the
   human's remaining path: it does not step into a door or corridor the human is about to use);
2. **wait** where it is, if the human's next :data:`RESERVE_S` of walking stays clear of it;
3. **back up** along its path (out of a door the human is coming through);
4. a **detour** planned with OMPL around a standing human (the human's disc inflated by the
   clearance is an obstacle, :func:`detour`), once per standing human;

otherwise it does whichever of forward / wait / back keeps the largest distance.  A standing human
that is busy is waited for (until its action ends, at most :data:`MAX_YIELD_S`); an idle one that no
detour passes is passed as closely as the path allows (the robot cannot know when it will leave).  A
move never waits longer than :data:`MAX_YIELD_S` in all: then it goes on regardless.  Its end is
nominal plus the ticks it did not advance (waits, back-ups and the extra length of a detour).

Both :class:`~dataplan_env.sim.symbolic.SymbolicExecutor` and the MuJoCo executor drive one
:class:`Avoidance`, so they report identical ends, yields and separations.  With ``enabled=False``
the robot never adapts but separations are still recorded (``avoidance="watch"``).  Separations are
kept on centres and on the actors' discs (``min_body_separation``: centres minus both radii; the MuJoCo
executor also measures its geoms, :mod:`dataplan_env.sim.mujoco.separation`).
Units: metres [m], seconds [s].
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

from dataplan_env.constants import DEFAULT_CLEARANCE
from dataplan_env.sim.motion import BasePath

if TYPE_CHECKING:
    from dataplan_env.household import Household

TICK = 0.1  # [s] grid of the robot's moves
DEFAULT_LOOKAHEAD = 1.5  # [s]
RESERVE_S = 4.0  # [s] of the human's walking ahead that the robot keeps clear of
MARGIN = 0.02  # [m] kept on top of the clearance (the grid and interpolation between ticks)
MAX_YIELD_S = 120.0  # [s] a single move never waits longer (then it continues regardless)
MIN_STEP = 0.03  # [m] per tick: the slowest the robot walks
KEEP_FALLBACK = (0.7, 0.6)  # [m] centre distances a detour tries when the clearance does not fit

Point = tuple[float, float]
Discs = tuple[tuple[Point, float], ...]  # keep-out discs (centre, radius) [m]
Detour = Callable[[Point, Point, Discs], "tuple[Point, ...] | None"]  # (from, to, discs) -> polyline
Route = Callable[[Point, Point], "tuple[Point, ...] | None"]  # (from, to) -> a collision-free polyline


@dataclass
class Travel:
    """The human (or a robot that is not moving): at ``rest``, or along ``path`` from ``start`` [s] for
    ``duration`` [s] at constant speed; ``busy_until`` [s]: the end of its current non-move action."""

    path: BasePath | None
    start: float
    duration: float
    rest: Point
    busy_until: float = -math.inf

    def moving(self, t: float) -> bool:
        return self.path is not None and self.start - 1e-9 <= t < self.start + self.duration

    def position(self, t: float) -> Point:
        if self.path is None or self.duration <= 0:
            return self.rest
        u = min(max((t - self.start) / self.duration, 0.0), 1.0)
        x, y, _ = self.path.at(u)
        return (x, y)


@dataclass
class RobotMove:
    """The robot's move: ``track[i]`` = (path index, arc length [m]) at ``start + i * TICK``."""

    paths: list[BasePath]
    start: float
    nominal_ticks: int
    step: float  # [m] per tick
    track: list[tuple[int, float]] = field(default_factory=list)
    goal: Point = (math.nan, math.nan)  # where the move ends (the last path ends here unless it is an escape)
    detoured_at: Point | None = None  # the standing human a detour went around
    escapes: int = 0  # steps aside off the human's way so far

    def pose_at(self, i: int) -> tuple[float, float, float]:
        k, s = self.track[min(max(i, 0), len(self.track) - 1)]
        return self.paths[k].at_distance(s)

    def pose(self, t: float) -> tuple[float, float, float]:
        u = (t - self.start) / TICK
        i = math.floor(u + 1e-9)
        a, b = self.pose_at(i), self.pose_at(i + 1)
        w = min(max(u - i, 0.0), 1.0)
        if w < 1e-9 or a == b:
            return a
        dyaw = (b[2] - a[2] + math.pi) % (2 * math.pi) - math.pi
        return (a[0] + w * (b[0] - a[0]), a[1] + w * (b[1] - a[1]), a[2] + w * dyaw)

    def done(self) -> bool:
        """At the end of the last path, and not before the nominal end (a shorter route waits there)."""
        return self.arrived() and len(self.track) > self.nominal_ticks

    def at_path_end(self) -> bool:
        k, s = self.track[-1]
        return k == len(self.paths) - 1 and s >= self.paths[k].length - 1e-9

    def arrived(self) -> bool:
        return self.at_path_end() and math.dist(self.paths[-1].points[-1], self.goal) < 1e-6

    @property
    def extra_ticks(self) -> int:
        return max(len(self.track) - 1 - self.nominal_ticks, 0)


class Avoidance:
    """The actors' base positions over time and the robot's yields (see the module docstring)."""

    def __init__(self, enabled: bool = False, clearance: float = DEFAULT_CLEARANCE,
                 lookahead_s: float = DEFAULT_LOOKAHEAD, radii: Mapping[str, float] | None = None,
                 detour: Detour | None = None, slots: Mapping[str, tuple[Point, ...]] | None = None,
                 route: Route | None = None) -> None:
        if not (isinstance(clearance, int | float) and math.isfinite(clearance) and clearance > 0):
            raise ValueError(f"clearance must be a positive distance [m], got {clearance!r}")
        if not (isinstance(lookahead_s, int | float) and math.isfinite(lookahead_s) and lookahead_s > 0):
            raise ValueError(f"lookahead must be a positive time [s], got {lookahead_s!r}")
        self.enabled = enabled is True
        self.clearance = float(clearance)
        self.lookahead_s = float(lookahead_s)
        self.radii = dict(radii or {})
        self._detour = detour
        self._slots = dict(slots or {})
        self._route = route
        self.travel: dict[str, Travel] = {}
        self.robot: RobotMove | None = None
        self.reset({})

    def reset(self, positions: Mapping[str, Point]) -> None:
        self.travel = {a: Travel(None, 0.0, 0.0, (float(p[0]), float(p[1]))) for a, p in positions.items()}
        self.robot = None
        self._checked_tick = 0
        self.min_separation = math.inf
        self.close_s = 0.0  # [s] of sampled time below the clearance
        self.robot_yield_s = 0.0
        self.detours = 0
        if positions:
            self._sample(0.0)

    # ------------------------------------------------------------------ what the executors call
    def start(self, actor: str, t: float, path: BasePath | None, duration: float, to: str | None = None) -> None:
        """``actor`` starts an action at ``t``: a move along ``path`` (to the place ``to``) or (``path``
        None) standing still."""
        here = self.position(actor, t)
        if actor == "robot" and path is not None:
            ticks = max(round(duration / TICK), 0)
            # the speed the planner's duration assumes (a move within one place: a slow walk to another slot)
            step = max(path.length / ticks, MIN_STEP) if ticks else max(path.length, MIN_STEP)
            path = self._to_slot(path, here, to, t)
            self.robot = RobotMove([path], float(t), ticks, step, [(0, 0.0)], goal=path.points[-1])
            self.travel[actor] = Travel(None, float(t), 0.0, (path.points[-1][0], path.points[-1][1]))
        elif path is not None:
            self.travel[actor] = Travel(path, float(t), float(duration), (path.points[-1][0], path.points[-1][1]))
        else:
            self.travel[actor] = Travel(None, float(t), 0.0, here, busy_until=float(t + duration))
        if self.robot is not None:
            self._plan_robot(t)

    def end_of(self, actor: str, nominal_end: float) -> float:
        """The end of ``actor``'s action [s]: nominal plus the robot's waiting."""
        if actor != "robot" or self.robot is None:
            return nominal_end
        return nominal_end + self.robot.extra_ticks * TICK

    def advance(self, t: float) -> None:
        """Record separations up to ``t`` [s] (on the tick grid)."""
        end = math.floor(t / TICK + 1e-9)
        for k in range(self._checked_tick + 1, end + 1):
            self._sample(k * TICK)
        self._checked_tick = max(self._checked_tick, end)

    def finish(self, actor: str) -> float:
        """``actor``'s action ended: the robot's waiting in it is added to the yield total; returns it [s]."""
        if actor == "robot" and self.robot is not None:
            move, self.robot = self.robot, None
            waited = move.extra_ticks * TICK
            self.robot_yield_s += waited
            x, y, _ = move.pose_at(len(move.track) - 1)
            self.travel["robot"] = Travel(None, move.start + len(move.track) * TICK, 0.0, (x, y))
            return waited
        tr = self.travel.get(actor)
        if tr is not None:
            end = tr.start + tr.duration if tr.path is not None else tr.busy_until
            self.travel[actor] = Travel(None, end, 0.0, tr.position(end))
        return 0.0

    def stats(self) -> dict[str, float]:
        body = self.radii.get("robot", 0.0) + self.radii.get("human", 0.0)
        sep = round(self.min_separation, 4) if math.isfinite(self.min_separation) else math.inf
        return {"min_separation": sep, "min_body_separation": round(sep - body, 4) if math.isfinite(sep) else sep,
                "close_s": round(self.close_s, 3), "robot_yield_s": round(self.robot_yield_s, 6),
                "detours": float(self.detours)}

    def position(self, actor: str, t: float) -> Point:
        if actor == "robot" and self.robot is not None:
            x, y, _ = self.robot.pose(t)
            return (x, y)
        return self.travel[actor].position(t)

    def pose(self, actor: str, t: float) -> tuple[float, float, float] | None:
        """The robot's base (x, y, yaw) at ``t`` while it moves (None otherwise: the executor's own)."""
        return self.robot.pose(t) if actor == "robot" and self.robot is not None else None

    # ------------------------------------------------------------------ the robot's plan
    def _plan_robot(self, t0: float) -> None:
        """(Re)plan the robot's move from ``t0`` on against the human's current motion."""
        move, human = self.robot, self.travel.get("human")
        assert move is not None
        i = max(math.ceil((t0 - move.start) / TICK - 1e-9), 0)
        del move.track[i + 1:]
        del move.paths[move.track[-1][0] + 1:]  # detours planned after t0 are planned again
        if not self.enabled or human is None:
            self._go_on(move)
            return
        need = self.clearance + MARGIN
        look, reserve = round(self.lookahead_s / TICK), round(RESERVE_S / TICK)
        while not move.done():
            if move.extra_ticks * TICK >= MAX_YIELD_S:
                self._go_on(move)
                return
            t = move.start + (len(move.track) - 1) * TICK
            k, s = move.track[-1]
            path = move.paths[k]
            stands = not human.moving(t) and not human.moving(t + reserve * TICK)
            if move.at_path_end() and not move.arrived():  # stepped aside: go on once the way is clear
                if not self._resume(move, human, t, look, reserve, need, force=stands):
                    move.track.append((k, s))
                continue
            fwd = (k, min(s + move.step, path.length))
            back = (k, max(s - move.step, 0.0))
            if self._clear_moving(move, fwd, human, t, look, need) and self._clear_still(move, fwd, human, t, reserve,
                                                                                          need):
                move.track.append(fwd)
                continue
            if stands and self._try_detour(move, human, t, need):
                continue
            if self._clear_still(move, (k, s), human, t, reserve, need) and (not stands or human.busy_until > t):
                move.track.append((k, s))  # wait: the human passes, or finishes its action here
                continue
            if not stands and s > 0 and self._clear_still(move, back, human, t, reserve, need):
                move.track.append(back)  # back out of the human's way
                continue
            if not stands and self._escape(move, human, t, reserve, need):
                continue
            if stands and human.busy_until <= t:  # an idle human no detour passes: go on past it
                move.track.append(fwd)
                continue
            options = [fwd, (k, s), back] if not stands else [fwd, (k, s)]
            move.track.append(max(options, key=lambda o: self._closest(move, o, human, t, reserve)))

    def _resume(self, move: RobotMove, human: Travel, t: float, look: int, reserve: int, need: float,
                force: bool = False) -> bool:
        """From a spot aside, a route on to the goal if moving along it is clear (or ``force``)."""
        here = self._xy(move, move.track[-1])
        pts = self._route(here, move.goal) if self._route is not None else None
        if pts is None:
            pts = (here, move.goal)
        nxt = BasePath(pts, move.paths[-1].yaw1, move.paths[0].yaw1)
        move.paths.append(nxt)
        first = (len(move.paths) - 1, min(move.step, nxt.length))
        if force or (self._clear_moving(move, first, human, t, look, need)
                     and self._clear_still(move, first, human, t, reserve, need)):
            move.track.append(first)
            return True
        move.paths.pop()
        return False

    def _escape(self, move: RobotMove, human: Travel, t: float, reserve: int, need: float) -> bool:
        """Step aside to the nearest free spot clear of the human's next ``reserve`` ticks (at most 3
        times per move): the robot waits off the human's path, then goes on (:meth:`_resume`)."""
        if self._route is None or move.escapes >= 3:
            return False
        here = self._xy(move, move.track[-1])
        ahead = [human.position(t + j * TICK) for j in range(0, reserve + 2, 2)] + [human.rest]
        best: tuple[float, Point] | None = None
        for r in (0.5, 0.8, 1.1, 1.4, 1.8):
            for j in range(16):
                a = 2 * math.pi * j / 16
                p = (here[0] + r * math.cos(a), here[1] + r * math.sin(a))
                room = min(math.dist(p, h) for h in ahead)
                if room < need + 0.1 or (best is not None and r >= best[0]):
                    continue
                pts = self._route(here, p)
                if pts is not None and len(pts) == 2:  # a straight step aside
                    best = (r, p)
            if best is not None:
                break
        if best is None:
            return False
        move.escapes += 1
        aside = BasePath((here, best[1]), move.paths[-1].at_distance(move.track[-1][1])[2], move.paths[0].yaw1)
        move.paths.append(aside)
        move.track.append((len(move.paths) - 1, min(move.step, aside.length)))
        return True

    def _go_on(self, move: RobotMove) -> None:
        while not move.done():
            if move.at_path_end() and not move.arrived():  # from a spot aside, straight on to the goal
                here = self._xy(move, move.track[-1])
                pts = self._route(here, move.goal) if self._route is not None else None
                move.paths.append(BasePath(pts or (here, move.goal), move.paths[-1].yaw1, move.paths[0].yaw1))
                move.track.append((len(move.paths) - 1, 0.0))
                continue
            k, s = move.track[-1]
            move.track.append((k, min(s + move.step, move.paths[k].length)))

    def _to_slot(self, path: BasePath, here: Point, to: str | None, t: float) -> BasePath:
        """The robot's path to the slot of ``to`` farthest from the human (its own slot unless the human
        stands or is heading near it), from where it actually stands."""
        goal = path.points[-1]
        options = self._slots.get(to or "", ())
        human = self.travel.get("human")
        if self.enabled and options and human is not None:
            spots = (human.position(t), human.rest)
            need = self.clearance + MARGIN

            def room(p: Point) -> float:
                return min(math.dist(p, h) for h in spots)

            # its own slot if it has room, else the nearest one that has, else the roomiest
            goal = next((p for p in options if room(p) >= need), max(options, key=room))
        if self._route is None or (math.dist(here, path.points[0]) < 1e-6 and math.dist(goal, path.points[-1]) < 1e-6):
            return path
        pts = self._route(here, goal)
        return path if pts is None else BasePath(pts, path.yaw0, path.yaw1)

    def destination(self) -> Point | None:
        """Where the robot's current move ends (None when it is not moving)."""
        return None if self.robot is None else self.robot.goal

    def _xy(self, move: RobotMove, at: tuple[int, float]) -> Point:
        x, y, _ = move.paths[at[0]].at_distance(at[1])
        return (x, y)

    def _clear_moving(self, move: RobotMove, at: tuple[int, float], human: Travel, t: float, steps: int,
                      need: float) -> bool:
        """Moving on from ``at`` (reached at t + TICK) keeps ``need`` from the human for ``steps`` ticks."""
        k, s = at
        path = move.paths[k]
        for j in range(steps + 1):
            x, y, _ = path.at_distance(min(s + j * move.step, path.length))
            hx, hy = human.position(t + (j + 1) * TICK)
            if math.hypot(x - hx, y - hy) < need:
                return False
        return True

    def _clear_still(self, move: RobotMove, at: tuple[int, float], human: Travel, t: float, steps: int,
                     need: float) -> bool:
        """Standing at ``at`` keeps ``need`` from where the human will be over ``steps`` ticks."""
        x, y = self._xy(move, at)
        return all(math.hypot(x - hx, y - hy) >= need
                   for hx, hy in (human.position(t + j * TICK) for j in range(1, steps + 2)))

    def _closest(self, move: RobotMove, at: tuple[int, float], human: Travel, t: float, steps: int) -> float:
        x, y = self._xy(move, at)
        return min(math.hypot(x - hx, y - hy) for hx, hy in (human.position(t + j * TICK) for j in range(1, steps + 2)))

    def _try_detour(self, move: RobotMove, human: Travel, t: float, need: float) -> bool:
        """Switch to an OMPL path around the standing human (once per human position)."""
        here, who = self._xy(move, move.track[-1]), human.position(t)
        if self._detour is None or move.detoured_at == who or math.dist(move.goal, who) < need:
            return False
        move.detoured_at = who
        now = math.dist(here, who) - 0.01  # never closer than now
        pts = None
        for keep in (need, *KEEP_FALLBACK):  # as wide a berth as the room allows
            pts = self._detour(here, move.goal, ((who, min(keep, now)),)) if min(keep, now) > 0 else None
            if pts is not None or keep >= now:
                break
        if pts is None:
            return False
        k = move.track[-1][0]
        move.paths.append(BasePath(pts, move.paths[k].at_distance(move.track[-1][1])[2], move.paths[0].yaw1))
        move.track[-1] = (len(move.paths) - 1, 0.0)
        self.detours += 1
        return True

    def _sample(self, t: float) -> None:
        if "robot" in self.travel and "human" in self.travel:
            (rx, ry), (hx, hy) = self.position("robot", t), self.position("human", t)
            d = math.hypot(rx - hx, ry - hy)
            self.min_separation = min(self.min_separation, d)
            if d < self.clearance:
                self.close_s += TICK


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
                     slots=slot_options(household, clearance), route=route_planner(household))


def route_planner(household: Household, seed: int = 0) -> Route:
    """Collision-free robot paths between any two free points (OMPL, cached per pair of points)."""
    from dataplan_env import geometry
    from dataplan_env.layout import floor_plan

    plan = floor_plan(household)
    radius = household.actors["robot"].radius
    memo = _ROUTES.setdefault((household.fingerprint, seed), {})
    if len(_ROUTES) > 8:
        _ROUTES.pop(next(iter(_ROUTES)))

    def route(start: Point, goal: Point) -> tuple[Point, ...] | None:
        key = (round(start[0], 3), round(start[1], 3), round(goal[0], 3), round(goal[1], 3))
        if key not in memo:
            try:
                memo[key] = geometry.plan_path(plan, start, goal, radius, seed, time_limit_s=0.05, restarts=1).points
            except (geometry.NoPathError, geometry.BlockedPointError):
                memo[key] = None
        return memo[key]

    return route
