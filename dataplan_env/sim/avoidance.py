"""The robot keeps its distance from the human: its moves on a 0.1 s grid, shared by both executors.

Both actors travel along the polylines their travel costs came from
(:func:`dataplan_env.geometry.travel_paths`).  The human walks at constant speed over its action's
duration and never yields.  The robot's move is planned tick by tick against the human's predicted
motion: its current move, and its **next walk** as the published joint plan has it
(:mod:`dataplan_env.sim.anticipate`: the plan-following human does what the plan says, from the
earliest time it can set off).  The robot *reserves* that walk: it does not wait on it, enters it only
if it is off again before the human can set off (or reaches its goal 2 x :data:`RESERVE_S` before), and
leaves it the shorter way if it is on it.  At every tick the robot takes the first of these that
keeps at least ``clearance`` [m] between the centres (plus :data:`MARGIN`):

1. **forward** along its path, if moving on keeps the clearance over the next ``lookahead_s``, the
   spot it reaches stays clear of the human's next :data:`RESERVE_S` of walking, and off the reserved walk;
2. **wait** where it is, if the human's next :data:`RESERVE_S` of walking stays clear of it;
3. **back up** along its path (out of a door the human is coming through), or step aside;
4. a **detour** planned with OMPL around a standing human (the human's disc inflated by the
   clearance is an obstacle), once per standing human;

otherwise it does whichever of forward / wait / back, kept up over :data:`RESERVE_S`, keeps the largest
distance.  A **robot that is not moving** steps off the human's way too: when the human's remaining
walk, its reserved next walk (from :data:`RESERVE_S` before it can start) or, for an idle robot, where
it will stand comes within the clearance, the robot goes to the nearest spot clear of all of it
(rings of 0.5-2.6 m, reached in a straight line) by the same tick rule; an idle robot also keeps
:data:`IDLE_BERTH` more from a standing human.  An idle robot stays there; a working robot pauses its
action and comes back once the human has passed, and the action ends later by the time away (the
executor contract lets an action end later than nominal, never earlier).  The slot the robot heads
for is picked off where the human will stand and its next walks (re-picked when the human starts something).

A standing human that is busy is waited for (until its action ends, at most :data:`MAX_YIELD_S`); an
idle one that no detour passes is waited for :data:`IDLE_WAIT_S` (not at all when the plan keeps it
there until the robot has done something), then passed as widely as the room allows.  A move never
waits longer than :data:`MAX_YIELD_S` in all.  Its end is nominal plus the ticks it did not advance.

Both :class:`~dataplan_env.sim.symbolic.SymbolicExecutor` and the MuJoCo executor drive one :class:`Avoidance`
(and pass it the published plan): identical ends, yields and separations.  ``enabled=False``: the robot never
adapts, separations are still recorded (``avoidance="watch"``), on centres and on the actors' discs
(``min_body_separation``; MuJoCo also on its geoms, :mod:`dataplan_env.sim.mujoco.separation`).  Units: m, s.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import TYPE_CHECKING

from dataplan_env.constants import DEFAULT_CLEARANCE
from dataplan_env.sim.anticipate import PlanWatch
from dataplan_env.sim.keep_distance import (
    IDLE_WAIT_S,
    MARGIN,
    MAX_YIELD_S,
    RESERVE_S,
    TICK,
    Detour,
    MovePlanner,
    Point,
    RobotMove,
    Route,
    Straight,
    Travel,
    aside_spot,
    pick_slot,
    remaining_walk,
)
from dataplan_env.sim.motion import BasePath

if TYPE_CHECKING:
    from dataplan_env.plan_channel import SharedPlan

__all__ = ["IDLE_WAIT_S", "MARGIN", "MAX_YIELD_S", "RESERVE_S", "TICK", "Avoidance"]

DEFAULT_LOOKAHEAD = 1.5  # [s]
IDLE_BERTH = 0.4  # [m] an idle robot keeps clearance + this from a standing human
DEFAULT_STEP = 0.05  # [m] per tick: the robot's speed stepping aside before its first move
MIN_STEP = 0.03  # [m] per tick: the slowest the robot walks


class Avoidance:
    """The actors' base positions over time and the robot's yields (see the module docstring)."""

    def __init__(self, enabled: bool = False, clearance: float = DEFAULT_CLEARANCE,
                 lookahead_s: float = DEFAULT_LOOKAHEAD, radii: Mapping[str, float] | None = None,
                 detour: Detour | None = None, slots: Mapping[str, tuple[Point, ...]] | None = None,
                 route: Route | None = None, straight: Straight | None = None,
                 walks: Mapping[tuple[str, str], tuple[Point, ...]] | None = None) -> None:
        if not (isinstance(clearance, int | float) and math.isfinite(clearance) and clearance > 0):
            raise ValueError(f"clearance must be a positive distance [m], got {clearance!r}")
        if not (isinstance(lookahead_s, int | float) and math.isfinite(lookahead_s) and lookahead_s > 0):
            raise ValueError(f"lookahead must be a positive time [s], got {lookahead_s!r}")
        self.enabled, self.clearance, self.lookahead_s = enabled is True, float(clearance), float(lookahead_s)
        self.radii, self._slots, self._route, self._straight = dict(radii or {}), dict(slots or {}), route, straight
        self._detour = detour
        self.planner = MovePlanner(self.clearance, self.lookahead_s, detour, route, straight)
        self.travel: dict[str, Travel] = {}
        self.robot: RobotMove | None = None
        self._walks = dict(walks or {})  # the human's paths between places: its next walk by the plan
        self.watch = PlanWatch()
        self.reset({})

    def reset(self, positions: Mapping[str, Point], robot_yaw: float = 0.0) -> None:
        self.travel = {a: Travel(None, 0.0, 0.0, (float(p[0]), float(p[1]))) for a, p in positions.items()}
        self.robot = None
        self._checked_tick = 0
        self.min_separation, self.close_s, self.robot_yield_s = math.inf, 0.0, 0.0  # close_s: [s] below the clearance
        self.planner.detours = 0
        self._home: Point | None = None  # the robot's standing point at its place (it returns there to work)
        self._home_yaw = float(robot_yaw)  # [rad] its heading there (a step aside ends facing the same way)
        self._busy_from = math.nan  # [s] start of the robot's running non-move action (nan: none)
        self._paused = 0  # ticks that action was paused by earlier steps aside
        self._step = DEFAULT_STEP  # [m] per tick: the robot's speed on its last move
        self._robot_to: str | None = None  # the place the robot's current move goes to
        self.watch.publish(None)
        if "robot" in self.travel:
            self._home = self.travel["robot"].rest
        if positions:
            self._sample(0.0)

    # ------------------------------------------------------------------ what the executors call
    def start(self, actor: str, t: float, path: BasePath | None, duration: float, to: str | None = None,
              action: str | None = None) -> None:
        """``actor`` starts an action (ground name ``action``) at ``t``: a move along ``path`` (to the
        place ``to``) or (``path`` None) standing still."""
        here = self.position(actor, t)
        self.watch.started(actor, action)
        if actor == "robot" and path is not None:
            ticks = max(round(duration / TICK), 0)
            # the speed the planner's duration assumes (a move within one place: a slow walk to another slot)
            step = max(path.length / ticks, MIN_STEP) if ticks else max(path.length, MIN_STEP)
            path = self._to_slot(path, here, to)
            self._robot_to = to
            self.robot = RobotMove([path], float(t), ticks, step, [(0, 0.0)], goal=path.points[-1])
            self.travel[actor] = Travel(None, float(t), 0.0, (path.points[-1][0], path.points[-1][1]))
            self._step, self._busy_from, self._paused = step, math.nan, 0
        elif actor == "robot":  # works where it stands: first back from a spot aside, the action paused meanwhile
            home = self._home or here
            self.travel[actor] = Travel(None, float(t), 0.0, home, busy_until=float(t + duration))
            self._busy_from, self._paused = float(t), 0
            if self.robot is not None and self.robot.aside:  # an idle step aside ends here
                self.robot = None
            if self.enabled and math.dist(here, home) > 1e-6:
                self._aside_move(t, here, home)
        elif path is not None:
            self.travel[actor] = Travel(path, float(t), float(duration), (path.points[-1][0], path.points[-1][1]))
        else:
            self.travel[actor] = Travel(None, float(t), 0.0, here, busy_until=float(t + duration))
        if self.enabled:
            self._foresee(t)
        if self.enabled and actor == "human":
            self._retarget(t)
        if self.robot is not None:
            self.planner.plan(self.robot, self.travel.get("human"), t, self.enabled)
        if self.enabled:
            self._step_aside(t)

    def end_of(self, actor: str, nominal_end: float) -> float:
        """The end of ``actor``'s action [s]: nominal plus the robot's waiting."""
        if actor != "robot":
            return nominal_end
        if self.robot is None or self.robot.aside:
            return nominal_end + self._paused_ticks() * TICK
        return nominal_end + self.robot.extra_ticks * TICK

    def advance(self, t: float) -> None:
        """Record separations up to ``t`` [s] (on the tick grid)."""
        end = math.floor(t / TICK + 1e-9)
        for k in range(self._checked_tick + 1, end + 1):
            self._sample(k * TICK)
        self._checked_tick = max(self._checked_tick, end)

    def near_ticks(self, t0: float, t1: float, within: float) -> list[float]:
        """Grid times in (``t0``, ``t1``] [s] at which the centres are closer than ``within`` [m]."""
        if "robot" not in self.travel or "human" not in self.travel:
            return []
        out = []
        for k in range(math.floor(t0 / TICK + 1e-9) + 1, math.floor(t1 / TICK + 1e-9) + 1):
            (rx, ry), (hx, hy) = self.position("robot", k * TICK), self.position("human", k * TICK)
            if math.hypot(rx - hx, ry - hy) < within:
                out.append(k * TICK)
        return out

    def expect(self, plan: SharedPlan | None, t: float) -> None:
        """The robot published ``plan`` at ``t`` [s]: the human's next walk is read off it (and reserved)."""
        self.watch.publish(plan)
        if self.enabled:
            self._foresee(t)
            if self.robot is not None:
                self.planner.plan(self.robot, self.travel.get("human"), t, True)
            self._step_aside(t)

    def finish(self, actor: str) -> float:
        """``actor``'s action ended: the robot's waiting in it is added to the yield total; returns it [s]."""
        self.watch.ended(actor)
        waited = self._finish(actor)
        if self.enabled and actor == "human":
            self._foresee(self.travel["human"].start)
        return waited

    def _finish(self, actor: str) -> float:
        if actor == "robot" and self.robot is not None and self.robot.aside and math.isnan(self._busy_from):
            return 0.0  # an idle robot aside (the episode was cut): no action of its own ended
        if actor == "robot" and self.robot is not None:
            waited = (self._paused_ticks() if self.robot.aside else self.robot.extra_ticks) * TICK
            # when it ends: a move at its last tick, an action in place at its nominal end plus the pause
            end = self.travel["robot"].busy_until + waited if self.robot.aside else \
                self.robot.start + (len(self.robot.track) - 1) * TICK
            move, self.robot, self._busy_from, self._paused = self.robot, None, math.nan, 0
            self.robot_yield_s += waited
            x, y, _ = move.pose_at(len(move.track) - 1)
            self.travel["robot"] = Travel(None, move.start + len(move.track) * TICK, 0.0, (x, y))
            if not move.aside:
                self._home, self._home_yaw = (x, y), move.pose_at(len(move.track) - 1)[2]
            if self.enabled:  # idle now: off the human's way if it is close
                self._step_aside(end)
            return waited
        if actor == "robot":
            self._busy_from, self._paused = math.nan, 0
        tr = self.travel.get(actor)
        if tr is not None:
            end = tr.start + tr.duration if tr.path is not None else tr.busy_until
            self.travel[actor] = Travel(None, end, 0.0, tr.position(end))
            if actor == "robot" and self.enabled and math.isfinite(end):  # not when an idle robot is cut
                self._step_aside(end)
        return 0.0

    def stats(self) -> dict[str, float]:
        body = self.radii.get("robot", 0.0) + self.radii.get("human", 0.0)
        sep = round(self.min_separation, 4) if math.isfinite(self.min_separation) else math.inf
        return {"min_separation": sep, "min_body_separation": round(sep - body, 4) if math.isfinite(sep) else sep,
                "close_s": round(self.close_s, 3), "robot_yield_s": round(self.robot_yield_s, 6),
                "detours": float(self.planner.detours)}

    def position(self, actor: str, t: float) -> Point:
        if actor == "robot" and self.robot is not None:
            x, y, _ = self.robot.pose(t)
            return (x, y)
        return self.travel[actor].position(t)

    def pose(self, actor: str, t: float) -> tuple[float, float, float] | None:
        """``actor``'s base (x, y, yaw) at ``t`` while it moves (None otherwise: the executor's own)."""
        if actor == "robot" and self.robot is not None:
            return self.robot.pose(t)
        tr = self.travel.get(actor)
        if tr is None or tr.path is None:
            return None
        return tr.path.at(min(max((t - tr.start) / tr.duration, 0.0), 1.0) if tr.duration > 0 else 1.0)

    # ------------------------------------------------------------------ the robot's plan
    def _paused_ticks(self) -> int:
        """Ticks the robot's running non-move action has spent away from its spot (stepping aside and back)."""
        if math.isnan(self._busy_from):
            return 0
        move = self.robot
        if move is None or not move.aside:
            return self._paused
        before = max(round((self._busy_from - move.start) / TICK), 0)
        return self._paused + max(len(move.track) - 1 - before, 0)

    def away_s(self, t: float) -> float:
        """[s] the robot's running non-move action has been paused (away from its spot) before ``t``: its
        own clock reads ``t - away_s(t)`` (the MuJoCo arm's keyframes follow that clock)."""
        move = self.robot
        if math.isnan(self._busy_from) or move is None or not move.aside:
            return self._paused * TICK if not math.isnan(self._busy_from) else 0.0
        first = max(round((self._busy_from - move.start) / TICK), 0)
        upto = min(max(math.floor((t - move.start) / TICK + 1e-9), first), len(move.track) - 1)
        return (self._paused + upto - first) * TICK

    def wall_time(self, actor: str, t: float) -> float:
        """When the running action of ``actor`` reaches ``t`` [s] on its own clock (see :meth:`away_s`)."""
        if actor != "robot" or not self.enabled or math.isnan(self._busy_from):
            return t  # only a robot that steps aside (avoidance on) pauses its action
        t += self._paused * TICK
        move = self.robot
        if move is not None and move.aside and t > max(move.start, self._busy_from) + 1e-9:
            first = max(round((self._busy_from - move.start) / TICK), 0)
            t += max(len(move.track) - 1 - first, 0) * TICK
        return t

    def _foresee(self, t: float) -> None:
        """The human's next walk by the published plan, on its :class:`Travel` (the robot reserves it)."""
        human, move = self.travel.get("human"), self.robot
        if human is None:
            return
        human_free = human.start + human.duration if human.moving(t) else max(human.busy_until, t)
        if move is not None and not move.aside:
            robot_free = move.start + max(len(move.track) - 1, move.nominal_ticks) * TICK
        else:
            robot_free = max(self.travel["robot"].busy_until + self._paused_ticks() * TICK, t)
        nxt = self.watch.next_walk(t, human_free, robot_free, move is not None and not move.aside)
        pts = self._walks.get((nxt.origin, nxt.to)) if nxt is not None else None
        if nxt is None or not pts:
            human.then, human.then_at, human.then_s = None, math.inf, 0.0
        else:
            human.then, human.then_at, human.then_s = BasePath(pts, 0.0, 0.0), nxt.earliest, nxt.duration
        human.stays = nxt is None and self.watch.knows and not human.moving(t)
        human.later = self._walks.get(self.watch.next_route() or ("", ""))  # for the slot (no timing needed)

    def _step_aside(self, t: float) -> None:
        """A robot that is not moving steps off the human's way: when the human's remaining walk, its
        reserved next walk (from :data:`RESERVE_S` before it can start) and, for an idle robot, where it will
        stand come within the clearance, it goes to the nearest spot clear of all of it (:func:`aside_spot`)
        by the tick rule; a working robot pauses its action and comes back once the human has passed."""
        human, robot = self.travel.get("human"), self.travel.get("robot")
        move = self.robot
        if human is None or robot is None or self._straight is None:
            return
        if move is not None and not (move.aside and move.start + (len(move.track) - 1) * TICK <= t + 1e-9):
            return  # moving, or already stepping aside (replanned above)
        self._foresee(t)
        busy = not math.isnan(self._busy_from)
        if not human.moving(t) and math.isfinite(human.then_at) and human.then_at - RESERVE_S > t:  # leave just before
            t = human.then_at - RESERVE_S
            if busy and t >= robot.busy_until + self._paused_ticks() * TICK:
                return  # idle by then: it steps aside when its action ends
        if busy and not human.moving(t) and not human.reserves(t, t + RESERVE_S):
            return  # a standing human near a working robot: the places' spacing locks keep that apart
        here = self.position("robot", t)
        # an idle robot also keeps a wider berth from a standing human, who may turn and walk past it any time
        berth = IDLE_BERTH if not busy and not human.moving(t) else 0.0
        need = self.clearance + MARGIN
        ahead = remaining_walk(human, t)
        if min(math.dist(here, h) for h in ahead) >= need + berth:
            return
        now = human.position(t)
        spot = aside_spot(here, ahead, need + berth + 0.1, self._straight, now) or \
            (aside_spot(here, ahead, need + 0.1, self._straight, now) if berth else None)
        if spot is None:
            return
        if move is not None:  # an earlier step aside that has ended
            self._paused = self._paused_ticks()
            self.robot = None
        self._aside_move(t, here, spot, back=self._home if busy else None)

    def _aside_move(self, t: float, here: Point, spot: Point, back: Point | None = None) -> None:
        """The robot's body from ``here`` to ``spot`` (and on ``back`` to where it works), planned tick by
        tick against the human like a move (not an action of its own)."""
        yaw, home = (self.robot.pose(t)[2] if self.robot is not None else self._home_yaw), self._home_yaw
        paths = [BasePath((here, spot), yaw, home)] + ([BasePath((spot, back), home, home)] if back is not None else [])
        self.robot = RobotMove(paths, float(t), 0, self._step, [(0, 0.0)], goal=back or spot, aside=True)
        self.planner.plan(self.robot, self.travel.get("human"), t, True)

    def _slot(self, to: str | None, here: Point) -> Point | None:
        """The slot of place ``to`` the robot heads for from ``here`` (:func:`pick_slot`; None: no slots)."""
        options, human = self._slots.get(to or "", ()), self.travel.get("human")
        if not (self.enabled and options and human is not None):
            return None
        return pick_slot(options, human, here, self.clearance + MARGIN, self._route, self._detour)

    def _retarget(self, t: float) -> None:
        """The human started something while the robot walks: the robot heads for another slot of that
        place (:meth:`_slot`) if the human now stands or heads too close to the one it walks to."""
        move = self.robot
        goal = self._slot(self._robot_to, self.position("robot", t)) if move is not None and not move.aside else None
        if move is None or goal is None or math.dist(goal, move.goal) < 1e-6 or self._route is None:
            return
        i = max(math.ceil((t - move.start) / TICK - 1e-9), 0)
        del move.track[i + 1:]
        x, y, yaw = move.pose_at(i)
        pts = self._route((x, y), goal)
        if pts is None:
            return
        del move.paths[move.track[-1][0] + 1:]
        move.paths.append(BasePath(pts, yaw, move.paths[0].yaw1))
        move.track[-1] = (len(move.paths) - 1, 0.0)
        move.goal = goal
        self.travel["robot"] = Travel(None, move.start, 0.0, goal)

    def _to_slot(self, path: BasePath, here: Point, to: str | None) -> BasePath:
        """The robot's path from where it stands to the slot of ``to`` that :meth:`_slot` picks."""
        goal = self._slot(to, here) or path.points[-1]
        if self._route is None or (math.dist(here, path.points[0]) < 1e-6 and math.dist(goal, path.points[-1]) < 1e-6):
            return path
        pts = self._route(here, goal)
        return path if pts is None else BasePath(pts, path.yaw0, path.yaw1)

    def destination(self, actor: str = "robot") -> Point | None:
        """Where the robot's current move ends (None for the human, or when the robot is not moving)."""
        return None if self.robot is None or actor != "robot" else self.robot.goal

    def _sample(self, t: float) -> None:
        if "robot" in self.travel and "human" in self.travel:
            (rx, ry), (hx, hy) = self.position("robot", t), self.position("human", t)
            d = math.hypot(rx - hx, ry - hy)
            self.min_separation = min(self.min_separation, d)
            if d < self.clearance:
                self.close_s += TICK
