"""How short could an H3 plan be?  An admissible lower bound on the makespan of every trial of a run.

    python benchmarks/makespan_bound.py RUN_DIR/trials.csv [--objective makespan]

The bound is the temporal h^max of the goal (Haslum & Geffner 2001) from the trial's start state, over
both actors' ground actions: a fact true at the start is ready at 0, an action can start when its last
positive precondition is ready and makes its effects ready ``duration`` later, and the goal is ready
when its last literal is.  Every plan that the env's schedule runs obeys these times (an action starts
after the steps that establish its preconditions have ended), so no plan of either actor, with any
amount of collaboration, is shorter: ``bound / fixed makespan`` is the least ``zeta_fixed`` any planner
could reach on that trial.  Prints, per household and setting, the mean of that least ``zeta_fixed``
beside the run's own mean ``zeta_fixed``, and the share of trials where the run is within 2 % of it.
"""

from __future__ import annotations

import argparse
import csv
import heapq
import statistics
from collections import defaultdict
from pathlib import Path

from dataplan_agent.planning import durations_table, grounding, resolve_tasks
from dataplan_env.constants import ACTORS
from dataplan_env.household import load_household
from dataplan_env.symbolic.facts import initial_fluents
from dataplan_env.tasks import goal_for


def hmax(g, seconds, init, goal) -> float:  # type: ignore[no-untyped-def]
    """Temporal h^max of ``goal`` (fact ids) from ``init`` (module docstring); inf if unreachable."""
    ready = dict.fromkeys(init, 0.0)
    waiting = [len(set(a.pre_pos)) for a in g.actions]
    users = defaultdict(list)
    for i, a in enumerate(g.actions):
        for f in set(a.pre_pos):
            users[f].append(i)
    start = [0.0] * len(g.actions)
    heap = [(0.0, f) for f in init]
    heapq.heapify(heap)
    done: set[int] = set()

    def fire(i: int, at: float) -> None:
        end = at + seconds[i]
        for f in g.actions[i].add:
            if end < ready.get(f, float("inf")):
                ready[f] = end
                heapq.heappush(heap, (end, f))

    for i, n in enumerate(waiting):
        if n == 0:
            fire(i, 0.0)
    while heap:
        t, f = heapq.heappop(heap)
        if f in done or t > ready.get(f, float("inf")):
            continue
        done.add(f)
        for i in users[f]:
            start[i] = max(start[i], t)
            waiting[i] -= 1
            if waiting[i] == 0:
                fire(i, start[i])
    return max((ready.get(f, float("inf")) for f in goal), default=0.0)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("trials", type=Path)
    ap.add_argument("--objective", default="makespan")
    args = ap.parse_args()
    with open(args.trials, newline="") as f:
        rows = [r for r in csv.DictReader(f) if r["objective"] == args.objective]
    out: dict[tuple[str, str], list[tuple[float, float, float]]] = defaultdict(list)
    cache: dict[tuple[str, ...], float] = {}
    for r in rows:
        if not r["fixed_makespan_s"] or not r["joint_makespan_s"]:
            continue
        tasks = tuple(r["tasks"].split(";"))
        key = (r["household"], r["setting"], r["robot_start"], r["human_start"], *tasks)
        if key not in cache:
            h = load_household(r["household"])
            g = grounding(h, ACTORS)
            table = durations_table(h, ACTORS, r["setting"])
            goal = goal_for(h, resolve_tasks(h, tasks), initial_fluents(h))
            starts = {"robot": r["robot_start"], "human": r["human_start"]}
            init = g.state_of(initial_fluents(h, ACTORS, starts) | frozenset(goal.incidents))
            cache[key] = hmax(g, table.seconds, init, [g.index[f] for f in goal.facts])
        fixed, joint = float(r["fixed_makespan_s"]), float(r["joint_makespan_s"])
        out[r["household"], r["setting"]].append((cache[key] / fixed, joint / fixed, joint / cache[key]))
    print(f"{'household':12} {'setting':7} {'trials':>6} {'least zeta_fixed (bound)':>25} {'run zeta_fixed':>15} "
          f"{'run within 2 % of bound':>24}")
    for (household, setting), vals in sorted(out.items()):
        print(f"{household:12} {setting:7} {len(vals):>6} {statistics.mean(v[0] for v in vals):>25.3f} "
              f"{statistics.mean(v[1] for v in vals):>15.3f} {sum(v[2] <= 1.02 for v in vals) / len(vals):>23.0%}")


if __name__ == "__main__":
    main()
