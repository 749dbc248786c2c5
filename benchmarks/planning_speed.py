"""Planning speed: warm replanning (first plan and final plan) and cold ``dataplan plan`` processes.

    python benchmarks/planning_speed.py [--goals 40] [--seed 0] [--cold 10] [--budget 1]

Warm (one process): for each household, draws random 2-task and 4-task goals from the task instances
(seeded) and plans each one jointly with the default search (anytime LAMA, ``--budget`` seconds) and
with ``lama-first``; prints the medians of the time to the first plan (``timings.first_plan_s``), of
the whole call (``total_s``: the final plan, after the budget and the chained candidate), the p90 of
total_s, and the grounded operator count.  The grounding, costs and mutex groups are loaded once
first (set-up).  Cold: ``--cold`` fresh ``dataplan plan`` processes for one 2-task goal (grounding,
costs and mutex groups already cached on disk), median wall time, for both searches.
"""

from __future__ import annotations

import argparse
import random
import statistics
import subprocess
import sys
import time
from pathlib import Path

from dataplan_agent.planning import plan_joint
from dataplan_env.household import load_household
from dataplan_env.tasks import instances


def sample_goals(household_name: str, size: int, count: int, seed: int) -> list[list[str]]:
    h = load_household(household_name)
    by_family: dict[str, list[str]] = {}
    for t in instances(h):
        by_family.setdefault(t.family, []).append(t.instance)
    rng = random.Random(seed)
    goals = []
    for _ in range(count):
        families = rng.sample(sorted(by_family), size)
        goals.append([rng.choice(by_family[f]) for f in families])
    return goals


def _cold(runs: int, alias: str) -> float:
    """Median wall seconds of fresh ``dataplan plan`` processes for a 2-task goal (caches warm)."""
    exe = Path(sys.executable).with_name("dataplan")
    cmd = [str(exe), "plan", "--tasks", "prepare_food/breakfast/boiled_eggs", "serve_drink/coffee",
           "--alias", alias]
    subprocess.run(cmd, capture_output=True, check=False)  # warm the disk caches
    walls = []
    for _ in range(runs):
        t0 = time.perf_counter()
        subprocess.run(cmd, capture_output=True, check=False)
        walls.append(time.perf_counter() - t0)
    return statistics.median(walls)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--goals", type=int, default=40, help="goals per size and household")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--cold", type=int, default=10, help="fresh processes per search (0: skip)")
    ap.add_argument("--budget", type=float, default=1.0, help="anytime budget [s]")
    args = ap.parse_args()
    print(f"{'household':12} {'tasks':>5} {'search':>10} {'solved':>7} {'median first_plan_s':>20} "
          f"{'median total_s':>15} {'p90 total_s':>12} {'operators':>10}")
    for name in ("household-1", "household-2"):
        h = load_household(name)
        t0 = time.perf_counter()
        plan_joint(h, sample_goals(name, 1, 1, 0)[0], alias="lama-first")  # grounding, costs, mutex groups
        setup = time.perf_counter() - t0
        for size in (2, 4):
            goals = sample_goals(name, size, args.goals, args.seed + size)
            for alias in ("lama", "lama-first"):
                firsts, totals, solved, ops = [], [], 0, 0
                for goal in goals:
                    plan = plan_joint(h, goal, alias=alias, time_limit_s=10, budget_s=args.budget)
                    firsts.append(plan.timings["first_plan_s"])
                    totals.append(plan.timings["total_s"])
                    solved += plan.solved
                    ops = plan.operators
                p90 = statistics.quantiles(totals, n=10)[-1]
                label = f"{alias} {args.budget:g}s" if alias == "lama" else alias
                print(f"{name:12} {size:>5} {label:>10} {solved:>4}/{len(totals):<2} "
                      f"{statistics.median(firsts):>20.3f} {statistics.median(totals):>15.3f} {p90:>12.3f} {ops:>10}")
        print(f"{name:12} set-up (grounding + costs + mutex groups, once per process): {setup:.2f} s")
    if args.cold:
        for alias in ("lama-first", "lama"):
            print(f"cold `dataplan plan` 2-task goal, {alias}: median of {args.cold} fresh processes "
                  f"{_cold(args.cold, alias):.3f} s wall")


if __name__ == "__main__":
    main()
