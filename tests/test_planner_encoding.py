"""The multi-valued SAS encoding (mutex groups as variables, goal relevance pruning), the translator's
invariants read from its output, and the anytime budget of the search."""

from __future__ import annotations

import itertools
import logging
import random
import time
from pathlib import Path

import pytest
from test_planner_fd import FIXTURE_TASK_ARGS, corridor_args, gripper_task, optimal_cost, random_task, replay

from dataplan_agent.fast_downward import invariants as inv
from dataplan_agent.fast_downward.driver import FastDownward
from dataplan_agent.fast_downward.encoding import Focus, usable_groups, write_sas_mv
from dataplan_agent.fast_downward.result import PlanStatus
from dataplan_agent.fast_downward.sas import write_sas
from dataplan_env.symbolic.task import GroundOperator, GroundTask


@pytest.fixture(scope="module")
def fd() -> FastDownward:
    return FastDownward()


def gripper_groups(task: GroundTask) -> tuple[tuple[int, ...], ...]:
    """True invariants of the gripper task: where each ball is (a room or a gripper), where the robot is."""
    by_ball: dict[str, list[int]] = {}
    robby = []
    for i, f in enumerate(task.facts):
        parts = f.strip("()").split()
        if parts[0] in ("at", "carry"):
            by_ball.setdefault(parts[1], []).append(i)
        elif parts[0] == "at-robby":
            robby.append(i)
    return (*(tuple(v) for v in by_ball.values()), tuple(robby))


def reachable_invariant_pairs(task: GroundTask) -> tuple[tuple[int, ...], ...]:
    """Pairs of facts never true together in a reachable state (brute force, tiny tasks only)."""
    seen = {frozenset(task.init)}
    todo = list(seen)
    while todo:
        s = todo.pop()
        for op in task.operators:
            if all(f in s for f in op.pre_pos) and not any(f in s for f in op.pre_neg):
                t = (s - set(op.delete)) | set(op.add)
                if t not in seen:
                    seen.add(t)
                    todo.append(t)
    n = len(task.facts)
    return tuple((a, b) for a, b in itertools.combinations(range(n), 2) if not any(a in s and b in s for s in seen))


def test_groups_become_variables_and_plans_agree(fd: FastDownward) -> None:
    task = gripper_task(**FIXTURE_TASK_ARGS)
    groups = usable_groups(len(task.facts), task.operators, gripper_groups(task))
    assert len(groups) == 4  # three balls and the robot
    sas = write_sas_mv(task, groups)
    assert sas.groups == 4 and sas.fallback_groups == 0
    assert "<none of those>" in sas.text and sas.variables < len(task.facts)
    result = fd.plan_sas(sas.text, "lama", 5.0)
    assert result.solved and replay(task, result.steps) == result.cost == 38  # as the binary encoding


def test_random_tasks_with_brute_force_invariants_agree_with_dijkstra(fd: FastDownward) -> None:
    rng = random.Random(11)
    solved = 0
    for _ in range(30):
        task = random_task(rng)
        groups = usable_groups(len(task.facts), task.operators, reachable_invariant_pairs(task))
        sas = write_sas_mv(task, groups)
        result = fd.plan_sas(sas.text, "lama-first", 5.0)
        if optimal_cost(task) is None:
            assert result.status is PlanStatus.UNSOLVABLE, result.message
        else:
            assert result.solved, result.message
            assert replay(task, result.steps) == result.cost >= optimal_cost(task)
            solved += 1
    assert solved >= 5


def test_violated_group_falls_back_to_binary(fd: FastDownward) -> None:
    task = gripper_task(**FIXTURE_TASK_ARGS)
    groups = usable_groups(len(task.facts), task.operators, gripper_groups(task))
    ball1 = next(g for g in groups if "ball1" in task.facts[g[0]])
    two = GroundTask(task.facts, task.init | {ball1[-1]}, task.goal_pos, (), task.operators)  # ball1 twice
    sas = write_sas_mv(two, groups)
    assert sas.fallback_groups == 1 and sas.groups == 3
    assert fd.plan_sas(sas.text, "lama-first", 5.0).solved


def test_usable_groups_rejects_what_cannot_be_a_variable() -> None:
    neg = (GroundOperator("x", (), (0,), (1,), (2,), 1), GroundOperator("y", (1,), (), (0,), (1,), 1))
    assert usable_groups(3, neg, ((0, 1),)) == ()  # a negative precondition on an atom of the group
    blind = (GroundOperator("x", (), (), (2,), (1,), 1), GroundOperator("y", (0,), (), (1,), (0,), 1))
    assert usable_groups(3, blind, ((0, 1),)) == ()  # deletes (b) without requiring it or adding (a)
    ok = (GroundOperator("x", (1,), (), (0,), (1,), 1), GroundOperator("y", (0,), (), (1,), (0,), 1))
    assert usable_groups(3, ok, ((0, 1), (1, 2))) == ((0, 1),)  # (b) stays in its first group


def test_irrelevant_operators_are_pruned(fd: FastDownward) -> None:
    task = gripper_task(**FIXTURE_TASK_ARGS)
    n = len(task.facts)
    facts = task.facts + ("(radio-on)",)
    radio = (GroundOperator("radio on", (), (n,), (n,), (), 1), GroundOperator("radio off", (n,), (), (), (n,), 1))
    bigger = GroundTask(facts, task.init, task.goal_pos, (), task.operators + radio)
    pruned = write_sas_mv(bigger, ())
    full = write_sas_mv(bigger, (), prune=False)
    assert "radio on" not in pruned.text and "radio on" in full.text
    assert pruned.operators < full.operators
    assert fd.plan_sas(pruned.text, "lama", 5.0).cost == 38


def test_parse_groups_reads_variables_and_mutexes() -> None:
    sas = ("begin_variable\nvar0\n-1\n3\nAtom at(ball1, kitchen)\nAtom carry(ball1, left)\n<none of those>\n"
           "end_variable\nbegin_variable\nvar1\n-1\n2\nAtom free(left)\nNegatedAtom free(left)\nend_variable\n"
           "1\nbegin_mutex_group\n2\n0 1\n1 0\nend_mutex_group\n")
    found = inv.parse_groups(sas)
    assert found.groups == (("(at ball1 kitchen)", "(carry ball1 left)"),)
    assert found.mutexes == (("(carry ball1 left)", "(free left)"),)


def test_translator_groups_are_cached_and_a_bad_cache_is_recomputed(tmp_path: Path,
                                                                     caplog: pytest.LogCaptureFixture) -> None:
    domain = (Path(__file__).parent / "fixtures" / "pddl" / "gripper_domain.pddl").read_text()
    problem = (Path(__file__).parent / "fixtures" / "pddl" / "gripper_problem.pddl").read_text()
    calls = []

    def problem_text() -> str:
        calls.append(1)
        return problem

    first = inv.mutex_groups(domain, problem_text, "fp-test", ("robot",), tmp_path)
    assert any("(carry ball1 left)" in g for g in first.groups)
    inv._MEMORY.clear()
    assert inv.mutex_groups(domain, problem_text, "fp-test", ("robot",), tmp_path) == first and len(calls) == 1
    (cached,) = tmp_path.glob("mutex-*.json")
    cached.write_bytes(b"\xff\xfe not json")
    inv._MEMORY.clear()
    with caplog.at_level(logging.WARNING):
        again = inv.mutex_groups(domain, problem_text, "fp-test", ("robot",), tmp_path)
    assert again == first and len(calls) == 2 and str(cached) in caplog.text


def test_budget_stops_anytime_search_with_its_best_plan(fd: FastDownward) -> None:
    task = gripper_task(**corridor_args(12, 10))
    t0 = time.perf_counter()
    result = fd.plan_sas(write_sas(task), "lama", time_limit_s=20.0, budget_s=0.5)
    elapsed = time.perf_counter() - t0
    assert result.solved and result.message == ""
    assert elapsed < 2.0  # the budget, not the 20 s limit
    assert result.first_plan_s is not None and 0 < result.first_plan_s < 0.5
    assert result.first_cost is not None and result.cost is not None and result.cost <= result.first_cost
    assert result.plans >= 1 and replay(task, result.steps) == result.cost
    with pytest.raises(ValueError, match="budget_s"):
        fd.plan_sas(write_sas(task), "lama", 5.0, budget_s=-1)


def test_focus_keeps_only_the_items_a_relaxed_plan_uses(fd: FastDownward) -> None:
    balls = {f"ball{k}": ("kitchen", "hall")[k % 2] for k in range(8)}
    task = gripper_task(**dict(FIXTURE_TASK_ARGS, balls=balls))
    one = GroundTask(task.facts, task.init, (task.facts.index("(at ball0 pantry)"),), (), task.operators)
    groups = gripper_groups(one)
    full = write_sas_mv(one, groups)
    focused = write_sas_mv(one, groups, focus=Focus(frozenset(balls), frozenset()))
    assert focused.focused and not full.focused
    kept = {line.split()[1] for line in focused.text.split("begin_operator\n")[1:] for line in [line.split("\n")[0]]
            if line.split()[0] in ("pick", "drop")}
    assert kept == {"ball0"}
    assert fd.plan_sas(focused.text, "lama", 5.0).cost == fd.plan_sas(full.text, "lama", 5.0).cost == 5 + 7 + 2 + 2
    # nothing to cut: the goal names every ball
    assert not write_sas_mv(task, gripper_groups(task), focus=Focus(frozenset(balls), frozenset())).focused
