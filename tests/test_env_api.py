"""The PettingZoo and Gymnasium checkers on household-v0, for each scripted human model.

In the AEC env both agents are external (the checkers drive them); the human model matters for the
Gymnasium robot env (checked with every model inside) and for the runner (one seeded episode each).
"""

from __future__ import annotations

import types
import warnings

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env
from pettingzoo.test import api_test, max_cycles_test, parallel_api_test, render_test, seed_test, state_test

import dataplan_env
from dataplan_env import wrappers
from dataplan_env.env.runner import run_episode
from dataplan_env.humans import HUMAN_MODELS, make_human

HUMANS = list(HUMAN_MODELS)


@pytest.fixture(autouse=True)
def _quiet() -> None:
    # PettingZoo warns about Dict observations and agent names without a number; both are by design
    warnings.filterwarnings("ignore", module="pettingzoo")
    warnings.filterwarnings("ignore", module="gymnasium")


def test_human_models_are_registered() -> None:
    assert HUMANS == ["plan-following", "independent", "collaborative", "random", "idle"]
    for name in HUMANS:
        model = make_human(name)
        assert hasattr(model, "reset") and hasattr(model, "act")


@pytest.mark.parametrize("human", HUMANS)
def test_api_test(human: str) -> None:
    api_test(dataplan_env.make("household-v0", human=human), num_cycles=300)


@pytest.mark.parametrize("human", HUMANS)
def test_seed_test(human: str) -> None:
    seed_test(lambda **kw: dataplan_env.make("household-v0", human=human, **kw), 100)


@pytest.mark.parametrize("human", HUMANS)
def test_render_test(human: str, capsys: pytest.CaptureFixture[str]) -> None:
    render_test(lambda **kw: dataplan_env.make("household-v0", human=human, **kw))
    assert "household-1" in capsys.readouterr().out  # render_mode="human" prints the timeline


@pytest.mark.parametrize("human", HUMANS)
def test_max_cycles_test(human: str) -> None:
    # max_cycles_test samples actions without the mask, so masked-out actions are waits here
    module = types.SimpleNamespace(
        env=lambda **kw: dataplan_env.make("household-v0", human=human, illegal_action="wait", **kw),
        parallel_env=lambda **kw: wrappers.parallel_env(human=human, illegal_action="wait", **kw))
    max_cycles_test(module)


def test_parallel_api_test() -> None:
    parallel_api_test(wrappers.parallel_env(), num_cycles=300)


def test_state_test() -> None:
    state_test(dataplan_env.make("household-v0", illegal_action="wait"),
               wrappers.parallel_env(illegal_action="wait"), 100)


@pytest.mark.parametrize("human", HUMANS)
def test_gymnasium_check_env(human: str) -> None:
    env = gymnasium.make(wrappers.ROBOT_ENV_ID, human=human)
    check_env(env.unwrapped)
    obs, info = env.reset(seed=3)
    assert set(obs) == {"observation", "action_mask"} and obs["action_mask"].dtype == np.int8
    obs, _, terminated, _, info = env.step(0)
    assert info["time"] > 0 and not terminated


def test_gymnasium_make_by_module_path() -> None:
    env = gymnasium.make("dataplan_env.wrappers:dataplan_env/HouseholdRobot-v0", human="idle", max_time=5.0)
    env.reset(seed=0)
    for _ in range(5):
        *_, truncated, _ = env.step(0)
    assert truncated


def test_rgb_array_shows_the_house() -> None:
    env = dataplan_env.make("household-v0", render_mode="rgb_array")
    env.reset(seed=0)
    image = env.render()
    assert image.dtype == np.uint8 and image.ndim == 3 and image.shape[2] == 3
    assert image.shape[0] > 400 and image.shape[1] > 500 and image.std() > 10


def test_ansi_is_a_timeline() -> None:
    env = dataplan_env.make("household-v0", render_mode="ansi")
    env.reset(seed=0)
    env.step(env.unwrapped.action_index("robot", "move robot charging_point fridge"))
    env.step(0)
    text = env.render()
    assert "move robot charging_point fridge" in text and "t = " in text


@pytest.mark.parametrize("human", HUMANS)
def test_each_human_runs_a_seeded_episode(human: str) -> None:
    def run() -> tuple:
        env = dataplan_env.make("household-v0", human=human, max_time=120.0, tasks=["prepare_clothes/casual"])
        record = run_episode(env, seed=11)
        return record.timeline, record.events

    first = run()
    assert first == run()
    if human == "independent":  # it plans its task alone and does it
        assert any(e.action.startswith("place human casual_clothes") for e in first[0])


def test_public_names_resolve() -> None:
    for name in dataplan_env.__all__:
        assert getattr(dataplan_env, name) is not None, name
    assert dataplan_env.ENV_IDS["household-v0"] == "household-1"


def test_robot_env_is_registered_when_gymnasium_is_imported_first() -> None:
    import subprocess
    import sys

    code = ("import gymnasium, dataplan_env; env = gymnasium.make('dataplan_env/HouseholdRobot-v0', human='idle'); "
            "print(env.reset(seed=0)[1]['time'])")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "0.0"


def test_parallel_api_is_exactly_the_aec_cycle() -> None:
    aec = dataplan_env.make("household-v0")
    par = wrappers.parallel_env()
    aec.reset(seed=4)
    observations, _ = par.reset(seed=4)
    rng = np.random.default_rng(4)
    for _ in range(60):
        actions = {a: int(rng.choice(np.flatnonzero(observations[a]["action_mask"]))) for a in par.agents}
        for agent in ("robot", "human"):
            assert np.array_equal(aec.observe(agent)["observation"], observations[agent]["observation"])
            aec.step(actions[agent])
        observations, rewards, _, _, infos = par.step(actions)
        assert rewards["robot"] == aec.rewards["robot"] and infos["human"] == aec.infos["human"]


def test_the_picture_labels_nested_contents() -> None:
    from dataplan_env.render import item_contents, item_label, item_locations

    facts = ("(on tray countertop)", "(in plate_1 tray)", "(in egg plate_1)", "(in bowl_1 tray)")
    contents = item_contents(item_locations(facts))
    assert item_label("tray", contents) == "tray[plate_1[egg],bowl_1]"
    assert item_label("egg", contents) == "egg"
