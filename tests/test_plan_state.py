"""The planning-state file: one marshal file per (household, actors, setting) that primes the grounding,
the integer costs, the mutex groups and the rendered SAS operators, so that a fresh process plans
without JSON decoding, travel distances or re-rendering; a bad file is reported and rewritten."""

from __future__ import annotations

import io
import logging
import marshal
from contextlib import redirect_stdout
from pathlib import Path

import pytest

from dataplan_agent.cli import build_parser
from dataplan_agent.fast_downward import operator_encoding
from dataplan_agent.fast_downward.encoding import write_sas_mv
from dataplan_agent.planning import DEFAULT_BUDGET_S, plan_joint, subplans
from dataplan_agent.planning import durations as plan_durations
from dataplan_agent.planning import search as plan_search
from dataplan_agent.planning import state as plan_state
from dataplan_env import layout
from dataplan_env.env.compiled import compile_household
from dataplan_env.household import load_household
from dataplan_env.symbolic import durations as env_durations
from dataplan_env.symbolic import ground as G
from dataplan_env.symbolic.facts import initial_fluents
from dataplan_env.symbolic.task import GroundTask

ACTORS = ("robot", "human")
TASKS = ["prepare_food/breakfast/boiled_eggs", "serve_drink/coffee"]


@pytest.fixture
def fresh_state(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """Empty in-memory caches and a planning-state folder of its own (the other disk caches are shared)."""
    monkeypatch.setattr(plan_state, "_path", lambda key: tmp_path / f"planstate-{key[:32]}.marshal")
    forget(monkeypatch)
    return tmp_path


def forget(monkeypatch: pytest.MonkeyPatch) -> None:
    """A fresh process's memory: nothing grounded, costed, encoded or known about mutex groups."""
    monkeypatch.setattr(plan_durations, "_OPERATORS", {})
    monkeypatch.setattr(subplans, "_FOUND", {})
    monkeypatch.setattr(env_durations, "_TABLES", {})
    monkeypatch.setattr(plan_state, "_ON_DISK", set())
    monkeypatch.setattr(G, "_CACHE", {})
    monkeypatch.setattr(plan_search, "_INVARIANTS", {})
    monkeypatch.setattr(operator_encoding, "_entries", [])


def _sas_text(household, setting: str = "HFAS") -> str:
    ops = plan_durations.costed_operators(household, ACTORS, setting)
    g = G.grounding_of(household, ACTORS)
    groups, mutexes, order = plan_search.known_invariants(household, ACTORS)
    init = g.state_of(initial_fluents(household, ACTORS))
    goal = (g.index["(at mug_1 dining_table)"],) if "(at mug_1 dining_table)" in g.index else (len(g.facts) - 1,)
    return write_sas_mv(GroundTask(g.facts, init, goal, (), ops), groups, mutexes, order=order).text


def test_the_state_file_round_trips(fresh_state: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    h = load_household("household-1")
    computed = plan_joint(h, TASKS, alias="lama-first")
    (path,) = fresh_state.glob("planstate-*.marshal")
    ops = plan_durations.costed_operators(h, ACTORS, "HFAS")
    table = env_durations.durations_for(h, G.grounding_of(h, ACTORS), "HFAS")
    g = G.grounding_of(h, ACTORS)
    inv = plan_search.known_invariants(h, ACTORS)
    text = _sas_text(h)

    forget(monkeypatch)
    loaded_ops = plan_durations.costed_operators(h, ACTORS, "HFAS")  # reads the file only
    loaded_g = G.grounding_of(h, ACTORS)
    assert loaded_ops is not ops and loaded_ops == ops
    loaded_table = env_durations.durations_for(h, loaded_g, "HFAS")  # primed by the file, shared with the env
    assert loaded_table is not table and loaded_table.tenths == table.tenths
    assert loaded_table.seconds == table.seconds and [o.cost for o in ops] == list(table.tenths)
    assert (loaded_g.facts, loaded_g.actions, loaded_g.statics, loaded_g.objects, loaded_g.domain_text) == (
        g.facts, g.actions, g.statics, g.objects, g.domain_text)
    assert plan_search.known_invariants(h, ACTORS) == inv
    assert _sas_text(h) == text  # the pre-rendered operators give the very same SAS task
    again = plan_joint(h, TASKS, alias="lama-first")
    assert [s.action.name for s in again.steps] == [s.action.name for s in computed.steps]
    assert (again.cost_s, again.makespan) == (computed.cost_s, computed.makespan)
    assert marshal.loads(path.read_bytes())["key"] == plan_state.state_key(h, ACTORS, "HFAS")


def test_a_plan_from_the_state_file_never_looks_up_travel_distances(fresh_state: Path,
                                                                     monkeypatch: pytest.MonkeyPatch) -> None:
    h = load_household("household-2")
    computed = plan_joint(h, TASKS, alias="lama-first")
    forget(monkeypatch)

    def no_geometry(*args: object, **kwargs: object) -> None:
        raise AssertionError("travel distances looked up although every cost is cached")

    monkeypatch.setattr(layout, "travel_distances", no_geometry)
    again = plan_joint(h, TASKS, alias="lama-first")
    assert again.solved and [s.duration for s in again.steps] == [s.duration for s in computed.steps]
    compiled = compile_household(h, G.grounding_of(h, ACTORS), "HFAS")  # the env reads the same table
    local = {a.name: compiled.duration[i] for i, a in enumerate(compiled.actions)}
    assert [local[s.action.name] for s in again.steps] == [s.duration for s in again.steps]


def test_a_bad_state_file_is_reported_and_rewritten(fresh_state: Path, monkeypatch: pytest.MonkeyPatch,
                                                   caplog: pytest.LogCaptureFixture) -> None:
    h = load_household("household-2")
    plan_joint(h, TASKS, alias="lama-first")
    (path,) = fresh_state.glob("planstate-*.marshal")
    good = path.read_bytes()
    key = marshal.loads(good)["key"]
    for damage in (b"\x00not marshal", marshal.dumps({"key": "another key"}),
                   marshal.dumps({"key": key, "facts": (), "actions": (), "costs": (1,)})):
        path.write_bytes(damage)
        forget(monkeypatch)
        caplog.clear()
        with caplog.at_level(logging.WARNING):
            plan = plan_joint(h, TASKS, alias="lama-first")
        assert plan.solved
        assert str(path) in caplog.text and "recomputing" in caplog.text
        assert marshal.loads(path.read_bytes())["key"] == key  # rewritten


def test_the_key_names_household_actors_and_setting() -> None:
    h1, h2 = load_household("household-1"), load_household("household-2")
    keys = {plan_state.state_key(h, actors, setting) for h in (h1, h2) for actors in (ACTORS, ("robot",))
            for setting in ("HFAS", "AFHS")}
    assert len(keys) == 8


def test_plan_help_names_the_library_default_budget() -> None:
    out = io.StringIO()
    with redirect_stdout(out), pytest.raises(SystemExit):
        build_parser().parse_args(["plan", "--help"])
    assert f"(default {DEFAULT_BUDGET_S:g})" in " ".join(out.getvalue().split())
