"""Your own household file in the env, and tasks that already hold when the episode starts."""

from __future__ import annotations

from pathlib import Path

import pytest

import dataplan_env
from dataplan_agent.policies.open_loop import OpenLoopRobot
from dataplan_env.env.runner import run_episode
from dataplan_env.household import HouseholdError, load_household
from dataplan_env.humans import make_human


@pytest.fixture
def house_with_casual_clothes_laid_out(tmp_path: Path) -> Path:
    text = load_household("household-1").source.read_text()
    before = 'name = "casual_clothes"\ntype = "clothes"\non = "closet"'
    assert before in text
    path = tmp_path / "my-house.toml"
    path.write_text(text.replace(before, before.replace('"closet"', '"ironing_board"')))
    return path


def test_a_task_that_holds_at_reset_is_done_at_time_zero(house_with_casual_clothes_laid_out: Path) -> None:
    env = dataplan_env.make("household-v0", household=str(house_with_casual_clothes_laid_out),
                            tasks=["prepare_clothes/casual"])
    record = run_episode(env, {}, seed=0)
    assert record.success and record.makespan == 0.0
    assert record.completed_tasks == ("prepare_clothes/casual",)


def test_with_a_change_of_mind_pending_the_episode_goes_on(house_with_casual_clothes_laid_out: Path) -> None:
    env = dataplan_env.make("household-v0", household=str(house_with_casual_clothes_laid_out),
                            tasks=["prepare_clothes/casual"],
                            interrupts=[(5.0, "I'd like some juice", ["serve_drink/juice"])])
    robot = OpenLoopRobot(["serve_drink/juice"])
    record = run_episode(env, {"robot": robot, "human": make_human("plan-following")}, seed=0)
    assert record.success and record.tasks == ("serve_drink/juice",)
    assert record.makespan is not None and record.makespan > 5.0  # when the juice arrived, not 0


def test_a_broken_household_file_is_refused_by_make(tmp_path: Path) -> None:
    bad = tmp_path / "bad.toml"
    bad.write_text(load_household("household-1").source.read_text().replace('kind = "fridge"', 'kind = "frige"', 1))
    with pytest.raises(HouseholdError, match="Did you mean 'fridge'"):
        dataplan_env.make("household-v0", household=str(bad))


def test_simulate_runs_on_a_household_file(house_with_casual_clothes_laid_out: Path, capsys) -> None:
    import json

    from dataplan_agent.cli import main

    # two tasks: with two hands one actor serves a juice alone, so give them something to do at once
    code = main(["simulate", "--household", str(house_with_casual_clothes_laid_out), "--tasks",
                 "serve_drink/juice", "charge_devices", "--json"])
    result = json.loads(capsys.readouterr().out)
    assert code == 0 and result["success"] and result["makespan"] > 0 and result["sum_cost"] >= result["makespan"]
