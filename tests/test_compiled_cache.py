"""The env's compiled tables on disk (:mod:`dataplan_env.env.compiled_cache`): read back, they equal the
tables built from the grounding; a file from other content, a damaged one or one whose code changed
is reported and rebuilt, never used."""

from __future__ import annotations

import logging

import numpy as np
import pytest

from dataplan_env import paths
from dataplan_env.env import compiled as C
from dataplan_env.env import compiled_cache
from dataplan_env.household import load_household
from dataplan_env.symbolic import ground
from dataplan_env.symbolic.durations import durations_for

SETTING = "HFAS"


@pytest.fixture()
def household():
    return load_household("household-1")


@pytest.fixture()
def cache_files(tmp_path, monkeypatch):
    """Compiled-table files go to a fresh folder (the grounding and distance caches stay where they are)."""
    monkeypatch.setattr(compiled_cache, "path_for", lambda key: tmp_path / f"compiled-{key[:32]}.npz")
    monkeypatch.setattr(C, "_COMPILED", {})
    return tmp_path


def fresh(household):
    g = ground.grounding_of(household)
    return C.from_tables(household, SETTING, g, durations_for(household, g, SETTING), C.build_tables(household, g))


def assert_same_tables(a: C.Compiled, b: C.Compiled) -> None:
    assert a.actions == b.actions and a.grounding.facts == b.grounding.facts
    assert a.grounding.objects == b.grounding.objects and a.grounding.statics == b.grounding.statics
    assert (a.offset, a.count, a.names, a.objects, a.schemas) == (b.offset, b.count, b.names, b.objects, b.schemas)
    assert (a.adds, a.deletes, a.effects, a.locks) == (b.adds, b.deletes, b.effects, b.locks)
    for name in ("duration", "pos_flat", "pos_owner", "neg_flat", "neg_owner", "schema_id", "pickup", "fact_names"):
        assert np.array_equal(getattr(a, name), getattr(b, name)), name
    for users in ("pos_users", "neg_users"):
        assert all(np.array_equal(x, y) for x, y in zip(getattr(a, users), getattr(b, users), strict=True)), users
    for x, y in zip(a.fact_change, b.fact_change, strict=True):
        assert len(x) == len(y)
        assert all(sx == sy and np.array_equal(rx, ry) for (sx, rx), (sy, ry) in zip(x, y, strict=True))
    r = a.internal("robot", 1)
    assert np.array_equal(a.blocked_slots(r, "human"), b.blocked_slots(r, "human"))


def test_tables_read_back_equal_the_ones_built(household, cache_files) -> None:
    built = C.compiled_for(household, SETTING)  # absent: built and stored
    assert len(list(cache_files.glob("compiled-*.npz"))) == 1
    C._COMPILED.clear()
    read = C.compiled_for(household, SETTING)
    assert read is not built
    assert_same_tables(read, built)
    assert_same_tables(read, fresh(household))
    g = ground.grounding_of(household)
    stored = compiled_cache.load(compiled_cache.key(household, SETTING, C.AGENTS, paths.domain_path().read_text()))
    again = compiled_cache.grounding_from(stored, household, g.domain_text)
    assert again.actions == g.actions and again.index == g.index and again.actors == g.actors
    assert int(stored["tenths"].sum()) == sum(durations_for(household, g, SETTING).tenths)


def test_a_file_from_other_content_is_reported_and_rebuilt(household, cache_files, caplog) -> None:
    C.compiled_for(household, SETTING)
    [path] = cache_files.glob("compiled-*.npz")
    other = C.compiled_for(load_household("household-2"), SETTING)  # its own file
    [other_path] = set(cache_files.glob("compiled-*.npz")) - {path}
    other_path.replace(path)  # household-2's tables where household-1's belong
    C._COMPILED.clear()
    with caplog.at_level(logging.WARNING):
        read = C.compiled_for(household, SETTING)
    assert "key mismatch" in caplog.text and str(path) in caplog.text
    assert read.household is household and len(read.actions) != len(other.actions)
    assert_same_tables(read, fresh(household))
    assert compiled_cache.load(compiled_cache.key(household, SETTING, C.AGENTS,
                                                  paths.domain_path().read_text())) is not None  # rewritten


@pytest.mark.parametrize("damage", ["truncated", "fact id out of range"])
def test_a_damaged_file_is_reported_and_rebuilt(household, cache_files, caplog, damage) -> None:
    C.compiled_for(household, SETTING)
    [path] = cache_files.glob("compiled-*.npz")
    if damage == "truncated":
        path.write_bytes(path.read_bytes()[:5000])
    else:
        with np.load(path, allow_pickle=False) as data:
            arrays = {k: data[k] for k in data.files}
        arrays["pos_flat"] = arrays["pos_flat"].copy()
        arrays["pos_flat"][7] = 10**6
        np.savez(path, **arrays)
    C._COMPILED.clear()
    with caplog.at_level(logging.WARNING):
        read = C.compiled_for(household, SETTING)
    assert "ignoring compiled-table cache" in caplog.text and str(path) in caplog.text
    assert_same_tables(read, fresh(household))


def test_the_key_follows_the_code_and_the_inputs(household, monkeypatch) -> None:
    domain = paths.domain_path().read_text()
    k = compiled_cache.key(household, SETTING, C.AGENTS, domain)
    assert k != compiled_cache.key(household, "AFHS", C.AGENTS, domain)
    assert k != compiled_cache.key(household, SETTING, C.AGENTS, domain + "\n; edited")
    assert k != compiled_cache.key(load_household("household-2"), SETTING, C.AGENTS, domain)
    monkeypatch.setattr(compiled_cache, "_sources_digest", lambda: "an edited interference.py")
    assert compiled_cache.key(household, SETTING, C.AGENTS, domain) != k
