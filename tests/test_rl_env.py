"""The env as learners use it: registration in either import order, step limits, masks, the flat
observation with the goal, the shaped reward, variety across seeds, and the padded multi-agent env."""

from __future__ import annotations

import subprocess
import sys
import warnings

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env
from pettingzoo.test import parallel_api_test

import dataplan_env
from dataplan_agent.rl import RLExtraMissing, require_rl
from dataplan_env.env.config import OptionError
from dataplan_env.env.registry import GYM_IDS, GYM_MAX_EPISODE_STEPS
from dataplan_env.household.model import HouseholdError
from dataplan_env.learning import GoalEncoding
from dataplan_env.tasks import goal_for, instance_by_id
from dataplan_env.wrappers import HouseholdRobotEnv

TASK = "serve_drink/juice"
OPTIONS = [
    {},
    {"observation": "flat"},
    {"observation": "flat", "reward": "shaped", "shaping": 2.0},
    {"observation": "flat", "goals": ["serve_drink/coffee", ["serve_drink/juice", "charge_devices"]],
     "start_places": {"robot": "all", "human": ["sofa", "fridge"]}, "pickup_failure_probs": [0.0, 0.5]},
    {"observation": "flat", "human": "independent", "skip_busy": True, "tasks": [TASK]},
]


@pytest.fixture(autouse=True)
def _quiet() -> None:
    warnings.filterwarnings("ignore", module="pettingzoo")
    warnings.filterwarnings("ignore", module="gymnasium")


@pytest.mark.parametrize("code", [
    "import dataplan_env, gymnasium as gym; gym.register_envs(dataplan_env)",
    "import gymnasium as gym, dataplan_env",
    "import dataplan_env\nimport gymnasium as gym",
])
def test_every_id_is_registered_in_either_import_order(code: str) -> None:
    check = ("\nfor i in dataplan_env.GYM_IDS:\n    e = gym.make(i, human='idle')\n"
             "    assert e.spec.max_episode_steps == dataplan_env.env.registry.GYM_MAX_EPISODE_STEPS\n"
             "    print(i, e.reset(seed=0)[1]['time'])")
    out = subprocess.run([sys.executable, "-c", code + check], capture_output=True, text=True, check=True).stdout
    assert out.split() == [w for i in GYM_IDS for w in (i, "0.0")]


def test_import_stays_light_until_gymnasium_is_imported() -> None:
    code = "import dataplan_env, sys; print('gymnasium' in sys.modules, 'pettingzoo' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.split() == ["False", "False"]


def test_a_waiting_policy_is_cut_at_the_step_limit() -> None:
    env = gymnasium.make("dataplan_env/HouseholdRobotFlat-v0", human="idle", max_time=10_000.0, wait_s=1.0)
    env.reset(seed=0)
    for step in range(1, GYM_MAX_EPISODE_STEPS + 1):
        _, _, terminated, truncated, info = env.step(0)
        if truncated:
            break
    assert step == GYM_MAX_EPISODE_STEPS and not terminated and info["time"] == GYM_MAX_EPISODE_STEPS * 1.0


@pytest.mark.parametrize("options", OPTIONS, ids=lambda o: ",".join(o) or "default")
def test_check_env_passes_for_every_option(options: dict) -> None:
    env = HouseholdRobotEnv(**options)
    check_env(env, skip_render_check=True)
    obs, _ = env.reset(seed=1)
    assert env.observation_space.contains(obs)
    mask = env.action_masks()
    assert mask.dtype == bool and mask[0] and mask.shape == (env.action_space.n,)
    np.testing.assert_array_equal(mask, env.aec.observe("robot")["action_mask"].astype(bool))


def test_the_flat_observation_is_the_aec_observation_then_the_goal() -> None:
    env = HouseholdRobotEnv(observation="flat", tasks=[TASK, "charge_devices"], human="idle")
    obs, _ = env.reset(seed=0)
    inner = env.aec.observe("robot")["observation"]
    np.testing.assert_array_equal(obs[: inner.size], inner)
    goal = obs[inner.size:]
    assert goal.sum() == 2.0
    assert {env.goal_tasks[k] for k in np.flatnonzero(goal)} == {TASK, "charge_devices"}
    assert len(env.goal_tasks) == goal.size == len(GoalEncoding(env.aec.episode.base_household).tasks)


def _share_by_names(env: HouseholdRobotEnv) -> float:
    """goal_progress recomputed from the fact names (the episode computes it from fact ids)."""
    household = env.aec.episode.household
    facts = set(env.aec.episode.fluents())
    goal = goal_for(household, [instance_by_id(household, t) for t in env.aec.episode.tasks], frozenset(facts))
    shares = [max(sum(f in facts for f in lits) / len(lits) for lits in goal.accepted_for(task))
              for task, _ in goal.per_task]
    return sum(shares) / len(shares)


def test_shaped_reward_is_sparse_plus_the_change_of_goal_progress() -> None:
    from dataplan_agent.policies.open_loop import OpenLoopRobot
    from dataplan_env.env.runner import policy_rngs

    envs = {kind: HouseholdRobotEnv(observation="flat", reward=kind, shaping=0.5, tasks=[TASK], human="idle")
            for kind in ("sparse", "shaped")}
    totals = {}
    for kind, env in envs.items():
        env.reset(seed=2)
        robot = OpenLoopRobot([TASK], actors=("robot",), alias="lama-first")
        robot.reset(policy_rngs(2)["robot"], env.aec.view("robot"))
        start = env.aec.episode.goal_progress()
        assert start == pytest.approx(_share_by_names(env)) and 0.0 <= start < 1.0
        rewards, progress = [], [start]
        terminated = truncated = False
        while not (terminated or truncated):
            _, reward, terminated, truncated, _ = env.step(robot.act(env.aec.observe("robot"), env.aec.infos["robot"]))
            rewards.append(reward)
            progress.append(env.aec.episode.goal_progress())
            assert progress[-1] == pytest.approx(_share_by_names(env))
        assert terminated and progress[-1] == 1.0
        assert any(0.0 < p < 1.0 for p in progress)  # the goal is reached in steps, not at once
        totals[kind] = (rewards, progress)
    sparse, (shaped, progress) = totals["sparse"][0], totals["shaped"]
    assert len(sparse) == len(shaped)
    for t, (r_sparse, r_shaped) in enumerate(zip(sparse, shaped, strict=True)):
        assert r_shaped == pytest.approx(r_sparse + 0.5 * (progress[t + 1] - progress[t]))
    assert sum(shaped) == pytest.approx(sum(sparse) + 0.5 * (1.0 - progress[0]))


def test_seeds_draw_goals_start_places_and_failure_probabilities() -> None:
    goals = [["serve_drink/coffee"], [TASK], ["charge_devices"]]
    env = HouseholdRobotEnv(observation="flat", goals=goals, start_places={"robot": "all"},
                            pickup_failure_probs=[0.0, 0.3], human="idle")
    drawn = []
    for seed in range(40):
        obs, _ = env.reset(seed=seed)
        config = env.aec.config
        drawn.append((config.tasks, config.starts["robot"], config.pickup_failure_prob))
        slot = env.goal_tasks.index(config.tasks[0])
        assert obs[-len(env.goal_tasks) + slot] == 1.0  # the observation names the drawn goal
        assert f"(at robot {config.starts['robot']})" in env.aec.episode.fluents()
    assert {d[0] for d in drawn} == {tuple(g) for g in goals}
    assert len({d[1] for d in drawn}) > 10 and {d[2] for d in drawn} == {0.0, 0.3}
    env.reset(seed=7)
    again = (env.aec.config.tasks, env.aec.config.starts["robot"], env.aec.config.pickup_failure_prob)
    assert again == drawn[7]


def test_skip_busy_makes_every_step_a_decision() -> None:
    env = HouseholdRobotEnv(observation="flat", human="independent", skip_busy=True, tasks=[TASK])
    env.reset(seed=0)
    rng = np.random.default_rng(0)
    for _ in range(40):
        _, _, terminated, truncated, _ = env.step(int(rng.choice(np.flatnonzero(env.action_masks()))))
        if terminated or truncated:
            break
        assert env.action_masks().sum() > 1


@pytest.mark.parametrize(("options", "error", "words"), [
    ({"observation": "box"}, OptionError, "observation must be one of dict, flat"),
    ({"reward": "dense"}, OptionError, "reward must be one of sparse, shaped"),
    ({"goals": ["serve_drink/nope"]}, ValueError, "serve_drink/juice"),
    ({"goals": "serve_drink/juice"}, OptionError, "list of goals"),
    ({"start_places": {"robot": ["kitchen"]}}, HouseholdError, "Valid choices"),
    ({"start_places": {"cat": "all"}}, OptionError, "unknown actor"),
    ({"pickup_failure_probs": [1.5]}, OptionError, "probabilities in [0, 1]"),
    ({"goals": [TASK], "tasks": [TASK]}, ValueError, "not both"),
])
def test_bad_learning_options_name_the_fix(options: dict, error: type, words: str) -> None:
    with pytest.raises(error, match=words.replace("[", r"\[").replace("]", r"\]")):
        HouseholdRobotEnv(**options)


def test_padded_parallel_env_shares_spaces_and_pads_masks() -> None:
    env = dataplan_env.padded_parallel_env(tasks=[TASK], max_cycles=80)
    parallel_api_test(env, num_cycles=100)
    assert env.observation_space("robot") == env.observation_space("human")
    assert env.action_space("robot") == env.action_space("human")
    observations, infos = env.reset(seed=0)
    n_human = env.aec.action_space("human").n
    assert not infos["human"]["action_mask"][n_human:].any() and infos["human"]["action_mask"][0] == 1
    assert observations["robot"][-2:].tolist() == [1.0, 0.0] and observations["human"][-2:].tolist() == [0.0, 1.0]
    padded = env.action_space("human").n - 1  # a padded index of the human's is a wait
    _, _, _, _, infos = env.step({"robot": 0, "human": padded})
    assert infos["human"]["current_actions"]["human"] is None
    with pytest.raises(ValueError, match="drop human="):
        dataplan_env.padded_parallel_env(human="idle")


def test_supersuit_vec_env_runs_the_padded_env() -> None:
    ss = pytest.importorskip("supersuit", reason="SuperSuit comes with the [rl] extra")
    vec = ss.pettingzoo_env_to_vec_env_v1(dataplan_env.padded_parallel_env(tasks=[TASK], max_cycles=30))
    obs, infos = vec.reset(seed=0)
    assert obs.shape == (2, vec.observation_space.shape[0])
    rng = np.random.default_rng(0)
    for _ in range(40):  # past the end: the vec env resets itself
        actions = np.array([rng.choice(np.flatnonzero(info["action_mask"])) for info in infos])
        obs, rewards, _, _, infos = vec.step(actions)
        assert obs.shape[0] == 2 and rewards[0] == rewards[1]  # the reward is shared


# ------------------------------------------------------------------ the RL baseline without its extra
def test_a_missing_extra_names_the_install_command(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setitem(sys.modules, "torch", None)  # `import torch` now raises ImportError
    with pytest.raises(RLExtraMissing, match=r"pip install torch==2\.13\.0 && pip install -e \"\.\[rl\]\""):
        require_rl()
    from dataplan_agent.cli import main

    assert main(["train", "--out", "/nonexistent/never-written"]) == 3


def test_the_summary_is_computed_from_the_trials() -> None:
    from dataplan_agent.bench.rl import summarise_rl

    def row(robot: str, seed: int, success: int, makespan: str, ret: float, decisions: int) -> dict[str, str]:
        return {"robot": robot, "task": "serve_drink/juice", "seed": str(seed), "success": str(success),
                "makespan_s": makespan, "episode_return": str(ret), "decisions": str(decisions), "robot_actions": "0",
                "cpu_s": "0.5"}

    rows = [row("trained", 1, 1, "80.0", 0.92, 10), row("trained", 2, 0, "", -0.1, 100),
            row("trained", 3, 1, "100.0", 0.9, 12), row("random", 1, 0, "", -0.1, 100)]
    trained, random_robot = summarise_rl(rows)
    assert (trained.robot, trained.episodes, trained.decisions) == ("trained", 3, (10 + 100 + 12) / 3)
    assert trained.success_rate == pytest.approx(2 / 3) and trained.makespan_s == pytest.approx(90.0)
    assert trained.episode_return == pytest.approx((0.92 - 0.1 + 0.9) / 3)
    assert random_robot.success_rate == 0.0 and random_robot.makespan_s is None
