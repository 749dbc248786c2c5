"""Planning speed: median wall time of the whole planning call (``timings.total_s``) with lama-first.

    python benchmarks/planning_speed.py [--goals 40] [--seed 0]

For each household, draws random 2-task and 4-task goals from the task instances (seeded), plans each
one jointly, and prints the median and 90th percentile of total_s, the median search and
translate (ground task + SAS writing) times, and the grounded operator count.  The grounding and the
cost model are built once per process first (reported separately as set-up).
"""

from __future__ import annotations

import argparse
import random
import statistics
import time

from dataplan_agent.planning import costed_operators, grounding, plan_joint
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


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--goals", type=int, default=40, help="goals per size and household")
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args()
    print(f"{'household':12} {'tasks':>5} {'solved':>7} {'median total_s':>15} {'p90 total_s':>12} "
          f"{'median search_s':>16} {'median translate_s':>19} {'operators':>10}")
    for name in ("household-1", "household-2"):
        h = load_household(name)
        t0 = time.perf_counter()
        grounding(h, ("robot", "human"))
        costed_operators(h, ("robot", "human"), "HFAS")
        setup = time.perf_counter() - t0
        for size in (2, 4):
            totals, searches, translates, solved, ops = [], [], [], 0, 0
            for goal in sample_goals(name, size, args.goals, args.seed + size):
                plan = plan_joint(h, goal, alias="lama-first", time_limit_s=10)
                totals.append(plan.timings["total_s"])
                searches.append(plan.timings["search_s"])
                translates.append(plan.timings["translate_s"])
                solved += plan.solved
                ops = plan.operators
            p90 = statistics.quantiles(totals, n=10)[-1]
            print(f"{name:12} {size:>5} {solved:>4}/{len(totals):<2} {statistics.median(totals):>15.3f} "
                  f"{p90:>12.3f} {statistics.median(searches):>16.3f} {statistics.median(translates):>19.3f} "
                  f"{ops:>10}")
        print(f"{name:12} set-up (grounding + costs, once per process): {setup:.2f} s")


if __name__ == "__main__":
    main()
