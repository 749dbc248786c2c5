"""The collaborative human: follows the published plan, and does the tasks the plan leaves out itself."""

from __future__ import annotations

from dataclasses import replace
from typing import Any

import numpy as np
import pytest

import dataplan_env
from dataplan_agent.planning import plan_joint
from dataplan_env.env.runner import run_episode
from dataplan_env.humans import HUMAN_MODELS, make_human
from dataplan_env.humans.collaborative import CollaborativeHuman
from dataplan_env.humans.plan_following import PlanFollowingHuman

TASKS = ("prepare_food/breakfast/boiled_eggs", "serve_drink/juice")


class PublishingRobot:
    """Plans ``planned`` jointly at reset, publishes the plan saying it covers ``claims``, follows its part."""

    def __init__(self, planned: tuple[str, ...], claims: tuple[str, ...] | None = None):
        self.planned, self.claims = planned, claims
        self.shared: Any = None

    def reset(self, rng: np.random.Generator, env_view: Any) -> None:
        plan = plan_joint(env_view.household, self.planned, setting=env_view.setting, state=env_view.fluents(),
                          alias="lama-first")
        assert plan.solved
        self.shared = plan.shared_plan()
        if self.claims is not None:
            self.shared = replace(self.shared, tasks=self.claims)
        env_view.publish_plan(self.shared)
        self.follower = PlanFollowingHuman(plan=self.shared, retry_failed_pickups=False)
        self.follower.reset(rng, env_view)

    def act(self, observation: dict[str, np.ndarray], info: dict[str, Any]) -> int:
        return int(self.follower.act(observation, info))


def human_started(record: Any) -> list[str]:
    return [e.action for e in sorted(record.timeline, key=lambda e: e.start) if e.actor == "human"]


def episode(robot: Any, human: Any, tasks: tuple[str, ...] = TASKS) -> Any:
    env = dataplan_env.make("household-v0", tasks=tasks, max_time=3600.0)
    policies = {"human": human} if robot is None else {"robot": robot, "human": human}  # no robot: it waits
    return run_episode(env, policies, seed=0)


def test_registered_by_name() -> None:
    assert "collaborative" in HUMAN_MODELS
    assert isinstance(make_human("collaborative"), CollaborativeHuman)


def test_a_plan_covering_every_task_is_followed_exactly_like_the_plan_following_human() -> None:
    robot = PublishingRobot(TASKS)
    human = CollaborativeHuman()
    record = episode(robot, human)
    assert record.success
    assert robot.shared.tasks == TASKS  # the planner's shared plan says what it covers
    assert human.own_actions == 0 and human.plans_made == 0
    planned = [s.action for s in robot.shared.for_actor("human")]
    assert planned and human_started(record) == planned
    baseline = episode(PublishingRobot(TASKS), PlanFollowingHuman())
    assert human_started(baseline) == planned and baseline.makespan == record.makespan


def test_uncovered_tasks_are_done_by_the_human_after_its_part_of_the_plan() -> None:
    # the robot plans (and says it covers) eggs and juice; the human also wants its office clothes (other
    # objects: an open-loop robot would wait forever for a step the human's own work made impossible)
    tasks = (*TASKS, "prepare_clothes/office")
    robot = PublishingRobot(TASKS)
    human = CollaborativeHuman()
    record = episode(robot, human, tasks)
    assert robot.shared.tasks == TASKS
    assert record.success and set(tasks) <= set(record.completed_tasks)
    started = human_started(record)
    planned = [s.action for s in robot.shared.for_actor("human")]
    assert planned and started[:len(planned)] == planned  # its part of the plan first, in order
    assert human.own_actions == len(started) - len(planned) > 0 and human.plans_made >= 1
    # the plan-following human leaves the clothes undone: nobody planned them
    follower = episode(PublishingRobot(TASKS), PlanFollowingHuman(), tasks)
    assert not follower.success and tasks[2] not in follower.completed_tasks


def test_a_plan_for_none_of_its_open_tasks_is_not_followed() -> None:
    # the joint plan for both tasks, published saying it covers nothing (or only tasks the human does not want)
    for claims in ((), ("do_laundry",)):
        robot = PublishingRobot(TASKS, claims=claims)
        human = CollaborativeHuman()
        record = episode(robot, human)
        started = human_started(record)
        assert started and human.own_actions == len(started)  # every action its own
        assert human.plans_made >= 1
        assert set(TASKS) <= set(record.completed_tasks)


def test_with_no_plan_published_the_human_does_its_tasks_alone() -> None:
    human = CollaborativeHuman()
    record = episode(None, human)
    assert record.success and set(TASKS) <= set(record.completed_tasks)
    assert human.own_actions == len(human_started(record)) > 0
    idle = episode(None, PlanFollowingHuman())
    assert not idle.success and human_started(idle) == []


def test_only_the_human_sees_which_true_tasks_hold() -> None:
    env = dataplan_env.make("household-v0", tasks=TASKS)
    env.reset(seed=0)
    assert env.unwrapped.view("human").tasks_holding() == ()
    with pytest.raises(PermissionError, match="completed_tasks"):
        env.unwrapped.view("robot").tasks_holding()
