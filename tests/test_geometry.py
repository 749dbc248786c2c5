"""Floor-plan geometry, OMPL paths and cached travel distances (dataplan_env.geometry).

The floor plan is built straight from assets/households/household-1.toml with tomllib, independent
of the household loader; query points are the places' approach points.
"""

from __future__ import annotations

import heapq
import itertools
import json
import math
import subprocess
import sys
import time
import tomllib
from pathlib import Path as FsPath

import pytest

from dataplan_env.geometry import (
    BlockedPointError,
    Box,
    Door,
    FloorPlan,
    NoPathError,
    Rect,
    Room,
    approach_point,
    blockers,
    default_cache_dir,
    is_free,
    plan_path,
    travel_distances,
    wall_segments,
)
from dataplan_env.geometry.distances import cache_file, cache_key

ROOT = FsPath(__file__).resolve().parents[1]
HOUSEHOLD = ROOT / "assets" / "households" / "household-1.toml"
ROBOT_R = 0.3
HUMAN_R = 0.25
# Approach points known to be blocked in household-1 (none since the dustbin moved off the toaster's); the
# test below fails if any other place becomes blocked.
KNOWN_BLOCKED: frozenset[str] = frozenset()
# A subset spread over all rooms, used where whole paths are checked densely.
SUBSET = ["fridge", "sink", "kitchen_cabinet", "dining_table", "closet", "sofa", "charging_point",
          "shelf", "washing_machine", "medicine_cabinet", "storage_shelf", "cleaning_cabinet"]


def build_plan(data: dict) -> FloorPlan:
    return FloorPlan(
        size=data["floor"]["size"],
        rooms=[Room(r["name"], Rect(*r["bounds"])) for r in data["rooms"]],
        doors=[Door(tuple(d["between"]), d["center"], d["width"]) for d in data["doors"]],
        obstacles=[Box(p["name"], p["center"], p["size"]) for p in data["places"] + data.get("obstacles", [])],
    )


@pytest.fixture(scope="module")
def data() -> dict:
    with HOUSEHOLD.open("rb") as f:
        return tomllib.load(f)


@pytest.fixture(scope="module")
def plan(data: dict) -> FloorPlan:
    return build_plan(data)


def approach_points(data: dict, radius: float) -> dict[str, tuple[float, float]]:
    return {p["name"]: approach_point(p["center"], p["size"], p["facing"], radius) for p in data["places"]}


@pytest.fixture(scope="module")
def robot_points(data: dict) -> dict[str, tuple[float, float]]:
    pts = approach_points(data, ROBOT_R)
    return {n: p for n, p in pts.items() if n not in KNOWN_BLOCKED}


def on_segment(p: tuple[float, float], seg, tol: float = 1e-9) -> bool:
    (x0, y0), (x1, y1) = seg
    (x, y) = p
    return (min(x0, x1) - tol <= x <= max(x0, x1) + tol and min(y0, y1) - tol <= y <= max(y0, y1) + tol
            and abs((x1 - x0) * (y - y0) - (y1 - y0) * (x - x0)) <= tol)


def dense_free(plan: FloorPlan, points, radius: float, step: float = 0.02) -> bool:
    for (x0, y0), (x1, y1) in itertools.pairwise(points):
        n = max(1, math.ceil(math.dist((x0, y0), (x1, y1)) / step))
        for k in range(n + 1):
            t = k / n
            if not is_free(plan, x0 + t * (x1 - x0), y0 + t * (y1 - y0), radius):
                return False
    return True


def grid_distances(plan: FloorPlan, source: tuple[float, float], radius: float, cell: float = 0.1):
    """8-connected grid shortest distances [m] from ``source`` over free cell centres (a yardstick).

    Returns a function giving the grid distance to a point (its nearest cell), plus the source leg.
    """
    nx, ny = round(plan.size[0] / cell), round(plan.size[1] / cell)
    free = [[is_free(plan, (i + 0.5) * cell, (j + 0.5) * cell, radius) for j in range(ny)] for i in range(nx)]

    def nearest(p):
        i0, j0 = int(p[0] / cell), int(p[1] / cell)
        cands = [(math.dist(p, ((i + 0.5) * cell, (j + 0.5) * cell)), i, j)
                 for i in range(i0 - 2, i0 + 3) for j in range(j0 - 2, j0 + 3)
                 if 0 <= i < nx and 0 <= j < ny and free[i][j]]
        return min(cands)

    d0, si, sj = nearest(source)
    dist = {(si, sj): d0}
    heap = [(d0, si, sj)]
    steps = [(di, dj, math.hypot(di, dj) * cell) for di in (-1, 0, 1) for dj in (-1, 0, 1) if di or dj]
    while heap:
        d, i, j = heapq.heappop(heap)
        if d > dist[i, j]:
            continue
        for di, dj, w in steps:
            a, b = i + di, j + dj
            if not (0 <= a < nx and 0 <= b < ny and free[a][b] and free[a][j] and free[i][b]):
                continue
            if d + w < dist.get((a, b), math.inf):
                dist[a, b] = d + w
                heapq.heappush(heap, (d + w, a, b))

    def to(p):
        e, i, j = nearest(p)
        return dist.get((i, j), math.inf) + e

    return to


def crossings(points, axis: int, value: float) -> list[float]:
    """Coordinates (along the other axis) where the polyline crosses the line ``axis == value``."""
    out = []
    for p, q in itertools.pairwise(points):
        a, b = p[axis] - value, q[axis] - value
        if (a < 0) != (b < 0):
            t = a / (a - b)
            out.append(p[1 - axis] + t * (q[1 - axis] - p[1 - axis]))
    return out


# --------------------------------------------------------------------------------------- shapes, walls
def test_walls_have_door_gaps_and_outer_boundary(plan: FloorPlan) -> None:
    segs = wall_segments(plan)
    for door in plan.doors:
        assert not any(on_segment(door.center, s) for s in segs), door.label
    # Points just beyond each door's ends are on a wall.
    (x, y0), (_, y1) = (4.0, 6.2 - 0.5), (4.0, 6.2 + 0.5)
    assert any(on_segment((x, y0 - 0.01), s) for s in segs) and any(on_segment((x, y1 + 0.01), s) for s in segs)
    assert any(on_segment((6.49, 2.5), s) for s in segs) and not any(on_segment((6.51, 2.5), s) for s in segs)
    total = sum(math.dist(a, b) for a, b in segs)
    outer = 2 * (10 + 8)
    inner = 4 + 6 + 8  # y=4 (0..4), y=2.5 (4..10), x=4 (0..8)
    assert total == pytest.approx(outer + inner - sum(d.width for d in plan.doors))
    # each shared edge once: no two segments overlap
    for i, (a, b) in enumerate(segs):
        for c, d in segs[i + 1:]:
            if (a[0] == b[0]) != (c[0] == d[0]):
                continue  # perpendicular segments may meet at a corner
            for t in (0.25, 0.5, 0.75):
                p = (c[0] + t * (d[0] - c[0]), c[1] + t * (d[1] - c[1]))
                assert not on_segment(p, (a, b)), ((a, b), (c, d))


def test_door_validation_names_door_and_rooms(plan: FloorPlan) -> None:
    rooms = plan.rooms
    with pytest.raises(ValueError, match=r"kitchen.*storeroom.*share no wall"):
        wall_segments(FloorPlan(plan.size, rooms, (Door(("kitchen", "storeroom"), (4.0, 3.0), 1.0),)))
    with pytest.raises(ValueError, match=r"door kitchen-livingroom.*not on the wall.*set its x to 4"):
        wall_segments(FloorPlan(plan.size, rooms, (Door(("kitchen", "livingroom"), (4.2, 6.0), 1.0),)))
    with pytest.raises(ValueError, match=r"runs past the end of the wall between 'kitchen' and 'livingroom'"):
        wall_segments(FloorPlan(plan.size, rooms, (Door(("kitchen", "livingroom"), (4.0, 4.2), 1.0),)))
    with pytest.raises(ValueError, match=r"unknown room 'kitchn'.*Did you mean 'kitchen'"):
        FloorPlan(plan.size, rooms, (Door(("kitchn", "livingroom"), (4.0, 6.0), 1.0),))
    with pytest.raises(ValueError, match="overlaps"):
        wall_segments(FloorPlan(plan.size, rooms, (Door(("kitchen", "livingroom"), (4.0, 6.0), 1.0),
                                                   Door(("kitchen", "livingroom"), (4.0, 6.5), 1.0))))


def test_floor_plan_validation_and_coercion() -> None:
    with pytest.raises(ValueError, match="tile the floor"):
        FloorPlan((4, 4), (Room("a", Rect(0, 0, 2, 4)),))
    with pytest.raises(ValueError, match="overlap"):
        FloorPlan((4, 4), (Room("a", Rect(0, 0, 3, 4)), Room("b", Rect(2, 0, 4, 4))))
    p = FloorPlan([4, 4], [Room("a", [0, 0, 4, 4])], [], [Box("t", [1, 1], [0.5, 0.5])])
    assert p.size == (4.0, 4.0) and isinstance(p.rooms, tuple) and hash(p) == hash(
        FloorPlan((4.0, 4.0), (Room("a", Rect(0, 0, 4, 4)),), (), (Box("t", (1, 1), (0.5, 0.5)),)))


def test_approach_point_in_front_of_facing_side() -> None:
    c, s = (1.0, 2.0), (0.8, 0.6)
    assert approach_point(c, s, "north", 0.3) == pytest.approx((1.0, 2.0 + 0.3 + 0.4))
    assert approach_point(c, s, "south", 0.3) == pytest.approx((1.0, 2.0 - 0.3 - 0.4))
    assert approach_point(c, s, "east", 0.25, margin=0.0) == pytest.approx((1.0 + 0.4 + 0.25, 2.0))
    assert approach_point(c, s, "west", 0.25) == pytest.approx((1.0 - 0.4 - 0.35, 2.0))
    with pytest.raises(ValueError, match="north, south, east, west"):
        approach_point(c, s, "up", 0.3)


def test_is_free_walls_furniture_floor(plan: FloorPlan) -> None:
    assert is_free(plan, 2.0, 6.0, ROBOT_R)  # middle of the kitchen
    assert not is_free(plan, 4.0, 5.0, ROBOT_R)  # in the kitchen/livingroom wall
    assert not is_free(plan, 4.0 + 0.05 + 0.29, 7.5, ROBOT_R)  # 1 cm too close to that wall
    assert is_free(plan, 4.0, 6.2, ROBOT_R)  # in the door opening
    assert not is_free(plan, 4.0, 6.2 + 0.25, ROBOT_R)  # door jamb too close
    assert not is_free(plan, 8.4, 4.4, ROBOT_R)  # in the sofa
    assert not is_free(plan, -1.0, 4.0, 0.0)  # off the floor
    assert "'sofa'" in blockers(plan, 8.4, 4.4, ROBOT_R)
    assert "wall between 'kitchen' and 'livingroom'" in blockers(plan, 4.0, 5.0, ROBOT_R)
    assert blockers(plan, 2.0, 6.0, ROBOT_R) == []


def test_household_approach_points_are_free(data: dict, plan: FloorPlan) -> None:
    for r in (HUMAN_R, ROBOT_R):
        blocked = {n for n, p in approach_points(data, r).items() if not is_free(plan, *p, r)}
        assert blocked <= KNOWN_BLOCKED, f"radius {r}: newly blocked approach points {blocked - KNOWN_BLOCKED}"


# --------------------------------------------------------------------------------------- paths
@pytest.fixture(scope="module")
def subset_paths(plan: FloorPlan, robot_points):
    out = {}
    for i, a in enumerate(SUBSET):
        for b in SUBSET[i + 1:]:
            out[a, b] = plan_path(plan, robot_points[a], robot_points[b], ROBOT_R, seed=3)
    return out


def test_paths_are_collision_free_and_sane(plan: FloorPlan, robot_points, subset_paths) -> None:
    grids = {a: grid_distances(plan, robot_points[a], ROBOT_R) for a in SUBSET[:-1]}
    assert len(subset_paths) == len(SUBSET) * (len(SUBSET) - 1) // 2
    for (a, b), path in subset_paths.items():
        assert path.points[0] == robot_points[a] and path.points[-1] == robot_points[b]
        assert dense_free(plan, path.points, ROBOT_R), (a, b, path.points)
        straight = math.dist(robot_points[a], robot_points[b])
        # A sane bound that allows furniture detours: not longer than a shortest path on an 8-connected
        # 10 cm grid of free cells (that grid path overestimates the true shortest by up to 8 %).
        grid = grids[a](robot_points[b])
        assert straight - 1e-9 <= path.length <= grid + 0.1, (a, b, path.length, straight, grid)
        assert path.length == pytest.approx(sum(math.dist(p, q) for p, q in path.segments))


def test_finds_the_narrow_but_short_side_of_a_table() -> None:
    # Table leaves 0.65 m to the north wall (passable for r=0.25) and 0.85 m to the south one; RRTConnect
    # alone usually goes south (larger free region), the corner roadmap candidate finds the north.
    room = FloorPlan((8, 4), (Room("r", Rect(0, 0, 8, 4)),), (), (Box("table", (4.0, 2.1), (1.0, 2.4)),))
    start, goal = (1.0, 3.5), (7.0, 3.5)
    path = plan_path(room, start, goal, HUMAN_R, seed=0)
    assert path.length < 6.05 and all(y > 3.3 for x, y in path.points if 3.5 <= x <= 4.5)
    assert dense_free(room, path.points, HUMAN_R)


def test_visible_pair_uses_the_exact_straight_line(plan: FloorPlan, robot_points) -> None:
    a, b = robot_points["fridge"], robot_points["stove"]
    path = plan_path(plan, a, b, ROBOT_R, seed=0)
    assert path.points == (a, b) and path.length == math.dist(a, b)


@pytest.mark.parametrize(("a", "b", "axis", "value", "gap"), [
    ("fridge", "closet", 0, 4.0, (5.7, 6.7)),  # kitchen -> livingroom
    ("washing_machine", "sofa", 0, 4.0, (2.75, 3.75)),  # bathroom -> livingroom
    ("storage_shelf", "sofa", 1, 2.5, (6.5, 7.5)),  # storeroom -> livingroom
])
def test_paths_between_rooms_pass_through_the_door(plan, robot_points, a, b, axis, value, gap) -> None:
    path = plan_path(plan, robot_points[a], robot_points[b], ROBOT_R, seed=11)
    xs = crossings(path.points, axis, value)
    assert len(xs) % 2 == 1, xs
    assert all(gap[0] + ROBOT_R <= x <= gap[1] - ROBOT_R for x in xs), (xs, gap)


def test_kitchen_to_bathroom_goes_through_the_livingroom(plan, robot_points) -> None:
    path = plan_path(plan, robot_points["fridge"], robot_points["washing_machine"], ROBOT_R, seed=5)
    kitchen_door = crossings(path.points, 0, 4.0)
    assert any(5.7 < y < 6.7 for y in kitchen_door) and any(2.75 < y < 3.75 for y in kitchen_door)
    through_livingroom = crossings(path.points, 1, 4.0)  # kitchen/bathroom wall line y = 4
    assert through_livingroom and all(x > 4.05 for x in through_livingroom)


_RAW_OMPL_SCRIPT = """
import json, sys
from dataplan_env.geometry import Box, Door, FloorPlan, Rect, Room
from dataplan_env.geometry.collision import collision_model
from dataplan_env.geometry.planning import _ompl_path
d, a, b, r, seed = json.loads(sys.argv[1])
plan = FloorPlan(d["size"], [Room(n, Rect(*bb)) for n, bb in d["rooms"]],
                 [Door(tuple(bt), c, w) for bt, c, w in d["doors"]], [Box(n, c, s) for n, c, s in d["obstacles"]],
                 d["wall_thickness"])
print(json.dumps(_ompl_path(collision_model(plan, r), tuple(a), tuple(b), seed, 1.0)))
"""


def test_plan_path_is_deterministic_within_and_across_processes(plan, robot_points) -> None:
    from dataplan_env.geometry.collision import collision_model
    from dataplan_env.geometry.planning import _ompl_path

    a, b = robot_points["sink"], robot_points["sofa"]
    p1 = plan_path(plan, a, b, ROBOT_R, seed=42)
    p2 = plan_path(plan, a, b, ROBOT_R, seed=42)
    assert len(p1.points) > 2 and p1 == p2
    # The raw seeded RRTConnect + simplifyMax result, here and in a fresh interpreter.
    model = collision_model(plan, ROBOT_R)
    raw = _ompl_path(model, a, b, 1234, 1.0)
    assert raw == _ompl_path(model, a, b, 1234, 1.0)
    assert any(_ompl_path(model, a, b, s, 1.0) != raw for s in (1, 2, 3))  # the seed matters
    arg = json.dumps([plan.to_dict(), a, b, ROBOT_R, 1234])
    out = subprocess.run([sys.executable, "-c", _RAW_OMPL_SCRIPT, arg], capture_output=True, text=True,
                         check=True, cwd=ROOT).stdout
    assert [tuple(p) for p in json.loads(out.strip().splitlines()[-1])] == raw


def test_blocked_start_and_no_path_errors(plan: FloorPlan, robot_points) -> None:
    with pytest.raises(BlockedPointError, match=r"'start' at \(8.400, 4.400\) is blocked by 'sofa'.*move it"):
        plan_path(plan, (8.4, 4.4), robot_points["closet"], ROBOT_R, seed=0)
    narrow = FloorPlan((4, 2), (Room("a", Rect(0, 0, 2, 2)), Room("b", Rect(2, 0, 4, 2))),
                       (Door(("a", "b"), (2.0, 1.0), 0.5),))
    with pytest.raises(NoPathError, match=r"door a-b at \(2, 1\) \(0.5 m\).*Widen a door"):
        plan_path(narrow, (1.0, 1.0), (3.0, 1.0), ROBOT_R, seed=0, time_limit_s=0.05, retry_time_limit_s=0.1)
    assert plan_path(narrow, (1.0, 1.0), (3.0, 1.0), 0.2, seed=0).length < 2.2


# --------------------------------------------------------------------------------------- distances
@pytest.fixture(scope="module")
def full_distances(plan, robot_points, tmp_path_factory):
    cache = tmp_path_factory.mktemp("travel-cache")
    t0 = time.perf_counter()
    d = travel_distances(plan, robot_points, ROBOT_R, seed=7, cache_dir=cache)
    return d, cache, time.perf_counter() - t0


def test_travel_distances_all_pairs_symmetric_and_metric(robot_points, full_distances) -> None:
    d, _, elapsed = full_distances
    names = sorted(robot_points)
    assert set(d) == {(a, b) for a in names for b in names}
    for a in names:
        assert d[a, a] == 0.0
        for b in names:
            assert d[a, b] == d[b, a]
            assert d[a, b] >= math.dist(robot_points[a], robot_points[b]) - 1e-9
            for c in names[::4]:
                assert d[a, b] <= d[a, c] + d[c, b] + 1e-9
    assert elapsed < 60, f"all-pairs distances took {elapsed:.1f} s"


def test_travel_distances_cache_hit_is_fast_and_equal(plan, robot_points, full_distances) -> None:
    d, cache, _ = full_distances
    t0 = time.perf_counter()
    again = travel_distances(plan, robot_points, ROBOT_R, seed=7, cache_dir=cache)
    assert time.perf_counter() - t0 < 0.5
    assert again == d
    # insertion order of the points does not matter (same cache entry, same values)
    reordered = dict(reversed(list(robot_points.items())))
    assert travel_distances(plan, reordered, ROBOT_R, seed=7, cache_dir=cache) == d


def test_same_seed_gives_identical_distances(plan, robot_points) -> None:
    pts = {n: robot_points[n] for n in SUBSET[:7]}
    a = travel_distances(plan, pts, ROBOT_R, seed=9, use_cache=False)
    b = travel_distances(plan, pts, ROBOT_R, seed=9, use_cache=False)
    assert a == b


@pytest.mark.parametrize("garbage", ["{not json", "", '{"key": "x"}', "[1, 2, 3]"])
def test_corrupt_cache_file_is_recomputed(plan, robot_points, tmp_path, garbage) -> None:
    pts = {n: robot_points[n] for n in ["fridge", "sink", "dining_table", "sofa"]}
    fresh = travel_distances(plan, pts, ROBOT_R, seed=1, cache_dir=tmp_path)
    f = cache_file(tmp_path, cache_key(plan, pts, ROBOT_R, 1))
    assert f.is_file()
    f.write_text(garbage)
    assert travel_distances(plan, pts, ROBOT_R, seed=1, cache_dir=tmp_path) == fresh
    assert json.loads(f.read_text())["names"] == sorted(pts)  # rewritten
    assert not [p for p in tmp_path.iterdir() if p.suffix == ".tmp"]


def test_wrong_shape_cache_is_recomputed(plan, robot_points, tmp_path) -> None:
    pts = {n: robot_points[n] for n in ["fridge", "sofa"]}
    fresh = travel_distances(plan, pts, ROBOT_R, seed=1, cache_dir=tmp_path)
    f = cache_file(tmp_path, cache_key(plan, pts, ROBOT_R, 1))
    data = json.loads(f.read_text())
    data["matrix"] = [[0.0]]
    f.write_text(json.dumps(data))
    assert travel_distances(plan, pts, ROBOT_R, seed=1, cache_dir=tmp_path) == fresh


def test_point_inside_furniture_raises_a_clear_error(plan, robot_points, tmp_path) -> None:
    pts = {"fridge": robot_points["fridge"], "in_sofa": (8.4, 4.5), "in_wall": (4.0, 1.0)}
    with pytest.raises(BlockedPointError) as err:
        travel_distances(plan, pts, ROBOT_R, seed=0, cache_dir=tmp_path, what="approach point of place")
    msg = str(err.value)
    assert "approach point of place 'in_sofa' at (8.400, 4.500) is blocked by 'sofa'" in msg
    assert "'in_wall'" in msg and "wall between 'bathroom' and 'storeroom'" in msg
    assert "move it" in msg and "shrink" in msg and "'fridge'" not in msg


def test_default_cache_dir_follows_environment(monkeypatch, tmp_path) -> None:
    monkeypatch.setenv("DATAPLAN_CACHE_DIR", str(tmp_path / "a"))
    assert default_cache_dir() == tmp_path / "a"
    monkeypatch.delenv("DATAPLAN_CACHE_DIR")
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "x"))
    assert default_cache_dir() == tmp_path / "x" / "dataplan"
    monkeypatch.delenv("XDG_CACHE_HOME")
    assert default_cache_dir() == FsPath.home() / ".cache" / "dataplan"


def test_cache_key_depends_on_inputs(plan, robot_points) -> None:
    pts = {n: robot_points[n] for n in ["fridge", "sofa"]}
    k = cache_key(plan, pts, ROBOT_R, 1)
    assert k != cache_key(plan, pts, HUMAN_R, 1) and k != cache_key(plan, pts, ROBOT_R, 2)
    moved = FloorPlan(plan.size, plan.rooms, plan.doors, plan.obstacles[1:])
    assert k != cache_key(moved, pts, ROBOT_R, 1)
    assert k != cache_key(plan, {**pts, "sofa": (pts["sofa"][0] + 0.01, pts["sofa"][1])}, ROBOT_R, 1)
