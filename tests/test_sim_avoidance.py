"""Collision avoidance between the actors: a crossing-paths scenario in both sims, the same yields; the
robot's tick planner on an open floor (detour around a standing human, waiting for a busy one, backing
out of a walking human's way); watching only never yields."""

from __future__ import annotations

import math

import pytest

import dataplan_env
from dataplan_env import geometry
from dataplan_env.household import load_household
from dataplan_env.household.standing import spaced
from dataplan_env.sim.avoidance import Avoidance
from dataplan_env.sim.avoidance_setup import household_paths
from dataplan_env.sim.keep_distance import TICK, Travel
from dataplan_env.sim.motion import BasePath

ROBOT_MOVE = "move robot charging_point fridge"
HUMAN_MOVE = "move human sofa cleaning_cabinet"  # crosses the robot's way in the livingroom
STARTS = {"robot": "charging_point", "human": "sofa"}
CLEARANCE = 0.8


SPACED = spaced(load_household("household-1"), CLEARANCE)  # what make(avoidance=True) runs in


def crossing(sim: str, avoidance: bool | str, household=SPACED):
    """Both actors start their move at t = 0, then wait; returns (timeline, the robot's last info)."""
    env = dataplan_env.make("household-v0", household=household, sim=sim, avoidance=avoidance, clearance=CLEARANCE,
                            starts=STARTS, tasks=["serve_drink/juice"], max_time=120.0)
    env.reset(seed=0)
    raw = env.unwrapped
    todo = {"robot": [ROBOT_MOVE], "human": [HUMAN_MOVE]}
    info: dict = {}
    for _ in range(12):
        for agent in ("robot", "human"):
            assert env.agent_selection == agent
            info = env.last()[4] if agent == "robot" else info
            env.step(raw.action_index(agent, todo[agent].pop(0)) if todo[agent] else 0)
        if not todo["robot"] and not todo["human"] and all(raw.episode.running[a] is None for a in todo):
            break
    info = raw.episode.info("robot")
    timeline = [e for e in raw.episode.timeline if e.action.startswith("move")]
    env.close()
    return timeline, info


def test_without_avoidance_the_actors_come_closer_than_the_clearance() -> None:
    timeline, info = crossing("mujoco", avoidance=False, household=load_household("household-1"))
    assert info["sim"]["min_separation"] < CLEARANCE
    assert info["sim"]["robot_yield_s"] == 0.0
    symbolic, sym_info = crossing("symbolic", avoidance="watch", household=load_household("household-1"))
    assert [(e.start, e.end) for e in timeline] == [(e.start, e.end) for e in symbolic]  # nominal durations
    assert sym_info["sim"]["robot_yield_s"] == 0.0 and sym_info["sim"]["min_separation"] < CLEARANCE


@pytest.mark.parametrize("sim", ["symbolic", "mujoco"])
def test_with_avoidance_the_robot_waits_and_keeps_the_clearance(sim) -> None:
    plain, _ = crossing(sim, avoidance=False)
    timeline, info = crossing(sim, avoidance=True)
    assert info["sim"]["min_separation"] >= CLEARANCE
    assert info["sim"]["robot_yield_s"] > 0
    robot = next(e for e in timeline if e.actor == "robot")
    robot_plain = next(e for e in plain if e.actor == "robot")
    assert robot.end == pytest.approx(robot_plain.end + info["sim"]["robot_yield_s"], abs=1e-6)
    human = next(e for e in timeline if e.actor == "human")
    assert human.end == next(e for e in plain if e.actor == "human").end  # the human never yields


def test_symbolic_and_mujoco_report_the_same_yield() -> None:
    sym, sym_info = crossing("symbolic", avoidance=True)
    mj, mj_info = crossing("mujoco", avoidance=True)
    assert [(e.actor, e.action, e.start, e.end) for e in sym] == [(e.actor, e.action, e.start, e.end) for e in mj]
    assert sym_info["sim"]["robot_yield_s"] == mj_info["sim"]["robot_yield_s"]
    assert sym_info["sim"]["min_separation"] == mj_info["sim"]["min_separation"]


def test_default_symbolic_infos_carry_no_sim_keys() -> None:
    env = dataplan_env.make("household-v0")
    env.reset(seed=0)
    assert "sim" not in env.unwrapped.episode.info("robot")


def test_avoidance_schedule_is_a_whole_number_of_ticks_and_rejects_bad_clearance() -> None:
    env = dataplan_env.make("household-v0")
    h = env.unwrapped.episode.compiled.household
    paths = household_paths(h)
    av = Avoidance(True, CLEARANCE)
    robot_path = BasePath(paths["robot"][("charging_point", "fridge")], 0.0, 0.0)
    human_path = BasePath(paths["human"][("sofa", "cleaning_cabinet")], 0.0, 0.0)
    av.reset({"robot": robot_path.points[0], "human": human_path.points[0]})
    av.start("robot", 0.0, robot_path, 20.0)
    av.start("human", 0.0, human_path, 8.0)
    waited = av.end_of("robot", 20.0) - 20.0
    assert waited > 0 and math.isclose(waited / 0.1, round(waited / 0.1), abs_tol=1e-6)
    with pytest.raises(ValueError, match="clearance must be a positive distance"):
        Avoidance(True, -1.0)
    with pytest.raises(ValueError, match="applies to sim='mujoco' only"):
        dataplan_env.make("household-v0", mode="hybrid")


# ------------------------------------------------------------------ the tick planner on an open floor
OPEN = geometry.FloorPlan((12.0, 6.0), (geometry.Room("hall", geometry.Rect(0.0, 0.0, 12.0, 6.0)),))


def open_floor(enabled: bool = True) -> Avoidance:
    def detour(start, goal, discs):
        found = geometry.plan_path_around(OPEN, start, goal, 0.3, discs, seed=0)
        return None if found is None else found.points

    def straight(a, b):
        return geometry.is_free(OPEN, b[0], b[1], 0.3)

    return Avoidance(enabled, CLEARANCE, radii={"robot": 0.3, "human": 0.25}, detour=detour,
                     route=lambda a, b: (a, b), straight=straight)


def robot_track(av: Avoidance, t0: float, t1: float) -> list[tuple[float, float]]:
    return [av.position("robot", t0 + k * TICK) for k in range(round((t1 - t0) / TICK) + 1)]


def test_a_detour_round_a_standing_person_is_taut_and_independent_of_earlier_ompl_runs() -> None:
    from ompl import util

    disc = ((6.0, 3.0), 1.0)  # keep the robot's centre 1 m from a person standing on the straight line
    first = geometry.plan_path_around(OPEN, (1.0, 3.0), (11.0, 3.0), 0.3, (disc,), seed=0)
    util.RNG().uniform01()  # OMPL's shared seed sequence moves on (as any earlier RRTConnect run does)
    second = geometry.plan_path_around(OPEN, (1.0, 3.0), (11.0, 3.0), 0.3, (disc,), seed=0)
    assert first is not None and second is not None and first.points == second.points
    # the taut path: two tangents of length sqrt(5^2 - 1^2) and the arc between the tangent points
    taut = 2 * math.sqrt(24.0) + (math.pi - 2 * math.acos(0.2))
    assert taut - 1e-9 <= first.length <= taut + 0.05
    for (x0, y0), (x1, y1) in zip(first.points, first.points[1:]):
        for k in range(101):
            x, y = x0 + (x1 - x0) * k / 100, y0 + (y1 - y0) * k / 100
            assert math.hypot(x - 6.0, y - 3.0) >= 1.0 - 1e-9


def test_a_standing_human_on_the_way_is_walked_around_at_the_clearance() -> None:
    av = open_floor()
    av.reset({"robot": (1.0, 3.0), "human": (6.0, 3.0)})  # the human stands idle on the straight line
    av.start("robot", 0.0, BasePath(((1.0, 3.0), (11.0, 3.0)), 0.0, 0.0), 20.0)  # 10 m at 0.5 m/s
    end = av.end_of("robot", 20.0)
    av.advance(end)
    track = robot_track(av, 0.0, end)
    assert av.planner.detours == 1 and av.stats()["min_separation"] >= CLEARANCE
    assert min(math.dist(p, (6.0, 3.0)) for p in track) >= CLEARANCE
    assert track[-1] == pytest.approx((11.0, 3.0))
    assert 20.0 < end < 24.0  # the detour is longer than the straight line, walked at the same speed


def test_a_busy_human_in_the_way_is_waited_for_when_no_detour_fits() -> None:
    av = open_floor()
    av.planner._detour = None  # no detour planner: waiting is all the robot can do
    av.reset({"robot": (1.0, 3.0), "human": (6.0, 3.0)})
    av.start("human", 0.0, None, 15.0)  # working there for 15 s
    av.start("robot", 0.0, BasePath(((1.0, 3.0), (11.0, 3.0)), 0.0, 0.0), 20.0)
    stop = next(k * TICK for k in range(200) if av.position("robot", (k + 1) * TICK) == av.position("robot", k * TICK))
    assert math.dist(av.position("robot", stop), (6.0, 3.0)) >= CLEARANCE
    assert av.end_of("robot", 20.0) >= 20.0 + (15.0 - stop) - 1.0  # it waited about until the human was done


def test_a_walking_human_coming_head_on_makes_the_robot_back_up_or_step_aside() -> None:
    av = open_floor()
    av.reset({"robot": (4.0, 3.0), "human": (9.0, 3.0)})
    av.start("robot", 0.0, BasePath(((4.0, 3.0), (10.0, 3.0)), 0.0, 0.0), 12.0)
    av.start("human", 1.0, BasePath(((9.0, 3.0), (2.0, 3.0)), 0.0, 0.0), 7.0)  # 1 m/s straight at the robot
    end = av.end_of("robot", 12.0)
    av.advance(end)
    assert av.stats()["min_separation"] >= CLEARANCE
    assert av.stats()["min_body_separation"] == pytest.approx(av.stats()["min_separation"] - 0.55, abs=1e-4)
    assert end > 12.0 and av.position("robot", end) == pytest.approx((10.0, 3.0))


def test_watching_only_never_yields_but_measures() -> None:
    av = open_floor(enabled=False)
    av.reset({"robot": (4.0, 3.0), "human": (9.0, 3.0)})
    av.start("robot", 0.0, BasePath(((4.0, 3.0), (10.0, 3.0)), 0.0, 0.0), 12.0)
    av.start("human", 1.0, BasePath(((9.0, 3.0), (2.0, 3.0)), 0.0, 0.0), 7.0)
    assert av.end_of("robot", 12.0) == 12.0
    av.advance(12.0)
    assert av.stats()["min_separation"] < 0.2 and av.stats()["close_s"] > 0 and av.stats()["robot_yield_s"] == 0.0


def test_travel_positions_and_the_idle_human() -> None:
    tr = Travel(BasePath(((0.0, 0.0), (2.0, 0.0)), 0.0, 0.0), 1.0, 2.0, (2.0, 0.0))
    assert tr.position(0.0) == (0.0, 0.0) and tr.position(2.0) == pytest.approx((1.0, 0.0))
    assert tr.moving(1.5) and not tr.moving(3.0) and tr.position(5.0) == (2.0, 0.0)
