"""Contract 1 in the env itself: every joint plan executes action by action and reaches its goal,
with the plan-following human and the open-loop robot, at exactly the schedule's makespan."""

from __future__ import annotations

import random

import pytest

import dataplan_env
from dataplan_agent.planning import plan_joint
from dataplan_agent.policies.open_loop import OpenLoopRobot
from dataplan_env.env.events import Utterance
from dataplan_env.env.runner import run_episode
from dataplan_env.household import load_household
from dataplan_env.humans import make_human
from dataplan_env.symbolic.facts import initial_fluents, split_fact
from dataplan_env.tasks import Goal, default_instance, family_ids, goal_for, instance_by_id, instances


def _episode(household: str, tasks: list[str], setting: str = "HFAS", **kw):
    env = dataplan_env.make(dataplan_env.env_id_for(household), tasks=tasks, setting=setting, **kw)
    robot = OpenLoopRobot(tasks)
    record = run_episode(env, {"robot": robot, "human": make_human("plan-following")}, seed=0)
    return robot.plan, record


@pytest.mark.parametrize("household", ["household-1", "household-2"])
@pytest.mark.parametrize("family", family_ids())
def test_every_family_plan_runs_in_the_env(household: str, family: str) -> None:
    task = default_instance(load_household(household), family).instance
    plan, record = _episode(household, [task])
    assert plan.solved, plan.message
    assert record.success, record.events
    assert record.makespan == pytest.approx(plan.schedule.makespan, abs=1e-6)
    assert [e.action for e in sorted(record.timeline, key=lambda e: (e.start, e.actor))] == [
        s.action.name for s in sorted(plan.steps, key=lambda s: (s.start, s.actor))]


@pytest.mark.parametrize("seed", range(6))
def test_random_multi_task_goals_run_at_the_planned_makespan(seed: int) -> None:
    rng = random.Random(seed)
    household = ("household-1", "household-2")[seed % 2]
    offered = [t.instance for t in instances(load_household(household))]
    tasks = rng.sample(offered, 3)
    setting = ("HFAS", "AFHS")[seed // 2 % 2]
    plan, record = _episode(household, tasks, setting)
    if not plan.solved:  # a few random combinations contradict each other; those are reported, not run
        assert plan.status.value in ("unsolvable", "timeout"), plan.message
        return
    assert record.success
    assert record.makespan == pytest.approx(plan.schedule.makespan, abs=1e-6)


def test_scenario_interrupt_fires_after_the_first_tasks_are_done() -> None:
    """A preference change scheduled after the robot's tasks are finished still happens."""
    env = dataplan_env.make("household-v0", tasks=["serve_drink/juice"],
                            interrupts=[(900.0, "Guests are coming over", ["decorate"])])
    record = run_episode(env, {"robot": OpenLoopRobot(["serve_drink/juice"]),
                               "human": make_human("plan-following")}, seed=0)
    said = [e for e in record.events if isinstance(e, Utterance)]
    assert [e.time for e in said] == [900.0]
    assert record.tasks == ("decorate",)  # the human's true tasks changed
    assert not record.success  # the open-loop robot never learns about the decorations


@pytest.mark.parametrize("household", ["household-1", "household-2"])
def test_every_scenario_builds_an_env(household: str) -> None:
    """Each scenario of the household files makes an env; preference changes come after their base."""
    h = load_household(household)
    for s in h.scenarios:
        env = dataplan_env.make(dataplan_env.env_id_for(household), scenario=s.id)
        env.reset(seed=0)
        interrupts = env.unwrapped.episode.config.interrupts
        if s.kind == "preference-change":
            assert len(interrupts) == 1 and interrupts[0].time_s > 0
            assert interrupts[0].utterance == s.utterance
        else:
            assert not interrupts


def test_a_dish_made_in_another_bowl_than_the_goal_allocated_completes_the_task() -> None:
    """The env judges a task by what it asks for, not by the container its goal happened to allocate:
    a robot that plans the fruit salad into another bowl (its own allocation, made from another state or
    with other tasks) has still made the fruit salad."""
    household = load_household("household-2")
    task = "prepare_food/snack/fruit_salad"
    goal = goal_for(household, [instance_by_id(household, task)], frozenset(initial_fluents(household)))
    (literals,) = [lits for _, lits in goal.per_task]
    (allocated,) = {a for lit in literals for a in split_fact(lit)[1:] if a.startswith("bowl_")}
    other = next(b.name for b in household.containers("bowl") if b.name != allocated)
    moved = tuple(lit.replace(allocated, other) for lit in literals)
    assert moved in goal.accepted_for(task) and literals == goal.accepted_for(task)[0]

    def planner(*args, **kwargs):  # type: ignore[no-untyped-def]
        return plan_joint(*args, **dict(kwargs, goal=Goal(moved, (), ((task, moved),))))

    env = dataplan_env.make("household-2-v0", tasks=[task])
    robot = OpenLoopRobot([task], alias="lama-first", planner=planner)
    record = run_episode(env, {"robot": robot, "human": make_human("plan-following")}, seed=0)
    assert robot.plan.solved and f"(in apple {other})" in robot.plan.goal.facts
    assert record.success and record.completed_tasks == (task,)
