"""A joint Fast Downward plan executes in the env: the open-loop robot and the plan-following human."""

from __future__ import annotations

import json

import pytest

from dataplan_agent.planning import plan_joint
from dataplan_agent.simulate import KEYS, format_timeline, simulate

TASKS = ["prepare_food/breakfast/boiled_eggs", "serve_drink/juice"]
ALIAS = "lama-first"  # one greedy search: the robot's plan is the same in every call (the anytime default
# is stopped by a clock), so episodes can be compared with each other and with this plan


@pytest.fixture(scope="module")
def plan():
    p = plan_joint("household-1", TASKS, alias=ALIAS)  # what the open-loop robot plans with
    assert p.solved, p.message
    return p


@pytest.fixture(scope="module")
def result() -> dict:
    return simulate("household-1", TASKS, alias=ALIAS)


def test_the_joint_plan_reaches_the_goal_in_the_env(result: dict) -> None:
    assert result["success"] is True
    assert set(result) == set(KEYS) | {"timeline"}
    json.dumps(result)  # --json prints it as is


def test_the_env_reproduces_the_schedule(result: dict, plan) -> None:
    assert result["makespan"] == pytest.approx(plan.schedule.makespan, abs=1e-9)
    assert result["sum_cost"] == pytest.approx(plan.cost_s, abs=0.05)
    executed = {(e["actor"], e["action"], round(e["start"], 6)) for e in result["timeline"]}
    planned = {(s.actor, s.action.name, round(s.start, 6)) for s in plan.steps}
    assert executed == planned  # every step started exactly at its scheduled time


def test_both_actors_work_at_once(result: dict) -> None:
    assert result["both_busy_s"] > 0
    actors = {e["actor"] for e in result["timeline"]}
    assert actors == {"robot", "human"}


@pytest.mark.parametrize("k", [1, 2])
def test_k_pickup_failures_fail_exactly_k_human_pickups(k: int, result: dict) -> None:
    first = simulate("household-1", TASKS, pickup_failures=k, seed=5, alias=ALIAS)
    again = simulate("household-1", TASKS, pickup_failures=k, seed=5, alias=ALIAS)
    assert first == again
    failed = [e for e in first["events"] if e["type"] == "pickup_failed"]
    assert first["pickup_failures"] == k == len(failed)
    assert all(e["actor"] == "human" for e in failed)
    assert first["human_pickups"] == result["human_pickups"] + k  # the human tries again
    assert first["success"]  # retries keep the plan going; the open-loop robot waits for them


def test_an_interrupt_emits_its_utterance_and_changes_the_tasks() -> None:
    text = "I am working from home today"
    out = simulate("household-1", TASKS, interrupts=[(20.0, text, ["setup_office_table"])], seed=0, alias=ALIAS)
    (said,) = [e for e in out["events"] if e["type"] == "utterance"]
    assert said["time"] == 20.0 and said["text"] == text and said["tasks"] == ["setup_office_table"]
    assert out["success"] is False  # the open-loop robot keeps to the old plan; the tasks changed


def test_readable_output() -> None:
    out = simulate("household-1", TASKS, pickup_failures=1, alias=ALIAS)
    text = format_timeline(out)
    assert "pickup_failed" in text and "makespan" in text
