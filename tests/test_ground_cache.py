"""The grounding cached on disk (keyed by domain text, household fingerprint and actors, verified on read)
and the grounding limits (operator cap, deadline) that make a huge household fail fast."""

from __future__ import annotations

import dataclasses
import json
import logging
from pathlib import Path

import pytest

from dataplan_env.household import load_household
from dataplan_env.symbolic import ground as G
from dataplan_env.symbolic import ground_cache


@pytest.fixture
def fresh_cache(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    monkeypatch.setenv("DATAPLAN_CACHE_DIR", str(tmp_path))
    monkeypatch.setattr(G, "_CACHE", {})
    return tmp_path


def test_grounding_round_trips_through_the_disk_cache(fresh_cache: Path) -> None:
    h = load_household("household-2")
    built = G.grounding_of(h, ("human",))
    (path,) = fresh_cache.glob("grounding-*.json")
    G._CACHE.clear()
    loaded = G.grounding_of(h, ("human",))
    assert loaded is not built
    assert (loaded.facts, loaded.actions, loaded.statics, loaded.objects) == (
        built.facts, built.actions, built.statics, built.objects)
    assert json.loads(path.read_text())["key"] == ground_cache._key(built.domain_text, h.fingerprint, ("human",))


def test_other_household_content_gets_its_own_entry(fresh_cache: Path) -> None:
    h = load_household("household-2")
    G.grounding_of(h, ("human",))
    G.grounding_of(h, ("robot",))
    assert len(list(fresh_cache.glob("grounding-*.json"))) == 2


@pytest.mark.parametrize("damage", [b"\xff\xfe\x00", b'{"key": "nope"}', b'{"key": "KEY", "facts": [],'])
def test_a_bad_cache_file_is_reported_and_recomputed(fresh_cache: Path, damage: bytes,
                                                     caplog: pytest.LogCaptureFixture) -> None:
    h = load_household("household-2")
    built = G.grounding_of(h, ("human",))
    (path,) = fresh_cache.glob("grounding-*.json")
    path.write_bytes(damage.replace(b"KEY", json.loads(path.read_text())["key"].encode()))
    G._CACHE.clear()
    with caplog.at_level(logging.WARNING):
        again = G.grounding_of(h, ("human",))
    assert str(path) in caplog.text and "recomputing" in caplog.text
    assert again.actions == built.actions
    assert json.loads(path.read_text())["key"]  # rewritten


def test_a_cache_with_an_out_of_range_fact_is_rejected(fresh_cache: Path) -> None:
    h = load_household("household-2")
    G.grounding_of(h, ("human",))
    (path,) = fresh_cache.glob("grounding-*.json")
    data = json.loads(path.read_text())
    data["actions"][0][2] = [10 ** 9]
    path.write_text(json.dumps(data))
    G._CACHE.clear()
    assert ground_cache.load(h, ("human",)) is None


def test_operator_cap_fails_fast_with_a_fix() -> None:
    h = load_household("household-1")
    with pytest.raises(G.GroundingLimitError, match=r"more than 100 operators.*Fix:"):
        G.ground(h, ("robot", "human"), max_operators=100)


def test_deadline_fails_fast_with_a_fix() -> None:
    h = load_household("household-1")
    with pytest.raises(G.GroundingLimitError, match=r"took more than 0\.001 s.*DATAPLAN_GROUNDING_LIMIT_S"):
        G.ground(h, ("robot", "human"), deadline_s=0.001)


def test_a_household_with_many_objects_fails_within_the_time_limit(fresh_cache: Path) -> None:
    import time

    h = load_household("household-1")
    many = dataclasses.replace(h, items=h.items + tuple(
        dataclasses.replace(h.items[0], name=f"{h.items[0].name}_copy{k}") for k in range(3000)))
    t0 = time.perf_counter()
    with pytest.raises(G.GroundingLimitError):
        G.grounding_of(many, ("robot", "human"), deadline_s=1.0)
    assert time.perf_counter() - t0 < 5.0


def test_bundled_households_ground_whatever_the_bound(fresh_cache: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv(G.GROUNDING_LIMIT_ENV, "0.001")
    h = load_household("household-2")
    assert G.is_bundled(h) and G.grounding_limit_s(h) is None
    assert len(G.grounding_of(h, ("human",)).actions) > 1000  # a cold cache: grounded now, not refused


def test_user_files_get_a_bound_that_scales_with_their_size(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv(G.GROUNDING_LIMIT_ENV, raising=False)
    monkeypatch.setattr(G, "_CACHE", {})
    monkeypatch.setenv("DATAPLAN_CACHE_DIR", str(tmp_path / "cache"))
    source = load_household("household-1").source
    assert source is not None
    copy = tmp_path / "my-house.toml"
    copy.write_text(source.read_text())
    mine = load_household(copy)
    assert not G.is_bundled(mine)
    assert G.grounding_limit_s(mine) == pytest.approx(10.0 + 0.5 * len(mine.items))
    monkeypatch.setenv(G.GROUNDING_LIMIT_ENV, "120")
    assert G.grounding_limit_s(mine) == 120.0
    monkeypatch.setenv(G.GROUNDING_LIMIT_ENV, "0")
    assert G.grounding_limit_s(mine) is None
    monkeypatch.setenv(G.GROUNDING_LIMIT_ENV, "soon")
    with pytest.raises(ValueError, match=r"DATAPLAN_GROUNDING_LIMIT_S='soon' is not a number"):
        G.grounding_limit_s(mine)
    monkeypatch.setenv(G.GROUNDING_LIMIT_ENV, "0.001")
    with pytest.raises(G.GroundingLimitError, match=r"took more than 0\.001 s.*DATAPLAN_GROUNDING_LIMIT_S"):
        G.grounding_of(mine)
