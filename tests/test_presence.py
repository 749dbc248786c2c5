"""Presence edges (dataplan_env/symbolic/presence.py): with the robot keeping its distance the joint plan
keeps a waiting human off the places where the robot works, and the env executes that order."""

from __future__ import annotations

import pytest

import dataplan_env
from dataplan_agent.planning.schedule import partial_order, schedule
from dataplan_env.env.runner import run_episode
from dataplan_env.household import load_household
from dataplan_env.household.standing import spaced
from dataplan_env.humans.plan_following import PlanFollowingHuman
from dataplan_env.plan_channel import PlanStep, SharedPlan
from dataplan_env.symbolic.durations import durations_for
from dataplan_env.symbolic.facts import initial_fluents
from dataplan_env.symbolic.ground import grounding_of
from dataplan_env.symbolic.interference import linked_places
from dataplan_env.symbolic.presence import keep_apart, passed_places, presence_edges, stays
from dataplan_env.symbolic.replay import replay

# household-1: the robot fetches an egg from the fridge and takes it to the countertop while the human
# walks from the sofa to the stove and stays there; the robot's fridge slot is within the clearance of the
# human's point at the stove (checked below), so the two may not be there at once.
EGG = ["move robot charging_point fridge", "open robot fridge", "pick robot egg fridge h2 h1",
       "move robot fridge countertop", "place robot egg countertop h2 h1", "move human sofa stove"]


@pytest.fixture(scope="module")
def kitchen():
    household = spaced(load_household("household-1"), 0.8)
    g = grounding_of(household)
    steps = [g.action(n) for n in EGG]
    seconds = durations_for(household, g, "HFAS").seconds_of(steps)
    return household, g, steps, seconds


def test_the_stove_is_linked_to_the_fridge_slot_and_stays_are_read_off_the_plan(kitchen) -> None:
    household, _, steps, _ = kitchen
    assert "fridge" in linked_places(household, 0.8)["stove"]
    robot = stays(steps, "robot")
    assert [(s.place, s.arrive, s.leave, s.work) for s in robot] == [
        ("charging_point", None, 0, ()), ("fridge", 0, 3, (1, 2)), ("countertop", 3, None, (4,))]
    assert [(s.place, s.arrive, s.leave) for s in stays(steps, "human")] == [("sofa", None, 5), ("stove", 5, None)]


def test_the_humans_walk_to_the_stove_waits_for_the_robot_to_leave_the_fridge(kitchen) -> None:
    household, g, steps, seconds = kitchen
    assert seconds == [16.5, 3.0, 5.6, 7.0, 4.8, 7.2]  # the HFAS cost model's durations [s]
    plain = schedule(steps, seconds, g.is_place)
    assert plain.steps[5].start == 0.0 and plain.steps[5].predecessors == ()  # sets off at once without spacing
    assert schedule(steps, seconds, g.is_place, load_household("household-1")).steps == plain.steps  # no spacing
    # the robot's walk off the fridge (step 3) ends before the human's walk to the stove (5) starts
    assert presence_edges(household, steps, seconds, [s.predecessors for s in plain.steps]) == [(3, 5)]
    kept = schedule(steps, seconds, g.is_place, household)
    walk = kept.steps[5]
    assert walk.action.name == "move human sofa stove" and walk.predecessors == (3,)
    assert walk.start == pytest.approx(16.5 + 3.0 + 5.6 + 7.0)  # when the robot has walked off: 32.1 s
    assert kept.makespan == pytest.approx(32.1 + 7.2)
    assert replay(g, g.state_of(initial_fluents(household)), [s.action for s in kept.steps]).valid


def test_the_env_executes_the_kept_order_at_its_scheduled_times(kitchen) -> None:
    household, g, steps, seconds = kitchen
    kept = schedule(steps, seconds, g.is_place, household)
    plan = SharedPlan(tuple(PlanStep(s.index, s.actor, s.action.name, s.predecessors, s.start, s.duration)
                            for s in kept.steps))
    # spacing on (the household's robot slots and the places as resources), the robot not yielding
    env = dataplan_env.make("household-v0", household=household, tasks=["serve_drink/juice"], max_time=60.0)
    try:
        record = run_episode(env, {"robot": PlanFollowingHuman(plan=plan), "human": PlanFollowingHuman(plan=plan)},
                             seed=0)
    finally:
        env.close()
    done = {e.action: (e.start, e.end) for e in record.timeline}
    for s in kept.steps:
        assert done[s.action.name] == pytest.approx((s.start, s.end)), s.action.name


def test_keep_apart_reorders_only_commuting_steps() -> None:
    """An edge to an earlier step of the plan reorders the sequence; it still replays to the same state."""
    household = spaced(load_household("household-1"), 0.8)
    g = grounding_of(household)
    # the human first (it walks to the stove at once in the plan's own order), then the robot at the fridge
    names = [EGG[5]] + EGG[:5]
    steps = [g.action(n) for n in names]
    seconds = durations_for(household, g, "HFAS").seconds_of(steps)
    preds = [s.predecessors for s in schedule(steps, seconds, g.is_place).steps]
    ordered, _, after = keep_apart(household, steps, seconds, preds)
    assert [a.name for a in ordered] == EGG[:4] + [EGG[5], EGG[4]]  # the walk after the robot's walk off
    assert 3 in after[4]
    init = g.state_of(initial_fluents(household))
    assert replay(g, init, ordered).final_state == replay(g, init, steps).final_state


def test_a_robot_walk_past_where_the_human_will_stand_comes_first_only_when_that_is_free() -> None:
    """household-1: the robot's path from the charging point to the closet passes the human's point at the
    ironing board.  With work left for the robot at the closet, the human's walk there waiting for the
    robot's walk costs nothing (the robot is still busy when the human arrives); without it, it would
    cost the human's whole walk, so the walks stay as they are (the avoidance copes)."""
    household = spaced(load_household("household-1"), 0.8)
    g = grounding_of(household)
    assert "ironing_board" in passed_places(household, 0.8)[("charging_point", "closet")]
    names = ["move robot charging_point closet", "open robot closet", "pick robot plate_1 closet h2 h1",
             "move human sofa ironing_board"]
    steps = [g.action(n) for n in names]
    seconds = durations_for(household, g, "HFAS").seconds_of(steps)
    assert seconds == [12.3, 3.0, 5.6, 3.8]
    preds = [s.predecessors for s in schedule(steps, seconds, g.is_place).steps]
    assert presence_edges(household, steps, seconds, preds) == [(0, 3)]
    kept = schedule(steps, seconds, g.is_place, household)
    assert kept.steps[3].start == pytest.approx(12.3) and kept.makespan == pytest.approx(12.3 + 3.0 + 5.6)
    alone = [steps[0], steps[3]]  # the robot's walk only: waiting would make 16.1 s of 12.3 s
    assert presence_edges(household, alone, [12.3, 3.8], [(), ()]) == []


@pytest.mark.parametrize("tasks", [("prepare_food/breakfast/boiled_eggs", "serve_drink/milk")])
def test_a_joint_plan_with_spacing_on_runs_in_the_env_at_its_makespan(tasks: tuple[str, ...]) -> None:
    """The planner's schedule (presence edges included), the published predecessors and what the env
    executes stay equal with spacing on (the robot not yielding: the symbolic sim's nominal ends)."""
    from dataplan_agent.policies.open_loop import OpenLoopRobot
    from dataplan_env.humans import make_human

    household = spaced(load_household("household-1"), 0.8)
    env = dataplan_env.make("household-v0", household=household, tasks=list(tasks))
    robot = OpenLoopRobot(list(tasks))
    try:
        record = run_episode(env, {"robot": robot, "human": make_human("plan-following")}, seed=0)
    finally:
        env.close()
    plan = robot.plan
    assert plan.solved and record.success
    assert record.makespan == pytest.approx(plan.schedule.makespan, abs=1e-6)
    started = sorted((round(e.start, 6), e.actor, e.action) for e in record.timeline)
    assert started == sorted((round(s.start, 6), s.actor, s.action.name) for s in plan.steps)
    g = grounding_of(household)
    steps, seconds = [s.action for s in plan.steps], [s.duration for s in plan.steps]
    assert replay(g, g.state_of(initial_fluents(household)), steps).valid
    # the interference order alone would leave stays together; the published order keeps them all apart
    assert presence_edges(household, steps, seconds, partial_order(steps, g.is_place))
    assert presence_edges(household, steps, seconds, [s.predecessors for s in plan.steps]) == []
