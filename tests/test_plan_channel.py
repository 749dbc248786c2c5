"""The shared plan carries each step's env action index once it is published (followers read indices)."""

from __future__ import annotations

from dataclasses import replace

import numpy as np

import dataplan_env
from dataplan_env.humans.plan_following import PlanFollowingHuman
from dataplan_env.plan_channel import PlanStep, SharedPlan

MOVES = ("move human sofa sink", "move robot charging_point fridge", "move human sink nowhere")


def test_publishing_indexes_every_known_step_and_leaves_unknown_ones_none() -> None:
    env = dataplan_env.make("household-v0")
    env.reset(seed=0)
    raw = env.unwrapped
    plan = SharedPlan(tuple(PlanStep(n, a.split()[1], a, ()) for n, a in enumerate(MOVES)), revision=3)
    raw.publish_plan(plan)
    shared = raw.episode.shared_plan
    assert shared is not None and shared.revision == 3
    assert [s.action for s in shared.steps] == list(MOVES)
    human, robot, unknown = shared.steps
    assert human.action_index == raw.action_index("human", MOVES[0]) and human.action_index >= 1
    assert robot.action_index == raw.action_index("robot", MOVES[1])
    assert unknown.action_index is None and unknown.schema == "move"
    assert all(s.action_index is None for s in plan.steps)  # the robot's own value is untouched


def test_the_follower_starts_the_step_by_its_index_not_by_re_reading_its_name() -> None:
    env = dataplan_env.make("household-v0")
    env.reset(seed=0)
    raw = env.unwrapped
    env.step(0)  # the robot waits
    observation, _, _, _, info = env.last()
    legal = [int(k) for k in np.flatnonzero(observation["action_mask"]) if k]
    named, other = legal[0], legal[1]
    step = PlanStep(0, "human", raw.action_name("human", named), (), action_index=other)
    follower = PlanFollowingHuman(plan=SharedPlan((step,)))
    follower.reset(np.random.default_rng(0), raw.view("human"))
    assert follower.act(observation, info) == other
    unindexed = PlanFollowingHuman(plan=SharedPlan((replace(step, action_index=None),)))
    unindexed.reset(np.random.default_rng(0), raw.view("human"))
    assert unindexed.act(observation, info) == named  # without an index it looks the name up
