"""H3: does collaboration shorten the execution time?  (``dataplan bench h3``)

16 initial conditions (the robot's start room x the human's start room, each actor at the first place of
its room) x the speed settings (HFAS, AFHS) x ``trials`` goals, for each household. Goal ``i`` is
``tasks_per_goal`` distinct task instances drawn with ``numpy`` generator ``[seed, i]``; the same goals
serve every initial condition and setting (paired trials). Every plan of a trial is for the same goal
literals (computed once from the household's initial state).

zeta = makespan with collaboration / makespan without (< 1: collaboration pays).

* **With collaboration**: one joint plan for both actors (:func:`~dataplan_agent.planning.plan_joint`)
  for each ``objective`` (``cost``, the paper's sum of durations; ``makespan`` optionally).
* **Without collaboration, the paper's baseline** ("plans were generated separately for the human and the
  agent with the corresponding domain description only containing the human-specific and the
  agent-specific actions"): each task is assigned to one actor; each actor is planned *alone*, with its
  own actions only, from the initial state, for its tasks' literals; the two plans are executed in
  parallel (concatenated and scheduled by the same partial order as a joint plan, so actions on shared
  objects wait for each other; an assignment whose two plans cannot both run is infeasible).
  ``zeta_best`` uses the assignment with the smallest makespan (of the ``2^k`` ones, including "one actor
  does all"), ``zeta_fixed`` the paper's Fig. 1(b) split: the human does the goal's first task (and every
  other odd one), the robot the second (and every other even one).
* **Single actor** (our earlier baseline, kept beside): the better of the two actors doing every task
  alone: ``zeta_single``.
* The paper measures "execution time" and calls it "equivalently the cost": the same ratios of C(pi), the
  sum of durations, are ``zeta_cost_best`` (against the cheapest assignment) and ``zeta_cost_fixed``.

Cost: each actor's own plans are computed once per start room, setting and task literals in a process
(a task drawn for several goals is planned once); the joint plan once per start pair and objective.

``trials.csv``: one row per (household, setting, robot room, human room, trial, objective);
``summary.csv``: one row per (household, objective, setting, robot room, human room), the paper's cells.
"""

from __future__ import annotations

import time
from collections.abc import Iterator, Sequence
from dataclasses import dataclass, fields
from itertools import product
from pathlib import Path
from typing import Any

import numpy as np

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
from dataplan_env.constants import ACTORS, SETTINGS

__all__ = ["H3Config", "H3Summary", "H3Trial", "format_h3", "goals_h3", "run_h3", "summarise_h3"]

KEY = ("household", "setting", "robot_room", "human_room", "trial", "seed", "tasks_per_goal", "objective",
       "alias", "time_limit_s")
ZETAS = ("zeta_best", "zeta_fixed", "zeta_single", "zeta_cost_best", "zeta_cost_fixed")


@dataclass(frozen=True)
class H3Config:
    households: tuple[str, ...] = ("household-1",)
    trials: int = 50  # goals per initial condition and setting (the paper's 50)
    seed: int = 0
    tasks_per_goal: int = 2
    settings: tuple[str, ...] = SETTINGS
    robot_rooms: tuple[str, ...] = ()  # default: every room
    human_rooms: tuple[str, ...] = ()
    objectives: tuple[str, ...] = ("cost",)
    alias: Alias = "lama-first"
    time_limit_s: float = 5.0  # the planner's budget per call [s]

    def __post_init__(self) -> None:
        if self.trials < 1 or self.tasks_per_goal < 1:
            raise ValueError("trials and tasks_per_goal must be >= 1")
        if not self.households:
            raise ValueError("households must name at least one household")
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
    n_fixed: int  # trials whose fixed assignment is feasible
    zeta_fixed: float | None
    zeta_fixed_std: float | None
    zeta_single: float | None
    zeta_single_std: float | None
    zeta_cost_best: float | None
    zeta_cost_best_std: float | None
    zeta_cost_fixed: float | None
    zeta_cost_fixed_std: float | None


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
    household: str
    setting: str
    trial: int
    goal: tuple[str, ...]
    pairs: tuple[tuple[str, str], ...]  # (robot room, human room) still to run


class _Baselines:
    """Each actor's own plans (per start room and task subset) and the assignments built from them."""

    def __init__(self, household: Any, unit: _Unit, goal: Any) -> None:
        from dataplan_agent.planning import durations_table, grounding

        self.household, self.unit, self.goal = household, unit, goal
        self.literals = dict(goal.per_task)
        self.g = grounding(household, ACTORS)
        self.durations = durations_table(household, ACTORS, unit.setting)
        self.cache: dict[tuple[str, str, tuple[str, ...]], tuple[Any, ...] | None] = {}
        self.planning_s = 0.0

    def own_plan(self, actor: str, room: str, tasks: tuple[str, ...]) -> tuple[Any, ...] | None:
        """``actor``'s plan alone (its actions only) from its start in ``room`` for ``tasks``' literals."""
        key = (actor, room, tasks)
        if key not in self.cache:
            if not tasks:
                self.cache[key] = ()
            else:
                lits = tuple(dict.fromkeys(f for t in tasks for f in self.literals[t]))
                names = _own_plan_names(self, actor, room, tasks, lits)
                self.cache[key] = None if names is None else tuple(self.g.action(n) for n in names)
        return self.cache[key]

    def parallel(self, rooms: dict[str, str], share: dict[str, tuple[str, ...]]
                 ) -> tuple[float, float] | None:
        """(makespan, cost) [s] of the two own plans run in parallel, or None if they cannot both run."""
        from dataplan_agent.planning.schedule import schedule
        from dataplan_env.symbolic.facts import initial_fluents
        from dataplan_env.symbolic.replay import replay

        robot, human = (self.own_plan(a, rooms[a], share[a]) for a in ACTORS)
        if robot is None or human is None:
            return None
        plans = {"robot": robot, "human": human}
        starts = {a: self.household.places_in(rooms[a])[0].name for a in rooms}
        init = self.g.state_of(initial_fluents(self.household, ACTORS, starts)
                               | set(self.goal.incidents))
        goal_ids = tuple(self.g.index[f] for f in self.goal.facts)
        for first, second in (ACTORS, ACTORS[::-1]):
            steps = plans[first] + plans[second]
            if replay(self.g, init, steps, goal_ids).valid:
                durations = self.durations.seconds_of(steps)
                return round(schedule(steps, durations, self.g.is_place).makespan, 1), round(sum(durations), 1)
        return None


_OWN_PLANS: dict[tuple[Any, ...], tuple[str, ...] | None] = {}
"""Own plans by everything they depend on, shared by the units one process runs: a task drawn for
several goals is planned once per actor, start room and setting (the rows do not change)."""


def _own_plan_names(base: _Baselines, actor: str, room: str, tasks: tuple[str, ...], lits: tuple[str, ...]
                    ) -> tuple[str, ...] | None:
    from dataplan_agent.planning import plan_joint
    from dataplan_env.tasks import Goal

    config = base.unit.config
    key = (base.household.fingerprint, base.unit.setting, actor, room, tasks, lits, base.goal.incidents,
           config.alias, config.time_limit_s)
    if key not in _OWN_PLANS:
        goal = Goal(lits, base.goal.incidents, tuple((t, base.literals[t]) for t in tasks))
        t0 = time.perf_counter()
        plan = plan_joint(base.household, tasks, actors=(actor,), setting=base.unit.setting,
                          starts={actor: base.household.places_in(room)[0].name}, goal=goal,
                          alias=config.alias, time_limit_s=config.time_limit_s)
        base.planning_s += time.perf_counter() - t0
        _OWN_PLANS[key] = tuple(s.action.name for s in plan.steps) if plan.solved else None
    return _OWN_PLANS[key]


def _assignments(goal: tuple[str, ...]) -> Iterator[dict[str, tuple[str, ...]]]:
    for owners in product(ACTORS, repeat=len(goal)):
        yield {a: tuple(t for t, o in zip(goal, owners, strict=True) if o == a) for a in ACTORS}


def _label(share: dict[str, tuple[str, ...]]) -> str:
    return "; ".join(f"{a}: {', '.join(share[a]) or '-'}" for a in ACTORS)


def _baseline_cells(base: _Baselines, rooms: dict[str, str], goal: tuple[str, ...]) -> dict[str, Any]:
    """The paper's baseline (best and fixed assignment) and the single-actor one for one start pair."""
    results = [(share, base.parallel(rooms, share)) for share in _assignments(goal)]
    feasible = [(s, r) for s, r in results if r is not None]
    best = min(feasible, key=lambda sr: sr[1][0]) if feasible else None
    fixed_share = {"human": goal[0::2], "robot": goal[1::2]}
    fixed = base.parallel(rooms, fixed_share)
    singles = [(a, r) for s, r in feasible for a in ACTORS if len(s[a]) == len(goal)]
    single = min(singles, key=lambda ar: ar[1][0]) if singles else None
    cheapest = min((r[1] for _, r in feasible), default=None)
    return {"best_assignment": _label(best[0]) if best else "",
            "best_makespan_s": best[1][0] if best else None, "best_cost_s": best[1][1] if best else None,
            "fixed_assignment": _label(fixed_share), "fixed_makespan_s": fixed[0] if fixed else None,
            "fixed_cost_s": fixed[1] if fixed else None, "single_actor": single[0] if single else "",
            "single_makespan_s": single[1][0] if single else None,
            "single_cost_s": single[1][1] if single else None, "min_cost_s": cheapest}


def _run_unit(unit: _Unit) -> list[H3Trial]:
    """All rows of one goal in one setting: every start pair still to run, every objective."""
    from dataplan_agent.planning import plan_joint, resolve_tasks
    from dataplan_env.household import load_household
    from dataplan_env.symbolic.facts import initial_fluents
    from dataplan_env.tasks import goal_for

    config, prov = unit.config, provenance()
    household = load_household(unit.household)
    goal = goal_for(household, resolve_tasks(household, unit.goal), initial_fluents(household))
    base = _Baselines(household, unit, goal)
    rows = []
    for robot_room, human_room in unit.pairs:
        rooms = {"robot": robot_room, "human": human_room}
        starts = {a: household.places_in(r)[0].name for a, r in rooms.items()}
        before = base.planning_s
        cells = _baseline_cells(base, rooms, unit.goal)
        shared_s = (base.planning_s - before) / len(config.objectives)
        for objective in config.objectives:
            t0 = time.perf_counter()
            joint = plan_joint(household, unit.goal, setting=unit.setting, starts=starts, objective=objective,
                               goal=goal, alias=config.alias, time_limit_s=config.time_limit_s)
            ok = joint.solved
            span, cost = (joint.makespan, joint.cost_s) if ok else (None, None)
            rows.append(H3Trial(
                household=household.name, setting=unit.setting, robot_room=robot_room, human_room=human_room,
                robot_start=starts["robot"], human_start=starts["human"], trial=unit.trial, seed=config.seed,
                tasks_per_goal=config.tasks_per_goal, tasks=SEP.join(unit.goal), objective=objective,
                alias=config.alias, time_limit_s=config.time_limit_s, status=joint.status.value,
                joint_makespan_s=span, joint_cost_s=cost, joint_length=joint.length if ok else None, **cells,
                zeta_best=ratio(span, cells["best_makespan_s"]), zeta_fixed=ratio(span, cells["fixed_makespan_s"]),
                zeta_single=ratio(span, cells["single_makespan_s"]),
                zeta_single_cost=ratio(cost, cells["single_cost_s"]),
                zeta_cost_best=ratio(cost, cells["min_cost_s"]), zeta_cost_fixed=ratio(cost, cells["fixed_cost_s"]),
                planning_s=round(shared_s + time.perf_counter() - t0, 4), **prov))
    return rows


def _units(config: H3Config, log: TrialLog) -> list[_Unit]:
    from dataplan_env.household import load_household

    units = []
    for name in config.households:
        household = load_household(name)
        goals = goals_h3(household, config.trials, config.seed, config.tasks_per_goal)
        rooms_r = config.robot_rooms or household.room_names
        rooms_h = config.human_rooms or household.room_names
        for setting in config.settings:
            for trial, goal in enumerate(goals):
                common = {"household": household.name, "setting": setting, "trial": trial, "seed": config.seed,
                          "tasks_per_goal": config.tasks_per_goal, "alias": config.alias,
                          "time_limit_s": config.time_limit_s}
                pairs = tuple((r, h) for r in rooms_r for h in rooms_h
                              if not all(log.has(robot_room=r, human_room=h, objective=o, **common)
                                         for o in config.objectives))
                if pairs:
                    units.append(_Unit(config, name, setting, trial, goal, pairs))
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
        below = sum(v < 1 for v in z["zeta_best"]) / len(z["zeta_best"]) if z["zeta_best"] else None
        out.append(H3Summary(*key, len(z["zeta_best"]), best, best_sd, below, len(z["zeta_fixed"]),
                             *mean_std(z["zeta_fixed"]), *mean_std(z["zeta_single"]),
                             *mean_std(z["zeta_cost_best"]), *mean_std(z["zeta_cost_fixed"])))
    return out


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
