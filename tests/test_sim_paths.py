"""The travel-distance cache stores the path behind every distance (so bodies follow the path their
cost came from) and a content digest verified on read (issue 11: damaged or edited caches)."""

from __future__ import annotations

import itertools
import json
import logging
import math

import pytest

from dataplan_env import geometry
from dataplan_env.geometry.collision import collision_model
from dataplan_env.geometry.distances import cache_file, cache_key
from dataplan_env.household import load_household
from dataplan_env.layout import approach_points, floor_plan

NAMES = ["fridge", "sink", "dining_table", "sofa", "charging_point"]  # across three rooms


@pytest.fixture(scope="module")
def setup():
    h = load_household("household-1")
    plan = floor_plan(h)
    pts = {n: p for n, p in approach_points(h, 0.3).items() if n in NAMES}
    return plan, pts


def test_paths_have_the_cached_lengths_and_are_collision_free(setup, tmp_path) -> None:
    plan, pts = setup
    dist = geometry.travel_distances(plan, pts, 0.3, 1, cache_dir=tmp_path)
    paths = geometry.travel_paths(plan, pts, 0.3, 1, cache_dir=tmp_path)
    model = collision_model(plan, 0.3)
    for a, b in itertools.permutations(NAMES, 2):
        poly = paths[(a, b)]
        assert poly[0] == pytest.approx(pts[a]) and poly[-1] == pytest.approx(pts[b])
        length = sum(math.dist(p, q) for p, q in itertools.pairwise(poly))
        assert length == pytest.approx(dist[(a, b)], rel=1e-9)
        assert all(model.segment_free(p[0], p[1], q[0], q[1]) for p, q in itertools.pairwise(poly))
        assert paths[(b, a)] == tuple(reversed(poly))
    assert any(len(paths[(a, b)]) > 2 for a, b in itertools.combinations(NAMES, 2))  # round a wall


def test_invalid_utf8_cache_is_reported_with_its_path_and_recomputed(setup, tmp_path, caplog) -> None:
    plan, pts = setup
    fresh = geometry.travel_distances(plan, pts, 0.3, 1, cache_dir=tmp_path)
    f = cache_file(tmp_path, cache_key(plan, pts, 0.3, 1))
    f.write_bytes(b"\xff\xfe{ not utf-8 \xc3\x28")
    with caplog.at_level(logging.WARNING, logger="dataplan_env.geometry.distances"):
        assert geometry.travel_distances(plan, pts, 0.3, 1, cache_dir=tmp_path) == fresh
    assert str(f) in caplog.text and "recomputing" in caplog.text
    assert json.loads(f.read_text(encoding="utf-8"))["digest"]  # rewritten, valid


def test_plausible_but_edited_distance_fails_the_digest_and_is_recomputed(setup, tmp_path, caplog) -> None:
    plan, pts = setup
    fresh = geometry.travel_distances(plan, pts, 0.3, 1, cache_dir=tmp_path)
    f = cache_file(tmp_path, cache_key(plan, pts, 0.3, 1))
    data = json.loads(f.read_text())
    data["matrix"][0][1] *= 0.9  # shorter, still a valid-looking number
    data["matrix"][1][0] *= 0.9
    f.write_text(json.dumps(data))
    with caplog.at_level(logging.WARNING, logger="dataplan_env.geometry.distances"):
        again = geometry.travel_distances(plan, pts, 0.3, 1, cache_dir=tmp_path)
    assert again == fresh
    assert str(f) in caplog.text


def test_cache_without_paths_from_an_older_version_is_upgraded(setup, tmp_path, caplog) -> None:
    plan, pts = setup
    fresh = geometry.travel_distances(plan, pts, 0.3, 1, cache_dir=tmp_path)
    f = cache_file(tmp_path, cache_key(plan, pts, 0.3, 1))
    data = json.loads(f.read_text())
    for k in ("paths", "digest", "format"):
        data.pop(k)
    f.write_text(json.dumps(data))
    with caplog.at_level(logging.WARNING, logger="dataplan_env.geometry.distances"):
        assert geometry.travel_distances(plan, pts, 0.3, 1, cache_dir=tmp_path) == fresh
    assert "no stored paths" in caplog.text
    assert "paths" in json.loads(f.read_text())
