"""Planning time of ``objective="makespan"`` calls: every task assignment, handoffs, interleaving, local search.

    python benchmarks/makespan_speed.py [--goals 20] [--seed 0] [--sizes 2 4] [--households household-1 ...]
                                        [--improve-s 0.15]

One warm process per run (the planning state is loaded once first).  For each household and goal size,
random goals (the sampler of ``planning_speed.py``) are planned with the default search (anytime LAMA,
the default budget) and ``objective="makespan"``; every call starts with an empty sub-plan cache and a
fresh Fast Downward result cache, so no search is reused from an earlier goal.  Prints the median and
p90 wall seconds of a call (``timings.total_s``), the median CPU seconds of this process plus its
Fast Downward children per call, and the load average (the machine is shared: quote it with the figures).
"""

from __future__ import annotations

import argparse
import os
import resource
import statistics
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from planning_speed import sample_goals

from dataplan_agent.fast_downward.driver import FastDownward
from dataplan_agent.planning import plan_joint
from dataplan_agent.planning.improve import IMPROVE_BUDGET_S
from dataplan_agent.planning.subplans import clear_subplans
from dataplan_env.household import load_household


def _cpu() -> float:
    own = resource.getrusage(resource.RUSAGE_SELF)
    kids = resource.getrusage(resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime + kids.ru_utime + kids.ru_stime


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--goals", type=int, default=20, help="goals per size and household")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--sizes", type=int, nargs="+", default=[2, 4])
    ap.add_argument("--households", nargs="+", default=["household-1", "household-2"])
    ap.add_argument("--improve-s", type=float, default=IMPROVE_BUDGET_S,
                    help=f"CPU seconds of the local search (default {IMPROVE_BUDGET_S}, the product's; 0: off)")
    args = ap.parse_args()
    print(f"load average (1, 5, 15 min) at the start: {' '.join(f'{x:.2f}' for x in os.getloadavg())}")
    print(f"{'household':12} {'tasks':>5} {'solved':>7} {'median wall s':>14} {'p90 wall s':>11} "
          f"{'median CPU s':>13} {'median candidates':>18}")
    for name in args.households:
        h = load_household(name)
        plan_joint(h, sample_goals(name, 2, 1, 0)[0], objective="makespan")  # set-up: every grounding primed
        for size in args.sizes:
            walls, cpus, counts, solved = [], [], [], 0
            for goal in sample_goals(name, size, args.goals, args.seed + size):
                clear_subplans()
                planner = FastDownward()  # an empty result cache: nothing reused from the previous goal
                c0, t0 = _cpu(), time.perf_counter()
                plan = plan_joint(h, goal, objective="makespan", planner=planner, improve_s=args.improve_s)
                walls.append(time.perf_counter() - t0)
                cpus.append(_cpu() - c0)
                counts.append(len(plan.candidates))
                solved += plan.solved
            p90 = statistics.quantiles(walls, n=10)[-1] if len(walls) > 1 else walls[0]
            print(f"{name:12} {size:>5} {solved:>4}/{len(walls):<2} {statistics.median(walls):>14.3f} {p90:>11.3f} "
                  f"{statistics.median(cpus):>13.3f} {statistics.median(counts):>18.0f}")
    print(f"load average (1, 5, 15 min) at the end: {' '.join(f'{x:.2f}' for x in os.getloadavg())}")


if __name__ == "__main__":
    main()
