"""`dataplan bench h2|h3|h4|collaboration|all|report`: the paper's experiments.

Each sweep writes ``DIR/trials.csv`` (one row per trial; an existing file is resumed: trials already in it
are skipped, a torn last row is dropped and re-run) and ``DIR/summary.csv`` (computed from
``trials.csv``), and prints the summary table. ``all`` runs every hypothesis into ``DIR/<hypothesis>/``
and writes ``DIR/report.md`` and ``DIR/figures/*.png``; ``report`` re-draws those from the CSVs.
Exit codes: 0 success; 2 bad input, reported by :func:`dataplan_agent.cli.main`.
"""

from __future__ import annotations

import argparse
import time
from dataclasses import asdict
from pathlib import Path
from typing import Any

from dataplan_agent.commands.common import bench_subparsers, emit, seed_arg
from dataplan_env.constants import DEFAULT_HOUSEHOLD, DEFAULT_SETTING, SETTINGS


def _finish(args: argparse.Namespace, summary: list[Any], text: str, t0: float) -> int:
    out = Path(args.out)
    if args.json:
        emit({"summary": [asdict(s) for s in summary],
              "files": [str(out / "trials.csv"), str(out / "summary.csv")]})
    else:
        print(text)
        print(f"wrote {out / 'trials.csv'}, {out / 'summary.csv'} ({time.perf_counter() - t0:.1f} s)")
    return 0


def run_options(args: argparse.Namespace) -> Any:
    from dataplan_agent.bench.runner import RunOptions

    return RunOptions(executor=args.executor, jobs=args.jobs, ray_address=args.ray_address,
                      progress=not args.no_progress)


def _households(args: argparse.Namespace, default: tuple[str, ...]) -> tuple[str, ...]:
    return tuple(dict.fromkeys(args.households)) if args.households else default


def cmd_bench_h2(args: argparse.Namespace) -> int:
    from dataplan_agent.bench import h2

    t0 = time.perf_counter()
    config = h2.H2Config(households=_households(args, ()), scenarios=tuple(args.scenario or ()),
                         tasks=args.tasks, levels=tuple(args.levels), setting=args.setting, alias=args.alias,
                         objective=args.objective, budget_s=args.budget, time_increment_s=args.time_increment)
    summary = h2.run_h2(config, args.out, run_options(args))
    title = (f"H2 ratios to one task at a time ({args.tasks} tasks, {args.setting}, {args.alias}, objective "
             f"{args.objective}, {args.budget:g} s planning budget per level)")
    return _finish(args, summary, h2.format_h2(summary, title), t0)


def cmd_bench_h3(args: argparse.Namespace) -> int:
    from dataplan_agent.bench import h3

    t0 = time.perf_counter()
    config = h3.H3Config(households=_households(args, (DEFAULT_HOUSEHOLD,)), trials=args.trials, seed=args.seed,
                         tasks_per_goal=args.tasks_per_goal, settings=tuple(args.settings),
                         robot_rooms=tuple(args.robot_rooms or ()), human_rooms=tuple(args.human_rooms or ()),
                         objectives=tuple(args.objectives), alias=args.alias, time_limit_s=args.time_limit)
    summary = h3.run_h3(config, args.out, run_options(args))
    title = (f"H3 zeta = makespan joint / without collaboration ({args.trials} goals of {args.tasks_per_goal} "
             f"tasks per cell, seed {args.seed}, {args.alias})")
    return _finish(args, summary, h3.format_h3(summary, title), t0)


def cmd_bench_h4(args: argparse.Namespace) -> int:
    from dataplan_agent.bench import h4

    t0 = time.perf_counter()
    goals = tuple(tuple(t.strip() for t in g.split(",") if t.strip()) for g in args.goal or ())
    config = h4.H4Config(households=_households(args, (DEFAULT_HOUSEHOLD,)), task_counts=tuple(args.task_counts),
                         goals_per_count=args.goals_per_count, errors=tuple(args.errors), goals=goals,
                         seed=args.seed, setting=args.setting, alias=args.alias, time_limit_s=args.time_limit,
                         max_time=args.max_time)
    summary = h4.run_h4(config, args.out, run_options(args))
    title = (f"H4 fraction of goal tasks done without adaptation in the adaptive run's time "
             f"({args.setting}, seed {args.seed}, {args.alias})")
    return _finish(args, summary, h4.format_h4(summary, title), t0)


def cmd_bench_collaboration(args: argparse.Namespace) -> int:
    from dataplan_agent.bench import collaboration as collab

    t0 = time.perf_counter()
    config = collab.CollabConfig(households=_households(args, ("household-1", "household-2")),
                                 objectives=tuple(args.objectives), alias=args.alias,
                                 time_limit_s=args.time_limit, limit=args.limit)
    summary = collab.run_collaboration(config, args.out, run_options(args))
    title = f"zeta = joint makespan / best single actor, every pair of default task instances ({args.alias})"
    return _finish(args, summary, collab.format_collaboration(summary, title), t0)


def cmd_bench_all(args: argparse.Namespace) -> int:
    from dataplan_agent.bench.suite import SuiteConfig, run_all

    t0 = time.perf_counter()
    config = SuiteConfig(households=_households(args, ("household-1", "household-2")), quick=args.quick,
                         alias=args.alias, time_limit_s=args.time_limit, llm=args.llm)
    report = run_all(config, args.out, run_options(args))
    print(f"wrote {report} and {Path(args.out) / 'figures'} ({time.perf_counter() - t0:.1f} s)")
    return 0


def cmd_bench_report(args: argparse.Namespace) -> int:
    from dataplan_agent.bench.report import write_report

    report = write_report(args.dir)
    print(f"wrote {report} and {Path(args.dir) / 'figures'} from the CSV files")
    return 0


def _common(p: argparse.ArgumentParser, time_limit: float | None, out: bool = True) -> None:
    if out:
        p.add_argument("--out", required=True,
                       help="directory for trials.csv and summary.csv (resumed if present)")
    p.add_argument("--alias", choices=("lama-first", "lama"), default="lama-first",
                   help="Fast Downward configuration (default lama-first)")
    if time_limit is not None:
        p.add_argument("--time-limit", type=float, default=time_limit,
                       help=f"planner time budget per call [s] (default {time_limit:g})")
    p.add_argument("--json", action="store_true", help="print one JSON document")
    p.add_argument("--households", "--household", nargs="+", action="extend", metavar="HOUSEHOLD",
                   help="one or more household names or .toml files")
    p.add_argument("--jobs", type=int, default=1, help="parallel worker processes (or Ray CPUs; default 1)")
    p.add_argument("--executor", choices=("processes", "serial", "ray"), default="processes",
                   help="where trials run: local processes (default), this process, or Ray")
    p.add_argument("--ray-address", help="a running Ray cluster (with --executor ray; default: start one locally)")
    p.add_argument("--no-progress", action="store_true", help="no progress bar on stderr")


def register(sub: Any) -> None:
    bench = bench_subparsers(sub)
    p2 = bench.add_parser("h2", help="H2: execution cost, plan length, makespan, anticipating 0-4 tasks")
    _common(p2, None)
    p2.add_argument("--scenario", action="append", help="an anticipation scenario id (repeatable; default: all)")
    p2.add_argument("--tasks", choices=("anticipated", "expected"), default="anticipated",
                    help="the routine: the offline anticipator's 4 tasks (default) or the scenario's expected")
    p2.add_argument("--levels", type=int, nargs="+", default=[0, 1, 2, 3, 4], help="anticipation levels")
    p2.add_argument("--setting", choices=SETTINGS, default=DEFAULT_SETTING)
    p2.add_argument("--objective", choices=("cost", "makespan"), default="cost")
    p2.add_argument("--budget", type=float, default=20.0,
                    help="total planner budget of each level [s], the same for every level (default 20)")
    p2.add_argument("--time-increment", type=float, default=5.0,
                    help="added to a chunk's limit after a timeout, within the budget [s]")
    p2.set_defaults(func=cmd_bench_h2)

    p3 = bench.add_parser("h3", help="H3: zeta, makespan with collaboration / without, 16 initial conditions")
    _common(p3, 5.0)
    p3.add_argument("--trials", type=int, default=50, help="goals per initial condition (default 50, the paper's)")
    p3.add_argument("--seed", type=seed_arg, default=0)
    p3.add_argument("--tasks-per-goal", type=int, default=2)
    p3.add_argument("--settings", nargs="+", choices=SETTINGS, default=list(SETTINGS))
    p3.add_argument("--robot-rooms", nargs="+", help="robot start rooms (default: all four)")
    p3.add_argument("--human-rooms", nargs="+", help="human start rooms (default: all four)")
    p3.add_argument("--objectives", nargs="+", choices=("cost", "makespan"), default=["cost"],
                    help="joint-plan objectives to record (default cost, the paper's)")
    p3.set_defaults(func=cmd_bench_h3)

    p4 = bench.add_parser("h4", help="H4: adaptation to failed human pick-ups vs the paper's non-adaptive agent")
    _common(p4, 10.0)
    p4.add_argument("--task-counts", type=int, nargs="+", default=[1, 2, 3, 4], help="tasks per goal")
    p4.add_argument("--goals-per-count", type=int, default=4, help="goals per task count (default 4)")
    p4.add_argument("--errors", type=int, nargs="+", default=[1, 2, 3], help="failed human pick-ups K")
    p4.add_argument("--goal", action="append",
                    help="an explicit goal, comma-separated task ids (repeatable; replaces the seeded draw)")
    p4.add_argument("--seed", type=seed_arg, default=0)
    p4.add_argument("--setting", choices=SETTINGS, default=DEFAULT_SETTING)
    p4.add_argument("--max-time", type=float, default=3600.0, help="episode truncation [s] of adaptive runs")
    p4.set_defaults(func=cmd_bench_h4)

    pc = bench.add_parser("collaboration", help="joint vs best single actor over every pair of default tasks")
    _common(pc, 2.0)
    pc.add_argument("--objectives", nargs="+", choices=("cost", "makespan"), default=["cost", "makespan"])
    pc.add_argument("--limit", type=int, help="only the first N pairs per household (a quick look)")
    pc.set_defaults(func=cmd_bench_collaboration)

    pa = bench.add_parser("all", help="every hypothesis, per-trial and summary CSVs, PNG figures and report.md")
    _common(pa, 5.0)
    pa.add_argument("--quick", action="store_true", help="a smoke run: a few trials of each (minutes)")
    pa.add_argument("--llm", choices=("offline", "claude", "replay"), default="offline",
                    help="H1's anticipator (default offline: no network)")
    pa.set_defaults(func=cmd_bench_all)

    pr = bench.add_parser("report", help="re-draw DIR/report.md and DIR/figures from the CSVs of `bench all`")
    pr.add_argument("dir", help="the --out directory of `dataplan bench all`")
    pr.set_defaults(func=cmd_bench_report)
