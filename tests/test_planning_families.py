"""Every task family (default instance) is planned jointly and by each actor alone, in both houses.

Plans are replayed on the project's own state semantics (each step applicable, the goal true at the
end) by ``plan_joint``; the test replays them again here, independently of that code path, and
checks the schedule respects actor exclusivity and causal order.
"""

from __future__ import annotations

import itertools
from pathlib import Path

import pytest
from val_tool import validate_with_val

from dataplan_agent.planning import grounding, plan_joint
from dataplan_env.household import load_household
from dataplan_env.symbolic.facts import initial_fluents
from dataplan_env.symbolic.replay import applicable, apply
from dataplan_env.tasks import default_instance, family_ids, goal_for

HOUSEHOLDS = ("household-1", "household-2")
# Facts only human-only actions make (can-iron, can-slice, can-peel, can-light; see
# dataplan_env.symbolic.facts.CAPABILITIES).  No default instance needs a robot-only action: the robot's
# auto-vacuum is an alternative to the vacuum cleaner, which the human uses.
HUMAN_ONLY_FACTS = ("(ironed ", "(sliced ", "(peeled ", "(lit ")
BUDGET_S = 0.3  # anytime improvement per call: enough to exercise it, short enough for the suite



def _replay_ok(household_name, plan) -> None:
    h = load_household(household_name)
    g = grounding(h, plan.actors)
    state = g.state_of(initial_fluents(h, plan.actors) | set(plan.goal.incidents))
    for step in sorted(plan.steps, key=lambda s: s.index):
        assert applicable(step.action, state), step.action.name
        state = apply(step.action, state)
    assert all(g.index[f] in state for f in plan.goal.facts)


@pytest.mark.parametrize("household_name", HOUSEHOLDS)
@pytest.mark.parametrize("family", family_ids())
def test_family_jointly_and_alone(household_name: str, family: str, tmp_path: Path) -> None:
    h = load_household(household_name)
    task = default_instance(h, family)
    joint = plan_joint(h, [task], budget_s=BUDGET_S, save_dir=tmp_path / "joint")
    assert joint.solved, joint.message
    cost_line = (tmp_path / "joint" / "plan.txt").read_text().splitlines()[-1]
    tenths = int(cost_line.split("=")[1].split()[0])
    assert f"Value: {tenths}" in validate_with_val(tmp_path / "joint")
    assert joint.validation is not None and joint.validation.valid
    _replay_ok(household_name, joint)
    for s in joint.steps:  # each actor does one thing at a time; predecessors end first
        assert all(joint.steps[p].end <= s.start + 1e-9 for p in s.predecessors)
    for actor in ("robot", "human"):
        mine = sorted(joint.schedule.for_actor(actor), key=lambda s: s.start)
        assert all(a.end <= b.start + 1e-9 for a, b in itertools.pairwise(mine))
    assert joint.makespan <= joint.cost_s + 1e-6

    for actor in ("human", "robot"):
        alone = plan_joint(h, [task], actors=(actor,), budget_s=BUDGET_S, save_dir=tmp_path / actor)
        needs_human = any(f.startswith(HUMAN_ONLY_FACTS) for f in goal_for(h, [task], initial_fluents(h)).facts)
        if actor == "robot" and needs_human:
            assert not alone.solved
            assert "can never make" in alone.message
            assert any(f in alone.message for f in HUMAN_ONLY_FACTS), alone.message
            assert {p.name for p in (tmp_path / actor).iterdir()} == {"domain.pddl", "problem.pddl", "status.txt"}
            continue
        assert alone.solved, f"{actor} alone: {alone.message}"
        validate_with_val(tmp_path / actor)
        assert {s.actor for s in alone.steps} <= {actor}
        _replay_ok(household_name, alone)
        assert alone.makespan == pytest.approx(alone.cost_s, abs=0.11)  # one actor: no parallelism
