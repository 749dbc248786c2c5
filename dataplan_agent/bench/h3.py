"""H3: does collaboration shorten the execution time?  (``dataplan bench h3``)

16 initial conditions (the robot's start room x the human's start room, each actor at the first place of
its room) x the speed settings (HFAS, AFHS) x ``trials`` goals, for each household. Goal ``i`` is
``tasks_per_goal`` distinct task instances drawn with ``numpy`` generator ``[seed, i]``; the same goals
serve every initial condition and setting (paired trials). Every plan of a trial is for the same goal
literals (computed once from the household's initial state).

zeta = makespan with collaboration / makespan without (< 1: collaboration pays).

* **With collaboration**: one joint plan for both actors (:func:`~dataplan_agent.planning.plan_joint`)
  for each ``objective`` on the same goals (default both: ``cost``, the paper's sum of durations, and
  ``makespan``, the headline), anytime LAMA with the default budget counted in CPU seconds so that
  reruns agree more closely.  With ``makespan`` every assignment below is one of its candidates (the
  very same own plans, read from the sub-plan cache), so ``zeta_best <= 1`` by construction; handoffs
  inside a task, the joint search's plans and the plan-space local search (steps handed over between
  the actors, ``improve_s`` CPU seconds: :mod:`~dataplan_agent.planning.improve`) can make it shorter
  (``zeta_best < 0.98``: work sharing or coordination that no assignment achieves).  The reference
  planner (Aries) runs beside it on one cell: ``benchmarks/h3_reference.py``.
* **Without collaboration, the paper's baseline** ("plans were generated separately for the human and the
  agent with the corresponding domain description only containing the human-specific and the
  agent-specific actions"): each task is assigned to one actor; each actor is planned *alone*, with its
  own actions only, from the initial state, for its tasks' literals, by the cost-aware sub-search
  (anytime LAMA on the durations, ``sub_budget_s`` CPU seconds: the strongest fair baseline, not a
  cost-blind one, :mod:`~dataplan_agent.planning.subplans`); the two plans are executed in
  parallel (concatenated and scheduled by the same partial order as a joint plan, so actions on shared
  objects wait for each other; the better of both orders; an assignment whose two plans cannot both
  run is infeasible).
  ``zeta_best`` uses the assignment with the smallest makespan (of the ``2^k`` ones, including "one actor
  does all"), ``zeta_fixed`` the paper's Fig. 1(b) split: the human does the goal's first task (and every
  other odd one), the robot the second (and every other even one).
* **Single actor** (our earlier baseline, kept beside): the better of the two actors doing every task
  alone: ``zeta_single``.
* The paper measures "execution time" and calls it "equivalently the cost": the same ratios of C(pi), the
  sum of durations, are ``zeta_cost_best`` (against the cheapest assignment) and ``zeta_cost_fixed``.

Cost: each actor's own plans are computed once per start room, setting and task literals in a process
(a task drawn for several goals is planned once), two at a time, and shared with the makespan joint
plan; the joint plan once per start pair and objective.

``trials.csv``: one row per (household, setting, robot room, human room, trial, objective);
``summary.csv``: one row per (household, objective, setting, robot room, human room), the paper's cells.
"""

from __future__ import annotations

import argparse
import statistics
import time
from collections.abc import Sequence
from dataclasses import dataclass, fields
from pathlib import Path
from typing import Any

import numpy as np

from dataplan_agent.bench import paper
from dataplan_agent.bench.h3_baselines import Baselines, baseline_cells
from dataplan_agent.bench.protocol import Benchmark, Rows, SuiteContext, Table, add_sweep_arguments, num, pm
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
from dataplan_env.constants import SETTINGS
from dataplan_env.household import Household, HouseholdError

__all__ = ["BENCHMARK", "H3Config", "H3Summary", "H3Trial", "format_h3", "goals_h3", "run_h3", "summarise_h3"]

KEY = ("household", "setting", "robot_room", "human_room", "trial", "seed", "tasks_per_goal", "objective",
       "alias", "time_limit_s")
ZETAS = ("zeta_best", "zeta_fixed", "zeta_single", "zeta_cost_best", "zeta_cost_fixed")


@dataclass(frozen=True)
class H3Config:
    households: tuple[Household, ...]
    trials: int = 50  # goals per initial condition and setting (the paper's 50)
    seed: int = 0
    tasks_per_goal: int = 2
    settings: tuple[str, ...] = SETTINGS
    robot_rooms: tuple[str, ...] = ()  # default: every room
    human_rooms: tuple[str, ...] = ()
    objectives: tuple[str, ...] = ("cost", "makespan")
    alias: Alias = "lama"
    time_limit_s: float = 5.0  # the planner's budget per call [s]
    sub_budget_s: float = 0.1  # CPU seconds of each own-actor plan's anytime search (baseline and joint alike)
    improve_s: float = 0.5  # CPU seconds of the makespan objective's plan-space local search (planning.improve)

    def __post_init__(self) -> None:
        if self.trials < 1 or self.tasks_per_goal < 1:
            raise ValueError("trials and tasks_per_goal must be >= 1")
        if not self.households:
            raise ValueError("households must hold at least one Household")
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
    time_limit_s: float
    status: str  # the joint plan's
    joint_makespan_s: float | None
    joint_cost_s: float | None
    joint_length: int | None
    joint_candidate: str  # which candidate the joint plan is (e.g. "joint search (lama)", "assignment ...")
    best_assignment: str  # e.g. "robot: a; human: b" ("" if no assignment is feasible)
    best_makespan_s: float | None  # the paper's baseline, best assignment
    best_cost_s: float | None
    fixed_assignment: str
    fixed_makespan_s: float | None  # the paper's baseline, fixed assignment (None: infeasible)
    fixed_cost_s: float | None
    single_actor: str  # the better single actor ("" if neither can do everything)
    single_makespan_s: float | None
    single_cost_s: float | None
    zeta_best: float | None  # joint_makespan_s / best_makespan_s
    zeta_fixed: float | None  # joint_makespan_s / fixed_makespan_s
    zeta_single: float | None  # joint_makespan_s / single_makespan_s
    zeta_single_cost: float | None  # joint_cost_s / single_cost_s
    min_cost_s: float | None  # the cheapest feasible assignment's C(pi)
    zeta_cost_best: float | None  # joint_cost_s / min_cost_s (the paper: "time (or equivalently the cost)")
    zeta_cost_fixed: float | None  # joint_cost_s / fixed_cost_s
    planning_s: float  # wall time of this row's planner calls (the shared ones split evenly)
    env_version: str
    git_revision: str


@dataclass(frozen=True)
class H3Summary:
    household: str
    objective: str
    setting: str
    robot_room: str
    human_room: str
    n: int  # trials with a zeta_best
    zeta_best: float | None
    zeta_best_std: float | None
    zeta_best_below_1: float | None  # fraction of trials with zeta_best < 1
    zeta_best_below_098: float | None  # fraction with zeta_best < 0.98: shorter than any assignment (sharing)
    zeta_best_max: float | None  # the worst trial (the makespan objective: <= 1 by construction)
    n_fixed: int  # trials whose fixed assignment is feasible
    zeta_fixed: float | None
    zeta_fixed_std: float | None
    zeta_single: float | None
    zeta_single_std: float | None
    zeta_cost_best: float | None
    zeta_cost_best_std: float | None
    zeta_cost_fixed: float | None
    zeta_cost_fixed_std: float | None
    fixed_below_1: float | None  # fraction of trials with zeta_fixed < 1
    planning_s: float | None  # median planning seconds of a row (wall, the shared baseline split evenly)


SUMMARY_HEADER = tuple(f.name for f in fields(H3Summary))
TIMING_COLUMNS = ("planning_s",)


def goals_h3(household: Any, trials: int, seed: int, k: int) -> list[tuple[str, ...]]:
    """The seeded goals: goal ``i`` is ``k`` distinct instances drawn with ``default_rng([seed, i])``."""
    from dataplan_env.tasks.catalogue import instances

    ids = [i.instance for i in instances(household)]
    return [tuple(ids[j] for j in np.random.default_rng([seed, i]).choice(len(ids), size=k, replace=False))
            for i in range(trials)]


@dataclass(frozen=True)
class _Unit:
    config: H3Config
    household: Household
    setting: str
    trial: int
    goal: tuple[str, ...]
    pairs: tuple[tuple[str, str], ...]  # (robot room, human room) still to run


def _run_unit(unit: _Unit) -> list[H3Trial]:
    """All rows of one goal in one setting: every start pair still to run, every objective."""
    from dataplan_agent.planning import plan_joint, resolve_tasks
    from dataplan_env.symbolic.facts import initial_fluents
    from dataplan_env.tasks import goal_for

    config, prov, household = unit.config, provenance(), unit.household
    goal = goal_for(household, resolve_tasks(household, unit.goal), initial_fluents(household))
    base = Baselines(household, unit, goal)
    rows = []
    for robot_room, human_room in unit.pairs:
        rooms = {"robot": robot_room, "human": human_room}
        starts = {a: household.places_in(r)[0].name for a, r in rooms.items()}
        before = base.planning_s
        cells = baseline_cells(base, rooms, unit.goal)
        shared_s = (base.planning_s - before) / len(config.objectives)
        for objective in config.objectives:
            t0 = time.perf_counter()
            joint = plan_joint(household, unit.goal, setting=unit.setting, starts=starts, objective=objective,
                               goal=goal, alias=config.alias, time_limit_s=config.time_limit_s,
                               budget_clock="cpu", sub_budget_s=config.sub_budget_s, improve_s=config.improve_s)
            ok = joint.solved
            span, cost = (joint.makespan, joint.cost_s) if ok else (None, None)
            rows.append(H3Trial(
                household=household.name, setting=unit.setting, robot_room=robot_room, human_room=human_room,
                robot_start=starts["robot"], human_start=starts["human"], trial=unit.trial, seed=config.seed,
                tasks_per_goal=config.tasks_per_goal, tasks=SEP.join(unit.goal), objective=objective,
                alias=config.alias, time_limit_s=config.time_limit_s, status=joint.status.value,
                joint_makespan_s=span, joint_cost_s=cost, joint_length=joint.length if ok else None,
                joint_candidate=joint.chosen, **cells,
                zeta_best=ratio(span, cells["best_makespan_s"]), zeta_fixed=ratio(span, cells["fixed_makespan_s"]),
                zeta_single=ratio(span, cells["single_makespan_s"]),
                zeta_single_cost=ratio(cost, cells["single_cost_s"]),
                zeta_cost_best=ratio(cost, cells["min_cost_s"]), zeta_cost_fixed=ratio(cost, cells["fixed_cost_s"]),
                planning_s=round(shared_s + time.perf_counter() - t0, 4), **prov))
    return rows


def _units(config: H3Config, log: TrialLog) -> list[_Unit]:
    units = []
    for household in config.households:
        goals = goals_h3(household, config.trials, config.seed, config.tasks_per_goal)
        rooms_r = config.robot_rooms or household.room_names
        rooms_h = config.human_rooms or household.room_names
        unknown = sorted(set(rooms_r + rooms_h) - set(household.room_names))
        if unknown:
            raise HouseholdError(f"unknown start room(s) {', '.join(unknown)} for {household.name}; valid: "
                                 f"{', '.join(household.room_names)} (--robot-rooms / --human-rooms)")
        for setting in config.settings:
            for trial, goal in enumerate(goals):
                common = {"household": household.name, "setting": setting, "trial": trial, "seed": config.seed,
                          "tasks_per_goal": config.tasks_per_goal, "alias": config.alias,
                          "time_limit_s": config.time_limit_s}
                pairs = tuple((r, h) for r in rooms_r for h in rooms_h
                              if not all(log.has(robot_room=r, human_room=h, objective=o, **common)
                                         for o in config.objectives))
                if pairs:
                    units.append(_Unit(config, household, setting, trial, goal, pairs))
    return units


def run_h3(config: H3Config, out_dir: str | Path, options: RunOptions | None = None) -> list[H3Summary]:
    """Run the missing trials into ``out_dir/trials.csv``, write ``summary.csv``, return the summary."""
    out = Path(out_dir)
    log = TrialLog(out / "trials.csv", H3Trial, KEY)
    return run_sweep(_run_unit, _units(config, log), options, "H3", log, summarise_h3, SUMMARY_HEADER)


def summarise_h3(rows: Sequence[dict[str, str]]) -> list[H3Summary]:
    """Per (household, objective, setting, robot room, human room), in file order: mean and std of each zeta."""
    groups: dict[tuple[str, str, str, str, str], list[dict[str, str]]] = {}
    for r in rows:
        groups.setdefault((r["household"], r["objective"], r["setting"], r["robot_room"], r["human_room"]),
                          []).append(r)
    out = []
    for key, rs in groups.items():
        z = {name: [float(r[name]) for r in rs if r[name] != ""] for name in ZETAS}
        best, best_sd = mean_std(z["zeta_best"])
        out.append(H3Summary(*key, len(z["zeta_best"]), best, best_sd, _share(z["zeta_best"], 1.0),
                             _share(z["zeta_best"], 0.98), max(z["zeta_best"], default=None), len(z["zeta_fixed"]),
                             *mean_std(z["zeta_fixed"]), *mean_std(z["zeta_single"]),
                             *mean_std(z["zeta_cost_best"]), *mean_std(z["zeta_cost_fixed"]),
                             _share(z["zeta_fixed"], 1.0),
                             round(statistics.median(float(r["planning_s"]) for r in rs), 3)))
    return out


def _share(values: Sequence[float], below: float) -> float | None:
    return round(sum(v < below for v in values) / len(values), 3) if values else None


def format_h3(summary: Sequence[H3Summary], title: str = "") -> str:
    """The long table, then per household and objective the paper's layout: human rows x robot/setting."""
    parts = [table(SUMMARY_HEADER, summary, title)]
    for household, objective in dict.fromkeys((s.household, s.objective) for s in summary):
        mine = [s for s in summary if s.household == household and s.objective == objective]
        cols = list(dict.fromkeys((s.robot_room, s.setting) for s in mine))
        cells = {(s.human_room, s.robot_room, s.setting): s.zeta_best for s in mine}
        rows = []
        for human in dict.fromkeys(s.human_room for s in mine):
            row: dict[str, Any] = {"human \\ robot": human}
            for robot, setting in cols:
                row[f"{robot}/{setting}"] = cells.get((human, robot, setting))
            rows.append(row)
        head = ["human \\ robot", *(f"{r}/{s}" for r, s in cols)]
        parts.append(table(head, rows, f"{household}: mean zeta_best (paper's baseline, best assignment), "
                                       f"joint objective {objective}:"))
    return "\n\n".join(parts)


# ----------------------------------------------------------------------------------- the benchmark's hooks


def add_arguments(p: argparse.ArgumentParser) -> None:
    from dataplan_agent.commands.common import seed_arg

    add_sweep_arguments(p, 5.0)
    p.add_argument("--trials", type=int, default=50, help="goals per initial condition (default 50, the paper's)")
    p.add_argument("--seed", type=seed_arg, default=0)
    p.add_argument("--tasks-per-goal", type=int, default=2)
    p.add_argument("--settings", nargs="+", choices=SETTINGS, default=list(SETTINGS))
    p.add_argument("--robot-rooms", nargs="+", help="robot start rooms (default: all four)")
    p.add_argument("--human-rooms", nargs="+", help="human start rooms (default: all four)")
    p.add_argument("--objectives", "--objective", nargs="+", choices=("cost", "makespan"),
                   default=["cost", "makespan"],
                   help="joint-plan objectives to record, on the same goals (default both: the paper's "
                        "C(pi) and the makespan)")
    p.set_defaults(alias="lama")  # the cost-aware anytime search (the baseline's own plans are cost-aware)


def from_args(args: argparse.Namespace, households: tuple[Household, ...]) -> H3Config:
    return H3Config(households=households, trials=args.trials, seed=args.seed, tasks_per_goal=args.tasks_per_goal,
                    settings=tuple(args.settings), robot_rooms=tuple(args.robot_rooms or ()),
                    human_rooms=tuple(args.human_rooms or ()), objectives=tuple(args.objectives), alias=args.alias,
                    time_limit_s=args.time_limit)


def title(args: argparse.Namespace) -> str:
    return (f"H3 zeta = makespan joint / without collaboration ({args.trials} goals of {args.tasks_per_goal} "
            f"tasks per cell, seed {args.seed}, {args.alias})")


def suite(context: SuiteContext, out: Path) -> None:
    """``bench all``: 50 goals per cell (``--quick``: one goal, two robot and two human start rooms)."""
    q = context.quick
    run_h3(H3Config(households=context.households, trials=1 if q else 50, alias=context.alias,
                    time_limit_s=context.time_limit_s, robot_rooms=("kitchen", "bathroom") if q else (),
                    human_rooms=("livingroom", "storeroom") if q else ()), out, context.options)


def section(rows: Rows) -> Table:
    out = []
    for r in rows:
        ref = paper.H3.get((r["human_room"], r["robot_room"], r["setting"]))
        out.append([r["household"], r["objective"], r["setting"], r["robot_room"], r["human_room"], r["n"],
                    pm(r["zeta_best"], r["zeta_best_std"]), num(r.get("zeta_best_max", "")),
                    num(r["zeta_best_below_1"]), num(r.get("zeta_best_below_098", "")), r["n_fixed"],
                    pm(r["zeta_fixed"], r["zeta_fixed_std"]), num(r.get("fixed_below_1", "")),
                    pm(r["zeta_single"], r["zeta_single_std"]),
                    pm(r["zeta_cost_best"], r["zeta_cost_best_std"]), pm(r["zeta_cost_fixed"], r["zeta_cost_fixed_std"]),
                    num(r.get("planning_s", "")), num(ref)])
    return ("H3: zeta = makespan with collaboration / without (mean ± std over goals)",
            ["household", "objective", "setting", "robot room", "human room", "n", "zeta best assignment",
             "max", "share < 1", "share < 0.98", "n fixed", "zeta fixed assignment", "fixed share < 1",
             "zeta single actor", "cost zeta best", "cost zeta fixed", "median planning s", "paper zeta"], out)


def _weighted_mean(rows: Rows, column: str, count: str) -> float | None:
    pairs = [(float(r[column]), int(r[count])) for r in rows if r[column] != ""]
    total = sum(n for _v, n in pairs)
    return sum(v * n for v, n in pairs) / total if total else None


def differences(rows: Rows) -> list[str]:
    out = []
    for household, objective in dict.fromkeys((r["household"], r["objective"]) for r in rows):
        mine = [r for r in rows if (r["household"], r["objective"]) == (household, objective)]
        below = sum(r["zeta_best"] != "" and float(r["zeta_best"]) < 1 for r in mine)
        fixed = sum(r["zeta_fixed"] != "" and float(r["zeta_fixed"]) < 1 for r in mine)
        cost = sum(r["zeta_cost_fixed"] != "" and float(r["zeta_cost_fixed"]) < 1 for r in mine)
        worst = max((float(r["zeta_best_max"]) for r in mine if r.get("zeta_best_max", "") != ""), default=None)
        per_setting = "; ".join(
            f"{s}: mean zeta against the fixed assignment {num(_weighted_mean(sel, 'zeta_fixed', 'n_fixed'))}, "
            f"share of trials with zeta_best < 0.98 {num(_weighted_mean(sel, 'zeta_best_below_098', 'n'))}"
            for s in dict.fromkeys(r["setting"] for r in mine)
            if (sel := [r for r in mine if r["setting"] == s and r.get("zeta_best_below_098", "") != ""]))
        out.append(f"H3 {household} (objective {objective}): mean makespan zeta < 1 in {below} of {len(mine)} cells "
                   f"against the best assignment and {fixed} of {len(mine)} against the fixed one; the cost zeta "
                   f"(fixed assignment) < 1 in {cost} of {len(mine)} (paper: 32 of 32); worst trial against the "
                   f"best assignment {num(worst)}" + (f"; {per_setting}" if per_setting else "") + ".")
    return out


def figure(rows: Rows, folder: Path) -> Path | None:
    from dataplan_agent.bench import plots

    return plots.h3_heatmaps(rows, folder / "h3_zeta.png")


BENCHMARK = Benchmark(name="h3", run=run_h3, summary_header=SUMMARY_HEADER, add_arguments=add_arguments,
                      from_args=from_args, title=title, format=format_h3, default_households=("household-1",),
                      suite=suite, section=section, differences=differences, figures=(figure,))
