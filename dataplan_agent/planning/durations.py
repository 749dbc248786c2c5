"""The planner's costs: the durations table of a (household, actors, setting) and its costed operators.

The table is the env's (:mod:`dataplan_env.symbolic.durations`): operator index -> tenths of a second
(Fast Downward's integer costs) and seconds (the schedules').  The operators come from memory, else
from the planning-state file (:mod:`dataplan_agent.planning.state`, which also primes the grounding, the
table, the mutex groups and the SAS encoding), else from the grounding and the table's own caches.
"""

from __future__ import annotations

from dataplan_agent.planning import state
from dataplan_env.costs import check_setting
from dataplan_env.household import Household
from dataplan_env.symbolic.durations import Durations, durations_for
from dataplan_env.symbolic.ground import grounding_of
from dataplan_env.symbolic.task import GroundOperator

__all__ = ["costed_operators", "durations_table"]

_Key = tuple[str, tuple[str, ...], str]
_OPERATORS: dict[_Key, tuple[GroundOperator, ...]] = {}


def costed_operators(household: Household, actors: tuple[str, ...], setting: str) -> tuple[GroundOperator, ...]:
    """The grounding's operators with their integer costs (tenths of a second) under ``setting``."""
    key = (household.fingerprint, actors, setting)
    found = _OPERATORS.get(key)
    if found is None:
        check_setting(setting)  # before a fresh grounding
        found = state.load(household, actors, setting)
        if found is None:
            g = grounding_of(household, actors)
            table = durations_for(household, g, setting)
            found = tuple(GroundOperator(a.name, a.pre_pos, a.pre_neg, a.add, a.delete, c)
                          for a, c in zip(g.actions, table.tenths, strict=True))
        _OPERATORS[key] = found
    return found


def durations_table(household: Household, actors: tuple[str, ...], setting: str) -> Durations:
    """The durations table of ``household`` grounded for ``actors`` under ``setting``."""
    costed_operators(household, actors, setting)  # a fresh process reads the table from the planning state
    return durations_for(household, grounding_of(household, actors), setting)
