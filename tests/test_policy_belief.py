"""The DaTAPlan robot's task bookkeeping (issue 18): each case failed with the robot before the fix."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import pytest

import dataplan_env
from dataplan_agent.anticipation import context_from_state
from dataplan_agent.bench.h4 import GoalAnticipator
from dataplan_agent.planning import plan_joint
from dataplan_agent.policies import evidence
from dataplan_agent.policies.belief import TaskBelief
from dataplan_agent.policies.dataplan import DaTAPlanRobot, PlanWarning
from dataplan_env.household import load_household
from dataplan_env.symbolic.facts import fact

H1 = load_household("household-1")
JUICE, LAUNDRY = "serve_drink/juice", "do_laundry"


def robot_view() -> Any:
    env = dataplan_env.make("household-v0", tasks=[JUICE])
    env.reset(seed=0)
    return env.unwrapped.view("robot")


def belief_for(answer: tuple[str, ...], k: int = 4) -> tuple[TaskBelief, Any]:
    view = robot_view()
    belief = TaskBelief(GoalAnticipator(answer), k, "few-shot", max_reanticipations=12)
    belief.start(view, context_from_state(view.household, frozenset(view.fluents())))
    return belief, view


@dataclass
class Finished:
    finished: bool = True


def info(completed: tuple[str, ...], facts: frozenset[str], idle: bool = False) -> dict[str, Any]:
    return {"completed_tasks": completed, "facts": facts,
            "current_actions": {"robot": None, "human": None} if idle else {"robot": "x", "human": None}}


def test_a_completed_task_that_stops_holding_goes_back_on_the_list() -> None:
    belief, view = belief_for(("wash_dishes",))
    clean = fact("clean", "plate_2")
    belief.learn([("wash_dishes", (clean,))])
    facts = frozenset(view.fluents())
    held = facts | {clean}
    tasks, replan = belief.revise(info(("wash_dishes",), held), 10.0, ("wash_dishes",), None, None, None, None)
    assert not replan  # done and holding: nothing to do
    tasks, replan = belief.revise(info(("wash_dishes",), held - {clean}), 20.0, tasks, None, None, None, None)
    assert tasks[0] == "wash_dishes" and replan  # dirty again: the human still wants it


def test_a_re_anticipated_answer_is_kept_whole() -> None:
    # three of four anticipated tasks came true; the old robot kept max(2, k - right) = 2 of the new answer
    answer = ("serve_drink/coffee", "do_laundry", "charge_devices", "prepare_medicines")
    belief, view = belief_for(answer)
    facts = frozenset(view.fluents())
    old = ("wash_dishes", "decorate", "dust_electronics", "prepare_office_bag")
    belief.revise(info((), facts), 1.0, old, None, None, None, None)
    tasks, replan = belief.revise(info(old[:3], facts, idle=True), 2.0, old, None, Finished(), None, None)
    tasks, replan = belief.revise(info(old[:3], facts, idle=True), 3.0, tasks, None, Finished(), None, None)
    assert replan and set(answer) <= set(tasks)


def test_protected_literals_are_those_of_completed_goal_tasks_that_hold() -> None:
    belief, view = belief_for((JUICE,))
    served = (fact("poured", "juice", "glass_1"), fact("on", "glass_1", "dining_table"))
    belief.learn([(JUICE, served)])
    facts = frozenset(view.fluents()) | set(served)
    belief.revise(info((JUICE,), facts), 1.0, (LAUNDRY,), None, None, None, None)
    assert belief.protected(facts, (LAUNDRY,)) == served
    assert belief.protected(facts - {served[0]}, (LAUNDRY,)) == ()  # no longer holding: nothing to keep
    goal = belief.goal_with_protection(None, (LAUNDRY,), view.household, facts)
    assert goal is not None and set(served) <= set(goal.facts) and [t for t, _ in goal.per_task] == [LAUNDRY]


def test_variants_change_the_room_the_dish_and_the_drink() -> None:
    assert evidence.alternatives(H1, ["clean_room/bathroom/mop"], ()) == \
        ("clean_room/bathroom/vacuum", "clean_room/kitchen/mop")
    (drink,) = evidence.alternatives(H1, ["serve_drink/coffee"], ())
    assert drink.startswith("serve_drink/") and drink != "serve_drink/coffee"
    assert evidence.alternatives(H1, ["serve_drink/coffee"], ("serve_drink/juice",))[0] != "serve_drink/juice"
    dishes = evidence.alternatives(H1, ["prepare_food/breakfast/toast"], ())
    assert dishes[0].startswith("prepare_food/breakfast/") and dishes[0] != "prepare_food/breakfast/toast"


class _Counting:
    """plan_joint, counting calls; tasks in ``unsolvable`` get an impossible goal fact."""

    def __init__(self, unsolvable: tuple[str, ...] = ()) -> None:
        self.calls: list[tuple[str, ...]] = []
        self.goals: list[Any] = []
        self.unsolvable = unsolvable

    def __call__(self, household: Any, tasks: Any, **kwargs: Any) -> Any:
        tasks = tuple(tasks)
        self.calls.append(tasks)
        self.goals.append(kwargs.get("goal"))
        if set(tasks) & set(self.unsolvable):
            from dataplan_env.tasks import Goal

            kwargs["goal"] = Goal((fact("on-fire", "sofa"),), (), tuple((t, ()) for t in tasks))  # never reachable
        return plan_joint(household, tasks, **kwargs)


def test_an_unsolvable_task_is_dropped_with_a_warning_and_the_rest_planned() -> None:
    planner = _Counting(unsolvable=(LAUNDRY,))
    robot = DaTAPlanRobot(GoalAnticipator((JUICE, LAUNDRY)), k=2, planner=planner, alias="lama-first")
    view = robot_view()
    with pytest.warns(PlanWarning, match="do_laundry"):
        robot.reset(np.random.default_rng(0), view)
    assert robot.tasks == (JUICE,) and robot.plan.solved and robot.plan.length > 0
    assert view.shared_plan is not None and view.shared_plan.tasks == (JUICE,)  # published: the robot goes on
    assert [p.status for p in robot.record.plans] == ["solved"] and robot.record.plans[0].tasks == (JUICE,)


def test_an_empty_plan_is_not_made_again_from_the_same_state() -> None:
    from dataplan_env.tasks import Goal

    view = robot_view()
    true_now = min(view.fluents())
    calls: list[tuple[str, ...]] = []

    def holds_already(household: Any, tasks: Any, **kwargs: Any) -> Any:  # a goal that holds: an empty plan
        calls.append(tuple(tasks))
        kwargs["goal"] = Goal((true_now,), (), tuple((t, (true_now,)) for t in tasks))
        return plan_joint(household, tasks, **kwargs)

    robot = DaTAPlanRobot(GoalAnticipator((JUICE,)), k=1, planner=holds_already, alias="lama-first")
    robot.reset(np.random.default_rng(0), view)
    assert robot.plan.solved and robot.plan.length == 0 and len(calls) == 1
    for t in (1.0, 2.0, 3.0):
        robot._replan(t, "wrong_anticipation", None)  # the state has not changed: the old robot replanned each time
    assert len(calls) == 1 and len(robot.record.plans) == 1


def test_a_planned_task_undone_on_the_way_needs_no_new_plan() -> None:
    # H4 goal 4/12: the plan moves the laptop off the set desk to charge it, then back; the old check
    # replanned every 7 s of episode time, each new plan undoing the desk again
    belief, view = belief_for(("setup_office_table",))
    on_desk = fact("on", "laptop", "working_table")
    belief.learn([("setup_office_table", (on_desk,))])
    facts = frozenset(view.fluents()) | {on_desk}
    done = ("setup_office_table",)

    @dataclass
    class Plan:
        solved: bool = True
        goal: Any = None

    from dataplan_env.tasks import Goal

    plan = Plan(goal=Goal((on_desk,), (), (("setup_office_table", (on_desk,)), ("charge_devices", ()))))
    tasks = ("setup_office_table", "charge_devices")
    belief.revise(info(done, facts), 1.0, tasks, plan, None, None, None)
    _, replan = belief.revise(info(done, facts - {on_desk}), 2.0, tasks, plan, None, None, None)
    assert not replan  # the plan puts it back
    belief.revise(info(done, facts), 3.0, tasks, None, None, None, None)
    _, replan = belief.revise(info(done, facts - {on_desk}), 4.0, tasks, None, None, None, None)
    assert replan  # no plan for it: it has to be redone
