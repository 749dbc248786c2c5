"""The robot reads the human's next walk off the published plan and reserves it (dataplan_env.sim.anticipate,
dataplan_env.sim.avoidance): it leaves the walk before the human sets off and does not wait on it.  On an
open floor, so every figure can be worked out by hand."""

from __future__ import annotations

import math

import pytest

from dataplan_env import geometry
from dataplan_env.plan_channel import PlanStep, SharedPlan
from dataplan_env.sim.anticipate import PlanWatch
from dataplan_env.sim.avoidance import Avoidance
from dataplan_env.sim.keep_distance import RESERVE_S, TICK
from dataplan_env.sim.motion import BasePath

CLEARANCE = 0.8
OPEN = geometry.FloorPlan((12.0, 6.0), (geometry.Room("hall", geometry.Rect(0.0, 0.0, 12.0, 6.0)),))
WALK = ((1.0, 3.0), (11.0, 3.0))  # the human's path from place a to place b: y = 3, x from 1 to 11
PICK = "pick human cup a h1 h0"


def plan(gate: tuple[int, ...] = (), pick_s: float = 4.0) -> SharedPlan:
    """The human picks at a (``pick_s``), then walks a -> b (5 s: 2 m/s); ``gate``: robot steps the walk waits for."""
    return SharedPlan((PlanStep(0, "human", PICK, (), 0.0, pick_s),
                       PlanStep(1, "robot", "wipe robot table b", (), 0.0, 30.0),
                       PlanStep(2, "human", "move human a b", (0, *gate), pick_s, 5.0)))


def test_the_next_walk_starts_after_the_humans_action_and_the_robot_step_it_waits_for() -> None:
    watch = PlanWatch()
    watch.publish(plan())
    assert watch.next_walk(0.0, 0.0, 0.0) == ("a", "b", 4.0, 5.0)  # after the pick's planned 4 s
    watch.started("human", PICK)
    assert watch.next_walk(1.0, 6.5, 0.0).earliest == 6.5  # the pick runs late: the walk follows its end
    watch.publish(plan(gate=(1,)))
    assert watch.next_walk(0.0, 0.0, 0.0) is None  # waits for a robot step not started: not foreseeable
    watch.started("robot", "wipe robot table b")
    assert watch.next_walk(0.0, 0.0, 30.0).earliest == 30.0  # ... until it runs: then its end
    assert watch.next_walk(0.0, 0.0, 30.0, robot_moving=True) is None
    watch.ended("robot")
    watch.started("human", PICK)
    watch.ended("human")
    assert watch.next_walk(31.0, 31.0, 31.0).earliest == 31.0


def open_floor() -> Avoidance:
    return Avoidance(True, CLEARANCE, radii={"robot": 0.3, "human": 0.25}, route=lambda a, b: (a, b),
                     straight=lambda a, b: geometry.is_free(OPEN, b[0], b[1], 0.3), walks={("a", "b"): WALK})


def run(av: Avoidance, published: bool) -> None:
    """The human picks at (1, 3) from 0 to 8 s, then walks to (11, 3) in 5 s, through the robot at (3, 3)."""
    av.reset({"robot": (3.0, 3.0), "human": (1.0, 3.0)})
    if published:
        av.expect(plan(pick_s=8.0), 0.0)
    av.start("human", 0.0, None, 8.0, action=PICK)
    av.advance(8.0)
    av.finish("human")
    av.start("human", 8.0, BasePath(WALK, 0.0, 0.0), 5.0, "b", "move human a b")
    av.advance(16.0)


def test_an_idle_robot_leaves_the_humans_next_walk_before_the_human_sets_off() -> None:
    av = open_floor()
    run(av, published=True)
    _, y = av.position("robot", 8.0)
    assert abs(y - 3.0) >= CLEARANCE  # off the walk when the human sets off at 8 s
    assert av.position("robot", 8.0 - RESERVE_S) == (3.0, 3.0)  # leaving 4 s before, not earlier
    assert av.position("robot", 8.0 - RESERVE_S + 1.0) != (3.0, 3.0)
    assert av.stats()["min_separation"] >= CLEARANCE


def test_without_the_plan_the_robot_learns_the_walk_too_late() -> None:
    av = open_floor()
    run(av, published=False)
    # it steps aside only once the human sets off at 2 m/s: 0.6 s later the human is 0.8 m from (3, 3), and
    # the robot, at 0.5 m/s, has moved 0.3 m
    assert av.position("robot", 8.0) == (3.0, 3.0)
    assert av.stats()["min_separation"] < CLEARANCE


def cross(duration: float) -> tuple[Avoidance, float]:
    """The robot crosses the walk's line from (6, 0.5) to (6, 5.5) in ``duration`` while the human picks at
    (1, 3) until 4 s and then walks to (11, 3) in 5 s (past x = 6 at 6.5 s); returns it and the robot's end."""
    av = open_floor()
    av.reset({"robot": (6.0, 0.5), "human": (1.0, 3.0)})
    av.expect(plan(), 0.0)
    av.start("human", 0.0, None, 4.0, action=PICK)
    av.start("robot", 0.0, BasePath(((6.0, 0.5), (6.0, 5.5)), math.pi / 2, math.pi / 2), duration, "c")
    av.advance(4.0)
    av.finish("human")
    av.start("human", 4.0, BasePath(WALK, 0.0, 0.0), 5.0, "b", "move human a b")
    end = av.end_of("robot", duration)
    av.advance(end)
    assert av.position("robot", end) == pytest.approx((6.0, 5.5))
    seps = [math.dist(av.position("robot", k * TICK), av.position("human", k * TICK)) for k in range(round(end / TICK))]
    assert min(seps) >= CLEARANCE and av.stats()["min_separation"] >= CLEARANCE
    return av, end


def test_a_slow_robot_waits_off_the_next_walk_instead_of_crossing_it() -> None:
    # at 0.5 m/s it would be on the walk (|y - 3| < 0.82) from 3.4 s to 6.6 s: it waits at y = 2.18 instead
    av, end = cross(10.0)
    _, y = av.position("robot", 4.0)
    assert y <= 3.0 - CLEARANCE + 1e-9
    assert end > 10.0 + 2.0  # it waited (the human passes x = 6 at 6.5 s, 0.82 m clear of it by 6.9 s)


def test_a_robot_that_is_off_the_walk_before_the_human_sets_off_crosses_it() -> None:
    # at 1 m/s it is on the walk from 1.7 s to 3.3 s, before the human sets off at 4 s: it goes on
    av, end = cross(5.0)
    _, y = av.position("robot", 4.0)
    assert y >= 3.0 + CLEARANCE
    assert end < 6.0  # at most a few ticks at the walk's edge; waiting for the human would end after 6.9 s


def test_the_robot_heads_for_a_slot_whose_route_does_not_pass_the_standing_human() -> None:
    slots = {"p": ((7.0, 3.0), (5.0, 4.5))}  # its own slot is 1 m past the human, the other 1.8 m aside
    av = Avoidance(True, CLEARANCE, radii={"robot": 0.3, "human": 0.25}, route=lambda a, b: (a, b),
                   straight=lambda a, b: True, slots=slots)
    av.reset({"robot": (2.0, 3.0), "human": (6.0, 3.0)})  # the straight way to (7, 3) runs through the human
    av.start("robot", 0.0, BasePath(((2.0, 3.0), (7.0, 3.0)), 0.0, 0.0), 10.0, "p")
    assert av.destination() == (5.0, 4.5)
    av.reset({"robot": (2.0, 3.0), "human": (6.0, 0.5)})  # the human stands 2.5 m off the way: its own slot
    av.start("robot", 0.0, BasePath(((2.0, 3.0), (7.0, 3.0)), 0.0, 0.0), 10.0, "p")
    assert av.destination() == (7.0, 3.0)


def test_an_idle_human_the_plan_keeps_in_place_is_not_waited_for() -> None:
    """No detour fits (no planner): the robot waits 20 s for an idle human in its way, unless the plan says
    the human waits for the robot (its next step needs the robot's wipe, not started yet)."""
    ends = {}
    for published in (False, True):
        av = Avoidance(True, CLEARANCE, radii={"robot": 0.3, "human": 0.25}, route=lambda a, b: (a, b),
                       straight=lambda a, b: True)
        av.reset({"robot": (2.0, 3.0), "human": (6.0, 3.0)})
        if published:
            av.expect(plan(gate=(1,)), 0.0)
        av.start("robot", 0.0, BasePath(((2.0, 3.0), (10.0, 3.0)), 0.0, 0.0), 8.0, "c")
        ends[published] = av.end_of("robot", 8.0)
    assert ends[False] >= 8.0 + 20.0 - 5.0  # held up by the idle wait (it starts 3.2 m short of the human)
    assert ends[True] == pytest.approx(8.0)  # goes on past at once: waiting would not make the human leave
