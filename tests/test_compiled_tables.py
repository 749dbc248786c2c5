"""The env's precomputed tables say the same as the grounding they come from."""

from __future__ import annotations

import numpy as np
import pytest

from dataplan_env.env.compiled import compiled_for
from dataplan_env.household import load_household
from dataplan_env.symbolic.domain import load_domain, schema_names


@pytest.fixture(scope="module")
def compiled():
    return compiled_for(load_household("household-1"), "HFAS")


def test_schema_names_read_off_the_text_match_the_parsed_domain(compiled) -> None:
    parsed = tuple(s.name for s in load_domain().schemas)
    assert schema_names(load_domain().text) == parsed == compiled.schemas
    assert "move" in parsed and len(parsed) > 10


def test_dense_rows_equal_the_per_fact_reader_lists(compiled) -> None:
    n = len(compiled.actions)
    dense = [f for f, d in enumerate(compiled.dense_change) if d is not None]
    assert dense  # the hand counts at least
    assert any("hands-free" in compiled.grounding.facts[f] for f in dense)
    for f in range(compiled.n_facts):
        expected = np.zeros(n, dtype=np.int32)
        np.subtract.at(expected, compiled.pos_users[f], 1)
        np.add.at(expected, compiled.neg_users[f], 1)
        if compiled.dense_change[f] is None:
            continue
        lo, row = compiled.dense_change[f]
        got = np.zeros(n, dtype=np.int32)
        got[lo: lo + row.size] = row
        assert np.array_equal(got, expected), compiled.grounding.facts[f]


def test_conflict_and_interference_tables_are_shared_and_agree(compiled) -> None:
    again = compiled_for(load_household("household-1"), "HFAS")
    assert again is compiled
    r = compiled.internal("robot", 1)
    local = compiled.interference(r, "human")
    assert np.array_equal(compiled.blocked_slots(r, "human"), local + 1)
    for k in range(compiled.count["human"]):
        assert compiled.conflict(r, compiled.internal("human", k + 1)) == (k in set(local.tolist()))
