"""The env's precomputed tables say the same as the grounding they come from."""

from __future__ import annotations

import numpy as np
import pytest

from dataplan_env.env.compiled import _net_effects, compiled_for
from dataplan_env.household import load_household
from dataplan_env.symbolic.domain import load_domain, schema_names


@pytest.fixture(scope="module")
def compiled():
    return compiled_for(load_household("household-1"), "HFAS")


def test_schema_names_read_off_the_text_match_the_parsed_domain(compiled) -> None:
    parsed = tuple(s.name for s in load_domain().schemas)
    assert schema_names(load_domain().text) == parsed == compiled.schemas
    assert "move" in parsed and len(parsed) > 10


def test_fact_changes_equal_the_per_fact_reader_lists(compiled) -> None:
    n, n_robot = len(compiled.actions), compiled.count["robot"]
    both = 0
    for f in range(compiled.n_facts):
        expected = np.zeros(n, dtype=np.int32)
        np.subtract.at(expected, compiled.pos_users[f], 1)
        np.add.at(expected, compiled.neg_users[f], 1)
        got = np.zeros(n, dtype=np.int32)
        for where, row in compiled.fact_change[f]:  # the change when f becomes true (the episode subtracts it
            got[where] += row                      # when f becomes false)
            assert where.stop <= n_robot or where.start >= n_robot  # one actor's actions per segment
        assert np.array_equal(got, expected), compiled.grounding.facts[f]
        both += len(compiled.fact_change[f]) == 2
    assert both > 100  # facts both actors read (an item's place) get one segment each


def test_net_effects_are_the_deletes_then_the_adds(compiled) -> None:
    truth = np.zeros(compiled.n_facts, dtype=bool)
    rng = np.random.default_rng(3)
    for i in rng.choice(len(compiled.actions), size=400, replace=False):
        a = compiled.actions[i]
        truth[:] = rng.random(compiled.n_facts) < 0.5
        expected = truth.copy()
        expected[list(a.delete)] = False
        expected[list(a.add)] = True
        for f, value in compiled.effects[i]:
            truth[f] = value
        assert np.array_equal(truth, expected), a.name
    fake = type(compiled.actions[0])("x", "x", ("robot",), (), (), (1, 2), (2, 3), ("x", ()))
    assert _net_effects(fake) == ((3, False), (1, True), (2, True))  # a fact both deleted and added ends true


def test_conflict_and_interference_tables_are_shared_and_agree(compiled) -> None:
    again = compiled_for(load_household("household-1"), "HFAS")
    assert again is compiled
    r = compiled.internal("robot", 1)
    local = compiled.interference(r, "human")
    assert np.array_equal(compiled.blocked_slots(r, "human"), local + 1)
    for k in range(compiled.count["human"]):
        assert compiled.conflict(r, compiled.internal("human", k + 1)) == (k in set(local.tolist()))
