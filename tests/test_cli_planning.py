"""`dataplan tasks`, `dataplan plan` and `--save`: JSON contracts, exit codes, clear errors."""

from __future__ import annotations

import json
import re
import subprocess
import sys
import time

import pytest

from dataplan_agent.cli import main
from dataplan_agent.fast_downward.driver import FastDownward
from dataplan_agent.planning import grounding
from dataplan_env.household import load_household
from dataplan_env.symbolic.facts import initial_fluents
from dataplan_env.symbolic.replay import replay
from dataplan_env.tasks import family_ids


def run(capsys, *argv: str) -> tuple[int, str, str]:
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


@pytest.mark.parametrize("household", ["household-1", "household-2"])
def test_tasks_json_lists_every_family_with_goals(capsys, household: str) -> None:
    code, out, _ = run(capsys, "tasks", "--household", household, "--json")
    rows = json.loads(out)
    assert code == 0
    assert {r["family"] for r in rows} == set(family_ids())
    assert all(set(r) >= {"family", "instance", "goal"} and r["goal"] for r in rows)
    first = {}
    for r in rows:
        first.setdefault(r["family"], r["instance"])
    # the first instance listed per family is its default and is accepted by --tasks
    code, out, _ = run(capsys, "plan", "--household", household, "--tasks", first["serve_drink"], "--json")
    assert code == 0 and json.loads(out)["status"] == "solved"


def test_plan_json_contract(capsys) -> None:
    code, out, _ = run(capsys, "plan", "--household", "household-1", "--tasks", "serve_drink/juice",
                       "prepare_clothes/office", "--json")
    plan = json.loads(out)
    assert code == 0
    assert set(plan) >= {"status", "cost", "makespan", "length", "plan", "timings", "operators"}
    assert set(plan["timings"]) == {"translate_s", "search_s", "first_plan_s", "candidates_s", "total_s"}
    assert 0 < plan["timings"]["first_plan_s"] <= plan["timings"]["total_s"]
    assert plan["length"] == len(plan["plan"]) > 0
    assert plan["plan"] and {step["actor"] for step in plan["plan"]} <= {"robot", "human"}
    for step in plan["plan"]:
        assert set(step) == {"actor", "action", "args", "start", "duration"}
    assert plan["cost"] == pytest.approx(sum(s["duration"] for s in plan["plan"]), abs=0.05)
    assert plan["makespan"] == pytest.approx(max(s["start"] + s["duration"] for s in plan["plan"]), abs=0.05)
    assert plan["makespan"] <= plan["cost"] + 0.05  # the actors may work at once


def test_readable_timeline(capsys) -> None:
    code, out, _ = run(capsys, "plan", "--tasks", "prepare breakfast (toast)", "--human-room", "kitchen")
    assert code == 0
    assert re.search(r"\d+\.\ds\s+\+\s*\d+\.\ds\s+(robot|human)\s+toast bread toaster", out)
    assert "status solved" in out


@pytest.mark.parametrize("argv, needle", [
    (["plan", "--tasks", "fly to the moon"], "unknown task 'fly to the moon'"),
    (["plan", "--household", "household-7", "--tasks", "wash_dishes"], "Valid choices: household-1, household-2"),
    (["plan", "--tasks", "wash_dishes", "--robot-room", "garage"], "valid rooms: kitchen"),
    (["tasks", "--household", "nope"], "unknown household 'nope'"),
])
def test_bad_input_is_a_clear_error(capsys, argv: list[str], needle: str) -> None:
    code, _out, err = run(capsys, *argv)
    assert code == 2
    assert needle in err and "Traceback" not in err


def test_malformed_household_file(capsys, tmp_path) -> None:
    bad = tmp_path / "broken.toml"
    bad.write_text((load_household("household-1").source.read_text()).replace('on = "dish_rack"', 'on = "dishrack"', 1))
    code, _, err = run(capsys, "tasks", "--household", str(bad))
    assert code == 2 and "unknown place 'dishrack'" in err and "Did you mean 'dish_rack'" in err


def test_impassable_door_is_bad_input(capsys, tmp_path) -> None:
    narrow = tmp_path / "narrow-door.toml"
    text = load_household("household-1").source.read_text()
    narrow.write_text(text.replace("width = 1.0", "width = 0.3", 1))  # the kitchen-livingroom door
    code, out, err = run(capsys, "plan", "--household", str(narrow), "--tasks", "wash_dishes")
    assert code == 2 and out == "" and err.count("\n") == 1 and "Traceback" not in err
    assert err.startswith("dataplan: error: approach point of place ")
    assert "Doors too narrow for this actor: door kitchen-livingroom at (4, 6.2) (0.3 m). Widen a door" in err


def test_unsolvable_goal_exit_1(capsys) -> None:
    code, out, _ = run(capsys, "plan", "--tasks", "prepare_clothes/office", "--actors", "robot", "--json")
    plan = json.loads(out)
    assert code == 1 and plan["status"] == "unsolvable"
    assert "(ironed office_clothes)" in plan["message"]


def test_planner_timeout_exit_1(capsys) -> None:
    # anytime search for many tasks cannot even finish its first iteration in 1 ms
    code, out, _ = run(capsys, "plan", "--tasks", "serve_food/lunch/salad", "do_laundry", "wash_dishes",
                       "decorate", "--alias", "lama", "--time-limit", "0.001", "--json")
    plan = json.loads(out)
    assert code == 1 and plan["status"] == "timeout"
    assert "time-limit" in plan["message"]


def test_save_writes_files_any_pddl_tool_can_check(capsys, tmp_path) -> None:
    code, out, _ = run(capsys, "plan", "--tasks", "serve_drink/juice", "throw_leftovers", "--json",
                       "--save", str(tmp_path))
    assert code == 0
    ours = json.loads(out)
    domain, problem = (tmp_path / "domain.pddl").read_text(), (tmp_path / "problem.pddl").read_text()
    saved_plan = (tmp_path / "plan.txt").read_text().splitlines()
    assert saved_plan[-1].startswith("; cost = ")
    # Fast Downward's own translator on the saved files finds a plan our semantics accept, and the
    # saved plan's cost line equals the sum of our durations.
    result = FastDownward().plan_pddl(domain, problem, alias="lama-first", time_limit_s=20)
    assert result.solved, result.message
    h = load_household("household-1")
    g = grounding(h, ("robot", "human"))
    init = g.state_of(initial_fluents(h))
    goal = [g.index[f] for f in ours["goal"]]
    assert replay(g, init, [g.action(n) for n in result.steps], goal).valid
    assert replay(g, init, [g.action(line) for line in saved_plan[:-1]], goal).valid
    assert int(saved_plan[-1].split()[3]) == round(ours["cost"] * 10)


def test_help_starts_fast() -> None:
    t0 = time.perf_counter()
    subprocess.run([sys.executable, "-m", "dataplan_agent.cli", "--help"], check=True, capture_output=True)
    assert time.perf_counter() - t0 < 1.5  # generous on a loaded CI box; README quotes the measured figure


def test_the_command_line_parser_imports_no_heavy_module() -> None:
    """Every command's options are built on every call: none of them may pull in numpy or the policies
    (a help text that imported the robot policies once cost a cold `dataplan plan` 0.4 s)."""
    code = ("import sys; from dataplan_agent.cli import build_parser; build_parser(); "
            "heavy = [m for m in ('numpy', 'dataplan_agent.policies', 'dataplan_agent.planning', 'pettingzoo') "
            "if m in sys.modules]; assert not heavy, heavy")
    subprocess.run([sys.executable, "-c", code], check=True)
