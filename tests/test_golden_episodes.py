"""Bundled households behave exactly as before a restructuring: episodes compared with golden files.

``tests/golden/episodes.json`` holds, for a fixed set of cases, the joint plan and the whole
``simulate`` result (timeline, events, makespan) of the open-loop robot and the DaTAPlan robot's episode
record.  A change that alters any of them on purpose regenerates the file::

    .venv/bin/python tests/test_golden_episodes.py --regenerate
"""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Any

import pytest

GOLDEN = Path(__file__).parent / "golden" / "episodes.json"

SIMULATE_CASES: list[dict[str, Any]] = [
    {"household": "household-1", "tasks": ["prepare_food/breakfast/boiled_eggs", "serve_drink/juice"]},
    {"household": "household-1", "tasks": ["prepare_food/breakfast/boiled_eggs", "serve_drink/juice"],
     "setting": "AFHS", "pickup_failures": 1},
    {"household": "household-2", "tasks": ["wash_dishes", "prepare_clothes/office"], "setting": "AFHS"},
    {"household": "household-1", "tasks": ["serve_drink/juice"],
     "interrupts": [[120.0, "Guests are coming over", ["serve_drink/coke"]]]},
    {"household": "household-2", "tasks": ["clean_room/livingroom/vacuum"], "human": "idle"},
]
DEMO_CASES: list[dict[str, Any]] = [
    {"household": "household-1", "scenario": "h1-guests", "pickup_failures": 1},
    {"household": "household-2", "scenario": "h2-morning-phone", "setting": "AFHS"},
]


def _simulate(case: dict[str, Any]) -> dict[str, Any]:
    from dataplan_agent.simulate import simulate

    kwargs = dict(case)
    kwargs["interrupts"] = [tuple(i) for i in kwargs.get("interrupts", [])]
    return simulate(**kwargs, alias="lama-first")  # reproducible bit for bit (see _demo)


def _demo(case: dict[str, Any]) -> dict[str, Any]:
    import dataplan_env
    from dataplan_agent.anticipation import make_anticipator
    from dataplan_agent.policies.dataplan import DaTAPlanRobot
    from dataplan_env.env.runner import run_episode
    from dataplan_env.household import load_household
    from dataplan_env.humans import make_human

    env = dataplan_env.make("household-v0", **case)
    # lama-first: one greedy search, so the recorded episodes are bit-for-bit reproducible (the default
    # anytime search is stopped by a clock and may return another plan on a slower machine)
    robot = DaTAPlanRobot(make_anticipator(load_household(case["household"]), "offline"),
                          scenario=case["scenario"], alias="lama-first")
    record = run_episode(env, {"robot": robot, "human": make_human("plan-following")}, seed=0).as_dict()
    record["plans"] = [[p.reason, list(p.tasks)] for p in robot.record.plans]
    return record


def _compute() -> dict[str, Any]:
    return {"simulate": [_simulate(c) for c in SIMULATE_CASES], "demo": [_demo(c) for c in DEMO_CASES]}


def _normal(value: Any) -> Any:
    return json.loads(json.dumps(value))


@pytest.fixture(scope="module")
def golden() -> dict[str, Any]:
    return json.loads(GOLDEN.read_text())


@pytest.mark.parametrize("n", range(len(SIMULATE_CASES)))
def test_simulate_unchanged(golden: dict[str, Any], n: int) -> None:
    assert _normal(_simulate(SIMULATE_CASES[n])) == golden["simulate"][n]


@pytest.mark.parametrize("n", range(len(DEMO_CASES)))
def test_demo_episode_unchanged(golden: dict[str, Any], n: int) -> None:
    assert _normal(_demo(DEMO_CASES[n])) == golden["demo"][n]


if __name__ == "__main__":
    if "--regenerate" not in sys.argv:
        raise SystemExit("usage: python tests/test_golden_episodes.py --regenerate")
    GOLDEN.write_text(json.dumps(_normal(_compute()), indent=1) + "\n")
    print(f"wrote {GOLDEN}")
