"""Cost of all-pairs travel distances for household-1 (cold cache and cached lookup).

Run: ``python benchmarks/geometry_cost.py [household.toml]``.  Query points are the places' approach
points for each radius; points that are blocked are reported and left out.
"""

from __future__ import annotations

import sys
import tempfile
import time
import tomllib
from pathlib import Path

from dataplan_env.geometry import Box, Door, FloorPlan, Rect, Room, approach_point, blockers, travel_distances

ROOT = Path(__file__).resolve().parents[1]
RADII = (0.25, 0.3)
SEED = 0
SHOW = [("fridge", "dining_table"), ("sofa", "washing_machine"), ("charging_point", "stove"),
        ("sofa", "charging_point"), ("fridge", "washing_machine"), ("storage_shelf", "working_table")]


def main(argv: list[str]) -> None:
    path = Path(argv[1]) if len(argv) > 1 else ROOT / "assets" / "households" / "household-1.toml"
    with path.open("rb") as f:
        data = tomllib.load(f)
    plan = FloorPlan(
        size=data["floor"]["size"],
        rooms=[Room(r["name"], Rect(*r["bounds"])) for r in data["rooms"]],
        doors=[Door(tuple(d["between"]), d["center"], d["width"]) for d in data["doors"]],
        obstacles=[Box(p["name"], p["center"], p["size"]) for p in data["places"] + data.get("obstacles", [])],
    )
    print(f"{path.name}: {len(data['places'])} places, {len(plan.obstacles)} obstacle boxes")
    tables = {}
    for r in RADII:
        pts = {p["name"]: approach_point(p["center"], p["size"], p["facing"], r) for p in data["places"]}
        for name, (x, y) in list(pts.items()):
            why = blockers(plan, x, y, r)
            if why:
                print(f"  r={r}: skipping '{name}': approach point ({x:.2f}, {y:.2f}) blocked by {', '.join(why)}")
                del pts[name]
        with tempfile.TemporaryDirectory() as cache:
            t0, c0 = time.perf_counter(), time.process_time()
            d = travel_distances(plan, pts, r, SEED, cache_dir=cache)
            cold, cold_cpu = time.perf_counter() - t0, time.process_time() - c0
            t0 = time.perf_counter()
            travel_distances(plan, pts, r, SEED, cache_dir=cache)
            warm = time.perf_counter() - t0
        n = len(pts)
        print(f"  r={r:.2f} m: {n} points, {n * (n - 1) // 2} pairs: cold {cold:.2f} s wall ({cold_cpu:.2f} s CPU), cached {warm * 1e3:.1f} ms")
        tables[r] = d
    print(f"\n{'from':>16} {'to':<16}" + "".join(f"{f'r={r}':>10}" for r in RADII) + "  [m]")
    for a, b in SHOW:
        vals = "".join(f"{tables[r].get((a, b), float('nan')):>10.2f}" for r in RADII)
        print(f"{a:>16} {b:<16}{vals}")


if __name__ == "__main__":
    main(sys.argv)
