"""A search started in the background (the joint search, while the chained candidates are planned)
returns what the same search in the foreground returns, and stops when its caller is interrupted."""

from __future__ import annotations

import time

from dataplan_agent.plan_search import search, start_search
from dataplan_agent.plan_state import costed_operators
from dataplan_agent.planning import default_planner, resolve_tasks
from dataplan_env.household import load_household
from dataplan_env.symbolic.facts import initial_fluents
from dataplan_env.symbolic.ground import grounding_of
from dataplan_env.symbolic.task import GroundTask
from dataplan_env.tasks import goal_for

ACTORS = ("robot", "human")


def _task(tasks: list[str]):
    h = load_household("household-1")
    ops, model = costed_operators(h, ACTORS, "HFAS")
    g = grounding_of(h, ACTORS)
    fluents = initial_fluents(h, ACTORS)
    goal = goal_for(h, resolve_tasks(h, tasks), fluents)
    task = GroundTask(g.facts, g.state_of(fluents | set(goal.incidents)), tuple(g.index[f] for f in goal.facts), (),
                      ops)
    return h, g, task, model


def test_a_background_search_returns_what_search_returns() -> None:
    h, g, task, model = _task(["make_tea", "set_table"])
    planner = default_planner()
    planner.clear_cache()
    foreground = search(h, g, task, model, planner, alias="lama-first", time_limit_s=10, budget_s=None)
    planner.clear_cache()
    background = start_search(h, g, task, model, planner, alias="lama-first", time_limit_s=10, budget_s=None).result()
    assert foreground[0].solved and background[0].solved
    assert [a.name for a in background[1]] == [a.name for a in foreground[1]]
    assert background[0].cost == foreground[0].cost


def test_cancel_stops_the_background_search_at_once() -> None:
    h, g, task, model = _task(["prepare_food/dinner/pasta", "wash_dishes", "do_laundry", "clean_room/kitchen/mop"])
    planner = default_planner()
    planner.clear_cache()
    pending = start_search(h, g, task, model, planner, alias="lama", time_limit_s=30, budget_s=20)
    time.sleep(0.3)  # the search is running (anytime LAMA would go on for 20 s)
    t0 = time.perf_counter()
    pending.cancel()
    assert time.perf_counter() - t0 < 3.0
    result, _steps, _write_s = pending.result()
    assert result.search_s < 5.0
    assert not planner._running  # no search of this planner outlives the call
