"""`dataplan bench h2|h3|h4`: the planning, collaboration and adaptation benchmarks.

Each writes ``DIR/trials.csv`` (one row per trial; an existing file is resumed: trials already in it are
skipped) and ``DIR/summary.csv`` (computed from ``trials.csv``), and prints the summary table.
Exit codes: 0 success; 2 bad input, reported by :func:`dataplan_agent.cli.main`.
"""

from __future__ import annotations

import argparse
import time
from dataclasses import asdict
from pathlib import Path
from typing import Any

from dataplan_agent.commands.common import DEFAULT_HOUSEHOLD, bench_subparsers, emit, seed_arg


def _finish(args: argparse.Namespace, summary: list[Any], text: str, t0: float) -> int:
    out = Path(args.out)
    if args.json:
        emit({"summary": [asdict(s) for s in summary],
              "files": [str(out / "trials.csv"), str(out / "summary.csv")]})
    else:
        print(text)
        print(f"wrote {out / 'trials.csv'}, {out / 'summary.csv'} ({time.perf_counter() - t0:.1f} s)")
    return 0


def cmd_bench_h2(args: argparse.Namespace) -> int:
    from dataplan_agent.bench import h2

    t0 = time.perf_counter()
    config = h2.H2Config(households=tuple(args.household or ()), scenarios=tuple(args.scenario or ()),
                         tasks=args.tasks, levels=tuple(args.levels), setting=args.setting, alias=args.alias,
                         objective=args.objective, time_limit_s=args.time_limit,
                         time_increment_s=args.time_increment, max_time_limit_s=args.max_time_limit)
    summary = h2.run_h2(config, args.out)
    title = (f"H2 cost and plan length ratios to no anticipation ({args.tasks} tasks, {args.setting}, "
             f"{args.alias}, objective {args.objective})")
    return _finish(args, summary, h2.format_h2(summary, title), t0)


def cmd_bench_h3(args: argparse.Namespace) -> int:
    from dataplan_agent.bench import h3

    t0 = time.perf_counter()
    config = h3.H3Config(household=args.household, trials=args.trials, seed=args.seed,
                         tasks_per_goal=args.tasks_per_goal, settings=tuple(args.settings),
                         robot_rooms=tuple(args.robot_rooms or ()), human_rooms=tuple(args.human_rooms or ()),
                         objectives=tuple(args.objectives), alias=args.alias, time_limit_s=args.time_limit)
    summary = h3.run_h3(config, args.out)
    title = (f"H3 zeta = makespan joint / best single actor ({args.household}, {args.trials} goals of "
             f"{args.tasks_per_goal} tasks per cell, seed {args.seed}, {args.alias})")
    return _finish(args, summary, h3.format_h3(summary, title), t0)


def cmd_bench_h4(args: argparse.Namespace) -> int:
    from dataplan_agent.bench import h4

    t0 = time.perf_counter()
    goals = tuple(tuple(t.strip() for t in g.split(",") if t.strip()) for g in args.goal or ())
    config = h4.H4Config(household=args.household, task_counts=tuple(args.task_counts),
                         goals_per_count=args.goals_per_count, errors=tuple(args.errors), goals=goals,
                         seed=args.seed, setting=args.setting, alias=args.alias, time_limit_s=args.time_limit,
                         max_time=args.max_time)
    summary = h4.run_h4(config, args.out)
    title = (f"H4 fraction of goal tasks done without adaptation in the adaptive run's time "
             f"({args.household}, {args.setting}, seed {args.seed}, {args.alias})")
    return _finish(args, summary, h4.format_h4(summary, title), t0)


def _common(p: argparse.ArgumentParser, time_limit: float) -> None:
    p.add_argument("--out", required=True, help="directory for trials.csv and summary.csv (resumed if present)")
    p.add_argument("--alias", choices=("lama-first", "lama"), default="lama-first",
                   help="Fast Downward configuration (default lama-first)")
    p.add_argument("--time-limit", type=float, default=time_limit,
                   help=f"planner time limit per call [s] (default {time_limit:g})")
    p.add_argument("--json", action="store_true", help="print one JSON document")


def register(sub: Any) -> None:
    bench = bench_subparsers(sub)
    p2 = bench.add_parser("h2", help="H2: execution cost and plan length, anticipating 0-4 tasks")
    _common(p2, 5.0)
    p2.add_argument("--household", action="append", help="a household (repeatable; default: all)")
    p2.add_argument("--scenario", action="append", help="an anticipation scenario id (repeatable; default: all)")
    p2.add_argument("--tasks", choices=("anticipated", "expected"), default="anticipated",
                    help="the routine: the offline anticipator's 4 tasks (default) or the scenario's expected")
    p2.add_argument("--levels", type=int, nargs="+", default=[0, 1, 2, 3, 4], help="anticipation levels")
    p2.add_argument("--setting", choices=("HFAS", "AFHS"), default="HFAS")
    p2.add_argument("--objective", choices=("cost", "makespan"), default="cost")
    p2.add_argument("--time-increment", type=float, default=5.0, help="added to the limit after a timeout [s]")
    p2.add_argument("--max-time-limit", type=float, default=20.0, help="the largest limit [s]")
    p2.set_defaults(func=cmd_bench_h2)

    p3 = bench.add_parser("h3", help="H3: zeta, makespan with collaboration / without, 16 initial conditions")
    _common(p3, 5.0)
    p3.add_argument("--household", default=DEFAULT_HOUSEHOLD, help=f"default {DEFAULT_HOUSEHOLD}")
    p3.add_argument("--trials", type=int, default=5, help="goals per initial condition (default 5; paper 50)")
    p3.add_argument("--seed", type=seed_arg, default=0)
    p3.add_argument("--tasks-per-goal", type=int, default=2)
    p3.add_argument("--settings", nargs="+", choices=("HFAS", "AFHS"), default=["HFAS", "AFHS"])
    p3.add_argument("--robot-rooms", nargs="+", help="robot start rooms (default: all four)")
    p3.add_argument("--human-rooms", nargs="+", help="human start rooms (default: all four)")
    p3.add_argument("--objectives", nargs="+", choices=("cost", "makespan"), default=["cost", "makespan"],
                    help="joint-plan objectives to record (default both)")
    p3.set_defaults(func=cmd_bench_h3)

    p4 = bench.add_parser("h4", help="H4: adaptation to failed human pick-ups vs none")
    _common(p4, 10.0)
    p4.add_argument("--household", default=DEFAULT_HOUSEHOLD, help=f"default {DEFAULT_HOUSEHOLD}")
    p4.add_argument("--task-counts", type=int, nargs="+", default=[1, 2, 3, 4], help="tasks per goal")
    p4.add_argument("--goals-per-count", type=int, default=4, help="goals per task count (default 4)")
    p4.add_argument("--errors", type=int, nargs="+", default=[1, 2, 3], help="failed human pick-ups K")
    p4.add_argument("--goal", action="append",
                    help="an explicit goal, comma-separated task ids (repeatable; replaces the seeded draw)")
    p4.add_argument("--seed", type=seed_arg, default=0)
    p4.add_argument("--setting", choices=("HFAS", "AFHS"), default="HFAS")
    p4.add_argument("--max-time", type=float, default=3600.0, help="episode truncation [s] of adaptive runs")
    p4.set_defaults(func=cmd_bench_h4)
