"""The durations table (dataplan_env.symbolic.durations): one per cost model and grounding, read by the
env's clock, the planner's costs, the PDDL writer and the schedules; and plan_joint evaluates each
candidate (replay, schedule, cost) once."""

from __future__ import annotations

import re
from collections import Counter
from collections.abc import Sequence

import pytest

from dataplan_agent.planning import durations_table, grounding, joint, plan_joint
from dataplan_agent.planning.durations import costed_operators
from dataplan_agent.planning.problem import write_problem
from dataplan_env.costs import cost_model_for
from dataplan_env.env.compiled import compile_household
from dataplan_env.household import load_household
from dataplan_env.symbolic.durations import Durations, durations_for
from dataplan_env.symbolic.facts import initial_fluents
from dataplan_env.symbolic.ground import GroundAction

H1 = load_household("household-1")
BOTH = ("robot", "human")
TASKS = ["prepare_food/breakfast/boiled_eggs", "serve_drink/juice"]


@pytest.mark.parametrize("setting", ["HFAS", "AFHS"])
def test_the_table_holds_the_cost_models_tenths_and_exactly_a_tenth_of_them_in_seconds(setting: str) -> None:
    g = grounding(H1, BOTH)
    table = durations_for(H1, g, setting)
    model = cost_model_for(H1, setting)
    assert len(table.tenths) == len(table.seconds) == len(g.actions) > 10_000
    assert list(table.tenths) == [model.tenths(a.schema, a.args) for a in g.actions]
    assert all(s == t / 10 for s, t in zip(table.seconds, table.tenths, strict=True))
    move = g.action("move robot charging_point fridge")
    assert table.index(move.name) == table.index(move) == g.actions.index(move)
    assert table.seconds_of([move]) == [{"HFAS": 19.4, "AFHS": 9.7}[setting]]  # twice as fast in AFHS


def test_one_table_feeds_the_env_the_planner_and_the_pddl_writer() -> None:
    g = grounding(H1, BOTH)
    table = durations_table(H1, BOTH, "HFAS")
    assert table is durations_for(H1, g, "HFAS")  # the planner's table is the env's
    assert [o.cost for o in costed_operators(H1, BOTH, "HFAS")] == list(table.tenths)
    compiled = compile_household(H1, g, "HFAS")
    assert list(compiled.duration) == table.seconds_of(compiled.actions)
    text = write_problem(g, initial_fluents(H1, BOTH), ["(boiled egg)"], table)
    move = g.action("move human sofa dining_table")
    fn, args = move.cost_term
    written = re.search(rf"\(= \({fn} {' '.join(args)}\) (\d+)\)", text)
    assert written is not None and int(written.group(1)) == table.tenths[table.index(move)] == 23


def test_a_table_of_the_wrong_length_or_an_unknown_action_raises() -> None:
    g = grounding(H1, ("robot",))
    with pytest.raises(ValueError, match="rebuild the table"):
        Durations(g, "HFAS", (1, 2, 3))
    table = durations_for(H1, g, "HFAS")
    with pytest.raises(KeyError, match="not a ground action"):
        table.index("move human sofa dining_table")  # the robot-only grounding has no human actions


def test_plan_joint_replays_schedules_and_costs_each_candidate_once(monkeypatch: pytest.MonkeyPatch) -> None:
    replayed: Counter[tuple[str, ...]] = Counter()
    scheduled: Counter[tuple[str, ...]] = Counter()
    costed: Counter[tuple[str, ...]] = Counter()
    operator_calls: list[tuple[str, ...]] = []
    checks = {}
    real_replay, real_schedule, real_tenths = joint.replay, joint.schedule, Durations.tenths_of
    real_costed = joint.costed_operators

    def names(steps: Sequence[GroundAction]) -> tuple[str, ...]:
        return tuple(a.name for a in steps)

    def counting_replay(g, init, steps, goal):  # type: ignore[no-untyped-def]
        replayed[names(steps)] += 1
        checks[names(steps)] = found = real_replay(g, init, steps, goal)
        return found

    def counting_schedule(steps, durations, is_place, household=None):  # type: ignore[no-untyped-def]
        scheduled[names(steps)] += 1
        return real_schedule(steps, durations, is_place, household)

    def counting_tenths(self: Durations, steps: Sequence[GroundAction]) -> int:
        costed[names(steps)] += 1
        return real_tenths(self, steps)

    def counting_costed(household, actors, setting, **kwargs):  # type: ignore[no-untyped-def]
        operator_calls.append(actors)
        return real_costed(household, actors, setting, **kwargs)

    monkeypatch.setattr(joint, "replay", counting_replay)
    monkeypatch.setattr(joint, "schedule", counting_schedule)
    monkeypatch.setattr(Durations, "tenths_of", counting_tenths)
    monkeypatch.setattr(joint, "costed_operators", counting_costed)
    plan = plan_joint(H1, TASKS, alias="lama-first")

    assert plan.solved and len(plan.candidates) == 2  # the joint search and the chained one-task plans
    chosen = names([s.action for s in plan.steps])
    assert replayed[chosen] == scheduled[chosen] == costed[chosen] == 1
    assert set(replayed.values()) == set(scheduled.values()) == set(costed.values()) == {1}
    assert len(replayed) == 2  # both candidates, each once
    assert operator_calls == [BOTH]
    assert plan.validation is checks[chosen] and plan.validation.valid
    assert (plan.cost_s, plan.makespan) == (289.9, 254.0)  # the figures of `dataplan plan` before the change
