"""`dataplan simulate` and `dataplan demo` end to end (Fast Downward, the env, the offline anticipator)."""

from __future__ import annotations

import json

import pytest

from dataplan_agent.cli import main


def run(capsys, *argv: str) -> tuple[int, str, str]:
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_simulate_json_keys_and_collaboration(capsys) -> None:
    # the makespan objective: the cost objective's cheapest plan may leave one actor idle
    code, out, _ = run(capsys, "simulate", "--tasks", "prepare_food/breakfast/boiled_eggs", "serve_drink/juice",
                       "--objective", "makespan", "--json")
    result = json.loads(out)
    assert code == 0
    assert set(result) == {"success", "makespan", "sum_cost", "both_busy_s", "human_pickups", "pickup_failures",
                           "events"}
    assert result["success"] and result["both_busy_s"] > 0
    assert result["makespan"] < result["sum_cost"]


@pytest.mark.parametrize("k", [1, 2])
def test_pickup_failures_flag(capsys, k: int) -> None:
    # lama-first: one greedy search, so the whole episode is reproducible bit for bit
    code, out, _ = run(capsys, "simulate", "--tasks", "serve_drink/juice", "prepare_office_bag",
                       "--pickup-failures", str(k), "--seed", "3", "--alias", "lama-first", "--json")
    result = json.loads(out)
    assert result["pickup_failures"] == k
    assert sum(e["type"] == "pickup_failed" for e in result["events"]) == k
    assert result["human_pickups"] >= k
    again = json.loads(run(capsys, "simulate", "--tasks", "serve_drink/juice", "prepare_office_bag",
                           "--pickup-failures", str(k), "--seed", "3", "--alias", "lama-first", "--json")[1])
    assert again == result  # reproducible for a seed
    assert code == 0 and result["success"]  # the plan-following human retries a failed pick-up


def test_interrupt_emits_utterance(capsys) -> None:
    code, out, _ = run(capsys, "simulate", "--tasks", "serve_drink/juice", "--interrupt",
                       "5:Guests are coming over:decorate", "--json")
    result = json.loads(out)
    said = [e for e in result["events"] if e.get("text") == "Guests are coming over"]
    assert said and said[0]["time"] == pytest.approx(5.0)
    assert not result["success"]  # the open-loop robot never learns the new task
    assert code == 1


def test_bad_interrupt_is_a_clear_error(capsys) -> None:
    code, _, err = run(capsys, "simulate", "--tasks", "serve_drink/juice", "--interrupt", "soon:hello")
    assert code == 2 and "TIME:UTTERANCE" in err


def test_demo_runs_a_dataplan_episode(capsys) -> None:
    code, out, _ = run(capsys, "demo")
    assert code == 0
    assert "anticipated (offline, ok):" in out
    assert "joint plan: solved" in out
    assert "replans: 0;" in out  # nothing deviates in the default scenario
    assert "success True" in out


def test_demo_open_loop_policy(capsys) -> None:
    code, out, _ = run(capsys, "demo", "--policy", "open-loop", "--objective", "cost")
    assert code == 0
    assert "anticipated (offline, ok):" in out and "joint plan: solved" in out
    assert "replans:" not in out  # the open-loop robot never replans
    assert "success True" in out


@pytest.mark.parametrize("policy, success", [("dataplan", True), ("open-loop", False)])
def test_demo_preference_change_needs_the_closed_loop(capsys, policy: str, success: bool) -> None:
    code, out, _ = run(capsys, "demo", "--scenario", "h1-guests", "--objective", "cost", "--policy", policy)
    assert code == 0  # the first plan was solved
    assert "utterance  Guests are coming over tonight." in out
    assert ("re-anticipated at 1200.0 s" in out) is success
    # the closed loop may also correct a wrong evening anticipation before the utterance
    replans = next((line for line in out.splitlines() if line.startswith("replans:")), "")
    # the utterance (1200 s) is acted on when the robot's running action ends; later replans may follow
    assert ("utterance at 12" in replans) is success, replans
    assert f"success {success}" in out


def test_demo_rejects_an_unknown_policy(capsys) -> None:
    with pytest.raises(SystemExit):
        main(["demo", "--policy", "closed"])
    assert "invalid choice" in capsys.readouterr().err


def test_interrupt_without_tasks_takes_the_matching_scenarios_tasks(capsys) -> None:
    from dataplan_env.household import load_household

    guests = next(s for s in load_household("household-1").scenarios if s.id == "h1-guests")
    code, out, _ = run(capsys, "simulate", "--tasks", "serve_drink/juice", "--interrupt",
                       f"30:{guests.utterance}", "--json")
    said = [e for e in json.loads(out)["events"] if e["type"] == "utterance"]
    assert said[0]["tasks"] == list(guests.expected)  # the human's true tasks changed to the authored ones
    assert code == 1  # and the open-loop robot did not follow


def test_interrupt_with_an_unknown_utterance_uses_the_offline_reading(capsys) -> None:
    _, out, _ = run(capsys, "simulate", "--tasks", "serve_drink/juice", "--interrupt", "30:I feel unwell",
                    "--json")
    said = [e for e in json.loads(out)["events"] if e["type"] == "utterance"]
    assert "prepare_medicines" in said[0]["tasks"]
