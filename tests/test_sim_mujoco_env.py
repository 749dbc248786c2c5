"""sim="mujoco" through the public API: the PettingZoo checkers, the Gymnasium robot env, the DaTAPlan
robot replanning after a physically detected pick-up failure, and hybrid-mode determinism."""

from __future__ import annotations

import numpy as np
import pytest
from pettingzoo.test import api_test, seed_test

import dataplan_env
from dataplan_agent.anticipation import make_anticipator
from dataplan_agent.policies.dataplan import DaTAPlanRobot
from dataplan_env.env.runner import run_episode
from dataplan_env.household import load_household
from dataplan_env.humans.plan_following import PlanFollowingHuman

pytest.importorskip("mujoco")


def test_pettingzoo_api_test_passes_with_mujoco() -> None:
    api_test(dataplan_env.make("household-v0", sim="mujoco", max_cycles=60), num_cycles=60)


def test_pettingzoo_seed_test_passes_with_mujoco() -> None:
    seed_test(lambda **kw: dataplan_env.make("household-v0", sim="mujoco", max_cycles=40, **kw), 40)


def test_gymnasium_robot_env_runs_on_mujoco() -> None:
    import gymnasium

    env = gymnasium.make("dataplan_env.wrappers:dataplan_env/HouseholdRobot-v0", sim="mujoco")
    obs, info = env.reset(seed=0)
    for _ in range(5):
        mask = obs["action_mask"]
        obs, _, terminated, truncated, info = env.step(int(np.flatnonzero(mask)[-1]))
        if terminated or truncated:
            break
    assert "poses" in info and len(info["poses"]["robot"]["base"]) == 3
    env.close()


def test_datplan_robot_replans_after_a_physically_detected_failure() -> None:
    scenario = "h1-morning-office"
    household = load_household("household-1")
    records = {}
    for sim in ("symbolic", "mujoco"):
        env = dataplan_env.make("household-v0", scenario=scenario, max_time=2400.0, pickup_failures=1, sim=sim)
        robot = DaTAPlanRobot(make_anticipator(household, "offline"), scenario=scenario)
        records[sim] = (run_episode(env, {"robot": robot, "human": PlanFollowingHuman()}, seed=0), robot.record)
        if sim == "mujoco":
            info = env.unwrapped.episode.info("robot")
            assert info["sim"]["pose_check_failures"] == 0 and info["sim"]["pose_checks"] > 50
        env.close()
    (sym, _), (mj, mj_log) = records["symbolic"], records["mujoco"]
    assert mj.pickup_failures == 1 and mj.success
    assert [p.reason for p in mj_log.replans] == ["pickup_failed"]
    assert mj.timeline == sym.timeline and mj.makespan == sym.makespan


def test_hybrid_mode_same_seed_same_qpos() -> None:
    qpos = []
    for _ in range(2):
        env = dataplan_env.make("household-v0", sim="mujoco", mode="hybrid", tasks=["serve_drink/juice"],
                                max_cycles=6)
        env.reset(seed=3)
        for agent in env.agent_iter():
            obs, _, term, trunc, _ = env.last()
            env.step(None if term or trunc else int(np.flatnonzero(obs["action_mask"])[-1]))
        qpos.append(env.unwrapped.episode.executor.data.qpos.copy())
        env.close()
    assert np.array_equal(qpos[0], qpos[1])
