"""Planning speed: warm replanning (first plan and final plan) and cold ``dataplan plan`` processes.

    python benchmarks/planning_speed.py [--goals 40] [--seed 0] [--cold 10] [--budget S] [--against DIR]

Warm (one process): for each household, draws random 2-task and 4-task goals from the task instances
(seeded) and plans each one jointly with the default search (anytime LAMA, ``--budget`` seconds, default
the library's ``DEFAULT_BUDGET_S``) and with ``lama-first``; prints the medians of the time to the first
plan (``timings.first_plan_s``), of the whole call (``total_s``: the final plan, after the budget and
the chained candidate), the p90 of total_s, and the grounded operator count.  The planning state
(grounding, costs, mutex groups, SAS operators) is loaded once first (set-up).

Cold: ``--cold`` fresh ``dataplan plan`` processes for one 2-task goal with the default options and
with ``--alias lama-first`` (the disk caches warmed by one run first), median wall time.  The
packages are byte-compiled first, as ``pip install`` does: where ``PYTHONDONTWRITEBYTECODE`` is set
(this project's sandbox), a fresh process would otherwise compile ~60 modules from source each time;
the default search is also timed without bytecode, for the record.  ``--against DIR`` also times the
same commands from another checkout (``git worktree add DIR <rev>``), alternating with this one, so a
loaded machine slows both alike.
"""

from __future__ import annotations

import argparse
import compileall
import os
import random
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from dataplan_agent.planning import DEFAULT_BUDGET_S, plan_joint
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


ROOT = Path(__file__).resolve().parents[1]
COLD_TASKS = ("prepare_food/breakfast/boiled_eggs", "serve_drink/coffee")


def _cold_command(checkout: Path, options: list[str]) -> tuple[list[str], dict[str, str]]:
    """``dataplan plan`` for the cold goal, run from ``checkout`` (its packages first on the path)."""
    env = {**os.environ, "PYTHONPATH": str(checkout)}
    return [sys.executable, "-m", "dataplan_agent.cli", "plan", "--tasks", *COLD_TASKS, *options], env


def _cold(runs: int, options: list[str], checkouts: list[Path], bytecode: bool = True) -> list[float]:
    """Median wall seconds of fresh ``dataplan plan`` processes per checkout (alternating; caches warm)."""
    commands = []
    for checkout in checkouts:
        cmd, env = _cold_command(checkout, options)
        if bytecode:
            for package in ("dataplan_env", "dataplan_agent"):
                compileall.compile_dir(checkout / package, quiet=1)
        else:  # an empty bytecode folder: every module is compiled from source, nothing is written
            env.update(PYTHONDONTWRITEBYTECODE="1", PYTHONPYCACHEPREFIX=tempfile.mkdtemp(prefix="dataplan-nopyc-"))
        subprocess.run(cmd, env=env, cwd=checkout, capture_output=True, check=False)  # warm the disk caches
        commands.append((cmd, env, checkout))
    walls: list[list[float]] = [[] for _ in checkouts]
    for _ in range(runs):
        for k, (cmd, env, checkout) in enumerate(commands):
            t0 = time.perf_counter()
            subprocess.run(cmd, env=env, cwd=checkout, capture_output=True, check=False)
            walls[k].append(time.perf_counter() - t0)
    return [statistics.median(w) for w in walls]


def _print_cold(runs: int, against: Path | None) -> None:
    checkouts = [ROOT] + ([against.resolve()] if against else [])
    names = ["this checkout"] + ([f"--against {against}"] if against else [])
    default = f"default (lama, budget {DEFAULT_BUDGET_S:g} s)"
    cases = [(default, [], True), ("--alias lama-first", ["--alias", "lama-first"], True),
             (f"{default}, no bytecode", [], False)]
    for label, options, bytecode in cases:
        medians = _cold(runs, options, checkouts, bytecode)
        figures = "; ".join(f"{n} {m:.3f} s" for n, m in zip(names, medians))
        print(f"cold `dataplan plan` 2-task goal, {label}: median of {runs} fresh processes, wall: {figures}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--goals", type=int, default=40, help="goals per size and household (0: skip the warm part)")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--cold", type=int, default=10, help="fresh processes per search (0: skip)")
    ap.add_argument("--budget", type=float, default=DEFAULT_BUDGET_S,
                    help=f"anytime budget [s] (default {DEFAULT_BUDGET_S:g}, the library's default)")
    ap.add_argument("--against", type=Path, help="another checkout to time the cold commands against")
    args = ap.parse_args()
    print(f"load average (1, 5, 15 min) at the start: {' '.join(f'{x:.2f}' for x in os.getloadavg())}")
    print(f"{'household':12} {'tasks':>5} {'search':>10} {'solved':>7} {'median first_plan_s':>20} "
          f"{'median total_s':>15} {'p90 total_s':>12} {'operators':>10}")
    for name in ("household-1", "household-2") if args.goals else ():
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
        print(f"{name:12} set-up (planning state from the disk caches, once per process): {setup:.2f} s")
    if args.cold:
        _print_cold(args.cold, args.against)
    print(f"load average (1, 5, 15 min) at the end: {' '.join(f'{x:.2f}' for x in os.getloadavg())}")


if __name__ == "__main__":
    main()
