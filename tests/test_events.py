"""Typed events: the episode's records, ``info["events"]`` as their dicts, and back."""

from __future__ import annotations

import dataclasses

import pytest

import dataplan_env
from dataplan_agent.policies.open_loop import OpenLoopRobot
from dataplan_env.env.events import (
    ActionEnded,
    ActionStarted,
    Conflict,
    Illegal,
    PickupFailed,
    Utterance,
    event_from_dict,
    events_of,
)
from dataplan_env.env.runner import run_episode
from dataplan_env.humans import make_human

SAMPLES = (ActionStarted(0.0, "robot", "move robot charging_point fridge", 30.0),
           ActionEnded(30.0, "robot", "move robot charging_point fridge"),
           PickupFailed(12.5, "human", "pick human egg fridge h2 h1"),
           Illegal(1.0, "robot", "pick robot egg fridge h2 h1"),
           Conflict(2.0, "human", "open human fridge", "open robot fridge"),
           Utterance(10.0, "Guests are coming over"),
           Utterance(10.0, "Guests are coming over", ("decorate",)))


@pytest.mark.parametrize("event", SAMPLES, ids=lambda e: type(e).__name__)
def test_every_event_round_trips_through_its_dict(event: object) -> None:
    d = event.to_dict()  # type: ignore[attr-defined]
    assert d["type"] == event.kind and event_from_dict(d) == event  # type: ignore[attr-defined]


def test_the_dicts_are_the_documented_format() -> None:
    assert Conflict(2.0, "human", "a", "b").to_dict() == {"type": "conflict", "time": 2.0, "actor": "human",
                                                          "action": "a", "with": "b"}
    assert Utterance(10.0, "hi").to_dict() == {"type": "utterance", "time": 10.0, "text": "hi"}
    assert Utterance(10.0, "hi", ("decorate",)).to_dict()["tasks"] == ["decorate"]
    with pytest.raises(dataclasses.FrozenInstanceError):
        SAMPLES[0].time = 1.0  # type: ignore[misc]
    with pytest.raises(ValueError, match="unknown event type 'bogus'; event types: start, end"):
        event_from_dict({"type": "bogus", "time": 0.0})


def test_infos_carry_dicts_and_the_record_the_typed_history() -> None:
    env = dataplan_env.make("household-v0", tasks=["serve_drink/juice"], pickup_failures=1, human="random")
    seen: list[object] = []
    env.reset(seed=3)
    for agent in env.agent_iter(max_iter=400):
        obs, _, term, trunc, info = env.last()
        assert all(isinstance(e, dict) for e in info["events"])
        seen.extend(events_of(info))
        env.step(None if term or trunc else 0 if agent == "robot" else int(obs["action_mask"].nonzero()[0][-1]))
    assert any(isinstance(e, ActionStarted) for e in seen) and any(isinstance(e, ActionEnded) for e in seen)
    tasks = ["prepare_food/breakfast/boiled_eggs", "serve_drink/juice"]
    env = dataplan_env.make("household-v0", tasks=tasks, setting="AFHS", pickup_failures=1)
    record = run_episode(env, {"robot": OpenLoopRobot(tasks, alias="lama-first"),
                               "human": make_human("plan-following")}, seed=0)
    (failed,) = [e for e in record.events if isinstance(e, PickupFailed)]
    assert failed.actor == "human" and failed.action.startswith(("pick ", "take-out "))
    assert all(not isinstance(e, ActionStarted | ActionEnded) for e in record.events)  # the history skips them
    assert {"type": "pickup_failed", "time": failed.time, "actor": "human", "action": failed.action} \
        in record.as_dict()["events"]
