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
from typing import Any

from dataplan_env.env.config import Interrupt
from dataplan_env.household import Household, HouseholdError
from dataplan_env.names import did_you_mean


@dataclass(frozen=True)
class ScenarioSetup:
    scenario: str
    situation: Mapping[str, tuple[str, ...]]
    tasks: tuple[str, ...]
    interrupts: tuple[Interrupt, ...]


def _minutes(clock: str) -> int:
    hours, minutes = clock.split(":")
    return int(hours) * 60 + int(minutes)


def scenario_setup(household: Household, scenario_id: str) -> ScenarioSetup:
    """The situation, tasks and interrupts of ``scenario_id``; an unknown id lists the valid ones."""
    scenarios = {s.get("id"): s for s in household.scenarios}
    if not scenarios:
        raise HouseholdError(f"{household.name} defines no [[scenarios]]; pass tasks=[...] instead")
    if scenario_id not in scenarios:
        raise HouseholdError(f"{household.name} has no scenario '{scenario_id}'."
                             f"{did_you_mean(scenario_id, [str(k) for k in scenarios])}")
    s = scenarios[scenario_id]
    if s.get("kind") == "preference-change":
        base = scenarios[s["after"]]
        delay = (_minutes(s["time_of_day"]) - _minutes(base["time_of_day"])) * 60.0
        if delay < 0:
            raise HouseholdError(f"{household.name}: preference change '{scenario_id}' at {s['time_of_day']} "
                                 f"comes before the scenario it interrupts ('{s['after']}' at "
                                 f"{base['time_of_day']}); fix one of the times")
        interrupt = Interrupt(delay, s["utterance"], tuple(s["expected"]))
        return ScenarioSetup(scenario_id, _situation(base), tuple(base["expected"]), (interrupt,))
    return ScenarioSetup(scenario_id, _situation(s), tuple(s["expected"]), ())


def _situation(s: Mapping[str, Any]) -> dict[str, tuple[str, ...]]:
    return {k: tuple(v) for k, v in dict(s.get("situation", {})).items()}
