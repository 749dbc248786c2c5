"""H3's reference row: our makespan plans against Aries (a temporal planner) on the same H3 goals.

    python benchmarks/h3_reference.py [--households household-1] [--settings HFAS AFHS]
        [--robot-room kitchen] [--human-room livingroom] [--trials 5] [--seed 0] [--budget 60]
        [--out docs/bench/h3-reference]

Needs the ``reference`` extra (``make reference``).  For each goal of one H3 cell (the goals of
``dataplan bench h3``: :func:`~dataplan_agent.bench.h3.goals_h3`), our joint plan is made as H3 makes
it (``objective="makespan"``, CPU-time budgets) and Aries gets the durative version of the same task
(:mod:`dataplan_agent.bench.h3_reference`, restricted to the objects of our candidates) with ``--budget``
wall seconds; its plan is replayed and scheduled by our semantics.  ``zeta_reference`` = our makespan /
Aries' (< 1: ours is shorter).  Writes ``trials.csv`` and prints a summary per cell with the load.
"""

from __future__ import annotations

import argparse
import csv
import os
import statistics
import sys
import time
from pathlib import Path

from dataplan_agent.bench.h3 import H3Config, goals_h3
from dataplan_agent.bench.h3_reference import available, reference_makespan
from dataplan_agent.planning import durations_table, grounding, plan_joint, resolve_tasks
from dataplan_env.constants import ACTORS, SETTINGS
from dataplan_env.household import load_household
from dataplan_env.symbolic.facts import initial_fluents
from dataplan_env.tasks import goal_for

FIELDS = ("household", "setting", "robot_room", "human_room", "trial", "seed", "tasks", "ours_makespan_s",
          "reference_makespan_s", "reference_own_makespan_s", "reference_plans", "reference_reason",
          "zeta_reference", "budget_s", "reference_wall_s")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--households", nargs="+", default=["household-1"])
    ap.add_argument("--settings", nargs="+", choices=SETTINGS, default=list(SETTINGS))
    ap.add_argument("--robot-room", default="kitchen")
    ap.add_argument("--human-room", default="livingroom")
    ap.add_argument("--trials", type=int, default=5)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--budget", type=float, default=60.0, help="Aries' wall seconds per goal")
    ap.add_argument("--out", type=Path, default=Path("docs/bench/h3-reference"))
    args = ap.parse_args()
    missing = available()
    if missing:
        sys.exit(f"h3_reference: {missing}")
    config = H3Config(households=tuple(load_household(h) for h in args.households))  # H3's budgets
    print(f"load average at the start: {' '.join(f'{x:.2f}' for x in os.getloadavg())}")
    rows = []
    for h in config.households:
        g = grounding(h, ACTORS)
        starts = {"robot": h.places_in(args.robot_room)[0].name, "human": h.places_in(args.human_room)[0].name}
        for setting in args.settings:
            table = durations_table(h, ACTORS, setting)
            for trial, tasks in enumerate(goals_h3(h, args.trials, args.seed, config.tasks_per_goal)):
                goal = goal_for(h, resolve_tasks(h, tasks), initial_fluents(h))
                fluents = initial_fluents(h, ACTORS, starts) | frozenset(goal.incidents)
                ours = plan_joint(h, tasks, setting=setting, starts=starts, objective="makespan", goal=goal,
                                  alias=config.alias, time_limit_s=config.time_limit_s, budget_clock="cpu",
                                  sub_budget_s=config.sub_budget_s, improve_s=config.improve_s)
                t0 = time.perf_counter()
                ref = reference_makespan(g, table, fluents, goal.facts, args.budget,
                                         [[s.action for s in ours.steps]])
                wall = time.perf_counter() - t0
                span = ours.makespan if ours.solved else None
                rows.append({"household": h.name, "setting": setting, "robot_room": args.robot_room,
                             "human_room": args.human_room, "trial": trial, "seed": args.seed,
                             "tasks": ";".join(tasks), "ours_makespan_s": span,
                             "reference_makespan_s": ref.makespan, "reference_own_makespan_s": ref.aries_makespan,
                             "reference_plans": ref.plans, "reference_reason": ref.reason,
                             "zeta_reference": round(span / ref.makespan, 4) if span and ref.makespan else None,
                             "budget_s": args.budget, "reference_wall_s": round(wall, 1)})
                print(f"{h.name} {setting} {trial} {'+'.join(tasks)}: ours {span}, Aries "
                      f"{ref.makespan if ref.makespan is not None else ref.reason} ({ref.plans} plans, {wall:.0f} s)",
                      flush=True)
    args.out.mkdir(parents=True, exist_ok=True)
    with open(args.out / "trials.csv", "w", newline="") as f:
        w = csv.DictWriter(f, FIELDS)
        w.writeheader()
        w.writerows(rows)
    for key in dict.fromkeys((r["household"], r["setting"]) for r in rows):
        mine = [r for r in rows if (r["household"], r["setting"]) == key]
        zetas = [r["zeta_reference"] for r in mine if r["zeta_reference"] is not None]
        mean = f"{statistics.mean(zetas):.3f}" if zetas else "-"
        print(f"{key[0]} {key[1]} {args.robot_room}/{args.human_room}: Aries solved {len(zetas)} of {len(mine)} "
              f"within {args.budget:g} s; mean zeta against it {mean}; ours shorter in "
              f"{sum(z < 1 for z in zetas)} of {len(zetas)}")
    print(f"load average at the end: {' '.join(f'{x:.2f}' for x in os.getloadavg())}; wrote {args.out / 'trials.csv'}")


if __name__ == "__main__":
    main()
