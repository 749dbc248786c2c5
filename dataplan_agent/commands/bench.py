"""`dataplan bench NAME|all|report`: the registered benchmarks (:mod:`dataplan_agent.bench.registry`).

Each sweep writes ``DIR/trials.csv`` (one row per trial; an existing file is resumed: trials already in it
are skipped, a torn last row is dropped and re-run) and ``DIR/summary.csv`` (computed from
``trials.csv``), and prints the summary table. ``all`` runs every registered benchmark into
``DIR/<name>/`` and writes ``DIR/report.md`` and ``DIR/figures/*.png``; ``report`` re-draws those from the
CSVs. Households are resolved here, once, and handed on as values. A benchmark's options are added (and
its module imported) only when its sub-command is parsed.
Exit codes: 0 success; 2 bad input, reported by :func:`dataplan_agent.cli.main`.
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Callable, Sequence
from dataclasses import asdict
from pathlib import Path
from typing import Any

from dataplan_agent.commands.common import emit

SUITE_HOUSEHOLDS = ("household-1", "household-2")


class _BenchmarkParser(argparse.ArgumentParser):
    """A sub-command parser whose options are added on first use (so only that benchmark is imported)."""

    def __init__(self, *args: Any, add_arguments: Callable[[argparse.ArgumentParser], None] | None = None,
                 **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        self._pending = add_arguments

    def parse_known_args(self, *args: Any, **kwargs: Any) -> Any:
        if self._pending is not None:
            add, self._pending = self._pending, None
            add(self)
        return super().parse_known_args(*args, **kwargs)


def resolve_households(names: Sequence[str] | str | None, default: Sequence[str]) -> Any:
    """The CLI entry of households: names or .toml paths become values once, here (``()``: every file)."""
    from dataplan_agent.bench.protocol import Households
    from dataplan_env import paths
    from dataplan_env.household import resolve_household

    every = tuple(resolve_household(n) for n in paths.household_names())
    wanted = [names] if isinstance(names, str) else list(names or default)
    chosen = tuple(resolve_household(n) for n in dict.fromkeys(wanted)) if wanted else every
    return Households(chosen, every)


def run_options(args: argparse.Namespace) -> Any:
    from dataplan_agent.bench.runner import RunOptions

    return RunOptions(executor=args.executor, jobs=args.jobs, ray_address=args.ray_address,
                      progress=not args.no_progress)


def cmd_bench(args: argparse.Namespace) -> int:
    """``dataplan bench NAME``: build the benchmark's config from the options, run it, print its summary."""
    from dataplan_agent.bench.registry import BENCHMARKS

    benchmark = BENCHMARKS[args.benchmark]
    households = resolve_households(args.households, benchmark.default_households)
    if benchmark.command is not None:
        return benchmark.command(args, households)
    assert benchmark.from_args is not None and benchmark.run is not None  # checked by Benchmark
    t0 = time.perf_counter()
    summary = benchmark.run(benchmark.from_args(args, households.chosen), Path(args.out), run_options(args))
    out = Path(args.out)
    if args.json:
        emit({"summary": [asdict(s) for s in summary],
              "files": [str(out / "trials.csv"), str(out / "summary.csv")]})
    else:
        print(benchmark.render(summary, benchmark.title(args)))
        print(f"wrote {out / 'trials.csv'}, {out / 'summary.csv'} ({time.perf_counter() - t0:.1f} s)")
    return 0


def cmd_bench_all(args: argparse.Namespace) -> int:
    from dataplan_agent.bench.suite import SuiteConfig, run_all

    t0 = time.perf_counter()
    config = SuiteConfig(households=resolve_households(args.households, SUITE_HOUSEHOLDS).chosen, quick=args.quick,
                         alias=args.alias, time_limit_s=args.time_limit, llm=args.llm)
    report = run_all(config, args.out, run_options(args))
    print(f"wrote {report} and {Path(args.out) / 'figures'} ({time.perf_counter() - t0:.1f} s)")
    return 0


def cmd_bench_report(args: argparse.Namespace) -> int:
    from dataplan_agent.bench.report import write_report

    report = write_report(args.dir)
    print(f"wrote {report} and {Path(args.dir) / 'figures'} from the CSV files")
    return 0


def _benchmark_arguments(name: str) -> Callable[[argparse.ArgumentParser], None]:
    def add(parser: argparse.ArgumentParser) -> None:
        from dataplan_agent.bench.registry import BENCHMARKS

        hook = BENCHMARKS[name].add_arguments
        assert hook is not None  # the registry checks cli= against the declaration
        hook(parser)
        parser.set_defaults(func=cmd_bench)

    return add


def register(sub: Any) -> None:
    from dataplan_agent.bench.protocol import add_sweep_arguments
    from dataplan_agent.bench.registry import BENCHMARKS

    bench_parser = sub.add_parser("bench", help="run a benchmark of the paper's hypotheses")
    bench = bench_parser.add_subparsers(dest="benchmark", required=True, parser_class=_BenchmarkParser)
    for name in BENCHMARKS.commands():
        bench.add_parser(name, help=BENCHMARKS.help(name), add_arguments=_benchmark_arguments(name))

    pa = bench.add_parser("all", help="every hypothesis, per-trial and summary CSVs, PNG figures and report.md")
    add_sweep_arguments(pa, 5.0)
    pa.add_argument("--quick", action="store_true", help="a smoke run: a few trials of each (minutes)")
    pa.add_argument("--llm", choices=("offline", "claude", "replay"), default="offline",
                    help="H1's anticipator (default offline: no network)")
    pa.set_defaults(func=cmd_bench_all)

    pr = bench.add_parser("report", help="re-draw DIR/report.md and DIR/figures from the CSVs of `bench all`")
    pr.add_argument("dir", help="the --out directory of `dataplan bench all`")
    pr.set_defaults(func=cmd_bench_report)
