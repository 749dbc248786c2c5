"""Scenarios from a household file's ``[[scenarios]]``: the situation, the true tasks, the interrupt.

* ``kind = "anticipation"``: the ``situation`` (state changes: dirty, uncharged, leftover,
  dirty_rooms, unavailable) is applied to the household and the human's true tasks are ``expected``.
* ``kind = "preference-change"``: the scenario named by ``after`` runs, and at the difference of the
  two ``time_of_day`` clocks (e.g. 19:00 -> 19:30 is 1800 s) the human says ``utterance`` and its
  true tasks become this scenario's ``expected``.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

from dataplan_env.env.config import Interrupt
from dataplan_env.household import Household, Situation


@dataclass(frozen=True)
class ScenarioSetup:
    scenario: str
    situation: Mapping[str, tuple[str, ...]]
    tasks: tuple[str, ...]
    interrupts: tuple[Interrupt, ...]


def scenario_setup(household: Household, scenario_id: str) -> ScenarioSetup:
    """The situation, tasks and interrupts of ``scenario_id``; an unknown id lists the valid ones."""
    s = household.scenario(scenario_id)
    base = household.predecessor(scenario_id)
    if base is None:
        return ScenarioSetup(scenario_id, _situation(s.situation), s.expected, ())
    delay = (s.minutes - base.minutes) * 60.0  # the loader checked that the change comes after its base
    interrupt = Interrupt(delay, s.utterance or "", s.expected)
    return ScenarioSetup(scenario_id, _situation(base.situation), base.expected, (interrupt,))


def _situation(situation: Situation) -> dict[str, tuple[str, ...]]:
    return {key: tuple(names) for key, names in situation.as_dict().items()}
