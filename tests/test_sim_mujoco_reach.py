"""The arm reaches from a robot slot kept aside: the base shifts toward the place's centre line for the reach.

household-1's fridge faces south; the human stands centred in front of it at (0.45, 6.90) and the
spaced robot slot is (1.30, 6.85), 0.85 m to the side.  The fridge's front item slots are at y = 7.38,
x = 0.19 / 0.45 / 0.71: the middle one is 1.00 m from the slot, beyond :data:`ARM_REACH` (0.70 m).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import dataplan_env
from dataplan_env.household import load_household
from dataplan_env.household.standing import spaced
from dataplan_env.sim.motion import hold
from dataplan_env.sim.mujoco.acting import ABOVE, BACK, Act, shift_weight
from dataplan_env.sim.mujoco.arm_plan import ARM_REACH, reach_shift

SLOT = (1.3, 6.85)


@pytest.fixture(scope="module")
def fridge_env():
    env = dataplan_env.make("household-v0", household=spaced(load_household("household-1"), 0.8), sim="mujoco",
                            starts={"robot": "countertop", "human": "sofa"}, tasks=["serve_drink/juice"], max_time=300.0)
    yield env
    env.close()


def test_the_shift_is_the_smallest_step_toward_the_centre_line_that_brings_the_item_in_reach(fridge_env) -> None:
    fridge_env.reset(seed=0)
    scene = fridge_env.unwrapped.episode.executor.scene
    assert scene.places["fridge"].approach["robot"][:2] == pytest.approx(SLOT)
    assert scene.places["fridge"].centred["robot"] == pytest.approx((0.45, 6.85))
    act = Act("robot", "pick robot apple fridge h2 h1", "grasp", 0.0, 3.5, "fridge", (*SLOT, math.pi / 2), hold(np.zeros(1)))
    # (0.45, 7.38) is 1.00 m away; tenths of the 0.85-m way west: 1.30 - 0.085 k <= 0.45 + sqrt(0.49 - 0.53^2)
    # = 0.907 first holds at k = 5
    assert reach_shift(act, scene, np.array([0.45, 7.38, 0.9])) == pytest.approx((-0.425, 0.0))
    # (0.71, 7.38) is 0.79 m away: 1.30 - 0.085 k <= 0.71 + 0.457 = 1.167 at k = 2
    assert reach_shift(act, scene, np.array([0.71, 7.38, 0.9])) == pytest.approx((-0.17, 0.0))
    assert reach_shift(act, scene, np.array([1.3, 7.38, 0.9])) == (0.0, 0.0)  # 0.53 m: in reach


def test_the_weight_slides_in_with_the_arm_and_back_out() -> None:
    assert shift_weight(0.0) == 0.0 and shift_weight(1.0) == 0.0
    assert shift_weight(ABOVE / 2) == pytest.approx(0.5)
    assert shift_weight(0.5) == 1.0 and shift_weight(BACK) == pytest.approx(1.0)
    assert shift_weight((1 + BACK) / 2) == pytest.approx(0.5)


def test_the_robot_picks_the_apple_from_its_slot_aside(fridge_env) -> None:
    """Acted out: before the shift this pick closed the hand 1.19 m from the apple and the episode stopped
    with an EmbodimentMismatch (``bench collision --sim mujoco``, household-1 HFAS goal 2)."""
    env = fridge_env
    env.reset(seed=0)
    raw = env.unwrapped
    ex = raw.episode.executor
    apple = ex.data.xpos[ex.scene.item_body["apple"]].copy()
    assert math.dist(SLOT, apple[:2]) > ARM_REACH  # the reach needs the shift
    todo = ["move robot countertop fridge", "open robot fridge", "pick robot apple fridge h2 h1"]
    for _ in range(40):
        idle = raw.episode.running["robot"] is None
        env.step(raw.action_index("robot", todo.pop(0)) if idle and todo else 0)
        env.step(0)  # the human waits
        if not todo and raw.episode.running["robot"] is None:
            break
    assert [e.outcome for e in raw.episode.timeline] == ["done", "done", "done"]
    assert "(holding robot apple)" in ex.placement_facts()
    assert ex.stats()["reach_shifts"] == 1
    assert ex.poses()["robot"]["base"][:2] == pytest.approx(SLOT, abs=1e-6)  # back on its slot
