"""Plan quality: the project's plan cost vs Fast Downward's own driver on the saved PDDL, same search, same budget.

    python benchmarks/plan_quality.py [--budget S] [--multi 20] [--reference-limit 60 --reference-every 6]
                                      [--reference-cache refs.csv] [--out quality.csv] [--summarise quality.csv]
    python benchmarks/plan_quality.py --reference-only --reference-limit 60 --reference-cache refs.csv --jobs 2

Goal set per household: the default instance of each of the 16 task families, plus ``--multi``
multi-task goals (2-4 tasks, seeded), in both speed settings.  For each goal:

* **project**: ``plan_joint`` with the default search (anytime LAMA on the multi-valued encoding,
  ``budget_s=--budget``, chained one-task plans as a candidate), saving domain.pddl and problem.pddl;
  the budget counts the search's CPU seconds (``--clock cpu``, as the driver's limit does) unless
  ``--clock wall``;
* **driver**: Fast Downward's driver (``--alias lama``, its own translator, given 60 s) on those files
  with a search limit of ``--budget`` seconds (CPU seconds, rounded up to whole seconds);
* **reference** (every ``--reference-every``-th goal only): the driver with ``--reference-limit`` seconds
  of search CPU.  With ``--reference-cache FILE`` its results are kept in a CSV keyed by the SHA-256 of
  the saved domain and problem text (and the limit), with the anytime curve (search-clock seconds and
  cost of every improvement), so a later run reuses them while those files are unchanged and recomputes
  them otherwise.  ``--reference-only`` fills that cache, ``--jobs`` driver runs at a time (the driver's
  limit is CPU time, so running two at once does not change what each one finds).

Prints, per household and setting and overall: goals, the share of goals where the project's cost is
<= the driver's, the median cost ratio project/driver, and (if run) the median ratio project/reference.
Costs are C(pi) in tenths of a second.  All planner calls run one at a time (2-core machine).
"""

from __future__ import annotations

import argparse
import csv
import hashlib
import random
import re
import statistics
import tempfile
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

from dataplan_agent.fast_downward.driver import FastDownward
from dataplan_agent.planning import DEFAULT_BUDGET_S, plan_joint
from dataplan_env.constants import SETTINGS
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


_IMPROVEMENT = re.compile(r"^\[t=([0-9.eE+-]+)s[^\]]*\] Plan cost: (\d+)", re.MULTILINE)
REFERENCE_FIELDS = ("digest", "limit_s", "household", "setting", "tasks", "cost", "curve")


def problem_digest(domain: str, problem: str) -> str:
    return hashlib.sha256(domain.encode() + b"\0" + problem.encode()).hexdigest()


def saved_problem(household: str, setting: str, goal: list[str]) -> tuple[str, str]:
    """The domain and problem text ``plan_joint`` saves for this goal (they do not depend on the search)."""
    with tempfile.TemporaryDirectory(prefix="dataplan-quality-") as tmp:
        plan_joint(household, goal, setting=setting, alias="lama-first", chain=False, save_dir=Path(tmp))
        return (Path(tmp) / "domain.pddl").read_text(), (Path(tmp) / "problem.pddl").read_text()


def reference_run(fd: FastDownward, domain: str, problem: str, limit_s: float) -> tuple[int | None, str]:
    """Anytime LAMA through the official driver: final cost and its curve ``t:cost;...`` (search clock [s])."""
    with tempfile.TemporaryDirectory(prefix="dataplan-reference-") as tmp:
        result = fd.plan_pddl(domain, problem, alias="lama", time_limit_s=limit_s, translate_limit_s=60,
                              save_dir=tmp)
        log = (Path(tmp) / "search.log").read_text() if (Path(tmp) / "search.log").is_file() else ""
    return result.cost, ";".join(f"{float(t):.3f}:{c}" for t, c in _IMPROVEMENT.findall(log))


def cost_at(curve: str, t_s: float) -> int | None:
    """The reference's best cost after ``t_s`` seconds of its search clock (``None``: no plan yet)."""
    best = None
    for point in filter(None, curve.split(";")):
        t, c = point.split(":")
        if float(t) <= t_s:
            best = int(c)
    return best


class ReferenceCache:
    """Reference results in a CSV keyed by (problem digest, limit); rows are appended as they finish."""

    def __init__(self, path: Path | None) -> None:
        self.path = path
        self.rows: dict[tuple[str, float], dict[str, str]] = {}
        if path is not None and path.is_file():
            with path.open(newline="") as f:
                for r in csv.DictReader(f):
                    self.rows[(r["digest"], float(r["limit_s"]))] = r

    def get(self, digest: str, limit_s: float) -> dict[str, str] | None:
        return self.rows.get((digest, float(limit_s)))

    def put(self, row: dict[str, str]) -> None:
        self.rows[(row["digest"], float(row["limit_s"]))] = row
        if self.path is None:
            return
        new = not self.path.is_file()
        with self.path.open("a", newline="") as f:
            writer = csv.DictWriter(f, fieldnames=REFERENCE_FIELDS)
            if new:
                writer.writeheader()
            writer.writerow(row)


def reference(fd: FastDownward, cache: ReferenceCache, domain: str, problem: str, limit_s: float,
              label: tuple[str, str, str]) -> dict[str, str]:
    digest = problem_digest(domain, problem)
    hit = cache.get(digest, limit_s)
    if hit is not None:
        return hit
    cost, curve = reference_run(fd, domain, problem, limit_s)
    row = {"digest": digest, "limit_s": str(float(limit_s)), "household": label[0], "setting": label[1],
           "tasks": label[2], "cost": "" if cost is None else str(cost), "curve": curve}
    cache.put(row)
    return row


def run_goal(fd: FastDownward, household: str, setting: str, goal: list[str], budget: float,
             reference_limit: float | None, clock: str = "cpu",
             cache: ReferenceCache | None = None, driver_run: bool = True) -> dict[str, object]:
    with tempfile.TemporaryDirectory(prefix="dataplan-quality-") as tmp:
        plan = plan_joint(household, goal, setting=setting, budget_s=budget, save_dir=Path(tmp), budget_clock=clock)
        ours = round(plan.cost_s * 10) if plan.solved else None
        domain, problem = (Path(tmp) / "domain.pddl").read_text(), (Path(tmp) / "problem.pddl").read_text()
    driver = fd.plan_pddl(domain, problem, alias="lama", time_limit_s=budget, translate_limit_s=60) \
        if driver_run else None
    ref = None
    if reference_limit:
        ref = reference(fd, cache or ReferenceCache(None), domain, problem, reference_limit,
                        (household, setting, " ".join(goal)))
    return {"household": household, "setting": setting, "tasks": " ".join(goal), "project": ours,
            "project_first_plan_s": round(plan.timings.get("first_plan_s", 0.0), 3),
            "project_total_s": round(plan.timings["total_s"], 3), "driver": driver.cost if driver else None,
            "reference": int(ref["cost"]) if ref and ref["cost"] else None,
            "reference_at_budget": cost_at(ref["curve"], budget) if ref else None,
            "winner": plan.candidates and min(plan.candidates, key=lambda c: c[1])[0]}


def fill_references(args: argparse.Namespace) -> None:
    """``--reference-only``: the reference for every goal, ``--jobs`` driver runs at a time, into the cache."""
    fd, cache = FastDownward(cache_size=0), ReferenceCache(args.reference_cache)
    todo = []
    for name in args.households:
        for setting in args.settings:
            for goal in goal_set(name, args.multi, args.seed):
                domain, problem = saved_problem(name, setting, goal)
                if cache.get(problem_digest(domain, problem), args.reference_limit) is None:
                    todo.append((domain, problem, (name, setting, " ".join(goal))))
    print(f"{len(todo)} reference runs of {args.reference_limit:g} s to do, {args.jobs} at a time", flush=True)
    with ThreadPoolExecutor(max_workers=args.jobs) as pool:
        for row in pool.map(lambda t: reference(fd, cache, t[0], t[1], args.reference_limit, t[2]), todo):
            print(f"  {row['household']} {row['setting']} {row['tasks']}: {row['cost']} ({row['curve']})", flush=True)


def summarise(rows: list[dict[str, object]], label: str) -> str:
    pairs = [(r["project"], r["driver"]) for r in rows if r["project"] is not None and r["driver"] is not None]
    ratios = [p / d for p, d in pairs if d]  # type: ignore[operator]
    share = sum(p <= d for p, d in pairs) / len(pairs) if pairs else float("nan")  # type: ignore[operator]
    refs = [r["project"] / r["reference"] for r in rows  # type: ignore[operator]
            if r["reference"] and r["project"] is not None]
    ref = (f"{statistics.median(refs):.3f} max {max(refs):.2f} <=1.05: {sum(v <= 1.05 for v in refs)}/{len(refs)}"
           if refs else "-")
    unsolved = sum(r["project"] is None for r in rows)
    return (f"{label:24} {len(rows):>5} {unsolved:>8} {share * 100:>9.1f}% "
            f"{statistics.median(ratios) if ratios else float('nan'):>13.3f}   {ref}")


FIELDS = ("household", "setting", "tasks", "project", "project_first_plan_s", "project_total_s", "driver",
          "reference", "reference_at_budget", "winner")


def _typed(row: dict[str, str]) -> dict[str, object]:
    out: dict[str, object] = dict(row)
    for k in ("project", "driver", "reference", "reference_at_budget"):
        out[k] = int(row[k]) if row.get(k) not in (None, "", "None") else None
    return out


def _run_all(args: argparse.Namespace) -> list[dict[str, object]]:
    """Every goal, interleaved over (household, setting) cells so a cut-short run still covers all cells;
    each row is appended to ``--out`` as soon as it is done."""
    fd, cache = FastDownward(cache_size=0), ReferenceCache(args.reference_cache)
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
            rows.append(run_goal(fd, name, setting, goals[k], args.budget, ref, args.clock, cache,
                                 not args.skip_driver))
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
    ap.add_argument("--budget", type=float, default=DEFAULT_BUDGET_S,
                    help=f"search budget per goal [s] (default: the planner's default, {DEFAULT_BUDGET_S:g})")
    ap.add_argument("--multi", type=int, default=20, help="multi-task goals per household (default 20)")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--reference-limit", type=float, default=None, help="driver lama limit for the reference [s]")
    ap.add_argument("--reference-every", type=int, default=6, help="every n-th goal of each household and "
                    "setting also gets the reference run (default 6)")
    ap.add_argument("--households", nargs="+", default=["household-1", "household-2"])
    ap.add_argument("--settings", nargs="+", choices=SETTINGS, default=list(SETTINGS))
    ap.add_argument("--clock", choices=("cpu", "wall"), default="cpu", help="what the project's budget counts")
    ap.add_argument("--skip-driver", action="store_true", help="no driver run with the project's budget")
    ap.add_argument("--reference-cache", type=Path, default=None, help="reference results CSV (read and appended)")
    ap.add_argument("--reference-only", action="store_true", help="only fill --reference-cache for every goal")
    ap.add_argument("--jobs", type=int, default=1, help="reference runs at a time with --reference-only")
    ap.add_argument("--out", type=Path, default=None, help="write one CSV row per goal here (as it goes)")
    ap.add_argument("--summarise", type=Path, default=None, help="only print the summary of such a CSV file")
    args = ap.parse_args()
    if args.reference_only:
        if not args.reference_limit or args.reference_cache is None:
            ap.error("--reference-only needs --reference-limit and --reference-cache")
        fill_references(args)
        return
    if args.summarise:
        with args.summarise.open(newline="") as f:
            rows = [_typed(r) for r in csv.DictReader(f)]
    else:
        rows = _run_all(args)
    print(f"\nbudget {args.budget:g} s ({args.clock} clock for the project); project = plan_joint default search, driver = fast-downward.py --alias "
          f"lama on the saved PDDL; costs in tenths of a second")
    print(f"{'':24} {'goals':>5} {'unsolved':>8} {'<= driver':>10} {'median ratio':>13}   vs reference "
          "(median, max, goals within 5 %)")
    for name in args.households:
        for setting in args.settings:
            print(summarise([r for r in rows if r["household"] == name and r["setting"] == setting],
                            f"{name} {setting}"))
    print(summarise(rows, "all"))


if __name__ == "__main__":
    main()
