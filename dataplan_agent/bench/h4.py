"""H4: does adaptation to failed human pick-ups pay?  (``dataplan bench h4``)

Goals with 1-4 tasks (``goals_per_count`` each, drawn with ``numpy`` generator ``[seed, n_tasks, j, draw]``
among the household's task instances, keeping the first draw whose initial joint plan is solved and gives
the human at least one pick-up, so that an error can happen) x 1-3 human pick-up errors (``make(...,
pickup_failures=K)``: the human's first K pick-up attempts fail; the human does not retry a failed
pick-up, ``PlanFollowingHuman(retry_failed_pickups=False)``). Explicit ``goals`` replace the draw.

Paired episodes on the same seed, both with :class:`~dataplan_agent.policy.DaTAPlanRobot` planning for
the goal's tasks (a fixed "anticipator" returns them, so anticipation plays no part):

1. ``adapt=True``: monitoring and replanning from the observed state after each deviation;
   success, makespan, replans and planning time are recorded.
2. ``adapt=False`` (the non-adaptive baseline): the robot keeps executing its original plan and never
   replans, the env truncated at the adaptive run's makespan (``max_time``; the full ``max_time`` if the
   adaptive run failed). The measure is the paper's: the fraction of the goal's tasks completed in that
   time. Episode time is the env's event clock; planning wall time is not added to it.

After a replan the planner may give the remaining pick-ups to the robot, so fewer than K errors may
occur: ``adaptive_failures`` records how many did.

``trials.csv``: one row per (goal, K); ``summary.csv``: per (n_tasks, K) and per n_tasks over all K
(``errors = "all"``, the paper's last column): mean and std of the fraction, the adaptive success rate.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, fields
from pathlib import Path
from typing import Any

import numpy as np

from dataplan_agent.bench.records import SEP, TrialLog, mean_std, provenance, read_rows, table, write_rows
from dataplan_agent.planner.fast_downward import Alias

__all__ = ["GoalAnticipator", "H4Config", "H4Summary", "H4Trial", "format_h4", "goals_h4", "run_h4",
           "summarise_h4"]

KEY = ("household", "setting", "n_tasks", "goal", "tasks", "errors", "seed", "alias")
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
    household: str = "household-1"
    task_counts: tuple[int, ...] = (1, 2, 3, 4)
    goals_per_count: int = 4
    errors: tuple[int, ...] = (1, 2, 3)
    goals: tuple[tuple[str, ...], ...] = ()  # explicit goals instead of the seeded draw
    seed: int = 0
    setting: str = "HFAS"
    alias: Alias = "lama-first"
    time_limit_s: float = 10.0
    max_time: float = 3600.0

    def __post_init__(self) -> None:
        if any(n < 1 for n in self.task_counts) or self.goals_per_count < 1 or any(k < 0 for k in self.errors):
            raise ValueError("task_counts and goals_per_count must be >= 1, errors >= 0")


@dataclass(frozen=True)
class H4Trial:
    household: str
    setting: str
    n_tasks: int
    goal: int  # index of the goal among those with n_tasks tasks
    tasks: str
    errors: int  # K: the human's first K pick-up attempts fail
    seed: int  # the episode seed (and the base seed of the goal draw)
    alias: str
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
    baseline_planning_s: float
    fraction: float  # baseline_completed / n_tasks: the paper's measure
    env_version: str
    git_revision: str


@dataclass(frozen=True)
class H4Summary:
    n_tasks: int
    errors: str  # K, or "all"
    n: int
    fraction: float | None
    fraction_std: float | None
    adaptive_success: float | None
    replans: float | None
    adaptive_makespan_s: float | None
    adaptive_planning_s: float | None


SUMMARY_HEADER = tuple(f.name for f in fields(H4Summary))


def _eligible(household: Any, tasks: Sequence[str], setting: str, alias: Alias, time_limit_s: float) -> bool:
    from dataplan_agent.planning import plan_joint
    from dataplan_env.humans.plan_following import is_pickup

    plan = plan_joint(household, tasks, setting=setting, alias=alias, time_limit_s=time_limit_s)
    return plan.solved and any(s.actor == "human" and is_pickup(s.action.name) for s in plan.steps)


def goals_h4(config: H4Config) -> list[tuple[int, int, tuple[str, ...]]]:
    """(n_tasks, index, tasks) of every goal: the explicit ones, or the seeded eligible draws."""
    from dataplan_env.household import load_household
    from dataplan_env.tasks.catalogue import instances

    if config.goals:
        seen: dict[int, int] = {}
        out = []
        for g in config.goals:
            out.append((len(g), seen.get(len(g), 0), tuple(g)))
            seen[len(g)] = seen.get(len(g), 0) + 1
        return out
    household = load_household(config.household)
    ids = [i.instance for i in instances(household)]
    out = []
    for n in config.task_counts:
        for j in range(config.goals_per_count):
            for draw in range(MAX_DRAWS):
                rng = np.random.default_rng([config.seed, n, j, draw])
                tasks = tuple(ids[i] for i in rng.choice(len(ids), size=n, replace=False))
                if _eligible(household, tasks, config.setting, config.alias, config.time_limit_s):
                    out.append((n, j, tasks))
                    break
    return out


def _episode(config: H4Config, tasks: tuple[str, ...], errors: int, adapt: bool, max_time: float) -> tuple[Any, Any]:
    import dataplan_env
    from dataplan_agent.policy import DaTAPlanRobot
    from dataplan_env.env.registry import env_id_for
    from dataplan_env.env.runner import run_episode
    from dataplan_env.humans.plan_following import PlanFollowingHuman

    env = dataplan_env.make(env_id_for(config.household), tasks=tasks, setting=config.setting,
                            pickup_failures=errors, max_time=max_time)
    robot = DaTAPlanRobot(GoalAnticipator(tasks), k=len(tasks), alias=config.alias,
                          time_limit_s=config.time_limit_s, adapt=adapt, description="H4 goal")
    record = run_episode(env, {"robot": robot, "human": PlanFollowingHuman(retry_failed_pickups=False)},
                         seed=config.seed)
    return record, robot.record


def run_h4(config: H4Config, out_dir: str | Path) -> list[H4Summary]:
    out = Path(out_dir)
    log = TrialLog(out / "trials.csv", H4Trial, KEY)
    prov = provenance()
    for n, j, tasks in goals_h4(config):
        for errors in config.errors:
            common: dict[str, Any] = {"household": config.household, "setting": config.setting, "n_tasks": n, "goal": j,
                      "errors": errors, "seed": config.seed, "alias": config.alias}
            if log.has(**common, tasks=SEP.join(tasks)):  # the goal's tasks are part of the key
                continue
            adaptive, a_log = _episode(config, tasks, errors, True, config.max_time)
            limit = adaptive.makespan if adaptive.success and adaptive.makespan else config.max_time
            baseline, b_log = _episode(config, tasks, errors, False, limit)
            done = [t for t in baseline.completed_tasks if t in tasks]
            log.append(H4Trial(
                **common, tasks=SEP.join(tasks), adaptive_success=adaptive.success,
                adaptive_makespan_s=round(adaptive.makespan, 1) if adaptive.makespan is not None else None,
                adaptive_sum_cost_s=round(adaptive.sum_cost, 1), adaptive_replans=a_log.n_replans,
                adaptive_planning_s=round(a_log.planning_s, 4), adaptive_failures=adaptive.pickup_failures,
                adaptive_completed=len([t for t in adaptive.completed_tasks if t in tasks]),
                baseline_time_s=round(limit, 1), baseline_success=len(done) == len(tasks),
                baseline_completed=len(done), baseline_failures=baseline.pickup_failures,
                baseline_planning_s=round(b_log.planning_s, 4), fraction=round(len(done) / len(tasks), 4),
                **prov))
    summary = summarise_h4(read_rows(out / "trials.csv"))
    write_rows(out / "summary.csv", SUMMARY_HEADER, summary)
    return summary


def _summary(n_tasks: int, errors: str, rs: Sequence[dict[str, str]]) -> H4Summary:
    frac, sd = mean_std([float(r["fraction"]) for r in rs])
    spans = [float(r["adaptive_makespan_s"]) for r in rs if r["adaptive_makespan_s"] != ""]
    return H4Summary(n_tasks, errors, len(rs), frac, sd,
                     mean_std([float(r["adaptive_success"] == "True") for r in rs])[0],
                     mean_std([float(r["adaptive_replans"]) for r in rs])[0], mean_std(spans)[0],
                     mean_std([float(r["adaptive_planning_s"]) for r in rs])[0])


def summarise_h4(rows: Sequence[dict[str, str]]) -> list[H4Summary]:
    out = []
    for n in sorted({int(r["n_tasks"]) for r in rows}):
        mine = [r for r in rows if int(r["n_tasks"]) == n]
        for k in sorted({int(r["errors"]) for r in mine}):
            out.append(_summary(n, str(k), [r for r in mine if int(r["errors"]) == k]))
        out.append(_summary(n, "all", mine))
    return out


def format_h4(summary: Sequence[H4Summary], title: str = "") -> str:
    return table(SUMMARY_HEADER, summary, title)
