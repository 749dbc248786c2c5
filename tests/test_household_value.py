"""One household value through the whole system: your own file under any name works everywhere, and
what it says about geometry is what the planner and the env use (nothing re-loads a bundled file by name)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

import dataplan_env
from dataplan_agent.cli import main
from dataplan_agent.planning import plan_joint
from dataplan_env.costs import cost_model_for
from dataplan_env.env.runner import run_episode
from dataplan_env.household import load_household, resolve_household
from dataplan_env.humans import make_human

BUNDLED = load_household("household-1")
TEXT = Path(BUNDLED.source).read_text()  # type: ignore[arg-type]
TASKS = ["prepare_food/breakfast/boiled_eggs", "serve_drink/juice"]


def _variant(tmp_path: Path, name: str, *edits: tuple[str, str]) -> Path:
    text = TEXT.replace('name = "household-1"', f'name = "{name}"', 1)
    for old, new in edits:
        assert old in text, old
        text = text.replace(old, new, 1)
    path = tmp_path / f"{name}.toml"
    path.write_text(text)
    return path


@pytest.fixture
def my_house(tmp_path: Path) -> Path:
    return _variant(tmp_path, "my-house")


def test_a_renamed_copy_has_the_bundled_fingerprint_and_its_own_name(my_house: Path) -> None:
    mine = load_household(my_house)
    assert mine.name == "my-house" and mine.fingerprint == BUNDLED.fingerprint
    assert resolve_household(mine) is mine


def test_every_command_runs_on_a_renamed_copy(my_house: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = str(my_house)
    assert main(["tasks", "--household", path, "--json"]) == 0
    listed = json.loads(capsys.readouterr().out)
    assert any(t["instance"] == "serve_drink/juice" for t in listed)
    assert main(["plan", "--household", path, "--tasks", *TASKS, "--alias", "lama-first", "--json"]) == 0
    plan = json.loads(capsys.readouterr().out)
    assert plan["status"] == "solved" and plan["household"] == "my-house"
    assert main(["simulate", "--household", path, "--tasks", *TASKS, "--alias", "lama-first", "--json"]) == 0
    simulated = json.loads(capsys.readouterr().out)
    assert simulated["success"] and simulated["makespan"] == pytest.approx(plan["makespan"], abs=0.05)
    assert main(["demo", "--household", path, "--scenario", "h1-morning-office"]) in (0, 1)
    assert "my-house, scenario h1-morning-office" in capsys.readouterr().out


def test_make_runs_an_episode_on_a_renamed_copy(my_house: Path) -> None:
    from dataplan_agent.policies.open_loop import OpenLoopRobot

    env = dataplan_env.make("household-v0", household=str(my_house), tasks=TASKS)
    assert env.unwrapped.episode.household.name == "my-house"
    def policies() -> dict[str, object]:  # lama-first: the same plan in both runs
        return {"robot": OpenLoopRobot(TASKS, alias="lama-first"), "human": make_human("plan-following")}

    record = run_episode(env, policies(), seed=0)
    bundled = run_episode(dataplan_env.make("household-v0", tasks=TASKS), policies(), seed=0)
    assert record.success and record.timeline == bundled.timeline  # same geometry, same episode


def test_moving_furniture_changes_the_planned_travel_time(tmp_path: Path) -> None:
    # the sofa (livingroom, 1.8 x 0.8 m, used from its north side) moves 0.9 m west and 1.2 m north
    moved = load_household(_variant(tmp_path, "household-1",  # keeps the bundled name on purpose
                                    ("center = [8.4, 4.4]", "center = [7.5, 5.6]")))
    assert moved.name == BUNDLED.name and moved.fingerprint != BUNDLED.fingerprint
    before = cost_model_for(BUNDLED, "HFAS").travel_time("human", "sofa", "fridge")
    after = cost_model_for(moved, "HFAS").travel_time("human", "sofa", "fridge")
    assert after < before - 0.3  # [s] closer to the kitchen door: a shorter walk (8.14 -> 7.76 s)
    plan = plan_joint(moved, ["serve_drink/juice"], actors=("human",), setting="HFAS")
    moves = [s for s in plan.schedule.steps if s.action.schema == "move"
             and {"sofa", "fridge"} <= set(s.action.args[1:])]
    for step in moves:
        assert step.duration == pytest.approx(round(after * 10) / 10, abs=0.051)


def test_an_impassable_door_gives_the_no_path_error(tmp_path: Path, capsys: pytest.CaptureFixture[str],
                                                    monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("DATAPLAN_CACHE_DIR", str(tmp_path / "cache"))
    narrow = _variant(tmp_path, "household-1", ("center = [4.0, 6.2]\nwidth = 1.0", "center = [4.0, 6.2]\nwidth = 0.1"))
    code = main(["plan", "--household", str(narrow), "--tasks", "serve_drink/juice"])
    err = capsys.readouterr().err
    assert code != 0 and err.count("\n") == 1  # one line, no traceback
    assert "no collision-free path" in err and "door kitchen-livingroom" in err and "Widen a door" in err
