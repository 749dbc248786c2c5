"""Bodies, not only centres: three avoided encounters acted out in MuJoCo never interpenetrate.

Each encounter is a pair of scripted moves in household-1 with its robot standing slots (what
``make(..., avoidance=True)`` uses); watched (``avoidance="watch"``) the centres come closer than the
clearance, avoided they do not, and the geom distances between the Fetch and the CMU humanoid
(:mod:`dataplan_env.sim.mujoco.separation`) stay positive.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import dataplan_env
from dataplan_env.household import load_household
from dataplan_env.household.standing import spaced
from dataplan_env.sim.mujoco.separation import GeomSeparation

CLEARANCE = 0.8
ENCOUNTERS = {  # name: (robot's move, human's move, starts)
    "both walk to the sofa": ("move robot charging_point sofa", "move human cleaning_cabinet sofa",
                              {"robot": "charging_point", "human": "cleaning_cabinet"}),
    "crossing the livingroom": ("move robot charging_point fridge", "move human sofa countertop",
                                {"robot": "charging_point", "human": "sofa"}),
    "both to the countertop": ("move robot sofa countertop", "move human charging_point countertop",
                               {"robot": "sofa", "human": "charging_point"}),
}


@pytest.fixture(scope="module")
def household():
    return spaced(load_household("household-1"), CLEARANCE)


def encounter(household, name: str, avoidance: bool | str, sim: str = "mujoco") -> dict[str, float]:
    robot_move, human_move, starts = ENCOUNTERS[name]
    env = dataplan_env.make("household-v0", household=household, sim=sim, avoidance=avoidance, clearance=CLEARANCE,
                            starts=starts, tasks=["serve_drink/juice"], max_time=200.0)
    env.reset(seed=0)
    raw = env.unwrapped
    todo = {"robot": [robot_move], "human": [human_move]}
    for _ in range(30):
        for agent in ("robot", "human"):
            idle = raw.episode.running[agent] is None
            env.step(raw.action_index(agent, todo[agent].pop()) if idle and todo[agent] else 0)
        if not any(todo.values()) and all(raw.episode.running[a] is None for a in todo):
            break
    assert not any(todo.values()) and [e.outcome for e in raw.episode.timeline] == ["done", "done"]
    stats = dict(raw.episode.executor.stats())
    env.close()
    return stats


@pytest.mark.parametrize("name", list(ENCOUNTERS))
def test_an_avoided_encounter_keeps_centres_apart_and_bodies_from_touching(household, name) -> None:
    watched = encounter(household, name, "watch")
    avoided = encounter(household, name, True)
    assert watched["min_separation"] < CLEARANCE  # a potential collision
    assert avoided["min_separation"] >= CLEARANCE
    assert avoided["geom_samples"] > 0 and avoided["min_geom_separation"] > 0  # no interpenetration
    assert watched["min_geom_separation"] < avoided["min_geom_separation"]
    symbolic = encounter(household, name, True, sim="symbolic")  # both sims drive the same plan
    assert symbolic["min_separation"] == pytest.approx(avoided["min_separation"], abs=1e-3)
    assert symbolic["robot_yield_s"] == pytest.approx(avoided["robot_yield_s"], abs=1e-6)


def test_geom_distance_is_negative_when_the_bodies_overlap(household) -> None:
    """The measure itself: the robot's base put onto the human's gives a negative distance, 3 m apart a
    distance of more than 1.5 m (the arms and the base's footprint take the rest)."""
    env = dataplan_env.make("household-v0", household=household, sim="mujoco")
    env.reset(seed=0)
    ex = env.unwrapped.episode.executor
    m, d = ex.model, ex.data
    sep = GeomSeparation(m, m.body("robot/robot0:base_link").rootid[0], m.body("human/walker").rootid[0])
    hx, hy = (float(v) for v in d.qpos[ex.scene.actor_qadr["human"][:2]])
    for offset, check in ((0.2, lambda v: v < 0), (3.0, lambda v: v > 1.5)):
        d.qpos[ex.scene.actor_qadr["robot"][:2]] = (hx + offset, hy)
        import mujoco

        mujoco.mj_kinematics(m, d)
        value = sep.measure(d)
        assert check(value), (offset, value)
        assert math.isfinite(value) and np.isfinite(d.geom_xpos).all()
    env.close()
