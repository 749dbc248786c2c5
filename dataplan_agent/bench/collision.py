"""Collision avoidance between the actors: does the robot keep its distance, and at what cost?

For seeded two-task goals (the H3 draw, :func:`~dataplan_agent.bench.h3.goals_h3`) in each speed setting,
paired DaTAPlan episodes (robot + plan-following human) are run:

* **watching only** (``avoidance="watch"``): the product without any keep-distance measure (both actors
  at the places' default standing points, the robot never yields); the actors' separation is recorded.
  A *potential collision* is a trial whose minimum centre separation is below ``clearance`` (0.8 m).
* **avoiding** (``avoidance=True``): the robot keeps its distance (its own standing slots,
  :mod:`dataplan_env.household.standing`; waits, back-ups, detours, and steps aside when idle or
  working, :mod:`dataplan_env.sim.avoidance`).

Per trial: both minimum separations on centres and on bodies [m] (symbolic sim: the actors' discs,
centres minus both radii; ``sim="mujoco"``: the closest pair of robot and human geoms), the time spent
below the clearance [s], the robot's total yield [s], both makespans [s] and successes.  A trial *keeps
the clearance* when its avoiding run's centres never come closer than ``clearance`` and its bodies
never closer than ``clearance`` minus both radii (the surfaces of two discs at that centre distance).

``summary.csv`` per (household, setting): potential collisions, how many kept the clearance (centres,
bodies), the distribution of the trials' minimum separations (median and 10th percentile, watching and
avoiding, centres and bodies), the yield and the makespan ratio avoiding / watching (mean and median).
"""

from __future__ import annotations

import argparse
import statistics
from collections.abc import Sequence
from dataclasses import dataclass, fields
from pathlib import Path
from typing import Any

from dataplan_agent.bench.protocol import Benchmark, Rows, SuiteContext, Table, add_sweep_arguments, num
from dataplan_agent.bench.records import SEP, TrialLog, mean_std, provenance, ratio, table
from dataplan_agent.bench.runner import RunOptions, run_sweep
from dataplan_agent.fast_downward.driver import Alias
from dataplan_env.constants import ACTORS, DEFAULT_CLEARANCE, DEFAULT_SETTING, SETTINGS
from dataplan_env.household import Household

__all__ = ["BENCHMARK", "CollisionConfig", "CollisionSummary", "CollisionTrial", "format_collision", "percentile",
           "run_collision", "summarise_collision"]

KEY = ("household", "setting", "trial", "seed", "clearance_m", "alias", "time_limit_s", "sim")
SIMS = ("symbolic", "mujoco")


@dataclass(frozen=True)
class CollisionConfig:
    households: tuple[Household, ...]
    settings: tuple[str, ...] = SETTINGS
    trials: int = 20
    seed: int = 0  # draws the goals (and seeds the episodes)
    clearance_m: float = DEFAULT_CLEARANCE
    alias: Alias = "lama-first"
    time_limit_s: float = 10.0
    sim: str = "symbolic"

    def __post_init__(self) -> None:
        if self.sim not in SIMS:
            raise ValueError(f"sim must be one of {', '.join(SIMS)}, got {self.sim!r}")
        if not self.clearance_m > 0:
            raise ValueError(f"clearance_m must be a distance > 0 m, got {self.clearance_m!r}")


@dataclass(frozen=True)
class CollisionTrial:
    household: str
    setting: str
    trial: int
    tasks: str
    clearance_m: float
    alias: str
    time_limit_s: float
    sim: str
    body_clearance_m: float  # clearance minus both radii: the surfaces of two discs at the clearance
    watch_min_separation_m: float | None  # centres; None: never both placed (no sample)
    watch_min_body_separation_m: float | None
    potential_collision: bool  # watch_min_separation_m < clearance_m
    avoid_min_separation_m: float | None
    avoid_min_body_separation_m: float | None
    clearance_kept: bool  # centres >= clearance_m throughout the avoiding run
    body_clearance_kept: bool  # bodies >= body_clearance_m throughout the avoiding run
    watch_close_s: float  # [s] below the clearance
    avoid_close_s: float
    robot_yield_s: float
    detours: int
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
    kept_clearance: int  # of the potential collisions, those whose avoiding run kept the clearance (centres)
    kept_body_clearance: int  # ... and on bodies
    kept_share: float | None  # kept_clearance / potential_collisions
    watch_median_m: float | None  # median over trials of the minimum centre separation, watching
    watch_p10_m: float | None  # its 10th percentile
    avoid_median_m: float | None
    avoid_p10_m: float | None
    avoid_body_median_m: float | None  # the same on bodies
    avoid_body_p10_m: float | None
    watch_min_separation_m: float | None  # means (as before)
    avoid_min_separation_m: float | None
    robot_yield_s: float | None
    makespan_ratio: float | None  # mean of avoid / watch
    makespan_ratio_median: float | None
    both_succeeded: int


SUMMARY_HEADER = tuple(f.name for f in fields(CollisionSummary))
TIMING_COLUMNS: tuple[str, ...] = ()


@dataclass(frozen=True)
class _Unit:
    config: CollisionConfig
    household: Household
    setting: str
    trial: int
    goal: tuple[str, ...]


def _episode(unit: _Unit, avoidance: bool | str) -> tuple[Any, dict[str, float]]:
    import dataplan_env
    from dataplan_agent.bench.h4 import GoalAnticipator
    from dataplan_agent.policies.dataplan import DaTAPlanRobot
    from dataplan_env.env.runner import run_episode

    c = unit.config
    env = dataplan_env.make("household-v0", household=unit.household, tasks=unit.goal, setting=unit.setting,
                            avoidance=avoidance, clearance=c.clearance_m, sim=c.sim)
    try:
        robot = DaTAPlanRobot(GoalAnticipator(unit.goal), k=len(unit.goal), alias=c.alias,
                              time_limit_s=c.time_limit_s)
        record = run_episode(env, {"robot": robot}, seed=c.seed)
        return record, dict(env.unwrapped.episode.executor.stats())
    finally:
        env.close()


def _finite(value: float | None) -> float | None:
    return None if value is None or value == float("inf") else round(float(value), 4)


def _run_unit(unit: _Unit) -> CollisionTrial:
    c = unit.config
    watch, w = _episode(unit, "watch")
    avoid, a = _episode(unit, True)
    body = "min_geom_separation" if c.sim == "mujoco" else "min_body_separation"
    radii = sum(unit.household.actors[x].radius for x in ACTORS)
    body_clearance = round(c.clearance_m - radii, 4)
    w_sep, a_sep = _finite(w.get("min_separation")), _finite(a.get("min_separation"))
    w_body, a_body = _finite(w.get(body)), _finite(a.get(body))
    return CollisionTrial(
        unit.household.name, unit.setting, unit.trial, SEP.join(unit.goal), c.clearance_m, c.alias, c.time_limit_s,
        c.sim, body_clearance, w_sep, w_body, w_sep is not None and w_sep < c.clearance_m, a_sep, a_body,
        a_sep is None or a_sep >= c.clearance_m - 1e-6, a_body is None or a_body >= body_clearance - 1e-6,
        round(float(w.get("close_s", 0.0)), 3), round(float(a.get("close_s", 0.0)), 3),
        round(float(a.get("robot_yield_s", 0.0)), 3), int(a.get("detours", 0)),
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
                               clearance_m=config.clearance_m, alias=config.alias, time_limit_s=config.time_limit_s,
                               sim=config.sim):
                    units.append(_Unit(config, household, setting, trial, goal))
    return run_sweep(_run_unit, units, options, "collision", log, summarise_collision, SUMMARY_HEADER)


def percentile(values: Sequence[float], q: float) -> float | None:
    """The ``q``-th percentile (0-100, numpy's linear interpolation); None for no values."""
    import numpy as np

    return float(np.percentile(np.asarray(values, dtype=float), q)) if len(values) else None


def summarise_collision(rows: Sequence[dict[str, str]]) -> list[CollisionSummary]:
    groups: dict[tuple[str, str], list[dict[str, str]]] = {}
    for r in rows:
        groups.setdefault((r["household"], r["setting"]), []).append(r)
    out = []
    for (household, setting), rs in groups.items():
        potential = [r for r in rs if r["potential_collision"] == "True"]

        def values(column: str, subset: Sequence[dict[str, str]] = rs) -> list[float]:
            return [float(r[column]) for r in subset if r[column] != ""]

        def median(column: str) -> float | None:
            v = values(column)
            return round(statistics.median(v), 4) if v else None

        def p10(column: str) -> float | None:
            v = percentile(values(column), 10)
            return None if v is None else round(v, 4)

        kept = sum(r["clearance_kept"] == "True" for r in potential)
        out.append(CollisionSummary(
            household, setting, len(rs), len(potential), kept,
            sum(r["clearance_kept"] == "True" and r["body_clearance_kept"] == "True" for r in potential),
            round(kept / len(potential), 4) if potential else None,
            median("watch_min_separation_m"), p10("watch_min_separation_m"),
            median("avoid_min_separation_m"), p10("avoid_min_separation_m"),
            median("avoid_min_body_separation_m"), p10("avoid_min_body_separation_m"),
            mean_std(values("watch_min_separation_m"))[0], mean_std(values("avoid_min_separation_m"))[0],
            mean_std(values("robot_yield_s"))[0], mean_std(values("makespan_ratio"))[0], median("makespan_ratio"),
            sum(r["both_succeeded"] == "True" for r in rs)))
    return out


def format_collision(summary: Sequence[CollisionSummary], title: str = "") -> str:
    return table(SUMMARY_HEADER, summary, title)


# ----------------------------------------------------------------------------------- the benchmark's hooks


def add_arguments(p: argparse.ArgumentParser) -> None:
    add_sweep_arguments(p, 10.0)
    p.add_argument("--trials", type=int, default=20, help="seeded two-task goals per household and setting")
    p.add_argument("--seed", type=int, default=0, help="draws the goals and seeds the episodes (default 0)")
    p.add_argument("--settings", nargs="+", choices=SETTINGS, default=list(SETTINGS))
    p.add_argument("--clearance", type=float, default=DEFAULT_CLEARANCE,
                   help=f"the distance the robot keeps between the centres [m] (default {DEFAULT_CLEARANCE:g})")
    p.add_argument("--sim", choices=SIMS, default="symbolic",
                   help="symbolic (bodies as discs) or mujoco (bodies as geoms; slower)")


def from_args(args: argparse.Namespace, households: tuple[Household, ...]) -> CollisionConfig:
    return CollisionConfig(households=households, settings=tuple(args.settings), trials=args.trials, seed=args.seed,
                           clearance_m=args.clearance, alias=args.alias, time_limit_s=args.time_limit, sim=args.sim)


def title(args: argparse.Namespace) -> str:
    return (f"Collision avoidance ({args.trials} goals per household and setting, seed {args.seed}, clearance "
            f"{args.clearance:g} m, {args.sim} sim)")


def suite(context: SuiteContext, out: Path) -> None:
    """``bench all``: 20 goals in both settings (``--quick``: 2 goals, HFAS)."""
    q = context.quick
    run_collision(CollisionConfig(households=context.households, settings=(DEFAULT_SETTING,) if q else SETTINGS,
                                  trials=2 if q else 20, alias=context.alias,
                                  time_limit_s=2 * context.time_limit_s), out, context.options)


def section(rows: Rows) -> Table:
    out = [[r["household"], r["setting"], r["n"], r["potential_collisions"], r["kept_clearance"],
            r["kept_body_clearance"], num(r["watch_median_m"]), num(r["watch_p10_m"]), num(r["avoid_median_m"]),
            num(r["avoid_p10_m"]), num(r["avoid_body_median_m"]), num(r["robot_yield_s"]),
            num(r["makespan_ratio"]), num(r["makespan_ratio_median"])] for r in rows]
    heading = ("Collision avoidance: potential collisions (centres below the clearance when only watching) and "
               "whether the robot keeps its distance")
    return (heading,
            ["household", "setting", "n", "potential collisions", "of which kept clearance",
             "kept on bodies too", "median min sep. watching [m]", "p10 watching [m]",
             "median min sep. avoiding [m]", "p10 avoiding [m]", "median body sep. avoiding [m]",
             "robot yield [s]", "makespan ratio (mean)", "makespan ratio (median)"], out)


BENCHMARK = Benchmark(name="collision", run=run_collision, summary_header=SUMMARY_HEADER, add_arguments=add_arguments,
                      from_args=from_args, title=title, suite=suite, section=section)
