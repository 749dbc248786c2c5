"""H2: does anticipation lower the execution cost and plan length?  (``dataplan bench h2``)

For every anticipation scenario of the households, the routine is 4 tasks: the offline anticipator's
answer for the scenario (``tasks="anticipated"``, default) or the scenario's ``expected`` list
(``tasks="expected"``). Anticipation level ``n`` (0..4) plans the routine ``n`` tasks at a time, jointly
for both actors (DaTAPlan, :func:`~dataplan_agent.planning.plan_joint`), each chunk from the previous
chunk's end state; level 0 (no anticipation) is the paper's baseline "a classical planner computing the
actions for one high-level task at a time" (chunks of 1), so level 1 equals level 0 by construction and
level 4 is one joint plan for all 4 tasks. Every level of a scenario starts from the same (situated)
initial state: paired trials. Measures (the paper's): execution cost C(pi) (sum of action durations,
both actors) and plan length (number of actions), summed over the chunks, and their ratios to level 0.
The makespan (both actors in parallel) is recorded too.

Equal planning budgets: every level gets the same total budget ``budget_s`` for all its planner calls
(level 0 plans 4 chunks, level 4 one). Each chunk may use the budget still unspent divided by the chunks
still to plan (time a chunk does not use passes on to the next); a chunk that times out is retried with
``time_increment_s`` more (the paper's increasing search limit) while the level's budget lasts. The run is
deterministic (``seed`` is 0).

Measures per level, as ratios to level 0 (one task at a time): execution cost C(pi), plan length,
makespan, planning time. ``cost_le_baseline`` says whether the level's cost is at most the chained
(level-0) cost.

``trials.csv``: one row per (household, scenario, level); ``summary.csv``: one row per (household,
level) with the mean and std of the ratios over the scenarios with a solved plan at that level and 0.
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Sequence
from dataclasses import dataclass, fields
from pathlib import Path
from typing import Any

from dataplan_agent.bench import paper
from dataplan_agent.bench.protocol import Benchmark, Rows, SuiteContext, Table, add_sweep_arguments, num, pm
from dataplan_agent.bench.records import (
    SEP,
    TrialLog,
    fnum,
    mean_std,
    provenance,
    ratio,
    table,
)
from dataplan_agent.bench.runner import RunOptions, run_sweep
from dataplan_agent.fast_downward.driver import Alias
from dataplan_env.constants import DEFAULT_SETTING, SETTINGS
from dataplan_env.household import Household

__all__ = ["BENCHMARK", "H2Config", "H2Summary", "H2Trial", "format_h2", "run_h2", "summarise_h2"]

TASK_SOURCES = ("anticipated", "expected")
KEY = ("household", "scenario", "tasks_source", "level", "setting", "alias", "objective", "budget_s")
TIMING_COLUMNS = ("planning_s", "baseline_planning_s", "planning_ratio")


@dataclass(frozen=True)
class H2Config:
    households: tuple[Household, ...]
    scenarios: tuple[str, ...] = ()  # default: every anticipation scenario
    tasks: str = "anticipated"  # or "expected"
    levels: tuple[int, ...] = (0, 1, 2, 3, 4)
    setting: str = DEFAULT_SETTING
    alias: Alias = "lama-first"
    objective: str = "cost"
    budget_s: float = 20.0  # total planner budget of every level [s]
    time_increment_s: float = 5.0

    def __post_init__(self) -> None:
        if not self.households:
            raise ValueError("households must hold at least one Household")
        if self.tasks not in TASK_SOURCES:
            raise ValueError(f"tasks must be one of {', '.join(TASK_SOURCES)}, got {self.tasks!r}")
        if not self.levels or any(not 0 <= n <= 4 for n in self.levels):
            raise ValueError(f"levels must be anticipation levels in 0..4, got {self.levels!r}")
        if not self.budget_s > 0:
            raise ValueError(f"budget_s must be a positive number of seconds, got {self.budget_s!r}")


@dataclass(frozen=True)
class H2Trial:
    """One scenario at one anticipation level; the field names are the ``trials.csv`` header."""

    household: str
    scenario: str
    tasks_source: str
    tasks: str  # the routine, "; "-separated, in order
    level: int  # tasks anticipated (planned jointly) at a time; 0 = none (one at a time)
    chunks: str  # e.g. "2+2"
    setting: str
    alias: str
    objective: str
    budget_s: float  # the level's total planner budget
    status: str  # solved, or the first failing chunk's status
    cost_s: float | None  # sum of action durations over the chunks [s]
    length: int | None  # number of actions over the chunks
    makespan_s: float | None  # sum of the chunks' makespans [s]
    planning_s: float  # wall time of the planner calls
    baseline_cost_s: float | None  # level 0
    baseline_length: int | None
    baseline_makespan_s: float | None
    baseline_planning_s: float
    cost_ratio: float | None  # cost_s / baseline_cost_s
    length_ratio: float | None
    makespan_ratio: float | None
    planning_ratio: float | None
    cost_le_baseline: bool | None  # cost_s <= baseline_cost_s (None: either unsolved)
    seed: int
    env_version: str
    git_revision: str


@dataclass(frozen=True)
class H2Summary:
    household: str
    level: int
    n: int  # scenarios with a solved plan at this level and at level 0
    cost_ratio: float | None
    cost_ratio_std: float | None
    length_ratio: float | None
    length_ratio_std: float | None
    makespan_ratio: float | None
    makespan_ratio_std: float | None
    planning_ratio: float | None
    planning_ratio_std: float | None
    cost_above_baseline: int  # trials whose cost exceeds the chained (level-0) cost
    mean_cost_s: float | None
    mean_length: float | None


TRIALS_HEADER = tuple(f.name for f in fields(H2Trial))
SUMMARY_HEADER = tuple(f.name for f in fields(H2Summary))


def _routine(household: Any, table_: Any, source: str) -> tuple[Any, tuple[str, ...]]:
    """The situated household of a scenario and its 4 tasks (anticipated offline, or expected)."""
    from dataplan_agent.anticipation.factory import make_anticipator
    from dataplan_agent.anticipation.prompts import build_prompt, scenario_context
    from dataplan_agent.bench.h1 import _expected

    context = scenario_context(household, table_.id)
    if source == "expected":
        return context.household, tuple(t.instance for t in _expected(household, table_))
    result = make_anticipator(context.household, "offline").anticipate(build_prompt(context, k=4), 4)
    return context.household, tuple(t.instance for t in result.tasks)


def _plan(config: H2Config, household: Any, tasks: Sequence[str], state: frozenset[str] | None,
          goal: Any, allowance: float, deadline: float) -> Any:
    """One chunk: ``allowance`` seconds, retried with ``time_increment_s`` more after a timeout until the
    level's ``deadline`` (a ``time.perf_counter`` value)."""
    from dataplan_agent.fast_downward.result import PlanStatus
    from dataplan_agent.planning import plan_joint

    limit = allowance
    while True:
        plan = plan_joint(household, tasks, setting=config.setting, state=state, alias=config.alias,
                          time_limit_s=max(limit, 0.1), objective=config.objective, goal=goal)
        left = deadline - time.perf_counter()
        if plan.status is not PlanStatus.TIMEOUT or left < 0.1:
            return plan
        limit = min(limit + config.time_increment_s, left)


def _level(config: H2Config, household: Any, tasks: tuple[str, ...], level: int) -> dict[str, Any]:
    """Plan the routine ``max(level, 1)`` tasks at a time, each chunk from the previous end state.

    Every level plans for the same literals: the routine's goal is computed once, from the initial
    state, and each chunk gets its own tasks' literals plus those of the chunks before it (a finished
    task is not undone), so all levels end in the same goal and the trials are paired.
    """
    from dataplan_agent.planning import grounding, resolve_tasks
    from dataplan_env.symbolic.facts import initial_fluents
    from dataplan_env.tasks import Goal, goal_for

    full = goal_for(household, resolve_tasks(household, tasks), initial_fluents(household))
    literals = dict(full.per_task)
    size = max(level, 1)
    chunks = [tasks[i:i + size] for i in range(0, len(tasks), size)]
    state: frozenset[str] | None = None
    cost = makespan = 0.0
    length = 0
    t0 = time.perf_counter()
    deadline = t0 + config.budget_s
    status = "solved"
    done: list[str] = []
    for number, chunk in enumerate(chunks):
        ids = [t.instance for t in resolve_tasks(household, chunk)]
        wanted = tuple(dict.fromkeys(f for t in [*done, *ids] for f in literals[t]))
        goal = Goal(wanted, full.incidents if number == 0 else (), tuple((t, literals[t]) for t in ids))
        allowance = (deadline - time.perf_counter()) / (len(chunks) - number)
        plan = _plan(config, household, chunk, state, goal, allowance, deadline)
        done += ids
        if not plan.solved or plan.validation is None:
            status = plan.status.value
            break
        cost += plan.cost_s
        makespan += plan.makespan
        length += plan.length
        g = grounding(household, plan.actors)
        state = frozenset(g.facts[f] for f in plan.validation.final_state)
    ok = status == "solved"
    return {"chunks": "+".join(str(len(c)) for c in chunks), "status": status,
            "cost_s": round(cost, 1) if ok else None, "length": length if ok else None,
            "makespan_s": round(makespan, 1) if ok else None,
            "planning_s": round(time.perf_counter() - t0, 4)}


@dataclass(frozen=True)
class _Unit:
    config: H2Config
    household: Household
    scenario: str
    levels: tuple[int, ...]  # still to run


def _run_unit(unit: _Unit) -> list[H2Trial]:
    """Every missing level of one scenario (level 0 is always planned: it is the baseline)."""
    from dataplan_agent.bench.h1 import project_scenarios

    config = unit.config
    household, table_ = next((h, t) for h, t in project_scenarios("anticipation", (unit.household,))
                             if t.id == unit.scenario)
    common: dict[str, Any] = {"household": household.name, "scenario": unit.scenario,
                              "tasks_source": config.tasks, "setting": config.setting, "alias": config.alias,
                              "objective": config.objective, "budget_s": config.budget_s}
    situated, tasks = _routine(household, table_, config.tasks)
    base = _level(config, situated, tasks, 0)
    rows = []
    for n in unit.levels:
        result = base if n <= 1 else _level(config, situated, tasks, n)
        cost, base_cost = result["cost_s"], base["cost_s"]
        rows.append(H2Trial(
            **common, tasks=SEP.join(tasks), level=n, **result,
            baseline_cost_s=base_cost, baseline_length=base["length"], baseline_makespan_s=base["makespan_s"],
            baseline_planning_s=base["planning_s"], cost_ratio=ratio(cost, base_cost),
            length_ratio=ratio(result["length"], base["length"]),
            makespan_ratio=ratio(result["makespan_s"], base["makespan_s"]),
            planning_ratio=ratio(result["planning_s"], base["planning_s"]),
            cost_le_baseline=None if cost is None or base_cost is None else cost <= base_cost + 1e-9,
            seed=0, **provenance()))
    return rows


def run_h2(config: H2Config, out_dir: str | Path, options: RunOptions | None = None) -> list[H2Summary]:
    """Run the missing trials into ``out_dir/trials.csv``, write ``summary.csv``, return the summary."""
    from dataplan_agent.bench.h1 import project_scenarios

    out = Path(out_dir)
    log = TrialLog(out / "trials.csv", H2Trial, KEY)
    units = []
    for household, table_ in project_scenarios("anticipation", config.households):
        sid = table_.id
        if config.scenarios and sid not in config.scenarios:
            continue
        common: dict[str, Any] = {"household": household.name, "scenario": sid, "tasks_source": config.tasks,
                                  "setting": config.setting, "alias": config.alias,
                                  "objective": config.objective, "budget_s": config.budget_s}
        todo = tuple(n for n in config.levels if not log.has(level=n, **common))
        if todo:
            units.append(_Unit(config, household, sid, todo))
    return run_sweep(_run_unit, units, options, "H2", log, summarise_h2, SUMMARY_HEADER)


def summarise_h2(rows: Sequence[dict[str, str]]) -> list[H2Summary]:
    """The summary of ``trials.csv`` rows: per household and level, mean/std over solved scenarios."""
    groups: dict[tuple[str, int], list[dict[str, str]]] = {}
    for r in rows:
        groups.setdefault((r["household"], int(r["level"])), []).append(r)
    out = []
    for (household, level), rs in sorted(groups.items()):
        ok = [r for r in rs if r["cost_ratio"] != "" and r["length_ratio"] != ""]
        ratios = [mean_std([float(r[c]) for r in ok if r[c] != ""])
                  for c in ("cost_ratio", "length_ratio", "makespan_ratio", "planning_ratio")]
        above = sum(r["cost_le_baseline"] == "False" for r in rs)
        mean_cost, _ = mean_std([fnum(r["cost_s"]) or 0.0 for r in ok])
        mean_len, _ = mean_std([float(r["length"]) for r in ok])
        (cost, cost_sd), (length, length_sd), (span, span_sd), (plan, plan_sd) = ratios
        out.append(H2Summary(household, level, len(ok), cost, cost_sd, length, length_sd, span, span_sd, plan,
                             plan_sd, above, mean_cost, mean_len))
    return out


def format_h2(summary: Sequence[H2Summary], title: str = "") -> str:
    return table(SUMMARY_HEADER, summary, title)


# ----------------------------------------------------------------------------------- the benchmark's hooks


def add_arguments(p: argparse.ArgumentParser) -> None:
    add_sweep_arguments(p, None)
    p.add_argument("--scenario", action="append", help="an anticipation scenario id (repeatable; default: all)")
    p.add_argument("--tasks", choices=("anticipated", "expected"), default="anticipated",
                   help="the routine: the offline anticipator's 4 tasks (default) or the scenario's expected")
    p.add_argument("--levels", type=int, nargs="+", default=[0, 1, 2, 3, 4], help="anticipation levels")
    p.add_argument("--setting", choices=SETTINGS, default=DEFAULT_SETTING)
    p.add_argument("--objective", choices=("cost", "makespan"), default="cost")
    p.add_argument("--budget", type=float, default=20.0,
                   help="total planner budget of each level [s], the same for every level (default 20)")
    p.add_argument("--time-increment", type=float, default=5.0,
                   help="added to a chunk's limit after a timeout, within the budget [s]")


def from_args(args: argparse.Namespace, households: tuple[Household, ...]) -> H2Config:
    return H2Config(households=households, scenarios=tuple(args.scenario or ()), tasks=args.tasks,
                    levels=tuple(args.levels), setting=args.setting, alias=args.alias, objective=args.objective,
                    budget_s=args.budget, time_increment_s=args.time_increment)


def title(args: argparse.Namespace) -> str:
    return (f"H2 ratios to one task at a time ({args.tasks} tasks, {args.setting}, {args.alias}, objective "
            f"{args.objective}, {args.budget:g} s planning budget per level)")


def suite(context: SuiteContext, out: Path) -> None:
    """``bench all``: every scenario (``--quick``: each household's first, levels 0, 1 and 4)."""
    from dataplan_agent.bench.h1 import project_scenarios

    first: dict[str, str] = {}
    for household, table_ in project_scenarios("anticipation", context.households):
        first.setdefault(household.name, table_.id)
    q = context.quick
    run_h2(H2Config(households=context.households, scenarios=tuple(first.values()) if q else (),
                    levels=(0, 1, 4) if q else (0, 1, 2, 3, 4), alias=context.alias,
                    budget_s=4 * context.time_limit_s), out, context.options)


def section(rows: Rows) -> Table:
    out = []
    for r in rows:
        at4 = r["level"] == "4" and r["household"] in paper.H2_COST_DROP
        out.append([r["household"], r["level"], r["n"], pm(r["cost_ratio"], r["cost_ratio_std"]),
                    pm(r["length_ratio"], r["length_ratio_std"]), pm(r["makespan_ratio"], r["makespan_ratio_std"]),
                    pm(r["planning_ratio"], r["planning_ratio_std"]), r["cost_above_baseline"],
                    num(1 - paper.H2_COST_DROP[r["household"]]) if at4 else "-",
                    num(1 - paper.H2_LENGTH_DROP[r["household"]]) if at4 else "-"])
    return ("H2: ratios to one task at a time (mean ± std over scenarios)",
            ["household", "level", "n", "cost", "plan length", "makespan", "planning time",
             "cost > chained", "paper cost", "paper length"], out)


def differences(rows: Rows) -> list[str]:
    out = []
    for r in rows:
        if r["level"] == "4" and r["cost_ratio"]:
            change = float(r["cost_ratio"]) - 1
            ref = paper.H2_COST_DROP.get(r["household"])
            out.append(f"H2 {r['household']}: level-4 cost ratio {float(r['cost_ratio']):.3f} "
                       f"({100 * abs(change):.1f} % {'lower' if change < 0 else 'higher'} than one task at a time; "
                       f"paper: {'-' if ref is None else f'{100 * ref:.1f} % lower'}); "
                       f"{r['cost_above_baseline']} of {r['n']} scenario(s) cost more than the chained plans.")
    return out


def figure(rows: Rows, folder: Path) -> Path | None:
    from dataplan_agent.bench import plots

    return plots.h2_curves(rows, folder / "h2_ratios.png")


BENCHMARK = Benchmark(name="h2", run=run_h2, summary_header=SUMMARY_HEADER, add_arguments=add_arguments,
                      from_args=from_args, title=title, suite=suite, section=section, differences=differences,
                      figures=(figure,))
