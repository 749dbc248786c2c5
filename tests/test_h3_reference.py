"""H3's reference planner (Aries through unified-planning, the optional ``reference`` extra): the
durative problem it gets, and a plan of it replayed and scheduled by the project's semantics.
The two that need Aries are skipped when the extra is not installed (``make reference``)."""

from __future__ import annotations

import csv
from pathlib import Path

import pytest

from dataplan_agent.bench.h3_reference import available, durative_problem, reference_makespan, reference_table
from dataplan_agent.planning import durations_table, grounding, plan_joint, resolve_tasks
from dataplan_env.constants import ACTORS
from dataplan_env.household import load_household
from dataplan_env.symbolic.facts import initial_fluents
from dataplan_env.tasks import goal_for

needs_extra = pytest.mark.skipif(available() is not None, reason=str(available()))

TASK = ("clean_room/kitchen/air",)
STARTS = {"robot": "fridge", "human": "dining_table"}


def _case():  # type: ignore[no-untyped-def]
    h = load_household("household-1")
    g, table = grounding(h, ACTORS), durations_table(h, ACTORS, "AFHS")
    goal = goal_for(h, resolve_tasks(h, TASK), initial_fluents(h))
    fluents = initial_fluents(h, ACTORS, STARTS) | frozenset(goal.incidents)
    ours = plan_joint(h, TASK, setting="AFHS", starts=STARTS, objective="makespan", goal=goal)
    assert ours.solved, ours.message
    return g, table, fluents, goal, ours


@needs_extra
def test_the_durative_problem_has_integer_durations_locks_and_the_makespan_metric() -> None:
    g, table, fluents, goal, ours = _case()
    problem = durative_problem(g, fluents, goal.facts, table, [[s.action for s in ours.steps]])
    kind = problem.kind
    assert kind.has_int_type_durations() and not kind.has_real_type_durations()
    assert kind.has_makespan()
    pick = problem.action("pick")
    assert "busy" in str(pick.conditions) and "locked-item" in str(pick.effects)
    # the kept objects: those of the goal, the plan and the start places; no item the plan never touches
    names = {o.name for o in problem.all_objects}
    assert {"o-" + x for s in ours.steps for x in s.action.args} <= names
    assert "o-fridge" in names and not any(n.startswith("o-egg") for n in names)


@needs_extra
@pytest.mark.slow
def test_aries_plan_replays_and_is_scheduled_like_ours() -> None:
    g, table, fluents, goal, ours = _case()
    ref = reference_makespan(g, table, fluents, goal.facts, 30.0, [[s.action for s in ours.steps]])
    assert ref.plans >= 1, ref.reason
    assert ref.makespan is not None, ref.reason  # it replayed on the project's semantics
    assert ref.makespan >= 0.5 * ours.makespan  # a single room aired: no plan is twice as fast


def test_the_report_rows_count_solved_goals_and_average_zeta_over_them(tmp_path: Path) -> None:
    """Hand-made rows: 2 goals Aries solved (our zeta 0.5 and 0.9), 1 it did not: one report row."""
    folder = tmp_path / "h3-reference"
    folder.mkdir()
    cell = {"household": "household-1", "setting": "AFHS", "robot_room": "kitchen", "human_room": "livingroom",
            "budget_s": "60.0"}
    rows = [{**cell, "zeta_reference": "0.5", "reference_reason": ""},
            {**cell, "zeta_reference": "0.9", "reference_reason": ""},
            {**cell, "zeta_reference": "", "reference_reason": "no plan within 60 s"}]
    with open(folder / "trials.csv", "w", newline="") as f:
        w = csv.DictWriter(f, list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    table = reference_table(tmp_path)
    assert table is not None
    _title, header, body = table
    assert dict(zip(header, body[0], strict=True)) == {
        "household": "household-1", "setting": "AFHS", "robot room": "kitchen", "human room": "livingroom",
        "goals": "3", "Aries solved": "2", "mean zeta vs Aries": "0.700", "ours shorter": "2",
        "Aries budget s": "60.0", "why not solved": "no plan within 60 s"}
    assert reference_table(tmp_path / "absent") is None
