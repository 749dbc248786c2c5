"""The MuJoCo embodiment of shared work: two things in the hands at once, a tray carried with its
contents, and the washer's load-run-unload cycle, acted out with every physical check passing."""

from __future__ import annotations

import numpy as np
import pytest

import dataplan_env
from dataplan_env.sim.mujoco.world import InHand, Inside, OnSlot

pytest.importorskip("mujoco")

TRAY_PLAN = ["move robot charging_point dish_rack", "pick robot plate_1 dish_rack h2 h1",
             "pick robot bowl_1 dish_rack h1 h0", "move robot dish_rack countertop",
             "put-in robot plate_1 tray countertop h1 h0", "put-in robot bowl_1 tray countertop h2 h1",
             "pick robot tray countertop h2 h0", "move robot countertop dining_table",
             "place robot tray dining_table h2 h0"]
WASH_PLAN = ["move robot charging_point laundry_bag", "pick robot gym_clothes laundry_bag h2 h1",
             "pick robot towel laundry_bag h1 h0", "move robot laundry_bag washing_machine",
             "load-washer robot gym_clothes washing_machine h1 h0", "load-washer robot towel washing_machine h2 h1",
             "run-washer robot washing_machine", "unload-washer robot gym_clothes washing_machine h2 h1",
             "unload-washer robot towel washing_machine h1 h0"]


def _act(plan: list[str], check=None):
    """Run the robot through ``plan`` in the MuJoCo env (the human waits); ``check(step, executor)``
    after each step.  Every action's physical check runs inside the env (a failure raises)."""
    env = dataplan_env.make("household-v0", sim="mujoco", tasks=["serve_drink/coke"])
    env.reset(seed=0)
    raw = env.unwrapped
    ex = raw.episode.executor
    for step in plan:
        env.step(raw.action_index("robot", step))
        env.step(raw.action_index("human", "wait"))
        assert raw.episode.timeline[-1].action == step and raw.episode.timeline[-1].outcome == "done"
        if check is not None:
            check(step, ex)
    facts = set(raw.episode.fluents())
    assert {f for f in facts if f.startswith(("(on ", "(in ", "(holding "))} == set(ex.placement_facts())
    stats = ex.stats()
    env.close()
    return facts, stats


def test_two_items_in_the_hands_and_a_tray_carried_with_its_contents() -> None:
    offsets: dict[str, np.ndarray] = {}

    def check(step: str, ex) -> None:
        where = ex.placements.where
        body = {i: ex.data.xpos[ex.scene.item_body[i]].copy() for i in ("plate_1", "bowl_1", "tray")}
        if step == "pick robot bowl_1 dish_rack h1 h0":  # both held at once, both at the hand
            assert isinstance(where["plate_1"], InHand) and isinstance(where["bowl_1"], InHand)
            assert sorted(ex.placements.held_by("robot")) == ["bowl_1", "plate_1"]
        if step == "pick robot tray countertop h2 h0":  # the tray in hand, the dishes inside it
            assert isinstance(where["tray"], InHand)
            assert isinstance(where["plate_1"], Inside) and where["plate_1"].container == "tray"
            offsets.update({i: body[i] - body["tray"] for i in ("plate_1", "bowl_1")})
        if step == "move robot countertop dining_table":  # the contents rode along, rigidly
            for i in ("plate_1", "bowl_1"):
                assert np.linalg.norm(body[i] - body["tray"] - offsets[i]) < 1e-6, i
            assert np.linalg.norm(body["tray"][:2] - np.array([6.2, 6.5])) < 1.5  # at the table
        if step.startswith("place robot tray"):
            assert isinstance(where["tray"], OnSlot) and where["tray"].place == "dining_table"
            for i in ("plate_1", "bowl_1"):  # still on the tray, which lies on the table
                assert np.linalg.norm(body[i][:2] - body["tray"][:2]) < 0.16, i

    facts, stats = _act(TRAY_PLAN, check)
    assert {"(in plate_1 tray)", "(in bowl_1 tray)", "(on tray dining_table)", "(hands-free robot h2)"} <= facts
    assert stats["pose_check_failures"] == 0 and stats["pose_checks"] == len(TRAY_PLAN)


def test_the_wash_cycle_is_acted_out() -> None:
    def check(step: str, ex) -> None:
        if step.startswith("load-washer robot towel"):
            assert all(isinstance(ex.placements.where[c], OnSlot) and ex.placements.where[c].place == "washing_machine"
                       for c in ("gym_clothes", "towel"))
        if step.startswith("unload-washer robot towel"):
            assert sorted(ex.placements.held_by("robot")) == ["gym_clothes", "towel"]

    facts, stats = _act(WASH_PLAN, check)
    assert {"(clean gym_clothes)", "(wet towel)", "(cycle-done washing_machine)"} <= facts
    assert stats["pose_check_failures"] == 0


@pytest.mark.parametrize("env_id", ["household-v0", "household-2-v0"])
def test_items_at_rest_stay_put_when_physics_starts(env_id: str) -> None:
    # hybrid mode integrates only while something lying is awake; items laid out where they cannot rest
    # (a wide tray dropped on a banana, an item inside a wall) kept it awake for the whole episode
    env = dataplan_env.make(env_id, sim="mujoco", mode="hybrid", tasks=["serve_drink/water"])
    env.reset(seed=0)
    ex = env.unwrapped.episode.executor
    lying = [i for i, p in ex.placements.where.items() if isinstance(p, OnSlot)]
    before = {i: ex.data.xpos[ex.model.body(i).id].copy() for i in lying}
    ex._go_to(ex.t + 3.0)
    assert not [i for i in lying if ex.data.tree_awake[ex._item_tree[i]]]  # everything fell asleep
    moved = {i: float(np.linalg.norm(ex.data.xpos[ex.model.body(i).id] - before[i])) for i in lying}
    # the 0.32-m laundry basket shares the 0.5-m laundry bag with two garments and is pushed aside
    # (README, "The embodiment"); everything else settles within 2.5 cm of where it was laid out
    assert moved["laundry_basket"] < 0.15
    assert max(d for i, d in moved.items() if i != "laundry_basket") < 0.025, moved
    env.close()
