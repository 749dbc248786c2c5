"""Does collaboration pay?  Joint makespan vs the better single actor's makespan over 2-task goals.

    python benchmarks/collaboration.py [--alias lama-first] [--time-limit 2] [--out results/collab]

Goals are all pairs of the families' default instances in each household (120 pairs each).  For each
goal and speed setting the joint plan (both actors) and each actor's own plan are computed; the
ratio zeta = joint makespan / best single-actor makespan (< 1: collaboration pays) is recorded, one
CSV row per goal and setting, and the distribution per setting is printed.
"""

from __future__ import annotations

import argparse
import csv
import itertools
import statistics
from pathlib import Path

from dataplan_agent.planning import plan_joint
from dataplan_env.household import load_household
from dataplan_env.tasks import default_instance, family_ids

FIELDS = ("household", "setting", "tasks", "alias", "objective", "joint_makespan", "joint_cost", "robot_makespan",
          "human_makespan", "best_single_makespan", "zeta", "status")


def run(alias: str, time_limit: float, households: tuple[str, ...], limit: int | None,
        objective: str = "makespan") -> list[dict]:
    rows = []
    for name in households:
        h = load_household(name)
        defaults = [default_instance(h, f).instance for f in family_ids()]
        pairs = list(itertools.combinations(defaults, 2))[:limit]
        for setting in ("HFAS", "AFHS"):
            for goal in pairs:
                joint = plan_joint(h, goal, setting=setting, alias=alias, time_limit_s=time_limit,
                                   objective=objective)
                single = {a: plan_joint(h, goal, actors=(a,), setting=setting, alias=alias,
                                        time_limit_s=time_limit) for a in ("robot", "human")}
                spans = [p.makespan for p in single.values() if p.solved]
                best = min(spans) if spans else None
                rows.append({
                    "household": name, "setting": setting, "tasks": " ".join(goal), "alias": alias,
                    "objective": objective,
                    "joint_makespan": joint.makespan if joint.solved else None,
                    "joint_cost": joint.cost_s if joint.solved else None,
                    "robot_makespan": single["robot"].makespan if single["robot"].solved else None,
                    "human_makespan": single["human"].makespan if single["human"].solved else None,
                    "best_single_makespan": best,
                    "zeta": round(joint.makespan / best, 4) if joint.solved and best else None,
                    "status": joint.status.value,
                })
    return rows


def summarise(rows: list[dict]) -> None:
    print(f"{'household':12} {'setting':7} {'goals':>5} {'zeta<1':>8} {'median zeta':>12} {'p10':>6} {'p90':>6}")
    keys = sorted({(r["household"], r["setting"]) for r in rows})
    for hh, st in keys:
        z = [r["zeta"] for r in rows if r["household"] == hh and r["setting"] == st and r["zeta"] is not None]
        if not z:
            continue
        dec = statistics.quantiles(z, n=10) if len(z) > 1 else [z[0]] * 9
        wins = sum(v < 1 for v in z)
        print(f"{hh:12} {st:7} {len(z):>5} {wins / len(z):>8.0%} {statistics.median(z):>12.3f} "
              f"{dec[0]:>6.2f} {dec[-1]:>6.2f}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--alias", default="lama-first", choices=("lama-first", "lama"))
    ap.add_argument("--time-limit", type=float, default=2.0)
    ap.add_argument("--out", type=Path)
    ap.add_argument("--households", nargs="+", default=["household-1", "household-2"])
    ap.add_argument("--limit", type=int, help="only the first N pairs per household (quick look)")
    ap.add_argument("--objective", nargs="+", default=["cost", "makespan"], choices=("cost", "makespan"))
    args = ap.parse_args()
    rows = []
    for objective in args.objective:
        print(f"objective {objective}:")
        part = run(args.alias, args.time_limit, tuple(args.households), args.limit, objective)
        summarise(part)
        rows += part
    if args.out:
        args.out.mkdir(parents=True, exist_ok=True)
        with open(args.out / "collaboration.csv", "w", newline="") as f:
            w = csv.DictWriter(f, FIELDS)
            w.writeheader()
            w.writerows(rows)


if __name__ == "__main__":
    main()
