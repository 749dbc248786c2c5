"""Joint plans are never costlier than the chained one-task plans (the H2 routines), and multi-task
plans validate with KCL VAL; the makespan objective tries every task assignment."""

from __future__ import annotations

from pathlib import Path

import pytest
from val_tool import validate_with_val

from dataplan_agent.anticipation.prompts import scenarios_of
from dataplan_agent.bench.h2 import _routine
from dataplan_agent.planning import grounding, plan_joint, resolve_tasks
from dataplan_env.household import load_household
from dataplan_env.symbolic.facts import initial_fluents
from dataplan_env.tasks import Goal, goal_for

BUDGET_S = 0.3


def _routines() -> list[tuple[str, str]]:
    return [(name, t.id) for name in ("household-1", "household-2")
            for t in scenarios_of(load_household(name), "anticipation")]


def _chained_cost(household, tasks) -> float:
    """The one-task plans, each from the previous end state for its literals and the earlier ones'."""
    full = goal_for(household, resolve_tasks(household, tasks), initial_fluents(household))
    literals = dict(full.per_task)
    state, cost, done = None, 0.0, []
    for number, t in enumerate(resolve_tasks(household, tasks)):
        done.append(t.instance)
        wanted = tuple(dict.fromkeys(f for d in done for f in literals[d]))
        goal = Goal(wanted, full.incidents if number == 0 else (), ((t.instance, literals[t.instance]),))
        # the same one-task searches as the joint planner's chained candidate (focused, as for lama)
        plan = plan_joint(household, [t], state=state, goal=goal, alias="lama-first", chain=False, focus=True)
        assert plan.solved, plan.message
        cost += plan.cost_s
        g = grounding(household, plan.actors)
        state = frozenset(g.facts[f] for f in plan.validation.final_state)
    return round(cost, 1)


@pytest.mark.parametrize(("household_name", "scenario"), _routines())
def test_joint_never_costlier_than_chained(household_name: str, scenario: str) -> None:
    h = load_household(household_name)
    table = next(t for t in scenarios_of(h, "anticipation") if t.id == scenario)
    situated, tasks = _routine(h, table, "anticipated")
    joint = plan_joint(situated, tasks, budget_s=BUDGET_S)
    assert joint.solved, joint.message
    assert joint.cost_s <= _chained_cost(situated, tasks) + 1e-6
    assert any(what.startswith("the one-task plans chained") for what, _, _ in joint.candidates)


def test_multi_task_plans_validate_with_val(tmp_path: Path) -> None:
    h = load_household("household-1")
    goals = (["prepare_food/breakfast/boiled_eggs", "serve_drink/coffee"],
             ["wash_dishes", "prepare_clothes/office", "charge_devices"])
    for n, tasks in enumerate(goals):
        plan = plan_joint(h, tasks, budget_s=BUDGET_S, save_dir=tmp_path / str(n))
        assert plan.solved, plan.message
        validate_with_val(tmp_path / str(n))


def test_makespan_tries_every_assignment() -> None:
    h = load_household("household-1")
    tasks = ["prepare_food/breakfast/boiled_eggs", "serve_drink/coffee"]
    cost = plan_joint(h, tasks, budget_s=BUDGET_S)
    fast = plan_joint(h, tasks, budget_s=BUDGET_S, objective="makespan")
    assert fast.solved
    labels = [what for what, _, _ in fast.candidates]
    assert {w.split(" (")[0] for w in labels if w.startswith("assignment")} == {
        f"assignment robot: {r}; human: {hm}" for r, hm in
        ((", ".join(tasks), "-"), (tasks[0], tasks[1]), (tasks[1], tasks[0]), ("-", ", ".join(tasks)))}
    assert fast.makespan <= min(m for _, _, m in fast.candidates) + 0.11
    assert fast.makespan <= cost.makespan + 1e-6


def test_unsolvable_goal_still_saves_the_pddl(tmp_path: Path) -> None:
    h = load_household("household-1")
    plan = plan_joint(h, ["prepare_food/lunch/salad"], actors=("robot",), budget_s=BUDGET_S, save_dir=tmp_path)
    assert not plan.solved  # slicing is the human's job
    assert (tmp_path / "domain.pddl").is_file() and (tmp_path / "problem.pddl").is_file()
    assert (tmp_path / "status.txt").read_text().split()[0] == plan.status.value


def test_timed_out_goal_still_saves_the_pddl(tmp_path: Path) -> None:
    tasks = ["prepare_food/breakfast/boiled_eggs", "serve_drink/coffee", "wash_dishes", "do_laundry"]
    plan = plan_joint("household-1", tasks, alias="lama-first", time_limit_s=0.01, save_dir=tmp_path)
    assert plan.status.value == "timeout", plan.message
    assert sorted(p.name for p in tmp_path.iterdir()) == ["domain.pddl", "problem.pddl", "status.txt"]
    assert (tmp_path / "status.txt").read_text().startswith("timeout\nno plan found")
