"""The admissible makespan lower bounds (planning.bound): hand-computed single-machine and assignment
bounds, the landmark jobs of a real goal, and no returned plan shorter than its bound."""

from __future__ import annotations

import pytest

from dataplan_agent.planning import durations_table, grounding, plan_joint
from dataplan_agent.planning.bound import (
    Job,
    _one_actor,
    _walks,
    job_bound,
    landmark_jobs,
    lower_bound,
    ready_times,
    travel_times,
)
from dataplan_env.constants import ACTORS
from dataplan_env.household import load_household
from dataplan_env.symbolic.facts import initial_fluents

STARTS = {"robot": "fridge", "human": "dining_table"}  # the first places of the kitchen and the living room
DISHES_WIPE = ("wash_dishes", "clean_room/storeroom/wipe")


def test_one_actor_bound_counts_releases_durations_and_tails() -> None:
    # two 30 s jobs released at 6.7 s: 6.7 + 60
    assert _one_actor([(30.0, 6.7, 0.0, None), (30.0, 6.7, 0.0, None)]) == pytest.approx(66.7)
    # a late 50 s job dominates an early short one: 20 + 50, not 0 + 55
    assert _one_actor([(5.0, 0.0, 0.0, None), (50.0, 20.0, 0.0, None)]) == pytest.approx(70.0)
    # a tail: the 7 s job must be followed by 60 s more, so 6.4 + 7 + 60
    assert _one_actor([(7.0, 6.4, 60.0, None)]) == pytest.approx(73.4)


def test_job_bound_takes_the_best_assignment_of_the_busier_actor() -> None:
    """Two dishes (robot 30 s, human 40 s) and a wipe (robot 60 s, human 75 s), all released at 0: the
    best split is robot two dishes (60 s) and human the wipe (75 s), or robot the wipe and one dish
    (90 s) ...: 75 s.  A job only the robot can do goes to the robot."""
    anywhere = {"robot": None, "human": None}
    dish = Job("dish", {"robot": 30.0, "human": 40.0}, {"robot": 0.0, "human": 0.0}, 0.0, anywhere)
    wipe = Job("wipe", {"robot": 60.0, "human": 75.0}, {"robot": 0.0, "human": 0.0}, 0.0, anywhere)
    assert job_bound([dish, dish, wipe]) == pytest.approx(75.0)
    robot_only = Job("vacuum", {"robot": 100.0}, {"robot": 0.0}, 0.0, {"robot": None})
    assert job_bound([dish, robot_only]) == pytest.approx(100.0)  # the dish to the human (40 s)
    assert job_bound([robot_only, robot_only]) == pytest.approx(200.0)


def test_walks_between_the_jobs_places_count_once_per_place_but_the_first() -> None:
    """Places a, b, c on a line (a-b 10 s, b-c 5 s, a-c 15 s through b): visiting all three needs at
    least the entries into two of them from their nearest (10 + 5 of 10, 5, 5): 10 s, and a job set
    at a and c, 30 s of work after 0 s, needs at least 30 + 15."""
    travel = {("a", "b"): 10.0, ("b", "a"): 10.0, ("b", "c"): 5.0, ("c", "b"): 5.0, ("a", "c"): 15.0, ("c", "a"): 15.0}
    assert _walks({"a", "b", "c"}, travel) == pytest.approx(10.0)
    assert _walks({"a"}, travel) == 0.0
    assert _one_actor([(10.0, 0.0, 0.0, "a"), (20.0, 0.0, 0.0, "c")], travel) == pytest.approx(45.0)
    assert _one_actor([(10.0, 0.0, 0.0, "a"), (20.0, 0.0, 0.0, "c")]) == pytest.approx(30.0)  # no walks


def _dishes_wipe():  # type: ignore[no-untyped-def]
    h = load_household("household-1")
    g, table = grounding(h, ACTORS), durations_table(h, ACTORS, "AFHS")
    plan = plan_joint(h, DISHES_WIPE, setting="AFHS", starts=STARTS, objective="makespan")
    init = g.state_of(initial_fluents(h, ACTORS, STARTS) | frozenset(plan.goal.incidents))
    return g, table, plan, init, [g.index[f] for f in plan.goal.facts]


def test_landmark_jobs_of_the_dishes_and_the_wipe() -> None:
    """The three goal literals are jobs with the costs table's durations (wash-dish 30 s robot / 40 s
    human; the storeroom's wipe scaled by its area), and the damp cloth that every wipe needs is one
    more, whose tail is the shortest wipe; the bound lies between h^max and the plan's makespan."""
    g, table, plan, init, goal = _dishes_wipe()
    jobs = {j.fact: j for j in landmark_jobs(g, table.seconds, init, goal, ready_times(g, table.seconds, init))}
    assert set(jobs) == {"(clean bowl_2)", "(clean mug_2)", "(wiped storeroom)", "(damp cloth)"}
    assert jobs["(clean bowl_2)"].seconds == {"robot": 30.0, "human": 40.0}
    wipe = jobs["(wiped storeroom)"].seconds
    assert wipe["human"] / wipe["robot"] == pytest.approx(100.0 / 80.0)  # the base table's ratio
    assert jobs["(damp cloth)"].tail == pytest.approx(wipe["robot"])
    h_max, by_jobs = lower_bound(g, table.seconds, init, goal)
    assert h_max < by_jobs <= plan.makespan + 1e-6  # the jobs tighten h^max; still a bound
    walks = travel_times(g, table.seconds, "human")
    assert all(walks["sink", p] <= walks["sink", q] + walks[q, p] + 1e-9 for q in ("countertop", "fridge")
               for p in ("storage_shelf", "dining_table"))  # shortest walks: the triangle inequality holds


@pytest.mark.parametrize("tasks", [("serve_food/dinner/pasta", "wash_dishes"),
                                   ("serve_drink/milk", "serve_drink/coffee")])
@pytest.mark.parametrize("setting", ["AFHS", "HFAS"])
def test_no_plan_is_shorter_than_its_bound(tasks: tuple[str, str], setting: str) -> None:
    h = load_household("household-1")
    g, table = grounding(h, ACTORS), durations_table(h, ACTORS, setting)
    plan = plan_joint(h, tasks, setting=setting, starts=STARTS, objective="makespan")
    assert plan.solved, plan.message
    init = g.state_of(initial_fluents(h, ACTORS, STARTS) | frozenset(plan.goal.incidents))
    h_max, by_jobs = lower_bound(g, table.seconds, init, [g.index[f] for f in plan.goal.facts])
    assert 0.0 < max(h_max, by_jobs) <= plan.makespan + 1e-6
