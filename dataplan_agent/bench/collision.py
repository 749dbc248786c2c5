"""Collision avoidance between the actors (issue 10's "potential collisions detected and avoided").

For seeded two-task goals (the H3 draw, :func:`~dataplan_agent.bench.h3.goals_h3`) in each speed setting,
paired DaTAPlan episodes (robot + plan-following human, symbolic sim: both sims share the avoidance
schedule, :mod:`dataplan_env.sim.avoidance`) are run:

* **watching only**: ``avoidance=True`` with a 1 cm clearance, so the robot practically never yields but
  the actors' minimum centre-to-centre separation along their paths is measured; a *potential collision*
  is a minimum separation below ``clearance`` (default 0.8 m, the env's).
* **avoiding**: ``avoidance=True`` with ``clearance``: the robot stops for a passing human.

Recorded per trial: both minimum separations [m], the robot's total yield [s], both makespans [s] and
successes. ``summary.csv`` per (household, setting): potential collisions, how many of them kept the
clearance with avoidance, the mean minimum separations, yield and makespan ratio.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, fields
from pathlib import Path
from typing import Any

from dataplan_agent.bench.protocol import Benchmark, Rows, SuiteContext, Table, num
from dataplan_agent.bench.records import (
    SEP,
    TrialLog,
    mean_std,
    provenance,
    ratio,
    table,
)
from dataplan_agent.bench.runner import RunOptions, run_sweep
from dataplan_agent.fast_downward.driver import Alias
from dataplan_env.constants import DEFAULT_CLEARANCE, DEFAULT_SETTING, SETTINGS
from dataplan_env.household import Household

__all__ = ["BENCHMARK", "CollisionConfig", "CollisionSummary", "CollisionTrial", "format_collision", "run_collision",
           "summarise_collision"]

KEY = ("household", "setting", "trial", "seed", "clearance_m", "alias", "time_limit_s")
WATCH_CLEARANCE = 0.01  # [m] "watching only": yields only for near-contact


@dataclass(frozen=True)
class CollisionConfig:
    households: tuple[Household, ...]
    settings: tuple[str, ...] = SETTINGS
    trials: int = 20
    seed: int = 0
    clearance_m: float = DEFAULT_CLEARANCE
    alias: Alias = "lama-first"
    time_limit_s: float = 10.0


@dataclass(frozen=True)
class CollisionTrial:
    household: str
    setting: str
    trial: int
    tasks: str
    clearance_m: float
    alias: str
    time_limit_s: float
    watch_min_separation_m: float | None  # None: the actors never moved at the same time
    potential_collision: bool  # watch_min_separation_m < clearance_m
    avoid_min_separation_m: float | None
    clearance_kept: bool  # avoid_min_separation_m >= clearance_m (or never close)
    robot_yield_s: float
    watch_makespan_s: float | None
    avoid_makespan_s: float | None
    makespan_ratio: float | None  # avoid / watch
    both_succeeded: bool
    seed: int
    env_version: str
    git_revision: str


@dataclass(frozen=True)
class CollisionSummary:
    household: str
    setting: str
    n: int
    potential_collisions: int
    kept_clearance: int  # of the potential collisions, those that kept the clearance with avoidance
    watch_min_separation_m: float | None
    avoid_min_separation_m: float | None
    robot_yield_s: float | None
    makespan_ratio: float | None


SUMMARY_HEADER = tuple(f.name for f in fields(CollisionSummary))
TIMING_COLUMNS: tuple[str, ...] = ()


@dataclass(frozen=True)
class _Unit:
    config: CollisionConfig
    household: Household
    setting: str
    trial: int
    goal: tuple[str, ...]


def _episode(unit: _Unit, clearance: float) -> tuple[Any, dict[str, float]]:
    import dataplan_env
    from dataplan_agent.bench.h4 import GoalAnticipator
    from dataplan_agent.policies.dataplan import DaTAPlanRobot
    from dataplan_env.env.runner import run_episode

    c = unit.config
    env = dataplan_env.make("household-v0", household=unit.household, tasks=unit.goal, setting=unit.setting,
                            avoidance=True, clearance=clearance)
    robot = DaTAPlanRobot(GoalAnticipator(unit.goal), k=len(unit.goal), alias=c.alias, time_limit_s=c.time_limit_s)
    record = run_episode(env, {"robot": robot}, seed=c.seed)
    return record, dict(env.unwrapped.episode.executor.stats())


def _finite(value: float | None) -> float | None:
    return None if value is None or value == float("inf") else round(float(value), 4)


def _run_unit(unit: _Unit) -> CollisionTrial:
    c = unit.config
    watch, watch_stats = _episode(unit, WATCH_CLEARANCE)
    avoid, avoid_stats = _episode(unit, c.clearance_m)
    w_sep, a_sep = _finite(watch_stats.get("min_separation")), _finite(avoid_stats.get("min_separation"))
    return CollisionTrial(
        unit.household.name, unit.setting, unit.trial, SEP.join(unit.goal), c.clearance_m,
        c.alias, c.time_limit_s, w_sep, w_sep is not None and w_sep < c.clearance_m, a_sep,
        a_sep is None or a_sep >= c.clearance_m - 1e-6, round(float(avoid_stats.get("robot_yield_s", 0.0)), 3),
        watch.makespan, avoid.makespan, ratio(avoid.makespan, watch.makespan), watch.success and avoid.success,
        c.seed, **provenance())


def run_collision(config: CollisionConfig, out_dir: str | Path, options: RunOptions | None = None
                  ) -> list[CollisionSummary]:
    """Run the missing trials into ``out_dir/trials.csv``, write ``summary.csv``, return the summary."""
    from dataplan_agent.bench.h3 import goals_h3

    out = Path(out_dir)
    log = TrialLog(out / "trials.csv", CollisionTrial, KEY)
    units = []
    for household in config.households:
        for setting in config.settings:
            for trial, goal in enumerate(goals_h3(household, config.trials, config.seed, 2)):
                if not log.has(household=household.name, setting=setting, trial=trial, seed=config.seed,
                               clearance_m=config.clearance_m, alias=config.alias, time_limit_s=config.time_limit_s):
                    units.append(_Unit(config, household, setting, trial, goal))
    return run_sweep(_run_unit, units, options, "collision", log, summarise_collision, SUMMARY_HEADER)


def summarise_collision(rows: Sequence[dict[str, str]]) -> list[CollisionSummary]:
    groups: dict[tuple[str, str], list[dict[str, str]]] = {}
    for r in rows:
        groups.setdefault((r["household"], r["setting"]), []).append(r)
    out = []
    for (household, setting), rs in groups.items():
        potential = [r for r in rs if r["potential_collision"] == "True"]

        def mean(column: str, subset: Sequence[dict[str, str]] = rs) -> float | None:
            return mean_std([float(r[column]) for r in subset if r[column] != ""])[0]

        out.append(CollisionSummary(household, setting, len(rs), len(potential),
                                    sum(r["clearance_kept"] == "True" for r in potential),
                                    mean("watch_min_separation_m"), mean("avoid_min_separation_m"),
                                    mean("robot_yield_s"), mean("makespan_ratio")))
    return out


def format_collision(summary: Sequence[CollisionSummary], title: str = "") -> str:
    return table(SUMMARY_HEADER, summary, title)


# ----------------------------------------------------------------------------------- the benchmark's hooks


def suite(context: SuiteContext, out: Path) -> None:
    """``bench all``: 20 goals in both settings (``--quick``: 2 goals, HFAS)."""
    q = context.quick
    run_collision(CollisionConfig(households=context.households, settings=(DEFAULT_SETTING,) if q else SETTINGS,
                                  trials=2 if q else 20, alias=context.alias,
                                  time_limit_s=2 * context.time_limit_s), out, context.options)


def section(rows: Rows) -> Table:
    out = [[r["household"], r["setting"], r["n"], r["potential_collisions"], r["kept_clearance"],
            num(r["watch_min_separation_m"]), num(r["avoid_min_separation_m"]), num(r["robot_yield_s"]),
            num(r["makespan_ratio"])] for r in rows]
    return ("Collision avoidance: potential collisions (separation below the clearance) and the robot yielding",
            ["household", "setting", "n", "potential collisions", "of which kept clearance",
             "min separation watching [m]", "min separation avoiding [m]", "robot yield [s]",
             "makespan ratio"], out)


BENCHMARK = Benchmark(name="collision", run=run_collision, summary_header=SUMMARY_HEADER, suite=suite,
                      section=section)
