"""How much the default-instance task pairs share: goal facts, and work a joint plan saves over chaining.

    python benchmarks/sharing.py [--households household-1 household-2] [--budget 0.3]

For every pair of the 16 task families' default instances (120 pairs per household) it prints:

- ``goal``: pairs whose goal literals intersect (the issue counted 2 of 120 before this change);
- ``shared``: pairs whose joint plan is cheaper than the chained one, C(pi) joint < C(pi) chained - 0.5 s
  (chained: the first task planned from the initial state, the second from where that plan ends; both
  with the same search, ``lama`` anytime for ``--budget`` seconds, ``chain=False`` so the joint plan is
  the joint search's own);
- the median and total saving [s] over those pairs, and the wall time.

Run it on a checkout of an older revision (``PYTHONPATH=<checkout>``) to get the "before" figures.
"""

from __future__ import annotations

import argparse
import itertools
import os
import platform
import statistics
import time

from dataplan_agent.planning import grounding, plan_joint
from dataplan_env.household import load_household
from dataplan_env.symbolic.facts import initial_fluents
from dataplan_env.tasks import default_instance, family_ids, goal_for, instance_by_id


def chained_cost(household, first: str, second: str, budget: float) -> float | None:
    """C(pi) [s] of ``first`` then ``second`` planned one after the other (None if either fails)."""
    a = plan_joint(household, [first], budget_s=budget, chain=False)
    if not a.solved or a.validation is None:
        return None
    g = grounding(household, a.actors)
    state = {g.facts[f] for f in a.validation.final_state}
    b = plan_joint(household, [second], state=state, budget_s=budget, chain=False)
    return None if not b.solved else a.cost_s + b.cost_s


def survey(name: str, budget: float) -> dict[str, float]:
    h = load_household(name)
    defaults = [default_instance(h, f).instance for f in family_ids()]
    init = initial_fluents(h)
    pairs = list(itertools.combinations(defaults, 2))
    goal_share = 0
    savings: list[float] = []
    failed = 0
    t0 = time.perf_counter()
    for first, second in pairs:
        ga = set(goal_for(h, [instance_by_id(h, first)], init).facts)
        gb = set(goal_for(h, [instance_by_id(h, second)], init).facts)
        goal_share += bool(ga & gb)
        chained = chained_cost(h, first, second, budget)
        joint = plan_joint(h, [first, second], budget_s=budget, chain=False)
        if chained is None or not joint.solved:
            failed += 1
            continue
        if joint.cost_s < chained - 0.5:
            savings.append(chained - joint.cost_s)
    return {"pairs": len(pairs), "goal": goal_share, "shared": len(savings), "failed": failed,
            "median_saving_s": statistics.median(savings) if savings else 0.0,
            "total_saving_s": sum(savings), "wall_s": time.perf_counter() - t0}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--households", nargs="+", default=["household-1", "household-2"])
    ap.add_argument("--budget", type=float, default=0.3, help="anytime search seconds per plan call")
    args = ap.parse_args()
    print(f"machine: {platform.machine()}, {os.cpu_count()} cores, load {os.getloadavg()[0]:.1f}; "
          f"search: lama anytime, budget {args.budget:g} s per call")
    for name in args.households:
        r = survey(name, args.budget)
        print(f"{name}: {r['pairs']} pairs; share a goal fact: {r['goal']}; joint plan cheaper than chained: "
              f"{r['shared']} (median saving {r['median_saving_s']:.1f} s, total {r['total_saving_s']:.1f} s); "
              f"unsolved: {r['failed']}; wall {r['wall_s']:.0f} s")


if __name__ == "__main__":
    main()
