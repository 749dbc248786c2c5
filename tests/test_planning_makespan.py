"""The makespan objective: never longer than any task assignment, its plans run in the env at their
makespan, interleaving and handoffs on hand-checked cases."""

from __future__ import annotations

import pytest

import dataplan_env
from dataplan_agent.bench.h3 import goals_h3
from dataplan_agent.planning import default_planner, durations_table, grounding, plan_joint
from dataplan_agent.planning.assignments import assignments, handoff_firsts, label, merge_by_time
from dataplan_agent.planning.schedule import schedule
from dataplan_agent.planning.subplans import SUB_BUDGET_S, SubPlanner
from dataplan_agent.policies.open_loop import OpenLoopRobot
from dataplan_env.constants import ACTORS
from dataplan_env.env.runner import run_episode
from dataplan_env.household import load_household
from dataplan_env.humans import make_human
from dataplan_env.symbolic.facts import initial_fluents
from dataplan_env.symbolic.grounding import GroundAction
from dataplan_env.symbolic.replay import replay
from dataplan_env.tasks import Goal

# one H3 cell (household-1, AFHS, robot in the kitchen, human in the living room); seed 7 is not H3's 0
CELL = ("household-1", "AFHS", "kitchen", "livingroom")
GOALS = goals_h3(load_household(CELL[0]), 3, 7, 2)


def _starts(household, robot_room: str, human_room: str) -> dict[str, str]:
    return {"robot": household.places_in(robot_room)[0].name, "human": household.places_in(human_room)[0].name}


@pytest.mark.parametrize("goal", GOALS, ids=lambda g: "+".join(g))
def test_makespan_plans_of_an_h3_cell_run_in_the_env_at_their_makespan(goal: tuple[str, ...]) -> None:
    name, setting, robot_room, human_room = CELL
    starts = _starts(load_household(name), robot_room, human_room)
    env = dataplan_env.make(dataplan_env.env_id_for(name), tasks=list(goal), setting=setting, starts=starts)
    robot = OpenLoopRobot(goal, objective="makespan")
    record = run_episode(env, {"robot": robot, "human": make_human("plan-following")}, seed=0)
    plan = robot.plan
    assert plan.solved, plan.message
    assert plan.validation is not None and plan.validation.valid
    assert record.success, record.events
    assert record.makespan == pytest.approx(plan.schedule.makespan, abs=1e-6)
    assert plan.makespan == min(m for _what, _cost, m in plan.candidates)  # the shortest candidate won


@pytest.mark.parametrize("tasks", [("prepare_food/breakfast/boiled_eggs", "serve_drink/coffee"),
                                   ("wash_dishes", "clean_room/storeroom/wipe")])
def test_makespan_is_never_longer_than_any_assignment(tasks: tuple[str, str]) -> None:
    """Each of the 4 assignments rebuilt here from the actors' own plans (the same cost-aware sub-search)
    by concatenating them, replaying and scheduling: the makespan plan is no longer than any."""
    h = load_household("household-1")
    plan = plan_joint(h, tasks, objective="makespan")
    assert plan.solved, plan.message
    g, table = grounding(h, ACTORS), durations_table(h, ACTORS, "HFAS")
    fluents = initial_fluents(h) | frozenset(plan.goal.incidents)
    sub = SubPlanner(h, "HFAS", default_planner(), 10.0, SUB_BUDGET_S)
    per_task = dict(plan.goal.per_task)
    shares = assignments(tasks)
    assert len(shares) == 4 and {len(s["robot"]) for s in shares} == {0, 1, 2}  # one actor doing all included
    labels = [what for what, _c, _m in plan.candidates]
    spans = []
    for share in shares:
        own = {a: sub.plan_many([r := sub.request((a,), fluents, [f for t in share[a] for f in per_task[t]])])[r]
               if share[a] else () for a in ACTORS}
        if any(p is None for p in own.values()):
            continue
        assert any(w.startswith(f"assignment {label(share)}") for w in labels)
        for first, second in (ACTORS, ACTORS[::-1]):
            steps = [g.action(n) for n in own[first] + own[second]]  # type: ignore[operator]
            if replay(g, g.state_of(fluents), steps, [g.index[f] for f in plan.goal.facts]).valid:
                spans.append(schedule(steps, table.seconds_of(steps), g.is_place).makespan)
    assert spans
    assert plan.makespan <= round(min(spans), 1) + 1e-9


def _action(name: str, actor: str, add: tuple[int, ...]) -> GroundAction:
    return GroundAction(f"{name} {actor}", name, (actor,), (), (), add, (), ("cost", (actor,)))


def test_merge_by_time_lets_the_actor_that_gets_there_first_go_first() -> None:
    """Robot: a 10 s step, then a 1 s step on a shared fact x; human: a 1 s step on x, then 5 s.
    Robot's plan first: the human waits for the robot's x-step: 0-10, 10-11, then 11-12, 12-17 (17 s).
    Interleaved by start time: the human's x-step goes at 0, the robot's at 10: makespan 11 s."""
    r_long, r_x = _action("long", "robot", (1,)), _action("use-x", "robot", (0,))
    h_x, h_after = _action("use-x", "human", (0,)), _action("after", "human", (2,))
    seconds = {r_long: 10.0, r_x: 1.0, h_x: 1.0, h_after: 5.0}
    sequential = (r_long, r_x, h_x, h_after)

    def span(steps) -> float:
        return schedule(steps, [seconds[s] for s in steps], lambda _n: False).makespan

    assert span(sequential) == 17.0
    merged = merge_by_time(sequential, frozenset(), [seconds[s] for s in sequential], lambda _n: False)
    assert merged == (r_long, h_x, h_after, r_x)
    assert span(merged) == 11.0


def test_handoff_firsts_move_one_literal_around_the_assignment() -> None:
    goal = Goal(("a", "b", "c"), (), (("t1", ("a",)), ("t2", ("b", "c"))))
    firsts = handoff_firsts(goal, {"robot": ("t1",), "human": ("t2",)})
    # robot: {a} as assigned, {a,b} and {a,c} (one of the human's more); {} is not a handoff
    # human: {b,c} as assigned, {c} and {b} (one fewer), {a,b,c} is everything (not a handoff)
    assert firsts == [("robot", ("a",)), ("robot", ("a", "b")), ("robot", ("a", "c")),
                      ("human", ("b", "c")), ("human", ("c",)), ("human", ("b",))]


def test_four_tasks_keep_the_balanced_assignments_and_one_actor_doing_all() -> None:
    """Robot: a, b, c take 1 s each, d 100 s; the human 3 s each.  The busiest actor's load: robot a, b, c
    and human d 3 s; robot two of a, b, c and human the third and d 6 s; the rest 9 s or more."""
    seconds = {("robot", "d"): 100.0, **{("robot", t): 1.0 for t in "abc"}, **{("human", t): 3.0 for t in "abcd"}}
    shares = assignments(list("abcd"), lambda actor, task: seconds[actor, task])
    assert len(shares) == 2 + 4
    assert {(s["robot"], s["human"]) for s in shares} == {
        (("a", "b", "c", "d"), ()), ((), ("a", "b", "c", "d")), (("a", "b", "c"), ("d",)),
        (("a", "b"), ("c", "d")), (("a", "c"), ("b", "d")), (("b", "c"), ("a", "d"))}
    assert len(assignments(list("abc"))) == 8  # up to 3 tasks: every assignment
