"""Collision avoidance between the actors: a crossing-paths scenario in both sims, the same yields."""

from __future__ import annotations

import math

import pytest

import dataplan_env
from dataplan_env.sim.avoidance import Avoidance, household_paths
from dataplan_env.sim.motion import BasePath

ROBOT_MOVE = "move robot charging_point fridge"
HUMAN_MOVE = "move human sofa cleaning_cabinet"  # crosses the robot's way in the livingroom
STARTS = {"robot": "charging_point", "human": "sofa"}
CLEARANCE = 0.8


def crossing(sim: str, avoidance: bool):
    """Both actors start their move at t = 0, then wait; returns (timeline, the robot's last info)."""
    env = dataplan_env.make("household-v0", sim=sim, avoidance=avoidance, clearance=CLEARANCE, starts=STARTS,
                            tasks=["serve_drink/juice"], max_time=120.0)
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
    timeline, info = crossing("mujoco", avoidance=False)
    assert info["sim"]["min_separation"] < CLEARANCE
    assert info["sim"]["robot_yield_s"] == 0.0
    symbolic, _ = crossing("symbolic", avoidance=False)
    assert [(e.start, e.end) for e in timeline] == [(e.start, e.end) for e in symbolic]  # nominal durations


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
