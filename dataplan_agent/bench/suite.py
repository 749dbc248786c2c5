"""``dataplan bench all --out DIR``: every registered benchmark with the paper's trial counts (or ``--quick``),
then the report.

Each benchmark of :data:`~dataplan_agent.bench.registry.BENCHMARKS` that has a ``suite`` hook runs into
``DIR/<its folder>/`` in registry order (H1 both promptings in ``DIR/h1/<prompting>/``, ``DIR/h2``,
``DIR/h3``, ``DIR/h4``, ``DIR/preference``, ``DIR/preference/anticipation``, ``DIR/collision``; an
``extra`` one such as ``collaboration`` only when named in ``extras``), each with ``trials.csv`` and
``summary.csv``; then ``DIR/run.json`` (machine, versions, revision, durations) and ``DIR/report.md`` and
``DIR/figures`` (:func:`~dataplan_agent.bench.report.write_report`). Every part resumes like its own
command, so an interrupted ``all`` continues where it stopped.

``--quick`` is a smoke run: the same code on a few trials of each part (used by the test suite).
"""

from __future__ import annotations

import json
import sys
import time
from dataclasses import dataclass
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path

from dataplan_agent.bench.protocol import SuiteContext
from dataplan_agent.bench.provenance import git_revision, machine, package_version
from dataplan_agent.bench.registry import BENCHMARKS
from dataplan_agent.bench.runner import RunOptions
from dataplan_agent.fast_downward.driver import Alias
from dataplan_env.household import Household

__all__ = ["SuiteConfig", "run_all"]

VERSIONED = ("numpy", "pettingzoo", "gymnasium", "up-fast-downward", "matplotlib", "tqdm", "ray")


@dataclass(frozen=True)
class SuiteConfig:
    households: tuple[Household, ...]
    quick: bool = False
    alias: Alias = "lama-first"
    time_limit_s: float = 5.0  # the planner's budget per call [s] (H2: 4x this per level)
    llm: str = "offline"
    extras: tuple[str, ...] = ()  # extra benchmarks to run too (not one of the paper's experiments)

    def __post_init__(self) -> None:
        if not self.households:
            raise ValueError("bench all needs at least one household")
        unknown = [name for name in self.extras if name not in BENCHMARKS]
        if unknown:
            raise ValueError(f"unknown extra benchmark(s) {', '.join(unknown)}; registered: "
                             f"{', '.join(BENCHMARKS.names())}")


def _versions() -> dict[str, str]:
    out = {}
    for name in VERSIONED:
        try:
            out[name] = version(name)
        except PackageNotFoundError:
            continue
    return out


def run_all(config: SuiteConfig, out_dir: str | Path, options: RunOptions | None = None) -> Path:
    """Run every part into ``out_dir`` (resuming), record ``run.json``, write the report; returns its path."""
    from dataplan_agent.bench.report import write_report

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    options = options or RunOptions()
    context = SuiteContext(config.households, config.quick, config.alias, config.time_limit_s, config.llm, options)
    durations: dict[str, float] = {}
    for benchmark in BENCHMARKS:
        if benchmark.suite is None or (benchmark.extra and benchmark.name not in config.extras):
            continue
        t0 = time.perf_counter()
        if options.progress:
            print(f"bench all: {benchmark.name} ...", file=sys.stderr, flush=True)
        benchmark.suite(context, out / benchmark.directory)
        durations[benchmark.name] = round(time.perf_counter() - t0, 1)
    run = {"git_revision": git_revision(), "env_version": package_version(), "machine": machine(),
           "versions": _versions(), "command": " ".join(["dataplan", *sys.argv[1:]]) if sys.argv else "",
           "config": {"households": [h.name for h in config.households], "quick": config.quick,
                      "alias": config.alias, "time_limit_s": config.time_limit_s, "llm": config.llm,
                      "jobs": options.jobs, "executor": options.executor},
           "durations_s": durations}
    (out / "run.json").write_text(json.dumps(run, indent=2) + "\n", encoding="utf-8")
    return write_report(out)
