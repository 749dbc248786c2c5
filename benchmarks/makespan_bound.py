"""How short could an H3 plan be?  Admissible lower bounds on the makespan of every trial of a run.

    python benchmarks/makespan_bound.py RUN_DIR/trials.csv [--objective makespan] [--per-goal]

Two bounds from the trial's start state (:mod:`dataplan_agent.planning.bound`): the temporal h^max of the
goal over both actors' actions, and the landmark-job bound (each actor does one thing at a time: the goal
literals' achievers and what they all need, assigned to the actors in the best way, with release
dates and tails).  No plan of either actor, with any amount of collaboration, is shorter than the
larger of the two, so ``bound / fixed makespan`` is the least ``zeta_fixed`` any planner could reach on
that trial.  Prints, per household and setting, the mean of that least ``zeta_fixed`` (h^max alone and
both), the run's own mean ``zeta_fixed``, the mean of run / bound and the share of trials where the run
is within 2 % of the bound; ``--per-goal`` the same per goal.
"""

from __future__ import annotations

import argparse
import csv
import statistics
from collections import defaultdict
from pathlib import Path

from dataplan_agent.planning import durations_table, grounding, resolve_tasks
from dataplan_agent.planning.bound import lower_bound
from dataplan_env.constants import ACTORS
from dataplan_env.household import load_household
from dataplan_env.symbolic.facts import initial_fluents
from dataplan_env.tasks import goal_for


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("trials", type=Path)
    ap.add_argument("--objective", default="makespan")
    ap.add_argument("--per-goal", action="store_true", help="also print each goal's means")
    args = ap.parse_args()
    with open(args.trials, newline="") as f:
        rows = [r for r in csv.DictReader(f) if r["objective"] == args.objective]
    out: dict[tuple[str, str], list[tuple[float, float, float, float]]] = defaultdict(list)
    goals: dict[tuple[str, str, str], list[tuple[float, float, float, float]]] = defaultdict(list)
    cache: dict[tuple[str, ...], tuple[float, float]] = {}
    for r in rows:
        if not r["fixed_makespan_s"] or not r["joint_makespan_s"]:
            continue
        tasks = tuple(t.strip() for t in r["tasks"].split(";"))
        key = (r["household"], r["setting"], r["robot_start"], r["human_start"], *tasks)
        if key not in cache:
            h = load_household(r["household"])
            g = grounding(h, ACTORS)
            table = durations_table(h, ACTORS, r["setting"])
            goal = goal_for(h, resolve_tasks(h, tasks), initial_fluents(h))
            starts = {"robot": r["robot_start"], "human": r["human_start"]}
            init = g.state_of(initial_fluents(h, ACTORS, starts) | frozenset(goal.incidents))
            cache[key] = lower_bound(g, table.seconds, init, [g.index[f] for f in goal.facts])
        h_max, jobs = cache[key]
        fixed, joint = float(r["fixed_makespan_s"]), float(r["joint_makespan_s"])
        bound = max(h_max, jobs)
        value = (h_max / fixed, bound / fixed, joint / fixed, joint / bound)
        out[r["household"], r["setting"]].append(value)
        goals[r["household"], r["setting"], r["tasks"]].append(value)
    print(f"{'household':12} {'setting':7} {'trials':>6} {'least zeta_fixed: h^max':>24} {'h^max + jobs':>13} "
          f"{'run zeta_fixed':>15} {'run / bound':>12} {'run within 2 % of bound':>24}")
    for (household, setting), vals in sorted(out.items()):
        print(f"{household:12} {setting:7} {len(vals):>6} {statistics.mean(v[0] for v in vals):>24.3f} "
              f"{statistics.mean(v[1] for v in vals):>13.3f} {statistics.mean(v[2] for v in vals):>15.3f} "
              f"{statistics.mean(v[3] for v in vals):>12.3f} {sum(v[3] <= 1.02 for v in vals) / len(vals):>23.0%}")
    if args.per_goal:
        for (household, setting, tasks), vals in sorted(goals.items(), key=lambda kv: kv[0][:2]):
            print(f"{household:12} {setting:7} {len(vals):>3} bound zeta {statistics.mean(v[1] for v in vals):.3f} "
                  f"run {statistics.mean(v[2] for v in vals):.3f} run/bound {statistics.mean(v[3] for v in vals):.3f}"
                  f"  {tasks}")


if __name__ == "__main__":
    main()
