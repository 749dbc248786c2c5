"""How the robot keeps its distance during a move: the tick-by-tick choice of
:mod:`dataplan_env.sim.avoidance` (forward, wait, back up, step aside, detour, and keeping off the
human's reserved next walk), the human's predicted motion (:class:`Travel`) and the spots aside.  The
OMPL planners it calls are built in :mod:`dataplan_env.sim.avoidance_setup`.  Units: metres [m], seconds [s].
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable
from dataclasses import dataclass, field

from dataplan_env.sim.motion import BasePath

TICK = 0.1  # [s] grid of the robot's moves
RESERVE_S = 4.0  # [s] of the human's walking ahead that the robot keeps clear of
MARGIN = 0.02  # [m] kept on top of the clearance (the grid and interpolation between ticks)
MAX_YIELD_S = 120.0  # [s] a single move never waits longer (then it continues regardless)
KEEP_FALLBACK = (0.7, 0.6, 0.5, 0.4)  # [m] centre distances a detour tries when the clearance does not fit
IDLE_WAIT_S = 20.0  # [s] how long the robot waits for an idle human in its way that no detour passes
ASIDE_RADII = (0.5, 0.8, 1.1, 1.4, 1.8, 2.2, 2.6)  # [m] how far a step aside may go
MAX_ESCAPES = 3  # steps aside per move

Point = tuple[float, float]
Discs = tuple[tuple[Point, float], ...]  # keep-out discs (centre, radius) [m]
Detour = Callable[[Point, Point, Discs], "tuple[Point, ...] | None"]  # (from, to, discs) -> polyline
Route = Callable[[Point, Point], "tuple[Point, ...] | None"]  # (from, to) -> a collision-free polyline
Straight = Callable[[Point, Point], bool]  # is the straight segment free of walls and furniture?


@dataclass
class Travel:
    """The human (or a robot that is not moving): at ``rest``, or along ``path`` from ``start`` [s] for
    ``duration`` [s] at constant speed; ``busy_until`` [s]: the end of its current non-move action."""

    path: BasePath | None
    start: float
    duration: float
    rest: Point
    busy_until: float = -math.inf
    then: BasePath | None = None  # the human's next walk by the published plan (reserved by the robot)
    then_at: float = math.inf  # [s] the earliest it can set off on it
    then_s: float = 0.0  # [s] its planned duration
    stays: bool = False  # the plan keeps the human where it is until the robot has done something
    later: tuple[Point, ...] | None = None  # the human's next walk by the plan, whenever it sets off

    def later_gap(self, p: Point) -> float:
        """[m] from ``p`` to the next walk by the plan (foreseen or not; inf: none)."""
        return polyline_gap(p, self.later)

    def moving(self, t: float) -> bool:
        return self.path is not None and self.start - 1e-9 <= t < self.start + self.duration

    def reserves(self, t0: float, t1: float) -> bool:
        """Whether the next walk is reserved at some time in [``t0``, ``t1``]: from its earliest start
        until it could have ended (plus :data:`RESERVE_S`: the human may set off a little later)."""
        return self.then is not None and t1 >= self.then_at - 1e-9 and t0 <= self.then_at + self.then_s + RESERVE_S

    def walk_gap(self, p: Point) -> float:
        """[m] from ``p`` to the next walk's polyline (inf: none)."""
        return math.inf if self.then is None else polyline_gap(p, self.then.points)

    def position(self, t: float) -> Point:
        if self.path is None or self.duration <= 0:
            return self.rest
        u = min(max((t - self.start) / self.duration, 0.0), 1.0)
        x, y, _ = self.path.at(u)
        return (x, y)


def polyline_gap(p: Point, points: tuple[Point, ...] | None) -> float:
    """[m] from ``p`` to the polyline ``points`` (inf: None or empty)."""
    if not points:
        return math.inf
    if len(points) == 1:
        return math.dist(p, points[0])
    return min(_segment_gap(p, a, b) for a, b in itertools.pairwise(points))


def _segment_gap(p: Point, a: Point, b: Point) -> float:
    (px, py), (ax, ay), (bx, by) = p, a, b
    dx, dy = bx - ax, by - ay
    den = dx * dx + dy * dy
    u = 0.0 if den <= 1e-12 else min(max(((px - ax) * dx + (py - ay) * dy) / den, 0.0), 1.0)
    return math.hypot(px - ax - u * dx, py - ay - u * dy)


@dataclass
class RobotMove:
    """The robot's move: ``track[i]`` = (path index, arc length [m]) at ``start + i * TICK``."""

    paths: list[BasePath]
    start: float
    nominal_ticks: int
    step: float  # [m] per tick
    track: list[tuple[int, float]] = field(default_factory=list)
    goal: Point = (math.nan, math.nan)  # where the move ends (the last path ends here unless it is an escape)
    detours_tried: set[tuple[Point, bool]] = field(default_factory=set)  # (human position, narrow) tried
    escapes: int = 0  # steps aside off the human's way so far
    aside: bool = False  # not a move: the robot stepping off the human's path from where it stands, and back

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


class MovePlanner:
    """Plans a robot move tick by tick (see :mod:`dataplan_env.sim.avoidance` for the rule)."""

    def __init__(self, clearance: float, lookahead_s: float, detour: Detour | None = None,
                 route: Route | None = None, straight: Straight | None = None) -> None:
        self.clearance, self.lookahead_s = clearance, lookahead_s
        self._detour, self._route, self._straight = detour, route, straight
        self.detours = 0  # detours planned (an episode statistic)

    def plan(self, move: RobotMove, human: Travel | None, t0: float, enabled: bool) -> None:
        """(Re)plan ``move`` from ``t0`` [s] on against the human's current motion (``enabled=False``:
        straight on, as nominal)."""
        i = max(math.ceil((t0 - move.start) / TICK - 1e-9), 0)
        del move.track[i + 1:]
        del move.paths[move.track[-1][0] + 1:]  # detours planned after t0 are planned again
        if not enabled or human is None:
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
            stands = not human.moving(t) and not human.moving(t + reserve * TICK) \
                and not human.reserves(t, t + reserve * TICK)
            if move.at_path_end() and not move.arrived():  # stepped aside: go on once the way is clear
                if not self._resume(move, human, t, look, reserve, need, force=stands):
                    move.track.append((k, s))
                continue
            fwd = (k, min(s + move.step, path.length))
            back = (k, max(s - move.step, 0.0))
            if move.aside:  # stepping aside (or back): on only if the rest of the way and then standing there are clear
                rest = math.ceil((path.length - fwd[1]) / move.step - 1e-9)
                go = self._clear_moving(move, fwd, human, t, rest + reserve, need)
            else:
                go = self._clear_moving(move, fwd, human, t, look, need) and self._clear_still(
                    move, fwd, human, t, reserve, need, walk=False) and self._through_walk(move, fwd, human, t, need)
            if go:
                move.track.append(fwd)
                continue
            if stands and self._try_detour(move, human, t, need):
                continue
            # busy, or idle only briefly so far; not a human the plan keeps where it is (it waits for the robot)
            waits = not human.stays and (human.busy_until > t or t < human.start + IDLE_WAIT_S)
            if self._clear_still(move, (k, s), human, t, reserve, need) and (not stands or waits):
                move.track.append((k, s))  # wait: the human passes, or finishes its action here
                continue
            if not stands and s > 0 and self._clear_still(move, back, human, t, reserve, need):
                move.track.append(back)  # back out of the human's way
                continue
            if not stands and self._escape(move, human, t, reserve, need):
                continue
            if stands and self._try_detour(move, human, t, need, narrow=True):
                continue
            if stands:  # an idle human no detour passes: go on past it
                move.track.append(fwd)
                continue
            if not human.moving(t) and human.then is not None and human.walk_gap(self._xy(move, (k, s))) < need:
                way = self._off_walk(move, k, s, human, need)  # on the human's next walk: leave it the shorter way
                step = fwd if way == 1 else back if way == -1 else (k, s)  # (or wait, not deeper in)
                near = math.dist(self._xy(move, step), human.position(t)) < need  # not past the standing human
                move.track.append((k, s) if near else step)
                continue
            # nothing keeps the clearance: whichever of going on, waiting or backing up, kept up, stays farthest
            ways = (1, 0, -1)
            way = max(ways, key=lambda w: self._closest(move, k, s, w, human, t, reserve))
            move.track.append((fwd, (k, s), back)[ways.index(way)])

    def _off_walk(self, move: RobotMove, k: int, s: float, human: Travel, need: float) -> int | None:
        """On the human's reserved next walk (before it sets off): 1 if going on along the path leaves
        it sooner than backing up, -1 if backing up does (None: neither leaves it)."""
        path = move.paths[k]
        best: tuple[float, int] | None = None
        for way, end in ((1, path.length), (-1, 0.0)):
            d = 0.0
            while d <= abs(end - s) + 1e-9:
                x, y, _ = path.at_distance(s + way * d)
                if human.walk_gap((x, y)) >= need:
                    if best is None or d < best[0]:
                        best = (d, way)
                    break
                d += max(move.step, 0.05)
        return None if best is None else best[1]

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
        """Step aside to the nearest free spot clear of the human's whole remaining walk (at most 3
        times per move): the robot waits off the human's path, then goes on (:meth:`_resume`)."""
        if self._straight is None or move.escapes >= MAX_ESCAPES:
            return False
        here = self._xy(move, move.track[-1])
        best = aside_spot(here, remaining_walk(human, t, reserve), need + 0.1, self._straight, human.position(t))
        if best is None:
            return False
        move.escapes += 1
        aside = BasePath((here, best), move.paths[-1].at_distance(move.track[-1][1])[2], move.paths[0].yaw1)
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

    def _through_walk(self, move: RobotMove, at: tuple[int, float], human: Travel, t: float, need: float) -> bool:
        """Going on to ``at`` (reached at t + TICK) keeps off the human's reserved next walk: ``at`` is off
        it, or the robot, going on along its path, is off it again before the human can set off, or
        reaches its goal 2 x :data:`RESERVE_S` before that (it steps aside from there in time: it may
        be held up on the way)."""
        if human.then is None or t > human.then_at + human.then_s + RESERVE_S:
            return True
        k, s = at
        path = move.paths[k]
        d = 0.0
        while True:  # along the path every 0.1 m, until the time runs out
            when = t + TICK * (1 + d / move.step)
            if when > human.then_at:
                return False
            x, y, _ = path.at_distance(s + d)
            if human.walk_gap((x, y)) >= need:
                return True
            if s + d >= path.length - 1e-9:  # its goal (or spot aside) is on the walk
                return math.dist(path.points[-1], move.goal) < 1e-6 and when <= human.then_at - 2 * RESERVE_S
            d = min(d + 0.1, path.length - s)

    def _clear_still(self, move: RobotMove, at: tuple[int, float], human: Travel, t: float, steps: int,
                     need: float, walk: bool = True) -> bool:
        """Standing at ``at`` keeps ``need`` from where the human will be over ``steps`` ticks (``walk``:
        and off the human's next walk while it is reserved)."""
        x, y = self._xy(move, at)
        if walk and human.reserves(t, t + (steps + 1) * TICK) and human.walk_gap((x, y)) < need:
            return False  # on the human's next walk: not a place to wait before it sets off
        return all(math.hypot(x - hx, y - hy) >= need
                   for hx, hy in (human.position(t + j * TICK) for j in range(1, steps + 2)))

    def _closest(self, move: RobotMove, k: int, s: float, way: int, human: Travel, t: float, steps: int) -> float:
        """The closest the human comes over ``steps`` ticks while the robot keeps going ``way`` (1 forward,
        0 waiting, -1 back) along its path from arc length ``s``."""
        path = move.paths[k]
        out = math.inf
        for j in range(1, steps + 2):
            x, y, _ = path.at_distance(min(max(s + way * j * move.step, 0.0), path.length))
            hx, hy = human.position(t + j * TICK)
            out = min(out, math.hypot(x - hx, y - hy))
        return out

    def _try_detour(self, move: RobotMove, human: Travel, t: float, need: float, narrow: bool = False) -> bool:
        """Switch to an OMPL path around the standing human, keeping ``need`` (``narrow``: the widest
        berth of :data:`KEEP_FALLBACK` that fits); each once per human position."""
        here, who = self._xy(move, move.track[-1]), human.position(t)
        if self._detour is None or (who, narrow) in move.detours_tried or math.dist(move.goal, who) < need:
            return False
        move.detours_tried.add((who, narrow))
        now = math.dist(here, who) - 0.01  # never closer than now
        pts = None
        for keep in KEEP_FALLBACK if narrow else (need,):  # as wide a berth as the room allows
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


def remaining_walk(human: Travel, t: float, at_least: int = 0) -> list[Point]:
    """Where the human will be from ``t`` [s] on: every other tick of the rest of its walk (at least
    ``at_least`` ticks ahead), and where it ends; and its next walk while reserved (every 0.1 m)."""
    end = human.start + human.duration if human.moving(t) else t
    ticks = max(math.ceil((end - t) / TICK - 1e-9), at_least)
    out = [human.position(t + j * TICK) for j in range(0, ticks + 2, 2)] + [human.rest]
    if human.then is not None and human.reserves(t, t + RESERVE_S):
        n = max(math.ceil(human.then.length / 0.1), 1)
        out += [(x, y) for x, y, _ in (human.then.at_distance(human.then.length * j / n) for j in range(n + 1))]
    return out


def aside_spot(here: Point, avoid: list[Point], room: float, straight: Straight, past: Point | None = None
               ) -> Point | None:
    """The nearest spot (rings of :data:`ASIDE_RADII`, 16 directions) at least ``room`` [m] from every
    point of ``avoid`` that the robot reaches in a straight line from ``here`` (None: none fits), the
    line never nearer to ``past`` (a standing human) than ``room`` or than ``here`` is now."""
    keep = min(room, math.dist(here, past)) - 1e-9 if past is not None else 0.0
    for r in ASIDE_RADII:
        best: tuple[float, Point] | None = None
        for j in range(16):
            a = 2 * math.pi * j / 16
            p = (here[0] + r * math.cos(a), here[1] + r * math.sin(a))
            gap = min(math.dist(p, h) for h in avoid)
            if gap >= room and (best is None or gap > best[0]) and straight(here, p) \
                    and (past is None or _segment_gap(past, here, p) >= keep):
                best = (gap, p)
        if best is not None:
            return best[1]
    return None


def pick_slot(options: tuple[Point, ...], human: Travel, here: Point, need: float, route: Route | None,
              detour: Detour | None) -> Point:
    """The slot (of a place's ``options``, its own first) a robot at ``here`` heads for: the first with
    ``need`` [m] of room from where the human will stand, its foreseen walk and its next walk by the plan
    (whenever it sets off: the robot will stand there a while) that the robot reaches keeping ``need``
    from the standing human (its route, else an OMPL detour); else the first so reached with room from
    the first two; else the first with room (from all, else from two); else the roomiest."""
    def room(p: Point) -> float:  # (a walk passing the slot now is long gone when the robot arrives)
        return min(math.dist(p, human.rest), human.walk_gap(p))

    def reached(p: Point) -> bool:
        return route is None or polyline_gap(human.rest, route(here, p)) >= need or (
            detour is not None and detour(here, p, ((human.rest, need),)) is not None)

    roomy = [p for p in options if room(p) >= need]
    roomiest = [p for p in roomy if human.later_gap(p) >= need]
    return next((p for p in roomiest if reached(p)), None) or next((p for p in roomy if reached(p)), None) or \
        (roomiest or roomy or [max(options, key=room)])[0]
