"""A robot that is not moving steps off a walking human's way (dataplan_env.sim.avoidance): an idle one
stays aside, a working one pauses its action and comes back; a walking robot re-picks its slot when
the human comes to stand at it.  On an open floor, so every figure can be worked out by hand."""

from __future__ import annotations

import math

import pytest

from dataplan_env import geometry
from dataplan_env.sim.avoidance import Avoidance
from dataplan_env.sim.keep_distance import TICK, aside_spot
from dataplan_env.sim.motion import BasePath

CLEARANCE = 0.8
OPEN = geometry.FloorPlan((12.0, 6.0), (geometry.Room("hall", geometry.Rect(0.0, 0.0, 12.0, 6.0)),))


def straight(a, b) -> bool:
    return geometry.is_free(OPEN, b[0], b[1], 0.3)


def open_floor(enabled: bool = True, slots=None) -> Avoidance:
    return Avoidance(enabled, CLEARANCE, radii={"robot": 0.3, "human": 0.25}, route=lambda a, b: (a, b),
                     straight=straight, slots=slots)


def walk_through(av: Avoidance) -> None:
    """The human walks along y = 3 from x = 1 to x = 11 at 1 m/s from t = 2 s, through the robot at (6, 3)."""
    av.start("human", 2.0, BasePath(((1.0, 3.0), (11.0, 3.0)), 0.0, 0.0), 10.0)


def separations(av: Avoidance, t1: float) -> list[float]:
    return [math.dist(av.position("robot", k * TICK), av.position("human", k * TICK))
            for k in range(round(t1 / TICK) + 1)]


def test_aside_spot_is_the_nearest_ring_point_clear_of_every_point() -> None:
    line = [(x / 2, 3.0) for x in range(2, 23)]  # the human's walk along y = 3
    spot = aside_spot((6.0, 3.0), line, 0.92, straight)
    assert spot is not None and abs(spot[1] - 3.0) >= 0.92 - 1e-9
    assert math.dist(spot, (6.0, 3.0)) == pytest.approx(1.1)  # the rings 0.5 and 0.8 m are too close to y = 3
    assert aside_spot((6.0, 3.0), line, 9.0, straight) is None  # no room that wide on a 6 m floor


def test_an_idle_robot_steps_off_the_walking_humans_path_and_stays_there() -> None:
    av = open_floor()
    av.reset({"robot": (6.0, 3.0), "human": (1.0, 3.0)})
    walk_through(av)
    av.advance(14.0)
    assert min(separations(av, 14.0)) >= CLEARANCE
    assert av.stats()["min_separation"] >= CLEARANCE
    _, y = av.position("robot", 14.0)
    assert abs(y - 3.0) >= CLEARANCE  # still aside after the human passed: it has nothing to do at (6, 3)
    assert av.stats()["robot_yield_s"] == 0.0  # no action of the robot was held up


def test_watching_only_the_idle_robot_is_walked_through() -> None:
    av = open_floor(enabled=False)
    av.reset({"robot": (6.0, 3.0), "human": (1.0, 3.0)})
    walk_through(av)
    av.advance(14.0)
    assert av.stats()["min_separation"] == pytest.approx(0.0, abs=1e-9)
    assert av.position("robot", 8.0) == (6.0, 3.0)


def test_a_working_robot_pauses_steps_aside_and_comes_back() -> None:
    av = open_floor()
    av.reset({"robot": (6.0, 3.0), "human": (1.0, 3.0)})
    av.start("robot", 0.0, None, 20.0)  # working at (6, 3) for 20 s
    walk_through(av)
    end = av.end_of("robot", 20.0)
    av.advance(end)
    assert min(separations(av, end)) >= CLEARANCE
    assert av.position("robot", 7.0) != (6.0, 3.0)  # aside while the human passes (x = 6 at t = 7 s)
    assert av.position("robot", end) == pytest.approx((6.0, 3.0))  # back where it works
    # the action ends later by exactly the time away: 2 x 1.1 m at the default 0.05 m per tick is 4.4 s, plus waiting
    assert end - 20.0 >= 2 * 1.1 / 0.05 * TICK - 1e-6
    # the action's own clock stops while it is away (the MuJoCo arm follows it): 0 before the human comes
    assert av.away_s(2.0) == 0.0 and av.away_s(end) == pytest.approx(end - 20.0)
    assert av.wall_time("robot", 1.0) == 1.0  # an event before the pause happens on time
    assert av.wall_time("robot", 19.0) == pytest.approx(19.0 + end - 20.0)  # one after it, later by the pause
    assert av.wall_time("human", 19.0) == 19.0
    assert av.finish("robot") == pytest.approx(end - 20.0)
    assert av.stats()["robot_yield_s"] == pytest.approx(end - 20.0)


def test_an_idle_robot_aside_goes_back_before_it_works_and_that_action_is_delayed() -> None:
    av = open_floor()
    av.reset({"robot": (6.0, 3.0), "human": (1.0, 3.0)})
    walk_through(av)
    aside = av.position("robot", 13.0)
    av.start("robot", 13.0, None, 5.0)  # its next action is at (6, 3): walk back first (1.1 m, 2.2 s)
    end = av.end_of("robot", 18.0)
    assert end == pytest.approx(18.0 + math.dist(aside, (6.0, 3.0)) / 0.05 * TICK, abs=TICK + 1e-6)
    assert av.position("robot", end) == pytest.approx((6.0, 3.0))


def test_a_walking_robot_takes_another_slot_when_the_human_comes_to_stand_at_its_own() -> None:
    slots = {"table": ((10.0, 3.0), (10.0, 5.0))}
    av = open_floor(slots=slots)
    av.reset({"robot": (2.0, 3.0), "human": (10.0, 1.0)})
    av.start("robot", 0.0, BasePath(((2.0, 3.0), (10.0, 3.0)), 0.0, 0.0), 16.0, "table")
    assert av.destination() == (10.0, 3.0)  # the human is 2 m away: its own slot has room
    av.start("human", 4.0, BasePath(((10.0, 1.0), (10.0, 2.6)), 0.0, 0.0), 2.0)  # comes to stand next to it
    assert av.destination() == (10.0, 5.0)
    end = av.end_of("robot", 16.0)
    av.advance(end)
    assert av.position("robot", end) == pytest.approx((10.0, 5.0)) and av.stats()["min_separation"] >= CLEARANCE


def test_an_idle_robot_keeps_a_wider_berth_from_a_standing_human_and_a_working_one_does_not() -> None:
    from dataplan_env.sim.avoidance import IDLE_BERTH

    av = open_floor()
    av.reset({"robot": (6.0, 3.0), "human": (6.0, 4.0)})  # 1.0 m apart: the clearance, not the idle berth
    av.start("human", 1.0, None, 10.0)  # the human starts working where it stands
    av.advance(8.0)
    assert math.dist(av.position("robot", 8.0), (6.0, 4.0)) >= CLEARANCE + IDLE_BERTH
    busy = open_floor()
    busy.reset({"robot": (6.0, 3.0), "human": (6.0, 4.0)})
    busy.start("robot", 0.0, None, 20.0)
    busy.start("human", 1.0, None, 10.0)
    assert busy.position("robot", 8.0) == (6.0, 3.0) and busy.end_of("robot", 20.0) == 20.0


def test_finishing_while_an_idle_robot_is_aside_is_harmless() -> None:
    av = open_floor()  # the MuJoCo executor finishes every actor when an episode is cut
    av.reset({"robot": (6.0, 3.0), "human": (1.0, 3.0)})
    walk_through(av)
    assert av.finish("robot") == 0.0
    assert av.stats()["robot_yield_s"] == 0.0
    idle = open_floor()
    idle.reset({"robot": (6.0, 3.0), "human": (1.0, 3.0)})
    assert idle.finish("robot") == 0.0 and idle.position("robot", 1.0) == (6.0, 3.0)  # idle, nothing aside
