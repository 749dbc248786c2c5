"""The interference rule is written once: the env's indexed masks and conflict check, and the
planner's partial order, agree with :func:`~dataplan_env.symbolic.interference.interferes`."""

from __future__ import annotations

import numpy as np
import pytest

from dataplan_agent.planning.schedule import partial_order
from dataplan_env.env.compiled import compiled_for
from dataplan_env.household import load_household
from dataplan_env.symbolic.interference import interferes


@pytest.fixture(scope="module")
def compiled():
    return compiled_for(load_household("household-1"), "HFAS")


def test_the_index_agrees_with_the_rule_on_a_large_sample(compiled) -> None:
    actions, is_place = compiled.actions, compiled.grounding.is_place
    compiled.interference(0, "human")  # builds the index
    rng = np.random.default_rng(0)
    running = rng.choice(len(actions), size=60, replace=False)
    checked = 0
    for i in running:
        blocked = set(compiled.interference_index.interfering(int(i)).tolist())
        for j in range(len(actions)):  # every ground action of both actors against this one
            assert (j in blocked) == interferes(actions[i], actions[j], is_place), (actions[i].name, actions[j].name)
            checked += 1
    assert checked == 60 * len(actions) > 400_000


def test_masks_and_conflicts_use_the_same_rule(compiled) -> None:
    rng = np.random.default_rng(1)
    robot = [compiled.internal("robot", k) for k in rng.integers(1, compiled.count["robot"] + 1, size=40)]
    for r in robot:
        local = set(compiled.interference(r, "human").tolist())
        for k in range(compiled.count["human"]):
            h = compiled.internal("human", k + 1)
            assert (k in local) == compiled.conflict(r, h)


def test_the_schedule_orders_exactly_the_interfering_steps(compiled) -> None:
    g = compiled.grounding
    steps = [g.action(n) for n in ("open robot fridge", "pick robot egg fridge h2 h1", "move human sofa fridge",
                                   "pick human juice fridge h2 h1", "close human fridge")]
    preds = partial_order(steps, g.is_place)
    for j, b in enumerate(steps):
        for i in range(j):
            expected = steps[i].actor == b.actor or interferes(steps[i], b, g.is_place)
            assert (i in preds[j]) == expected
    assert 0 in preds[4]  # closing the fridge waits for the robot's opening of it
    assert 1 not in preds[3]  # two different items from an open fridge: no order between the actors


def test_contents_move_with_their_container_and_hand_counts_lock_nothing(compiled) -> None:
    g, is_place = compiled.grounding, compiled.grounding.is_place
    carry = g.action("pick robot tray countertop h2 h0")
    # taking a plate off the tray, or putting one on it, while the other actor lifts the tray: never
    for name in ("take-out human plate_1 tray countertop h2 h1", "put-in human bowl_1 tray countertop h1 h0"):
        assert interferes(carry, g.action(name), is_place), name
    # both actors picking different things with the same hand counts run at once
    assert not interferes(g.action("pick robot juice fridge h2 h1"), g.action("pick human milk fridge h2 h1"),
                          is_place)
