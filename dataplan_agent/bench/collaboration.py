"""Does collaboration pay?  Joint makespan vs the better single actor's over 2-task goals.
(``dataplan bench collaboration``; was ``benchmarks/collaboration.py``.)

Goals are all pairs of the task families' default instances of each household (120 pairs each), from
the household's start places. For each goal, speed setting and joint objective, the joint plan (both
actors) and each actor's own plan (its actions only, for every task) are computed; zeta = joint makespan /
best single-actor makespan (< 1: collaboration pays). H3 (:mod:`dataplan_agent.bench.h3`) is the
paper's version of this question; this sweep covers every family pair once, from the default starts.

``trials.csv``: one row per (household, setting, goal, objective), resumable like every benchmark;
``summary.csv``: per (household, setting, objective) the share of goals with zeta < 1, the median and the
10th/90th percentiles of zeta.
"""

from __future__ import annotations

import argparse
import itertools
import statistics
from collections.abc import Sequence
from dataclasses import dataclass, fields
from pathlib import Path
from typing import Any

from dataplan_agent.bench.protocol import Benchmark, SuiteContext, add_sweep_arguments
from dataplan_agent.bench.records import SEP, TrialLog, provenance, ratio, table
from dataplan_agent.bench.runner import RunOptions, run_sweep
from dataplan_agent.fast_downward.driver import Alias
from dataplan_env.constants import ACTORS, SETTINGS
from dataplan_env.household import Household

__all__ = ["BENCHMARK", "CollabConfig", "CollabSummary", "CollabTrial", "format_collaboration", "run_collaboration",
           "summarise_collaboration"]

KEY = ("household", "setting", "tasks", "alias", "objective", "time_limit_s")
TIMING_COLUMNS = ("planning_s",)


@dataclass(frozen=True)
class CollabConfig:
    households: tuple[Household, ...]
    settings: tuple[str, ...] = SETTINGS
    objectives: tuple[str, ...] = ("cost", "makespan")
    alias: Alias = "lama-first"
    time_limit_s: float = 2.0  # the planner's budget per call [s]
    limit: int | None = None  # only the first N pairs per household (a quick look)

    def __post_init__(self) -> None:
        if self.limit is not None and self.limit < 1:
            raise ValueError(f"limit must be >= 1 (or None for every pair), got {self.limit!r}")


@dataclass(frozen=True)
class CollabTrial:
    household: str
    setting: str
    tasks: str
    alias: str
    objective: str
    time_limit_s: float
    status: str  # the joint plan's
    joint_makespan_s: float | None
    joint_cost_s: float | None
    robot_makespan_s: float | None  # the robot alone (None: it cannot)
    human_makespan_s: float | None
    best_single_makespan_s: float | None
    zeta: float | None
    planning_s: float
    seed: int
    env_version: str
    git_revision: str


@dataclass(frozen=True)
class CollabSummary:
    household: str
    setting: str
    objective: str
    n: int
    zeta_below_1: float | None
    zeta_median: float | None
    zeta_p10: float | None
    zeta_p90: float | None


SUMMARY_HEADER = tuple(f.name for f in fields(CollabSummary))


@dataclass(frozen=True)
class _Unit:
    config: CollabConfig
    household: Household
    setting: str
    objective: str
    goal: tuple[str, str]


def _run_unit(unit: _Unit) -> CollabTrial:
    import time

    from dataplan_agent.planning import plan_joint

    h, c = unit.household, unit.config
    t0 = time.perf_counter()
    opts: dict[str, Any] = {"setting": unit.setting, "alias": c.alias, "time_limit_s": c.time_limit_s}
    joint = plan_joint(h, unit.goal, objective=unit.objective, **opts)
    single = {a: plan_joint(h, unit.goal, actors=(a,), **opts) for a in ACTORS}
    spans = [p.makespan for p in single.values() if p.solved]
    best = min(spans) if spans else None
    return CollabTrial(h.name, unit.setting, SEP.join(unit.goal), c.alias, unit.objective, c.time_limit_s,
                       joint.status.value, joint.makespan if joint.solved else None,
                       joint.cost_s if joint.solved else None,
                       single["robot"].makespan if single["robot"].solved else None,
                       single["human"].makespan if single["human"].solved else None, best,
                       ratio(joint.makespan, best) if joint.solved else None,
                       round(time.perf_counter() - t0, 4), 0, **provenance())


def run_collaboration(config: CollabConfig, out_dir: str | Path, options: RunOptions | None = None
                      ) -> list[CollabSummary]:
    """Run the missing goals into ``out_dir/trials.csv``, write ``summary.csv``, return the summary."""
    from dataplan_env.tasks import default_instance, family_ids

    out = Path(out_dir)
    log = TrialLog(out / "trials.csv", CollabTrial, KEY)
    units = []
    for h in config.households:
        defaults = [default_instance(h, f).instance for f in family_ids()]
        pairs = list(itertools.combinations(defaults, 2))[:config.limit]
        for setting, objective, goal in itertools.product(config.settings, config.objectives, pairs):
            if not log.has(household=h.name, setting=setting, tasks=SEP.join(goal), alias=config.alias,
                           objective=objective, time_limit_s=config.time_limit_s):
                units.append(_Unit(config, h, setting, objective, goal))
    return run_sweep(_run_unit, units, options, "collaboration", log, summarise_collaboration, SUMMARY_HEADER)


def summarise_collaboration(rows: Sequence[dict[str, str]]) -> list[CollabSummary]:
    groups: dict[tuple[str, str, str], list[float]] = {}
    for r in rows:
        z = groups.setdefault((r["household"], r["setting"], r["objective"]), [])
        if r["zeta"] != "":
            z.append(float(r["zeta"]))
    out = []
    for key, z in groups.items():
        if not z:
            out.append(CollabSummary(*key, 0, None, None, None, None))
            continue
        dec = statistics.quantiles(z, n=10) if len(z) > 1 else [z[0]] * 9
        out.append(CollabSummary(*key, len(z), sum(v < 1 for v in z) / len(z), statistics.median(z), dec[0],
                                 dec[-1]))
    return out


def format_collaboration(summary: Sequence[CollabSummary], title: str = "") -> str:
    return table(SUMMARY_HEADER, summary, title)


# ----------------------------------------------------------------------------------- the benchmark's hooks


def add_arguments(p: argparse.ArgumentParser) -> None:
    add_sweep_arguments(p, 2.0)
    p.add_argument("--objectives", nargs="+", choices=("cost", "makespan"), default=["cost", "makespan"])
    p.add_argument("--limit", type=int, help="only the first N pairs per household (a quick look)")


def from_args(args: argparse.Namespace, households: tuple[Household, ...]) -> CollabConfig:
    return CollabConfig(households=households, objectives=tuple(args.objectives), alias=args.alias,
                        time_limit_s=args.time_limit, limit=args.limit)


def suite(context: SuiteContext, out: Path) -> None:
    """``bench all`` with ``extras=("collaboration",)``: every pair (``--quick``: the first 3 per household)."""
    run_collaboration(CollabConfig(households=context.households, alias=context.alias,
                                   limit=3 if context.quick else None), out, context.options)


BENCHMARK = Benchmark(
    name="collaboration", run=run_collaboration, summary_header=SUMMARY_HEADER, add_arguments=add_arguments,
    from_args=from_args,
    title=lambda args: f"zeta = joint makespan / best single actor, every pair of default task instances ({args.alias})",
    default_households=("household-1", "household-2"), suite=suite, extra=True)
