"""The preference-change experiment (the paper's H4, first part)  (``dataplan bench all``).

For every ``preference-change`` scenario of the households: the env is made with the scenario
(``make(..., scenario=S)``: the situation and tasks of the scenario it interrupts, and the utterance as a
timed interrupt that changes the human's true tasks to the scenario's ``expected``), the DaTAPlan robot
(adaptive, with the given anticipator) anticipates, plans, and on the utterance re-anticipates and
replans. Recorded per episode: the re-anticipated tasks, their overlap with the scenario's expected tasks
(``overlap`` / k, the paper's measure, matched like H1), whether the episode reached the revised goal
(every revised task done before ``max_time``), its makespan and the robot's replans.

``trials.csv``: one row per (household, scenario, llm, seed); ``summary.csv``: per household the mean
overlap and the share of episodes that reached the revised goal.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass, fields
from pathlib import Path

from dataplan_agent.bench import paper
from dataplan_agent.bench.protocol import Benchmark, Rows, SuiteContext, Table, num, pm, read_summary
from dataplan_agent.bench.records import SEP, TrialLog, mean_std, provenance, read_rows, table
from dataplan_agent.bench.runner import RunOptions, run_sweep
from dataplan_agent.fast_downward.driver import Alias
from dataplan_env.household import Household

__all__ = ["ANTICIPATION", "BENCHMARK", "PrefConfig", "PrefSummary", "PrefTrial", "format_preference", "run_preference", "summarise_preference"]

KEY = ("household", "scenario", "llm", "seed", "alias", "time_limit_s")
TIMING_COLUMNS = ("planning_s", "wall_s")


@dataclass(frozen=True)
class PrefConfig:
    households: tuple[Household, ...]
    llm: str = "offline"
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
    alias: str
    time_limit_s: float
    utterance: str
    anticipated: str  # at reset
    reanticipated: str  # after the utterance ("" if it never came)
    expected: str  # the scenario's revised tasks
    overlap: float | None  # |re-anticipated ∩ expected| / k
    revised_goal_reached: bool
    makespan_s: float | None
    replans: int
    planning_s: float
    wall_s: float
    seed: int
    env_version: str
    git_revision: str


@dataclass(frozen=True)
class PrefSummary:
    household: str
    llm: str
    n: int
    overlap: float | None
    overlap_std: float | None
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

    config = unit.config
    household, table_ = next((h, t) for h, t in project_scenarios("preference-change", (unit.household,))
                             if t.id == unit.scenario)
    t0 = time.perf_counter()
    env = dataplan_env.make("household-v0", household=unit.household, scenario=unit.scenario,
                            max_time=config.max_time)
    robot = DaTAPlanRobot(make_anticipator(household, config.llm), k=4, scenario=unit.scenario,
                          alias=config.alias, time_limit_s=config.time_limit_s)
    record = run_episode(env, {"robot": robot}, seed=config.seed)
    log = robot.record
    later = [a for a in log.anticipations if a.utterance is not None]
    new = later[-1].tasks if later else ()
    expected = _expected(household, table_)
    resolve = resolver_for(household)
    refs = [r for r in (resolve(t) for t in new) if r is not None]
    score = overlap(refs, expected) / len(expected) if later and expected else None
    revised = table_.expected
    return PrefTrial(household.name, unit.scenario, config.llm, config.alias, config.time_limit_s,
                     table_.utterance or "", SEP.join(log.anticipations[0].tasks) if log.anticipations
                     else "", SEP.join(new), SEP.join(revised), round(score, 4) if score is not None else None,
                     bool(record.success), round(record.makespan, 1) if record.makespan is not None else None,
                     log.n_replans, round(log.planning_s, 4), round(time.perf_counter() - t0, 4), config.seed,
                     **provenance())


def run_preference(config: PrefConfig, out_dir: str | Path, options: RunOptions | None = None) -> list[PrefSummary]:
    """Run the missing scenarios into ``out_dir/trials.csv``, write ``summary.csv``, return the summary."""
    from dataplan_agent.bench.h1 import project_scenarios

    out = Path(out_dir)
    log = TrialLog(out / "trials.csv", PrefTrial, KEY)
    units: list[_Unit] = []
    for home in config.households:
        for household, table_ in project_scenarios("preference-change", (home,))[:config.limit]:
            sid = table_.id
            if not log.has(household=household.name, scenario=sid, llm=config.llm, seed=config.seed,
                           alias=config.alias, time_limit_s=config.time_limit_s):
                units.append(_Unit(config, household, sid))
    return run_sweep(_run_unit, units, options, "preference", log, summarise_preference, SUMMARY_HEADER)


def summarise_preference(rows: Sequence[dict[str, str]]) -> list[PrefSummary]:
    groups: dict[tuple[str, str], list[dict[str, str]]] = {}
    for r in rows:
        groups.setdefault((r["household"], r["llm"]), []).append(r)
    out = []
    for (household, llm), rs in groups.items():
        mean, sd = mean_std([float(r["overlap"]) for r in rs if r["overlap"] != ""])
        reached = mean_std([float(r["revised_goal_reached"] == "True") for r in rs])[0]
        out.append(PrefSummary(household, llm, len(rs), mean, sd, reached))
    return out


def format_preference(summary: Sequence[PrefSummary], title: str = "") -> str:
    return table(SUMMARY_HEADER, summary, title)


# ----------------------------------------------------------------------------------- the benchmark's hooks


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
    out = [[r["household"], r["llm"], r["n"], pm(r["overlap"], r["overlap_std"]), num(r["revised_goal_reached"]),
            claude] for r in rows if "part" not in r]
    out += [[r["household"], f"{r['llm']} ({r['prompting']}, anticipation only)", r["n"], num(r["mean_overlap"]),
             "-", claude] for r in rows if "part" in r]
    return ("Preference change: re-anticipation overlap and episodes reaching the revised goal",
            ["household", "anticipator", "n", "overlap", "revised goal reached", "paper overlap (Claude)"], out)


def _suite_anticipation(context: SuiteContext, out: Path) -> None:
    from dataplan_agent.bench.h1_cli import run_promptings

    run_promptings(context, out, "preference-change", ("cot",))


BENCHMARK = Benchmark(name="preference", run=run_preference, summary_header=SUMMARY_HEADER, suite=suite,
                      load=_load, section=section)
ANTICIPATION = Benchmark(name="preference_anticipation", suite=_suite_anticipation, folder="preference/anticipation")
"""H1's sweep over the preference-change scenarios (re-anticipation only); shown in the preference section."""
