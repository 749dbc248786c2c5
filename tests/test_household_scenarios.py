"""Typed routines and scenarios: the loader builds Routine/Scenario values and names bad fields."""

from __future__ import annotations

import tomllib
from collections.abc import Callable
from typing import Any

import pytest

from dataplan_env import paths
from dataplan_env.household import (
    HouseholdError,
    Routine,
    Scenario,
    Situation,
    load_household,
    parse_household,
)


def raw(name: str = "household-1") -> dict[str, Any]:
    with open(paths.household_path(name), "rb") as f:
        return tomllib.load(f)


def error(change: Callable[[dict[str, Any]], object], name: str = "household-1") -> str:
    data = raw(name)
    change(data)
    with pytest.raises(HouseholdError) as info:
        parse_household(data, source="broken.toml")
    message = str(info.value)
    assert message.startswith("broken.toml: ") and "\n" not in message
    return message


def scenario(data: dict[str, Any], sid: str) -> dict[str, Any]:
    return next(s for s in data["scenarios"] if s["id"] == sid)


def test_loader_builds_typed_values() -> None:
    h = load_household("household-1")
    assert all(isinstance(r, Routine) for r in h.routines)
    office = h.scenario("h1-morning-office")
    assert isinstance(office, Scenario) and office.kind == "anticipation"
    assert office.just_done == ("prepare_food/breakfast/toast",)
    assert office.situation == Situation(dirty=("office_clothes",))
    assert office.minutes == 7 * 60 + 30
    guests = h.scenario("h1-guests")
    assert guests.after == "h1-evening" and guests.utterance == "Guests are coming over tonight."
    assert guests.situation.empty and guests.just_done == ()


def test_predecessor_is_resolved_in_one_place() -> None:
    h = load_household("household-1")
    assert h.predecessor("h1-evening") is None
    assert h.predecessor("h1-guests") == h.scenario("h1-evening")
    assert h.opening_scenario("h1-guests") is h.scenario("h1-evening")
    assert h.opening_scenario("h1-evening") is h.scenario("h1-evening")
    with pytest.raises(HouseholdError, match="no scenario 'h1-gusts'.*h1-guests"):
        h.predecessor("h1-gusts")


def test_as_dict_round_trips_the_authored_fields() -> None:
    data = raw()
    h = load_household("household-1")
    for table in data["scenarios"]:
        out = h.scenario(table["id"]).as_dict()
        just_done = table.get("just_done")
        expected = {**table, **({"just_done": [just_done]} if just_done else {})}
        assert out == expected, table["id"]


@pytest.mark.parametrize(
    ("change", "needles"),
    [
        (lambda d: d["scenarios"][0].pop("id"), ["scenarios[0]", "missing key 'id'"]),
        (lambda d: d["scenarios"][0].update(id=5), ["scenarios[0]", "'id' must be a string", "5"]),
        (lambda d: d["scenarios"][0].update(just_done=42),
         ["scenarios[0] 'h1-morning-office'", "'just_done' must be a list of strings", "42"]),
        (lambda d: d["scenarios"][0].update(just_done=["cook_the_moon"]),
         ["'just_done' names unknown task 'cook_the_moon'"]),
        (lambda d: d["scenarios"][0].update(kind="anticipate"),
         ["unknown scenario kind 'anticipate'", "anticipation"]),
        (lambda d: d["scenarios"][0].update(time_of_day="7:30pm"), ["'time_of_day'", "HH:MM", "7:30pm"]),
        (lambda d: d["scenarios"][0].update(situation={"dirty": "office_clothes"}),
         ["situation", "'dirty' must be a list of strings"]),
        (lambda d: d["scenarios"][0].update(situation={"dirty": ["moon"]}),
         ["situation", "'dirty' names 'moon'"]),
        (lambda d: d["scenarios"][0].update(situation={"dirtyy": []}), ["unknown key 'dirtyy'", "dirty"]),
        (lambda d: d["scenarios"][0].update(requirements="the office clothes are dirty"),
         ["'requirements' must be a list of strings"]),
        (lambda d: d["scenarios"][0].update(utterance="hello"),
         ["scenarios[0]", "unknown key 'utterance'"]),
        (lambda d: scenario(d, "h1-guests").update(after="h1-guests"),
         ["scenario 'h1-guests'", "'after' must name an anticipation scenario"]),
        (lambda d: scenario(d, "h1-guests").update(after="h1-evenin"),
         ["'after' must name an anticipation scenario", "h1-evening"]),
        (lambda d: scenario(d, "h1-guests").pop("utterance"), ["'h1-guests'", "missing key 'utterance'"]),
        (lambda d: scenario(d, "h1-guests").update(time_of_day="18:00"),
         ["comes before the scenario it interrupts", "h1-evening"]),
        (lambda d: d["scenarios"][1].update(id="h1-morning-office"), ["id already used"]),
        (lambda d: d["scenarios"][0].update(expected={"a": 1}), ["'expected' must be a list of strings"]),
        (lambda d: d["routines"][0].update(tasks=7), ["routines[0] 'weekday-morning'", "'tasks' must be a list"]),
        (lambda d: d["routines"][0].update(time_of_day=700), ["'time_of_day' must be a string", "700"]),
        (lambda d: d["routines"][1].update(id="weekday-morning"), ["routine 'weekday-morning'", "id already used"]),
        (lambda d: d.update(scenarios={"id": "x"}), ["'scenarios' must be an array of tables"]),
        (lambda d: d["scenarios"].append("h1-more"), ["scenarios[10]", "must be a table"]),
    ],
)
def test_bad_scenarios_and_routines_name_file_entry_and_field(
    change: Callable[[dict[str, Any]], object], needles: list[str]
) -> None:
    message = error(change)
    for needle in needles:
        assert needle in message, (needle, message)


def test_a_file_without_scenarios_still_loads_and_says_so_when_asked() -> None:
    data = raw()
    del data["scenarios"], data["routines"]
    h = parse_household(data, source="bare.toml")
    assert h.scenarios == () and h.routines == ()
    with pytest.raises(HouseholdError, match="defines no \\[\\[scenarios\\]\\]"):
        h.scenario("h1-evening")
