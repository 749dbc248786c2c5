"""H3: does collaboration shorten the execution time?  (``dataplan bench h3``)

16 initial conditions (the robot's start room x the human's start room, each actor at the first place of
its room, via ``plan_joint(..., starts=...)``) x the speed settings (HFAS, AFHS) x ``trials`` goals. Goal
``i`` is ``tasks_per_goal`` distinct task instances of the household drawn with ``numpy`` generator
``[seed, i]``; the same goals are used for every initial condition and setting (paired trials).

zeta = makespan with collaboration / makespan without (< 1: collaboration pays).

* With collaboration: one joint plan for both actors (the joint domain), for each ``objective``:
  ``cost`` (the paper's, sum of durations) and ``makespan`` (also tries the task splits, see
  :func:`~dataplan_agent.planning.plan_joint`).
* Without collaboration (the baseline): each actor is planned alone with its own actions only (the
  paper's actor-specific domains) for the whole goal, and the better of the two (the smaller makespan;
  an actor that cannot reach the goal alone is skipped) does everything. This is the best fixed
  allocation "one actor does all the tasks"; splits of tasks between the actors are what collaboration
  adds. ``zeta_cost`` is the same ratio of the sums of durations C(pi).

``trials.csv``: one row per (setting, robot room, human room, trial, objective); ``summary.csv``: one row
per (objective, setting, robot room, human room) with the mean zeta (the paper's table cell).
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass, fields
from pathlib import Path
from typing import Any

import numpy as np

from dataplan_agent.bench.records import (
    SEP,
    TrialLog,
    mean_std,
    provenance,
    ratio,
    read_rows,
    table,
    write_rows,
)
from dataplan_agent.planner.fast_downward import Alias

__all__ = ["H3Config", "H3Summary", "H3Trial", "format_h3", "goals_h3", "run_h3", "summarise_h3"]

KEY = ("household", "setting", "robot_room", "human_room", "trial", "seed", "tasks_per_goal", "objective",
       "alias")
SETTINGS = ("HFAS", "AFHS")


@dataclass(frozen=True)
class H3Config:
    household: str = "household-1"
    trials: int = 5  # goals per initial condition and setting (the paper: 50)
    seed: int = 0
    tasks_per_goal: int = 2
    settings: tuple[str, ...] = SETTINGS
    robot_rooms: tuple[str, ...] = ()  # default: every room
    human_rooms: tuple[str, ...] = ()
    objectives: tuple[str, ...] = ("cost", "makespan")
    alias: Alias = "lama-first"
    time_limit_s: float = 5.0

    def __post_init__(self) -> None:
        if self.trials < 1 or self.tasks_per_goal < 1:
            raise ValueError("trials and tasks_per_goal must be >= 1")
        for s in self.settings:
            if s not in SETTINGS:
                raise ValueError(f"unknown setting {s!r}; valid: {', '.join(SETTINGS)}")


@dataclass(frozen=True)
class H3Trial:
    household: str
    setting: str
    robot_room: str
    human_room: str
    robot_start: str
    human_start: str
    trial: int
    seed: int  # the base seed; the goal is drawn with the generator [seed, trial]
    tasks_per_goal: int
    tasks: str
    objective: str  # of the joint plan
    alias: str
    status: str  # the joint plan's
    joint_makespan_s: float | None
    joint_cost_s: float | None
    joint_length: int | None
    robot_alone_makespan_s: float | None  # None: the robot cannot reach the goal alone
    human_alone_makespan_s: float | None
    baseline_actor: str  # the better single actor ("" if neither can)
    baseline_makespan_s: float | None
    baseline_cost_s: float | None
    zeta: float | None  # joint_makespan_s / baseline_makespan_s
    zeta_cost: float | None  # joint_cost_s / baseline_cost_s
    planning_s: float
    env_version: str
    git_revision: str


@dataclass(frozen=True)
class H3Summary:
    objective: str
    setting: str
    robot_room: str
    human_room: str
    n: int  # trials with a zeta
    zeta: float | None
    zeta_std: float | None
    zeta_below_1: float | None  # fraction of trials with zeta < 1
    zeta_cost: float | None


SUMMARY_HEADER = tuple(f.name for f in fields(H3Summary))


def goals_h3(household: Any, trials: int, seed: int, k: int) -> list[tuple[str, ...]]:
    """The seeded goals: goal ``i`` is ``k`` distinct instances drawn with ``default_rng([seed, i])``."""
    from dataplan_env.tasks.catalogue import instances

    ids = [i.instance for i in instances(household)]
    return [tuple(ids[j] for j in np.random.default_rng([seed, i]).choice(len(ids), size=k, replace=False))
            for i in range(trials)]


def run_h3(config: H3Config, out_dir: str | Path) -> list[H3Summary]:
    from dataplan_agent.planning import plan_joint
    from dataplan_env.household import load_household

    out = Path(out_dir)
    log = TrialLog(out / "trials.csv", H3Trial, KEY)
    prov = provenance()
    household = load_household(config.household)
    goals = goals_h3(household, config.trials, config.seed, config.tasks_per_goal)
    opts: dict[str, Any] = {"alias": config.alias, "time_limit_s": config.time_limit_s}
    for setting in config.settings:
        for robot_room in config.robot_rooms or household.room_names:
            for human_room in config.human_rooms or household.room_names:
                starts = {"robot": household.places_in(robot_room)[0].name,
                          "human": household.places_in(human_room)[0].name}
                for trial, goal in enumerate(goals):
                    common: dict[str, Any] = {"household": household.name, "setting": setting, "robot_room": robot_room,
                              "human_room": human_room, "trial": trial, "seed": config.seed,
                              "tasks_per_goal": config.tasks_per_goal, "alias": config.alias}
                    todo = [o for o in config.objectives if not log.has(objective=o, **common)]
                    if not todo:
                        continue
                    t0 = time.perf_counter()
                    alone = {a: plan_joint(household, goal, actors=(a,), setting=setting, starts=starts, **opts)
                             for a in ("robot", "human")}
                    single_s = time.perf_counter() - t0
                    solved = [a for a in ("robot", "human") if alone[a].solved]
                    best = min(solved, key=lambda a: alone[a].makespan) if solved else ""
                    base_span = alone[best].makespan if best else None
                    base_cost = alone[best].cost_s if best else None
                    for objective in todo:
                        t1 = time.perf_counter()
                        joint = plan_joint(household, goal, setting=setting, starts=starts, objective=objective,
                                           **opts)
                        ok = joint.solved
                        log.append(H3Trial(
                            **common, robot_start=starts["robot"], human_start=starts["human"],
                            tasks=SEP.join(goal), objective=objective, status=joint.status.value,
                            joint_makespan_s=joint.makespan if ok else None,
                            joint_cost_s=joint.cost_s if ok else None, joint_length=joint.length if ok else None,
                            robot_alone_makespan_s=alone["robot"].makespan if alone["robot"].solved else None,
                            human_alone_makespan_s=alone["human"].makespan if alone["human"].solved else None,
                            baseline_actor=best, baseline_makespan_s=base_span, baseline_cost_s=base_cost,
                            zeta=ratio(joint.makespan, base_span) if ok else None,
                            zeta_cost=ratio(joint.cost_s, base_cost) if ok else None,
                            planning_s=round(single_s + time.perf_counter() - t1, 4), **prov))
    summary = summarise_h3(read_rows(out / "trials.csv"))
    write_rows(out / "summary.csv", SUMMARY_HEADER, summary)
    return summary


def summarise_h3(rows: Sequence[dict[str, str]]) -> list[H3Summary]:
    groups: dict[tuple[str, str, str, str], list[dict[str, str]]] = {}
    for r in rows:
        groups.setdefault((r["objective"], r["setting"], r["robot_room"], r["human_room"]), []).append(r)
    out = []
    for key, rs in groups.items():  # in file order: objective, setting, robot room, human room
        z = [float(r["zeta"]) for r in rs if r["zeta"] != ""]
        zc = [float(r["zeta_cost"]) for r in rs if r["zeta_cost"] != ""]
        mean, sd = mean_std(z)
        out.append(H3Summary(*key, len(z), mean, sd, sum(v < 1 for v in z) / len(z) if z else None,
                             mean_std(zc)[0]))
    return out


def format_h3(summary: Sequence[H3Summary], title: str = "") -> str:
    """The long table, then per objective the paper's layout: human room rows x (robot room, setting)."""
    parts = [table(SUMMARY_HEADER, summary, title)]
    for objective in dict.fromkeys(s.objective for s in summary):
        mine = [s for s in summary if s.objective == objective]
        cols = list(dict.fromkeys((s.robot_room, s.setting) for s in mine))
        cells = {(s.human_room, s.robot_room, s.setting): s.zeta for s in mine}
        rows = []
        for human in dict.fromkeys(s.human_room for s in mine):
            row: dict[str, Any] = {"human \\ robot": human}
            for robot, setting in cols:
                row[f"{robot}/{setting}"] = cells.get((human, robot, setting))
            rows.append(row)
        head = ["human \\ robot", *(f"{r}/{s}" for r, s in cols)]
        parts.append(table(head, rows, f"mean zeta, joint objective {objective}:"))
    return "\n\n".join(parts)
