"""H4: does adaptation to failed human pick-ups pay?  (``dataplan bench h4``)

Goals with 1-4 tasks (``goals_per_count`` each, 20 by default so that every cell has at least 20 trials, drawn with ``numpy`` generator ``[seed, n_tasks, j, draw]``
among the household's task instances, keeping the first draw whose initial joint plan is solved and gives
the human at least one pick-up, so that an error can happen) x 1-3 human pick-up errors K. Explicit
``goals`` replace the draw. Which pick-ups fail is drawn at random (seeded, generator
``[seed, n_tasks, j, K]``): K distinct attempt numbers among the first ``P + K - 1`` human pick-up
attempts, P being the human's pick-ups in the initial plan (``make(..., pickup_failure_at=...)``); the
human, the benchmarks' collaborative one (it follows the plan and does what the plan leaves out), does not
retry a failed pick-up (``CollaborativeHuman(retry_failed_pickups=False)``).

Paired episodes on the same seed and failures, both planning for the goal's tasks with
:class:`~dataplan_agent.policies.dataplan.DaTAPlanRobot` (a fixed "anticipator" returns them, so anticipation plays
no part):

1. **Adaptive** (DaTAPlan): monitoring, replanning from the observed state after each deviation.
2. **Non-adaptive, the paper's baseline** (:class:`~dataplan_agent.policies.late_replanning.LateReplanningRobot`): it keeps executing its plan "to
   the extent possible" and "became aware of the unexpected outcome only when the current plan resulted
   in failure, at which point a new plan could be generated": it replans (from the observed state, for
   the same goal) only when its plan can no longer proceed or has ended with the goal unmet, i.e. when a
   whole cycle passes with both actors idle and nothing started. The episode is truncated at the adaptive
   run's makespan (the full ``max_time`` if the adaptive run failed). The measure is the paper's: the
   fraction of the goal's tasks completed in that time.

Episode time is the env's event clock; planning wall time is not added to it. After a replan the planner
may give the remaining pick-ups to the robot, so fewer than K errors may occur (``*_failures`` record
how many did).

``trials.csv``: one row per (household, goal, K); ``summary.csv``: per (household, n_tasks, K) and per
n_tasks over all K (``errors = "all"``, the paper's last column): mean, std and 95 % confidence interval
(Student t) of the fraction over the trials whose adaptive run reached the goal (the paper's adaptive runs
all did; "the adaptive run's time" is undefined otherwise, so those trials are counted in
``adaptive_failed`` instead), and the adaptive success rate over all trials.  The ``all`` rows also carry
the least-squares slope of the fraction on K with its 95 % interval: the fraction *falls* with the number
of errors when the whole interval is below zero (:mod:`dataplan_agent.bench.stats`).
"""

from __future__ import annotations

import argparse
from collections.abc import Sequence
from dataclasses import dataclass, fields
from pathlib import Path
from typing import Any

import numpy as np

from dataplan_agent.bench import paper
from dataplan_agent.bench.protocol import Benchmark, Rows, SuiteContext, Table, add_sweep_arguments, num, pm
from dataplan_agent.bench.records import SEP, TrialLog, mean_std, provenance, table
from dataplan_agent.bench.runner import RunOptions, run_sweep
from dataplan_agent.fast_downward.driver import Alias
from dataplan_agent.policies.dataplan import DaTAPlanRobot
from dataplan_agent.policies.late_replanning import LateReplanningRobot
from dataplan_env.constants import BENCH_HUMAN, DEFAULT_SETTING, SETTINGS
from dataplan_env.household import Household

__all__ = ["BENCHMARK", "GoalAnticipator", "H4Config", "H4Summary", "H4Trial", "failure_attempts",
           "format_h4", "goals_h4", "run_h4", "summarise_h4"]

KEY = ("household", "setting", "n_tasks", "goal", "tasks", "errors", "seed", "alias", "time_limit_s")
TIMING_COLUMNS = ("adaptive_planning_s", "baseline_planning_s")
MAX_DRAWS = 40


class GoalAnticipator:
    """An "anticipator" that always answers the given task instances (the goal is known)."""

    name = "goal"

    def __init__(self, tasks: Sequence[str]) -> None:
        self.tasks = tuple(tasks)

    def anticipate(self, prompt: Any, k: int) -> Any:
        from dataplan_agent.anticipation.base import AnticipationResult, AnticipationStatus, TaskRef

        refs = tuple(TaskRef(t.split("/", 1)[0], tuple(t.split("/")[1:]), t) for t in self.tasks[:k])
        return AnticipationResult(refs, (), "", prompt, self.name, AnticipationStatus.OK)


@dataclass(frozen=True)
class H4Config:
    households: tuple[Household, ...]
    task_counts: tuple[int, ...] = (1, 2, 3, 4)
    goals_per_count: int = 20
    errors: tuple[int, ...] = (1, 2, 3)
    goals: tuple[tuple[str, ...], ...] = ()  # explicit goals instead of the seeded draw
    seed: int = 0
    setting: str = DEFAULT_SETTING
    alias: Alias = "lama-first"
    time_limit_s: float = 10.0  # the planner's budget per call [s]
    max_time: float = 3600.0

    def __post_init__(self) -> None:
        if any(n < 1 for n in self.task_counts) or self.goals_per_count < 1 or any(k < 0 for k in self.errors):
            raise ValueError("task_counts and goals_per_count must be >= 1, errors >= 0")
        if not self.households:
            raise ValueError("households must hold at least one Household")


@dataclass(frozen=True)
class H4Trial:
    household: str
    setting: str
    n_tasks: int
    goal: int  # index of the goal among those with n_tasks tasks
    tasks: str
    errors: int  # K
    failure_attempts: str  # which human pick-up attempts fail (1 = the first)
    seed: int  # the episode seed (and the base seed of the draws)
    alias: str
    time_limit_s: float
    adaptive_success: bool
    adaptive_makespan_s: float | None
    adaptive_sum_cost_s: float
    adaptive_replans: int
    adaptive_planning_s: float
    adaptive_failures: int  # pick-up errors that happened
    adaptive_completed: int  # goal tasks completed
    baseline_time_s: float  # the time the non-adaptive run got
    baseline_success: bool
    baseline_completed: int
    baseline_failures: int
    baseline_replans: int  # late replans (its plan stuck or over)
    baseline_planning_s: float
    fraction: float  # baseline_completed / n_tasks: the paper's measure
    env_version: str
    git_revision: str


@dataclass(frozen=True)
class H4Summary:
    household: str
    n_tasks: int
    errors: str  # K, or "all"
    n: int  # trials whose adaptive run reached the goal (the fraction is defined only for those)
    adaptive_failed: int  # trials whose adaptive run did not reach the goal (left out of the fraction)
    fraction: float | None
    fraction_std: float | None
    fraction_ci_low: float | None  # 95 % confidence interval of the mean fraction
    fraction_ci_high: float | None
    slope: float | None  # "all" rows: the fraction's change per extra error (least squares over the trials)
    slope_ci_low: float | None  # its 95 % interval (entirely below 0: the fraction falls with K)
    slope_ci_high: float | None
    adaptive_success: float | None
    replans: float | None
    baseline_replans: float | None
    adaptive_makespan_s: float | None
    adaptive_planning_s: float | None


SUMMARY_HEADER = tuple(f.name for f in fields(H4Summary))


def _human_pickups(household: Any, tasks: Sequence[str], setting: str, alias: Alias, time_limit_s: float) -> int:
    """The human's pick-ups in the initial joint plan (0 also when there is no plan)."""
    from dataplan_agent.planning import plan_joint
    from dataplan_env.symbolic.pickups import is_pickup

    plan = plan_joint(household, tasks, setting=setting, alias=alias, time_limit_s=time_limit_s)
    return sum(s.actor == "human" and is_pickup(s.action.name) for s in plan.steps) if plan.solved else 0


def failure_attempts(seed: int, n_tasks: int, goal: int, errors: int, pickups: int) -> tuple[int, ...]:
    """K distinct attempt numbers among the first ``pickups + K - 1`` human pick-up attempts (seeded)."""
    if errors == 0:
        return ()
    rng = np.random.default_rng([seed, n_tasks, goal, errors])
    pool = max(pickups, 1) + errors - 1
    return tuple(sorted(int(a) + 1 for a in rng.choice(pool, size=errors, replace=False)))


def goals_h4(config: H4Config, household: Household | None = None) -> list[tuple[int, int, tuple[str, ...], int]]:
    """(n_tasks, index, tasks, human pick-ups of the initial plan) of every goal: explicit or seeded draws."""
    from dataplan_env.tasks.catalogue import instances

    household = household or config.households[0]
    opts = (config.setting, config.alias, config.time_limit_s)
    if config.goals:
        seen: dict[int, int] = {}
        out = []
        for g in config.goals:
            out.append((len(g), seen.get(len(g), 0), tuple(g), _human_pickups(household, g, *opts)))
            seen[len(g)] = seen.get(len(g), 0) + 1
        return out
    ids = [i.instance for i in instances(household)]
    out = []
    for n in config.task_counts:
        for j in range(config.goals_per_count):
            for draw in range(MAX_DRAWS):
                rng = np.random.default_rng([config.seed, n, j, draw])
                tasks = tuple(ids[i] for i in rng.choice(len(ids), size=n, replace=False))
                pickups = _human_pickups(household, tasks, *opts)
                if pickups:
                    out.append((n, j, tasks, pickups))
                    break
    return out


@dataclass(frozen=True)
class _Unit:
    config: H4Config
    household: Household
    n_tasks: int
    goal: int
    tasks: tuple[str, ...]
    errors: int
    attempts: tuple[int, ...]


def _episode(unit: _Unit, adapt: bool, max_time: float) -> tuple[Any, Any]:
    import dataplan_env
    from dataplan_env.env.runner import run_episode
    from dataplan_env.humans import make_human

    config = unit.config
    env = dataplan_env.make("household-v0", household=unit.household, tasks=unit.tasks, setting=config.setting,
                            pickup_failure_at=unit.attempts, max_time=max_time)
    opts: dict[str, Any] = {"k": len(unit.tasks), "alias": config.alias, "time_limit_s": config.time_limit_s,
                            "description": "H4 goal"}
    anticipator = GoalAnticipator(unit.tasks)
    robot = DaTAPlanRobot(anticipator, adapt=True, **opts) if adapt else LateReplanningRobot(anticipator, **opts)
    human = make_human(BENCH_HUMAN, retry_failed_pickups=False)
    record = run_episode(env, {"robot": robot, "human": human}, seed=config.seed)
    return record, robot.record


def _run_unit(unit: _Unit) -> H4Trial:
    config, tasks = unit.config, unit.tasks
    adaptive, a_log = _episode(unit, True, config.max_time)
    limit = adaptive.makespan if adaptive.success and adaptive.makespan else config.max_time
    baseline, b_log = _episode(unit, False, limit)
    done = [t for t in baseline.completed_tasks if t in tasks]
    return H4Trial(
        household=unit.household.name, setting=config.setting, n_tasks=unit.n_tasks,
        goal=unit.goal, tasks=SEP.join(tasks), errors=unit.errors, failure_attempts=SEP.join(map(str, unit.attempts)),
        seed=config.seed, alias=config.alias, time_limit_s=config.time_limit_s,
        adaptive_success=adaptive.success,
        adaptive_makespan_s=round(adaptive.makespan, 1) if adaptive.makespan is not None else None,
        adaptive_sum_cost_s=round(adaptive.sum_cost, 1), adaptive_replans=a_log.n_replans,
        adaptive_planning_s=round(a_log.planning_s, 4), adaptive_failures=adaptive.pickup_failures,
        adaptive_completed=len([t for t in adaptive.completed_tasks if t in tasks]),
        baseline_time_s=round(limit, 1), baseline_success=len(done) == len(tasks),
        baseline_completed=len(done), baseline_failures=baseline.pickup_failures,
        baseline_replans=b_log.n_replans, baseline_planning_s=round(b_log.planning_s, 4),
        fraction=round(len(done) / len(tasks), 4), **provenance())


def run_h4(config: H4Config, out_dir: str | Path, options: RunOptions | None = None) -> list[H4Summary]:
    """Run the missing trials into ``out_dir/trials.csv``, write ``summary.csv``, return the summary."""
    out = Path(out_dir)
    log = TrialLog(out / "trials.csv", H4Trial, KEY)
    units = []
    for household in config.households:
        hname = household.name
        for n, j, tasks, pickups in goals_h4(config, household):
            for errors in config.errors:
                if log.has(household=hname, setting=config.setting, n_tasks=n, goal=j, tasks=SEP.join(tasks),
                           errors=errors, seed=config.seed, alias=config.alias, time_limit_s=config.time_limit_s):
                    continue
                units.append(_Unit(config, household, n, j, tasks, errors,
                                   failure_attempts(config.seed, n, j, errors, pickups)))
    return run_sweep(_run_unit, units, options, "H4", log, summarise_h4, SUMMARY_HEADER)


def _summary(household: str, n_tasks: int, errors: str, rs: Sequence[dict[str, str]]) -> H4Summary:
    from dataplan_agent.bench.stats import mean_ci, slope_ci

    paired = [r for r in rs if r["adaptive_success"] == "True"]
    fractions = [float(r["fraction"]) for r in paired]
    frac, sd = mean_std(fractions)
    trend = slope_ci([float(r["errors"]) for r in paired], fractions) if errors == "all" else None
    low, high = mean_ci(fractions)
    spans = [float(r["adaptive_makespan_s"]) for r in rs if r["adaptive_makespan_s"] != ""]
    return H4Summary(household, n_tasks, errors, len(paired), len(rs) - len(paired), frac, sd, low, high,
                     None if trend is None else trend.slope, None if trend is None else trend.low,
                     None if trend is None else trend.high,
                     mean_std([float(r["adaptive_success"] == "True") for r in rs])[0],
                     mean_std([float(r["adaptive_replans"]) for r in rs])[0],
                     mean_std([float(r["baseline_replans"]) for r in rs])[0], mean_std(spans)[0],
                     mean_std([float(r["adaptive_planning_s"]) for r in rs])[0])


def summarise_h4(rows: Sequence[dict[str, str]]) -> list[H4Summary]:
    """Per household and n_tasks: one row per K, then ``errors="all"``."""
    out = []
    for household in dict.fromkeys(r["household"] for r in rows):
        ours = [r for r in rows if r["household"] == household]
        for n in sorted({int(r["n_tasks"]) for r in ours}):
            mine = [r for r in ours if int(r["n_tasks"]) == n]
            for k in sorted({int(r["errors"]) for r in mine}):
                out.append(_summary(household, n, str(k), [r for r in mine if int(r["errors"]) == k]))
            out.append(_summary(household, n, "all", mine))
    return out


def format_h4(summary: Sequence[H4Summary], title: str = "") -> str:
    return table(SUMMARY_HEADER, summary, title)




# ----------------------------------------------------------------------------------- the benchmark's hooks


def add_arguments(p: argparse.ArgumentParser) -> None:
    from dataplan_agent.commands.common import seed_arg

    add_sweep_arguments(p, 10.0)
    p.add_argument("--task-counts", type=int, nargs="+", default=[1, 2, 3, 4], help="tasks per goal")
    p.add_argument("--goals-per-count", type=int, default=20,
                   help="goals per task count, i.e. trials per (tasks, errors) cell (default 20)")
    p.add_argument("--errors", type=int, nargs="+", default=[1, 2, 3], help="failed human pick-ups K")
    p.add_argument("--goal", action="append",
                   help="an explicit goal, comma-separated task ids (repeatable; replaces the seeded draw)")
    p.add_argument("--seed", type=seed_arg, default=0)
    p.add_argument("--setting", choices=SETTINGS, default=DEFAULT_SETTING)
    p.add_argument("--max-time", type=float, default=3600.0, help="episode truncation [s] of adaptive runs")


def from_args(args: argparse.Namespace, households: tuple[Household, ...]) -> H4Config:
    goals = tuple(tuple(t.strip() for t in g.split(",") if t.strip()) for g in args.goal or ())
    return H4Config(households=households, task_counts=tuple(args.task_counts), goals_per_count=args.goals_per_count,
                    errors=tuple(args.errors), goals=goals, seed=args.seed, setting=args.setting, alias=args.alias,
                    time_limit_s=args.time_limit, max_time=args.max_time)


def suite(context: SuiteContext, out: Path) -> None:
    """``bench all``: 20 goals of 1-4 tasks, 1-3 errors (``--quick``: 1 goal of 1-2 tasks, 1-2 errors)."""
    q = context.quick
    run_h4(H4Config(households=context.households, task_counts=(1, 2) if q else (1, 2, 3, 4),
                    goals_per_count=1 if q else 20, errors=(1, 2) if q else (1, 2, 3),
                    alias=context.alias, time_limit_s=2 * context.time_limit_s), out,
           context.options)


def _ci(r: dict[str, str]) -> str:
    return "-" if r["fraction_ci_low"] == "" else f"[{num(r['fraction_ci_low'])}, {num(r['fraction_ci_high'])}]"


def section(rows: Rows) -> Table:
    out = []
    for r in rows:
        if r["errors"] == "all":
            ref = paper.H4_ALL.get(int(r["n_tasks"]))
            paper_cell = "-" if ref is None else f"{ref[0] / 100:.3f} ± {ref[1] / 100:.3f}"
        else:
            ref = paper.H4.get((int(r["n_tasks"]), int(r["errors"])))
            paper_cell = "-" if ref is None else f"{ref[0]:.3f} ± {ref[1]:.3f}"
        trend = "-" if r["slope"] == "" else \
            f"{float(r['slope']):+.3f} [{float(r['slope_ci_low']):+.3f}, {float(r['slope_ci_high']):+.3f}]"
        out.append([r["household"], r["n_tasks"], r["errors"], r["n"], r["adaptive_failed"],
                    pm(r["fraction"], r["fraction_std"]), _ci(r), trend, paper_cell, num(r["adaptive_success"]),
                    num(r["replans"]), num(r["baseline_replans"])])
    return ("H4: fraction of the goal's tasks done without adaptation, in the adaptive run's time",
            ["household", "tasks", "errors", "n", "adaptive failed", "fraction (ours)", "95 % CI",
             "slope per error [95 % CI]", "paper", "adaptive success", "adaptive replans", "baseline replans"], out)


def differences(rows: Rows) -> list[str]:
    """Per household and goal size: does the fraction fall with the number of errors (the slope's 95 % CI)?"""
    out = []
    for r in rows:
        if r["errors"] != "all":
            continue
        cells = [x for x in rows if x["household"] == r["household"] and x["n_tasks"] == r["n_tasks"]
                 and x["errors"] != "all" and x["fraction"] != ""]
        values = ", ".join(f"K={x['errors']}: {num(x['fraction'], 2)} {_ci(x)}" for x in cells)
        if r["slope"] == "":
            out.append(f"H4 {r['household']}, {r['n_tasks']} task(s): {values}; too few trials for a trend.")
            continue
        low, high = float(r["slope_ci_low"]), float(r["slope_ci_high"])
        verdict = "falls" if high < 0 else "rises" if low > 0 else "shows no trend (the interval holds 0)"
        out.append(f"H4 {r['household']}, {r['n_tasks']} task(s), n={r['n']}: {values}; slope "
                   f"{float(r['slope']):+.3f} per error, 95 % CI [{low:+.3f}, {high:+.3f}]: the fraction {verdict} "
                   "as errors increase.")
    return out


def figure(rows: Rows, folder: Path) -> Path | None:
    from dataplan_agent.bench import plots

    return plots.h4_bars(rows, folder / "h4_fraction.png")


BENCHMARK = Benchmark(
    name="h4", run=run_h4, summary_header=SUMMARY_HEADER, add_arguments=add_arguments, from_args=from_args,
    title=lambda args: (f"H4 fraction of goal tasks done without adaptation in the adaptive run's time "
                        f"({args.setting}, seed {args.seed}, {args.alias})"),
    default_households=("household-1",), suite=suite, section=section, differences=differences, figures=(figure,))
