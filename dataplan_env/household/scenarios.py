"""Read a household file's ``[[routines]]`` and ``[[scenarios]]`` into :class:`~.model.Routine` and
:class:`~.model.Scenario` values.

Checked here: the keys of each entry, the type of every field, ``time_of_day`` as ``HH:MM``, unique
ids, task ids of known task families, a ``situation`` naming the household's own objects and rooms,
and for a preference change an ``after`` that names an anticipation scenario at an earlier time.
"""

from __future__ import annotations

import re
import tomllib
from collections.abc import Mapping
from dataclasses import replace
from functools import lru_cache
from typing import Any

from dataplan_env import paths
from dataplan_env.household.model import SCENARIO_KINDS, Household, Routine, Scenario, Situation
from dataplan_env.household.reader import Reader
from dataplan_env.names import did_you_mean

__all__ = ["ROUTINE_KEYS", "SCENARIO_KEYS", "with_scenarios"]

ROUTINE_KEYS = ("id", "time_of_day", "description", "tasks")
SCENARIO_KEYS = {
    "anticipation": ("id", "kind", "time_of_day", "just_done", "description", "requirements", "situation",
                     "expected", "expected_source"),
    "preference-change": ("id", "kind", "time_of_day", "after", "utterance", "expected", "expected_source"),
}
_ALL_SCENARIO_KEYS = tuple(dict.fromkeys(k for keys in SCENARIO_KEYS.values() for k in keys))
_CLOCK = re.compile(r"([01]\d|2[0-3]):[0-5]\d")


@lru_cache(maxsize=1)
def _families() -> tuple[str, ...]:
    with open(paths.assets_dir() / "tasks.toml", "rb") as f:
        return tuple(tomllib.load(f)["families"])


def _clock(r: Reader, table: Mapping[str, Any], where: str) -> str:
    value = r.text(table, "time_of_day", where)
    if not _CLOCK.fullmatch(value):
        raise r.fail(where, f"'time_of_day' must be a 24-hour clock \"HH:MM\", got {value!r}")
    return value


def _tasks(r: Reader, table: Mapping[str, Any], key: str, where: str, *, allow_single: bool = False) -> tuple[str, ...]:
    """Task instance ids (``family/param/...``) of known families."""
    tasks = r.names(table, key, where, allow_single=allow_single)
    families = _families()
    for task in tasks:
        family = task.split("/")[0]
        if family not in families:
            raise r.fail(where, f"'{key}' names unknown task '{task}'.{did_you_mean(family, families)}")
    return tasks


def _routine(r: Reader, table: Mapping[str, Any], n: int) -> Routine:
    where = f"routines[{n}]"
    rid = r.text(table, "id", where)
    where = f"routines[{n}] '{rid}'"
    return Routine(id=rid, time_of_day=_clock(r, table, where), description=r.text(table, "description", where, ""),
                   tasks=_tasks(r, table, "tasks", where))


def _scenario(r: Reader, table: Mapping[str, Any], n: int, household: Household) -> Scenario:
    where = f"scenarios[{n}]"
    sid = r.text(table, "id", where)
    where = f"scenarios[{n}] '{sid}'"
    kind = r.choice(r.text(table, "kind", where), SCENARIO_KINDS, where, "scenario kind")
    r.table(table, where, SCENARIO_KEYS[kind])
    common: dict[str, Any] = {"id": sid, "kind": kind, "time_of_day": _clock(r, table, where),
              "expected": _tasks(r, table, "expected", where),
              "expected_source": r.text(table, "expected_source", where, "")}
    if kind == "preference-change":
        return Scenario(**common, after=r.text(table, "after", where), utterance=r.text(table, "utterance", where))
    situation = table.get("situation", {})
    r.table(situation, f"{where} situation")
    for key in situation:
        r.names(situation, key, f"{where} situation")
    return Scenario(
        **common,
        description=r.text(table, "description", where, ""),
        just_done=_tasks(r, table, "just_done", where, allow_single=True),
        requirements=r.names(table, "requirements", where),
        situation=Situation.from_mapping(situation, household, f"{where} situation", source=r.source),
    )


def _check_predecessors(r: Reader, scenarios: tuple[Scenario, ...]) -> None:
    by_id: dict[str, Scenario] = {}
    for s in scenarios:
        if s.id in by_id:
            raise r.fail(f"scenario '{s.id}'", "id already used by another scenario; ids must be unique")
        by_id[s.id] = s
    openings = [s.id for s in scenarios if s.kind == "anticipation"]
    for s in scenarios:
        if s.after is None:
            continue
        where = f"scenario '{s.id}'"
        base = by_id.get(s.after)
        if base is None or base.kind != "anticipation":
            raise r.fail(where, f"'after' must name an anticipation scenario, got '{s.after}'."
                                f"{did_you_mean(s.after, openings)}")
        if s.minutes < base.minutes:
            raise r.fail(where, f"the preference change at {s.time_of_day} comes before the scenario it "
                                f"interrupts ('{base.id}' at {base.time_of_day}); fix one of the times")


def with_scenarios(household: Household, data: Mapping[str, Any], r: Reader) -> Household:
    """``household`` with the routines and scenarios of the file's ``data``, validated."""
    routines = tuple(_routine(r, t, n) for n, t in enumerate(r.entries(data, "routines", ROUTINE_KEYS, False)))
    seen: set[str] = set()
    for routine in routines:
        if routine.id in seen:
            raise r.fail(f"routine '{routine.id}'", "id already used by another routine; ids must be unique")
        seen.add(routine.id)
    tables = r.entries(data, "scenarios", _ALL_SCENARIO_KEYS, False)
    scenarios = tuple(_scenario(r, t, n, household) for n, t in enumerate(tables))
    _check_predecessors(r, scenarios)
    return replace(household, routines=routines, scenarios=scenarios)
