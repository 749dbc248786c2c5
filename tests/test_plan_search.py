"""A search started in the background (the joint search, while the chained candidates are planned)
returns what the same search in the foreground returns, and stops when its caller is interrupted."""

from __future__ import annotations

import time
from dataclasses import replace

from dataplan_agent.fast_downward.encoding import Focus, write_sas_mv
from dataplan_agent.fast_downward.result import PlanResult, PlanStatus
from dataplan_agent.planning import default_planner, resolve_tasks
from dataplan_agent.planning.durations import costed_operators, durations_table
from dataplan_agent.planning.search import invariants, search, start_search
from dataplan_env.household import load_household
from dataplan_env.symbolic.facts import initial_fluents
from dataplan_env.symbolic.ground import grounding_of
from dataplan_env.symbolic.replay import replay
from dataplan_env.symbolic.task import GroundTask
from dataplan_env.tasks import goal_for

ACTORS = ("robot", "human")


def _task(tasks: list[str]):
    h = load_household("household-1")
    ops, table = costed_operators(h, ACTORS, "HFAS"), durations_table(h, ACTORS, "HFAS")
    g = grounding_of(h, ACTORS)
    fluents = initial_fluents(h, ACTORS)
    goal = goal_for(h, resolve_tasks(h, tasks), fluents)
    task = GroundTask(g.facts, g.state_of(fluents | set(goal.incidents)), tuple(g.index[f] for f in goal.facts), (),
                      ops)
    return h, g, task, table


def test_a_background_search_returns_what_search_returns() -> None:
    h, g, task, table = _task(["make_tea", "set_table"])
    planner = default_planner()
    planner.clear_cache()
    foreground = search(h, g, task, table, planner, alias="lama-first", time_limit_s=10, budget_s=None)
    planner.clear_cache()
    background = start_search(h, g, task, table, planner, alias="lama-first", time_limit_s=10, budget_s=None).result()
    assert foreground[0].solved and background[0].solved
    assert [a.name for a in background[1]] == [a.name for a in foreground[1]]
    assert background[0].cost == foreground[0].cost


def test_cancel_stops_the_background_search_at_once() -> None:
    h, g, task, table = _task(["prepare_food/dinner/pasta", "wash_dishes", "do_laundry", "clean_room/kitchen/mop"])
    planner = default_planner()
    planner.clear_cache()
    pending = start_search(h, g, task, table, planner, alias="lama", time_limit_s=30, budget_s=20)
    time.sleep(0.3)  # the search is running (anytime LAMA would go on for 20 s)
    t0 = time.perf_counter()
    pending.cancel()
    assert time.perf_counter() - t0 < 3.0
    result, _steps, _write_s = pending.result()
    assert result.search_s < 5.0
    assert not planner._running  # no search of this planner outlives the call


class _FocusRefused:
    """A planner that finds no plan on a focused SAS text (fewer operators than the full one), then
    plans normally: the search must then plan the full task."""

    def __init__(self, planner, full_operators: int):  # type: ignore[no-untyped-def]
        self.planner, self.full_operators, self.texts = planner, full_operators, []

    def plan_sas(self, text, **kw):  # type: ignore[no-untyped-def]
        self.texts.append(text)
        if _operators(text) < self.full_operators:
            return replace(self.planner.plan_sas(text, **kw), status=PlanStatus.UNSOLVABLE, steps=())
        return self.planner.plan_sas(text, **kw)


def _operators(text: str) -> int:
    return text.count("begin_operator")


def test_the_search_focuses_on_few_items_and_plans_the_full_task_when_the_focus_has_no_plan() -> None:
    h, g, task, table = _task(["make_tea", "set_table"])
    groups, mutexes, order = invariants(h, g, task.operators, table)
    full = write_sas_mv(task, groups, mutexes, order=order)
    focused = write_sas_mv(task, groups, mutexes, order=order,
                           focus=Focus(frozenset(i.name for i in h.items), frozenset(ACTORS)))
    assert focused.focused and not full.focused and focused.operators < full.operators / 2
    planner = default_planner()
    planner.clear_cache()
    found = search(h, g, task, table, planner, alias="lama", time_limit_s=10, budget_s=0.2, budget_clock="cpu")
    assert found[0].solved and replay(g, task.init, found[1], task.goal_pos).valid
    refusing = _FocusRefused(planner, full.operators)
    planner.clear_cache()
    again = search(h, g, task, table, refusing, alias="lama", time_limit_s=10, budget_s=0.2,  # type: ignore[arg-type]
                   budget_clock="cpu")
    assert [_operators(t) for t in refusing.texts] == [focused.operators, full.operators]
    assert again[0].solved and replay(g, task.init, again[1], task.goal_pos).valid
    # lama-first (golden episodes, benchmarks) searches the full task
    refusing.texts.clear()
    planner.clear_cache()
    first = search(h, g, task, table, refusing, alias="lama-first", time_limit_s=10, budget_s=None)  # type: ignore[arg-type]
    assert first[0].solved and [_operators(t) for t in refusing.texts] == [full.operators]


class _FocusTimesOut:
    """A planner whose focused searches take ``focused_s`` seconds and time out; it records the limits
    each call was given."""

    def __init__(self, planner, full_operators: int, focused_s: float):  # type: ignore[no-untyped-def]
        self.planner, self.full_operators, self.focused_s, self.calls = planner, full_operators, focused_s, []

    def plan_sas(self, text, **kw):  # type: ignore[no-untyped-def]
        self.calls.append((_operators(text), kw["time_limit_s"], kw["budget_s"]))
        if _operators(text) < self.full_operators:
            time.sleep(self.focused_s)
            return PlanResult(PlanStatus.TIMEOUT, (), None, 0.0, self.focused_s, self.focused_s,
                              _operators(text), kw["alias"], "no plan in time")
        return self.planner.plan_sas(text, **kw)


def test_the_full_task_after_a_focused_timeout_gets_only_the_time_that_is_left() -> None:
    h, g, task, table = _task(["make_tea", "set_table"])
    groups, mutexes, order = invariants(h, g, task.operators, table)
    full = write_sas_mv(task, groups, mutexes, order=order)
    planner = default_planner()
    planner.clear_cache()
    slow = _FocusTimesOut(planner, full.operators, focused_s=0.5)
    found, steps, _ = search(h, g, task, table, slow, alias="lama", time_limit_s=3.0, budget_s=1.0,  # type: ignore[arg-type]
                             budget_clock="cpu")
    (_, limit1, budget1), (ops2, limit2, budget2) = slow.calls
    assert (limit1, budget1) == (3.0, 1.0) and ops2 == full.operators
    assert 2.3 < limit2 < 2.5 and 0.3 < budget2 < 0.5  # what the focused search left of both
    assert found.solved and replay(g, task.init, steps, task.goal_pos).valid
    assert found.search_s >= 0.5 and found.first_plan_s is not None and found.first_plan_s >= 0.5
    # no time left after the focused search: its timeout is the answer, the full task is not searched
    slow = _FocusTimesOut(planner, full.operators, focused_s=0.5)
    planner.clear_cache()
    out, steps, _ = search(h, g, task, table, slow, alias="lama", time_limit_s=0.55, budget_s=0.2,  # type: ignore[arg-type]
                           budget_clock="cpu")
    assert len(slow.calls) == 1 and out.status is PlanStatus.TIMEOUT and steps == ()
