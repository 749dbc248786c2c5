"""The problem writer is deterministic and matches its golden files.

Regenerate after a deliberate change with ``DATAPLAN_REGEN_GOLDEN=1 pytest tests/test_problem_writer.py``
and review the diff: it shows exactly what changed in the PDDL a user would see.
"""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from dataplan_agent.planning import durations_table, grounding
from dataplan_agent.planning.problem import write_problem
from dataplan_env.household import load_household
from dataplan_env.symbolic.facts import initial_fluents
from dataplan_env.tasks import goal_for, instance_by_id

GOLDEN = Path(__file__).parent / "golden"
CASES = [
    ("household-1", ("robot", "human"), "HFAS", ("serve_drink/juice", "prepare_clothes/office")),
    ("household-2", ("human",), "AFHS", ("extinguish_fire", "wash_dishes")),
]


def _problem(household_name: str, actors: tuple[str, ...], setting: str, tasks: tuple[str, ...]) -> str:
    h = load_household(household_name)
    state = initial_fluents(h, actors)
    goal = goal_for(h, [instance_by_id(h, t) for t in tasks], state)
    return write_problem(grounding(h, actors), state | set(goal.incidents), goal.facts,
                         durations_table(h, actors, setting))


@pytest.mark.parametrize("household_name, actors, setting, tasks", CASES)
def test_golden(household_name: str, actors: tuple[str, ...], setting: str, tasks: tuple[str, ...]) -> None:
    text = _problem(household_name, actors, setting, tasks)
    path = GOLDEN / f"{household_name}_{'-'.join(actors)}_{setting}.pddl"
    if os.environ.get("DATAPLAN_REGEN_GOLDEN"):
        path.write_text(text)
    assert text == path.read_text()
    assert text == _problem(household_name, actors, setting, tasks)  # deterministic within a run


def test_single_actor_problem_mentions_no_other_actor() -> None:
    text = _problem("household-2", ("human",), "AFHS", ("extinguish_fire",))
    assert " robot" not in text
    assert "(on-fire oven)" in text or "(on-fire stove)" in text  # the incident is part of the init
