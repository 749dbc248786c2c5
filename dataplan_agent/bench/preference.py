"""The preference-change experiment (the paper's H4, first part)  (``dataplan bench all``).

For every ``preference-change`` scenario of the households: the env is made with the scenario
(``make(..., scenario=S)``: the situation and tasks of the scenario it interrupts, and the utterance as a
timed interrupt that changes the human's true tasks to the scenario's ``expected``), the DaTAPlan robot
(adaptive, with the given anticipator) anticipates, plans, and on the utterance re-anticipates and
replans. The human is the benchmarks' default, the collaborative one
(:class:`~dataplan_env.humans.collaborative.CollaborativeHuman`: it follows the robot's plan and does the
revised tasks the plan leaves out itself); ``human="plan-following"`` runs the human that only ever does
what the robot published. Recorded per episode: the tasks of the *first* re-anticipation after the
utterance and of the *last* one of the episode, each scored against the scenario's expected tasks
(``overlap`` / k, matched like H1; the first is the paper's measure, 0.98 with Claude), whether the episode
reached the revised goal (every revised task holding at once before ``max_time``), its makespan, the
robot's replans and the actions the human took outside the robot's plan.

``trials.csv``: one row per (household, scenario, llm, human, seed); ``summary.csv``: per household the
mean first and last overlap and the share of episodes that reached the revised goal.
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Sequence
from dataclasses import dataclass, fields
from pathlib import Path

from dataplan_agent.bench import paper
from dataplan_agent.bench.protocol import (
    Benchmark,
    Rows,
    SuiteContext,
    Table,
    add_sweep_arguments,
    num,
    pm,
    read_summary,
)
from dataplan_agent.bench.records import SEP, TrialLog, mean_std, provenance, read_rows, table
from dataplan_agent.bench.runner import RunOptions, run_sweep
from dataplan_agent.fast_downward.driver import Alias
from dataplan_env.constants import BENCH_HUMAN
from dataplan_env.household import Household

__all__ = ["ANTICIPATION", "BENCHMARK", "PrefConfig", "PrefSummary", "PrefTrial", "format_preference", "run_preference", "summarise_preference"]

KEY = ("household", "scenario", "llm", "human", "seed", "alias", "time_limit_s")
DEFAULT_HUMAN = BENCH_HUMAN  # the benchmarks' human: follows the plan, does what it leaves out
TIMING_COLUMNS = ("planning_s", "wall_s")


@dataclass(frozen=True)
class PrefConfig:
    households: tuple[Household, ...]
    llm: str = "offline"
    human: str = DEFAULT_HUMAN  # a registered human model name
    seed: int = 0
    alias: Alias = "lama-first"
    time_limit_s: float = 10.0
    max_time: float = 3600.0
    limit: int | None = None  # only the first N scenarios per household


@dataclass(frozen=True)
class PrefTrial:
    household: str
    scenario: str
    llm: str
    human: str
    alias: str
    time_limit_s: float
    utterance: str
    anticipated: str  # at reset
    reanticipated_first: str  # right after the utterance ("" if it never came)
    reanticipated_last: str  # the last anticipation after the utterance
    expected: str  # the scenario's revised tasks
    overlap_first: float | None  # |first re-anticipation ∩ expected| / k: the paper's measure
    overlap_last: float | None  # |last re-anticipation ∩ expected| / k
    revised_goal_reached: bool
    makespan_s: float | None
    end_s: float  # [s] the episode clock at the end (max_time when the goal was not reached)
    replans: int
    reanticipations: int  # anticipations after the utterance
    human_own_actions: int  # actions the human started outside the robot's plan
    planning_s: float
    wall_s: float
    seed: int
    env_version: str
    git_revision: str


@dataclass(frozen=True)
class PrefSummary:
    household: str
    llm: str
    human: str
    n: int
    overlap_first: float | None
    overlap_first_std: float | None
    overlap_last: float | None
    overlap_last_std: float | None
    revised_goal_reached: float | None


SUMMARY_HEADER = tuple(f.name for f in fields(PrefSummary))


@dataclass(frozen=True)
class _Unit:
    config: PrefConfig
    household: Household
    scenario: str


def _run_unit(unit: _Unit) -> PrefTrial:
    import dataplan_env
    from dataplan_agent.anticipation.catalogue import resolver_for
    from dataplan_agent.anticipation.factory import make_anticipator
    from dataplan_agent.anticipation.scoring import overlap
    from dataplan_agent.bench.h1 import _expected, project_scenarios
    from dataplan_agent.policies.dataplan import DaTAPlanRobot
    from dataplan_env.env.runner import run_episode
    from dataplan_env.humans import make_human

    config = unit.config
    household, table_ = next((h, t) for h, t in project_scenarios("preference-change", (unit.household,))
                             if t.id == unit.scenario)
    t0 = time.perf_counter()
    env = dataplan_env.make("household-v0", household=unit.household, scenario=unit.scenario,
                            max_time=config.max_time)
    robot = DaTAPlanRobot(make_anticipator(household, config.llm), k=4, scenario=unit.scenario,
                          alias=config.alias, time_limit_s=config.time_limit_s)
    human = make_human(config.human)
    record = run_episode(env, {"robot": robot, "human": human}, seed=config.seed)
    log = robot.record
    later = [a for a in log.anticipations if a.utterance is not None]
    expected = _expected(household, table_)
    resolve = resolver_for(household)

    def score(tasks: Sequence[str]) -> float | None:
        if not later or not expected:
            return None
        refs = [r for r in (resolve(t) for t in tasks) if r is not None]
        return round(overlap(refs, expected) / len(expected), 4)

    first, last = (later[0].tasks, later[-1].tasks) if later else ((), ())
    return PrefTrial(household.name, unit.scenario, config.llm, config.human, config.alias, config.time_limit_s,
                     table_.utterance or "", SEP.join(log.anticipations[0].tasks) if log.anticipations
                     else "", SEP.join(first), SEP.join(last), SEP.join(table_.expected), score(first), score(last),
                     bool(record.success), round(record.makespan, 1) if record.makespan is not None else None,
                     round(record.time, 1), log.n_replans, len(later), int(getattr(human, "own_actions", 0)),
                     round(log.planning_s, 4), round(time.perf_counter() - t0, 4), config.seed, **provenance())


def run_preference(config: PrefConfig, out_dir: str | Path, options: RunOptions | None = None) -> list[PrefSummary]:
    """Run the missing scenarios into ``out_dir/trials.csv``, write ``summary.csv``, return the summary."""
    from dataplan_agent.bench.h1 import project_scenarios

    out = Path(out_dir)
    log = TrialLog(out / "trials.csv", PrefTrial, KEY)
    units: list[_Unit] = []
    for home in config.households:
        for household, table_ in project_scenarios("preference-change", (home,))[:config.limit]:
            sid = table_.id
            if not log.has(household=household.name, scenario=sid, llm=config.llm, human=config.human,
                           seed=config.seed, alias=config.alias, time_limit_s=config.time_limit_s):
                units.append(_Unit(config, household, sid))
    return run_sweep(_run_unit, units, options, "preference", log, summarise_preference, SUMMARY_HEADER)


def summarise_preference(rows: Sequence[dict[str, str]]) -> list[PrefSummary]:
    groups: dict[tuple[str, str, str], list[dict[str, str]]] = {}
    for r in rows:
        groups.setdefault((r["household"], r["llm"], r["human"]), []).append(r)
    out = []
    for (household, llm, human), rs in groups.items():
        first = mean_std([float(r["overlap_first"]) for r in rs if r["overlap_first"] != ""])
        last = mean_std([float(r["overlap_last"]) for r in rs if r["overlap_last"] != ""])
        reached = mean_std([float(r["revised_goal_reached"] == "True") for r in rs])[0]
        out.append(PrefSummary(household, llm, human, len(rs), *first, *last, reached))
    return out


def format_preference(summary: Sequence[PrefSummary], title: str = "") -> str:
    return table(SUMMARY_HEADER, summary, title)


# ----------------------------------------------------------------------------------- the benchmark's hooks


def add_arguments(p: argparse.ArgumentParser) -> None:
    from dataplan_agent.commands.anticipation import LLMS
    from dataplan_agent.commands.common import seed_arg
    from dataplan_env.humans import HUMAN_MODELS

    add_sweep_arguments(p, 20.0)
    p.add_argument("--llm", choices=LLMS, default="offline", help="anticipator (default offline, no network)")
    p.add_argument("--human", choices=tuple(HUMAN_MODELS), default=DEFAULT_HUMAN,
                   help=f"human model (default {DEFAULT_HUMAN}: follows the plan, does what it leaves out)")
    p.add_argument("--seed", type=seed_arg, default=0)
    p.add_argument("--max-time", type=float, default=3600.0, help="episode truncation [s] (default 3600)")
    p.add_argument("--limit", type=int, help="only the first N preference-change scenarios per household")


def from_args(args: argparse.Namespace, households: tuple[Household, ...]) -> PrefConfig:
    if args.limit is not None and args.limit < 1:
        raise ValueError(f"--limit must be >= 1, got {args.limit}")
    return PrefConfig(households=households, llm=args.llm, human=args.human, seed=args.seed, alias=args.alias,
                      time_limit_s=args.time_limit, max_time=args.max_time, limit=args.limit)


def suite(context: SuiteContext, out: Path) -> None:
    """``bench all``: every preference-change scenario (``--quick``: each household's first)."""
    run_preference(PrefConfig(households=context.households, llm=context.llm, alias=context.alias,
                              time_limit_s=2 * context.time_limit_s, limit=1 if context.quick else None),
                   out, context.options)


def _load(folder: Path) -> Rows:
    """The episodes' summary, then the re-anticipation rows (tagged ``part``) of :data:`ANTICIPATION`."""
    anticipation = folder.parent / ANTICIPATION.directory / "summary_by_household.csv"
    return (read_summary(folder / "summary.csv", SUMMARY_HEADER)
            + [{**r, "part": ANTICIPATION.name} for r in read_rows(anticipation)])


def section(rows: Rows) -> Table:
    claude = num(paper.REPROMPT_OVERLAP["claude"])
    out = [[r["household"], r["llm"], r["human"], r["n"], pm(r["overlap_first"], r["overlap_first_std"]),
            pm(r["overlap_last"], r["overlap_last_std"]), num(r["revised_goal_reached"]), claude]
           for r in rows if "part" not in r]
    out += [[r["household"], f"{r['llm']} ({r['prompting']}, anticipation only)", "-", r["n"],
             num(r["mean_overlap"]), "-", "-", claude] for r in rows if "part" in r]
    title = ("Preference change: re-anticipation overlap (first after the utterance, the paper's measure, and "
             "last) and episodes reaching the revised goal")
    return (title,
            ["household", "anticipator", "human", "n", "overlap first", "overlap last", "revised goal reached",
             "paper overlap (Claude)"], out)


def differences(rows: Rows) -> list[str]:
    """The first re-anticipation's overlap against the paper's, and the episodes that missed the revised goal."""
    paper_overlap = paper.REPROMPT_OVERLAP["claude"]
    out = []
    for r in rows:
        if "part" in r or r["overlap_first"] == "":
            continue
        reached = float(r["revised_goal_reached"])
        out.append(f"Preference change, {r['household']} ({r['llm']} anticipator, {r['human']} human, n={r['n']}): "
                   f"first re-anticipation overlap {float(r['overlap_first']):.2f} against the paper's "
                   f"{paper_overlap:.2f} (Claude); the revised goal reached in {reached:.0%} of the episodes"
                   + ("." if reached == 1.0 else " (the others end at max_time)."))
    return out


def _suite_anticipation(context: SuiteContext, out: Path) -> None:
    from dataplan_agent.bench.h1_cli import run_promptings

    run_promptings(context, out, "preference-change", ("cot",))


BENCHMARK = Benchmark(name="preference", run=run_preference, summary_header=SUMMARY_HEADER,
                      add_arguments=add_arguments, from_args=from_args,
                      title=lambda args: (f"Preference change: {args.llm} anticipator, {args.human} human, "
                                          f"seed {args.seed}, {args.alias}"),
                      default_households=("household-1", "household-2"), suite=suite, load=_load, section=section,
                      differences=differences)
ANTICIPATION = Benchmark(name="preference_anticipation", suite=_suite_anticipation, folder="preference/anticipation")
"""H1's sweep over the preference-change scenarios (re-anticipation only); shown in the preference section."""
