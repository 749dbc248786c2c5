"""The DaTAPlan robot replans after a bounded wait, and re-anticipates on evidence of a wrong anticipation."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

import dataplan_env
from dataplan_agent.anticipation import make_anticipator
from dataplan_agent.planning import plan_joint
from dataplan_agent.policies import evidence
from dataplan_agent.policies.dataplan import DaTAPlanRobot
from dataplan_env.env.runner import run_episode
from dataplan_env.household import load_household
from dataplan_env.humans import make_human
from dataplan_env.symbolic.facts import fact


def guests_episode(human: str, **make_kw: Any):  # type: ignore[no-untyped-def]
    household = load_household("household-2")
    env = dataplan_env.make("household-2-v0", scenario="h2-guests", **make_kw)
    robot = DaTAPlanRobot(make_anticipator(household, "offline"), scenario="h2-guests")
    record = run_episode(env, {"robot": robot, "human": make_human(human)}, seed=0)
    return record, robot.record


def test_h2_guests_finishes_with_a_human_doing_its_own_tasks() -> None:
    record, _ = guests_episode("independent")
    assert record.success and record.makespan is not None and record.makespan < 3600.0
    assert set(record.tasks) <= set(record.completed_tasks)


def test_h2_guests_finishes_with_a_plan_following_human_by_re_anticipating() -> None:
    # the offline model reads "guests" as mopping and a dinner: only re-anticipation finds the real tasks
    record, log = guests_episode("plan-following", max_time=7200.0)
    assert record.success and set(record.tasks) <= set(record.completed_tasks)
    reasons = [p.reason for p in log.plans]
    assert reasons[:2] == ["initial", "utterance"] and "wrong_anticipation" in reasons
    without, _ = guests_episode_non_adaptive()
    assert not without.success


def guests_episode_non_adaptive():  # type: ignore[no-untyped-def]
    household = load_household("household-2")
    env = dataplan_env.make("household-2-v0", scenario="h2-guests", max_time=7200.0)
    robot = DaTAPlanRobot(make_anticipator(household, "offline"), scenario="h2-guests", adapt=False)
    return run_episode(env, {"robot": robot, "human": make_human("plan-following")}, seed=0), robot.record


def test_an_incomplete_anticipation_is_completed_before_the_horizon() -> None:
    # h1-gym: the anticipated tasks are all done, the episode goes on: the robot asks again
    household = load_household("household-1")
    env = dataplan_env.make("household-v0", scenario="h1-gym")
    robot = DaTAPlanRobot(make_anticipator(household, "offline"), scenario="h1-gym")
    record = run_episode(env, {"robot": robot, "human": make_human("plan-following")}, seed=0)
    assert record.success and "wrong_anticipation" in [p.reason for p in robot.record.plans]


class _Recording:
    """plan_joint, remembering the state each call planned from."""

    def __init__(self) -> None:
        self.states: list[frozenset[str]] = []

    def __call__(self, *args: Any, **kwargs: Any) -> Any:
        self.states.append(frozenset(kwargs["state"]))
        return plan_joint(*args, **kwargs)


def test_a_pending_replan_waits_at_most_max_wait_s_then_plans_from_the_state_after_the_running_actions() -> None:
    env = dataplan_env.make("household-v0", tasks=["serve_drink/juice"])
    env.reset(seed=0)
    raw = env.unwrapped
    planner = _Recording()
    robot = DaTAPlanRobot(make_anticipator(load_household("household-1"), "offline"), max_wait_s=20.0,
                          planner=planner)
    robot.reset(np.random.default_rng(0), raw.view("robot"))
    assert len(robot.record.plans) == 1
    planned = robot.tracker.plan.for_actor("human")[0].action if robot.tracker else ""
    walk = next(w for w in ("move human sofa closet", "move human sofa fridge") if w != planned)
    there = walk.split()[-1]
    info0 = raw.infos["robot"]
    observation = raw.observe("robot")

    def info(cycle: int, t: float, events: list[dict[str, Any]]) -> dict[str, Any]:
        # the human is never idle when the robot looks (it keeps walking)
        return {**info0, "cycle": cycle, "time": t, "events": events,
                "current_actions": {"robot": None, "human": walk}}

    start = {"type": "start", "actor": "human", "action": walk, "time": 5.0}  # not its planned step
    assert robot.act(observation, info(1, 5.0, [start])) == 0
    assert robot.act(observation, info(2, 15.0, [])) == 0 and len(robot.record.plans) == 1  # still waiting
    robot.act(observation, info(3, 25.0, []))  # 20 s after the deviation: replan without both idle
    assert [p.reason for p in robot.record.plans] == ["initial", "unexpected_action"]
    after = planner.states[-1]
    assert fact("at", "human", there) in after and fact("at", "human", "sofa") not in after


def test_evidence_functions() -> None:
    assert evidence.surprises({"a", "b", "c"}, {"a"}, {"b"}) == ("c",)
    h = load_household("household-1")
    plan = plan_joint(h, ["serve_drink/juice"])
    literals = dict(plan.goal.per_task)["serve_drink/juice"]
    assert evidence.misses(plan, literals, completed=()) == ("serve_drink/juice",)
    assert evidence.misses(plan, literals, completed=("serve_drink/juice",)) == ()
    assert evidence.misses(plan, (), completed=()) == ()
    variants = evidence.alternatives(h, ["clean_room/livingroom/mop"], excluded=())
    # another method in the living room first, then mopping another room
    assert len(variants) == 2 and variants[0].startswith("clean_room/livingroom/") and variants[0] != \
        "clean_room/livingroom/mop" and variants[1].endswith("/mop") and variants[1] != "clean_room/livingroom/mop"
    state = evidence.state_after(h, [fact("at", "human", "sofa")], ["move human sofa fridge", None])
    assert state == {fact("at", "human", "fridge")}


def test_bad_policy_arguments() -> None:
    anticipator = make_anticipator(load_household("household-1"), "offline")
    with pytest.raises(ValueError, match="max_wait_s"):
        DaTAPlanRobot(anticipator, max_wait_s=-1)
    with pytest.raises(ValueError, match="max_reanticipations"):
        DaTAPlanRobot(anticipator, max_reanticipations=1.5)  # type: ignore[arg-type]


def test_a_goal_the_house_cannot_pose_drops_tasks_instead_of_crashing() -> None:
    def picky(household: Any, tasks: Any, **kwargs: Any) -> Any:
        if len(tuple(tasks)) > 2:
            raise ValueError("household-1 has no free plate for dish:omelette")
        return plan_joint(household, tasks, **kwargs)

    env = dataplan_env.make("household-v0", scenario="h1-evening")
    robot = DaTAPlanRobot(make_anticipator(load_household("household-1"), "offline"), scenario="h1-evening",
                          planner=picky)
    env.reset(seed=0)
    robot.reset(np.random.default_rng(0), env.unwrapped.view("robot"))
    (initial,) = robot.record.plans
    assert len(initial.tasks) == 2 and initial.tasks == robot.record.anticipated[:2]
    assert initial.status == "solved"


def _idle_human_episode(**robot_kw: Any):  # type: ignore[no-untyped-def]
    household = load_household("household-1")
    env = dataplan_env.make("household-v0", scenario="h1-morning-office", max_time=1200.0)
    robot = DaTAPlanRobot(make_anticipator(household, "offline"), scenario="h1-morning-office", alias="lama-first",
                          **robot_kw)
    return run_episode(env, {"robot": robot, "human": make_human("idle")}, seed=0), robot


def test_a_human_who_never_acts_makes_the_robot_do_alone_what_it_can() -> None:
    # the joint plan gives the human steps; the idle human never takes them, so after human_idle_s the
    # robot plans for itself: everything but the office clothes (ironing is the human's) gets done
    record, robot = _idle_human_episode()
    plans = robot.record.plans
    assert plans[1].reason == "human_idle" and plans[1].time >= 120.0
    assert "prepare_clothes/office" in plans[0].tasks and "prepare_clothes/office" not in plans[1].tasks
    assert {"serve_food/breakfast/toast", "do_laundry", "prepare_office_bag"} <= set(record.completed_tasks)
    assert "prepare_clothes/office" not in record.completed_tasks and not record.success
    # without the rule the robot waits for the human's steps of its first plan
    waiting, robot = _idle_human_episode(human_idle_s=1e9)
    assert "human_idle" not in [p.reason for p in robot.record.plans]
    assert len(waiting.completed_tasks) < len(record.completed_tasks)
