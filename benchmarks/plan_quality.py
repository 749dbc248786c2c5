"""Plan quality: the project's plan cost vs Fast Downward's own driver on the saved PDDL, same search, same budget.

    python benchmarks/plan_quality.py [--budget 1] [--multi 20] [--reference-limit 60 --reference-every 6]
                                      [--out quality.csv] [--summarise quality.csv]

Goal set per household: the default instance of each of the 16 task families, plus ``--multi``
multi-task goals (2-4 tasks, seeded), in both speed settings.  For each goal:

* **project**: ``plan_joint`` with the default search (anytime LAMA on the multi-valued encoding,
  ``budget_s=--budget``, chained one-task plans as a candidate), saving domain.pddl and problem.pddl;
  the budget counts the search's CPU seconds (``--clock cpu``, as the driver's limit does) unless
  ``--clock wall``;
* **driver**: Fast Downward's driver (``--alias lama``, its own translator, given 60 s) on those files
  with a search limit of ``--budget`` seconds (CPU seconds, rounded up to whole seconds);
* **reference** (every ``--reference-every``-th goal only): the driver with ``--reference-limit`` seconds.

Prints, per household and setting and overall: goals, the share of goals where the project's cost is
<= the driver's, the median cost ratio project/driver, and (if run) the median ratio project/reference.
Costs are C(pi) in tenths of a second.  All planner calls run one at a time (2-core machine).
"""

from __future__ import annotations

import argparse
import csv
import random
import statistics
import tempfile
from pathlib import Path

from dataplan_agent.planner.fast_downward import FastDownward
from dataplan_agent.planning import plan_joint
from dataplan_env.household import load_household
from dataplan_env.tasks import default_instance, family_ids, instances


def goal_set(household_name: str, multi: int, seed: int) -> list[list[str]]:
    """The 16 families' default instances, then ``multi`` seeded goals of 2-4 tasks of distinct families."""
    h = load_household(household_name)
    goals = [[default_instance(h, f).instance] for f in family_ids()]
    by_family: dict[str, list[str]] = {}
    for t in instances(h):
        by_family.setdefault(t.family, []).append(t.instance)
    rng = random.Random(seed)
    for _ in range(multi):
        families = rng.sample(sorted(by_family), rng.randint(2, 4))
        goals.append([rng.choice(by_family[f]) for f in families])
    return goals


def _ratio(a: int | None, b: int | None) -> float | None:
    return None if a is None or not b else a / b


def run_goal(fd: FastDownward, household: str, setting: str, goal: list[str], budget: float,
             reference_limit: float | None, clock: str = "cpu") -> dict[str, object]:
    with tempfile.TemporaryDirectory(prefix="dataplan-quality-") as tmp:
        plan = plan_joint(household, goal, setting=setting, budget_s=budget, save_dir=Path(tmp), budget_clock=clock)
        ours = round(plan.cost_s * 10) if plan.solved else None
        domain, problem = (Path(tmp) / "domain.pddl").read_text(), (Path(tmp) / "problem.pddl").read_text()
    driver = fd.plan_pddl(domain, problem, alias="lama", time_limit_s=budget, translate_limit_s=60)
    reference = fd.plan_pddl(domain, problem, alias="lama", time_limit_s=reference_limit,
                             translate_limit_s=60) if reference_limit else None
    return {"household": household, "setting": setting, "tasks": " ".join(goal), "project": ours,
            "project_first_plan_s": round(plan.timings.get("first_plan_s", 0.0), 3),
            "project_total_s": round(plan.timings["total_s"], 3), "driver": driver.cost,
            "reference": reference.cost if reference else None,
            "winner": plan.candidates and min(plan.candidates, key=lambda c: c[1])[0]}


def summarise(rows: list[dict[str, object]], label: str) -> str:
    pairs = [(r["project"], r["driver"]) for r in rows if r["project"] is not None and r["driver"] is not None]
    ratios = [p / d for p, d in pairs if d]  # type: ignore[operator]
    share = sum(p <= d for p, d in pairs) / len(pairs) if pairs else float("nan")  # type: ignore[operator]
    refs = [r["project"] / r["reference"] for r in rows  # type: ignore[operator]
            if r["reference"] and r["project"] is not None]
    ref = f"{statistics.median(refs):.3f} (n={len(refs)})" if refs else "-"
    unsolved = sum(r["project"] is None for r in rows)
    return (f"{label:24} {len(rows):>5} {unsolved:>8} {share * 100:>9.1f}% "
            f"{statistics.median(ratios) if ratios else float('nan'):>13.3f} {ref:>18}")


FIELDS = ("household", "setting", "tasks", "project", "project_first_plan_s", "project_total_s", "driver",
          "reference", "winner")


def _typed(row: dict[str, str]) -> dict[str, object]:
    out: dict[str, object] = dict(row)
    for k in ("project", "driver", "reference"):
        out[k] = int(row[k]) if row[k] not in ("", "None") else None
    return out


def _run_all(args: argparse.Namespace) -> list[dict[str, object]]:
    """Every goal, interleaved over (household, setting) cells so a cut-short run still covers all cells;
    each row is appended to ``--out`` as soon as it is done."""
    fd = FastDownward(cache_size=0)
    cells = [(name, setting, goal_set(name, args.multi, args.seed)) for name in args.households
             for setting in args.settings]
    rows: list[dict[str, object]] = []
    writer = None
    f = args.out.open("w", newline="") if args.out else None
    for k in range(max(len(goals) for _, _, goals in cells)):
        for name, setting, goals in cells:
            if k >= len(goals):
                continue
            ref = args.reference_limit if k % args.reference_every == 0 else None
            rows.append(run_goal(fd, name, setting, goals[k], args.budget, ref, args.clock))
            print(f"  {name} {setting} {' '.join(goals[k])}: project {rows[-1]['project']} "
                  f"driver {rows[-1]['driver']} reference {rows[-1]['reference']}", flush=True)
            if f is not None:
                if writer is None:
                    writer = csv.DictWriter(f, fieldnames=FIELDS)
                    writer.writeheader()
                writer.writerow(rows[-1])
                f.flush()
    if f is not None:
        f.close()
    return rows


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--budget", type=float, default=1.0, help="search budget per goal [s] (default 1)")
    ap.add_argument("--multi", type=int, default=20, help="multi-task goals per household (default 20)")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--reference-limit", type=float, default=None, help="driver lama limit for the reference [s]")
    ap.add_argument("--reference-every", type=int, default=6, help="every n-th goal of each household and "
                    "setting also gets the reference run (default 6)")
    ap.add_argument("--households", nargs="+", default=["household-1", "household-2"])
    ap.add_argument("--settings", nargs="+", default=["HFAS", "AFHS"])
    ap.add_argument("--clock", choices=("cpu", "wall"), default="cpu", help="what the project's budget counts")
    ap.add_argument("--out", type=Path, default=None, help="write one CSV row per goal here (as it goes)")
    ap.add_argument("--summarise", type=Path, default=None, help="only print the summary of such a CSV file")
    args = ap.parse_args()
    if args.summarise:
        with args.summarise.open(newline="") as f:
            rows = [_typed(r) for r in csv.DictReader(f)]
    else:
        rows = _run_all(args)
    print(f"\nbudget {args.budget:g} s ({args.clock} clock for the project); project = plan_joint default search, driver = fast-downward.py --alias "
          f"lama on the saved PDDL; costs in tenths of a second")
    print(f"{'':24} {'goals':>5} {'unsolved':>8} {'<= driver':>10} {'median ratio':>13} {'vs reference':>18}")
    for name in args.households:
        for setting in args.settings:
            print(summarise([r for r in rows if r["household"] == name and r["setting"] == setting],
                            f"{name} {setting}"))
    print(summarise(rows, "all"))


if __name__ == "__main__":
    main()
