"""H1 (and H4's LLM part): how well anticipated tasks match the expected ones.

Two entry points, both used by ``dataplan bench h1`` (this file also runs as a script with the same
options: ``python benchmarks/h1.py --llm offline --out results/h1``):

* :func:`run_h1` sweeps the project's scenarios (both households; ``kind="anticipation"`` for H1, or
  ``"preference-change"`` for re-anticipation after an utterance, H4's LLM part) with one anticipator and
  one prompting mode, ``repetitions`` times each. The ground truth of a scenario is its ``expected`` list
  as a single respondent (authored for this repository, labelled ``authored``; not the paper's human
  study).
* :func:`score_responses` scores recorded raw responses, ``DIR/<scenario>/<repetition>.txt``, against a
  JSON ground truth ``{scenario: {respondent: [task strings]}}``.

Both write ``responses.csv`` and ``summary.csv`` (see :mod:`dataplan_agent.anticipation.scoring`; one
summary row per ground-truth mode, ``top4`` and ``per_respondent``). :func:`run_h1` also writes
``trials.csv`` (one row per anticipation call, with the prompt mode, status, fallback flag, timings, the
package version and git revision) and ``summary_by_household.csv``. Model output is only ever parsed as
data (JSON / literals / list lines), never evaluated.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import fields
from pathlib import Path

from tqdm import tqdm

from dataplan_agent.anticipation.base import AnticipationResult, TaskRef
from dataplan_agent.anticipation.catalogue import resolver_for
from dataplan_agent.anticipation.factory import make_anticipator
from dataplan_agent.anticipation.prompts import build_prompt, scenario_context, scenarios_of
from dataplan_agent.anticipation.scoring import (
    Prediction,
    overlap,
    score_per_respondent,
    score_top4,
    write_score_csvs,
)
from dataplan_agent.bench.h1_records import (
    GROUND_TRUTH_SOURCE,
    KINDS,
    TRIALS_HEADER,
    H1Config,
    H1Run,
    HouseholdSummary,
    ResponsesRun,
    TrialRecord,
    format_summary,
    write_rows,
)
from dataplan_agent.bench.h1_responses import score_responses
from dataplan_agent.bench.provenance import git_revision, package_version
from dataplan_env.household import Household, Scenario
from dataplan_env.names import did_you_mean

__all__ = [
    "KINDS",
    "H1Config",
    "H1Run",
    "HouseholdSummary",
    "ResponsesRun",
    "TrialRecord",
    "format_summary",
    "git_revision",
    "project_scenarios",
    "run_h1",
    "score_responses",
]

_SEP = "; "


# ----------------------------------------------------------------------------------------------- the sweep


def project_scenarios(kind: str, households: Sequence[Household]) -> list[tuple[Household, Scenario]]:
    """(household, scenario) pairs of one kind, households in the given order; ids must be unique."""
    if kind not in KINDS:
        raise ValueError(f"unknown scenario kind '{kind}'.{did_you_mean(kind, KINDS)}")
    out: list[tuple[Household, Scenario]] = []
    seen: dict[str, str] = {}
    for household in households:
        for table in scenarios_of(household, kind):
            sid = table.id
            if sid in seen:
                raise ValueError(
                    f"scenario id '{sid}' is used by both {seen[sid]} and {household.name}; "
                    "scenario ids must be unique across households"
                )
            seen[sid] = household.name
            out.append((household, table))
    if not out:
        raise ValueError(f"no {kind} scenarios in {', '.join(h.name for h in households) or 'no household'}")
    return out


def _expected(household: Household, table: Scenario) -> tuple[TaskRef, ...]:
    resolve = resolver_for(household)
    refs = []
    for text in table.expected:
        ref = resolve(text)
        if ref is None:
            raise ValueError(
                f"{household.name}: scenario '{table.id}' expects '{text}', which is not a task "
                "of the household (see `dataplan tasks --household ...`)"
            )
        refs.append(ref)
    return tuple(refs)


def run_h1(config: H1Config, out_dir: str | Path) -> H1Run:
    """Anticipate every scenario ``config.repetitions`` times, score, and write the CSVs to ``out_dir``.

    Raises:
        ValueError: ``llm="claude"`` without ``$ANTHROPIC_API_KEY`` (a clear error before the sweep,
            rather than a CSV of failed calls); other failures of single calls are counted trials.
    """
    from dataplan_agent.anticipation.claude import ClaudeConfig

    _check_api_key(config)
    revision, version = git_revision(), package_version()
    claude_config = ClaudeConfig(model=config.model, base_url=config.base_url, timeout_s=config.timeout_s)
    predictions: list[Prediction] = []
    trials: list[TrialRecord] = []
    truth: dict[str, list[list[TaskRef]]] = {}
    household_of: dict[str, str] = {}
    scenarios = project_scenarios(config.kind, config.households)
    bar = tqdm(total=len(scenarios) * config.repetitions, desc=f"H1 {config.llm}", unit="call", leave=False,
               disable=config.llm == "offline")  # offline answers are instant
    for household, table in scenarios:
        sid = table.id
        expected = _expected(household, table)
        truth[sid] = [list(expected)]
        household_of[sid] = household.name
        context = scenario_context(household, sid)
        prompt = build_prompt(context, prompting=config.prompting, k=config.k)
        anticipator = make_anticipator(
            context.household,
            config.llm,
            recordings_dir=config.recordings_dir,
            model=config.model,
            config=claude_config,
            fallback=False,  # an unavailable model is an error in a benchmark, never an offline answer
        )
        for repetition in range(config.repetitions):
            result = anticipator.anticipate(prompt, config.k)
            bar.update(1)
            predictions.append(Prediction.from_result(sid, repetition, result))
            trials.append(_trial(config, household.name, sid, repetition, result, expected, version, revision))
    reports = (
        score_top4(predictions, truth, k=config.k),
        score_per_respondent(predictions, truth, k=config.k),
    )
    by_household = _household_summaries(config, predictions, truth, trials, household_of, revision)
    bar.close()
    out = Path(out_dir)
    written = write_score_csvs(out, *reports)
    extra = (
        write_rows(out / "trials.csv", TRIALS_HEADER, trials),
        write_rows(
            out / "summary_by_household.csv", tuple(f.name for f in fields(HouseholdSummary)), by_household
        ),
    )
    return H1Run(config, reports, tuple(trials), tuple(by_household), (*written, *extra))


def _check_api_key(config: H1Config) -> None:
    import os

    from dataplan_agent.anticipation.base import API_KEY_ENV

    if config.llm == "claude" and not os.environ.get(API_KEY_ENV):
        raise ValueError(f"bench h1 --llm claude needs {API_KEY_ENV}: export {API_KEY_ENV}=<your key>, or "
                         "score offline (--llm offline) or recorded answers (--llm replay)")


def _trial(
    config: H1Config,
    household: str,
    sid: str,
    repetition: int,
    result: AnticipationResult,
    expected: Sequence[TaskRef],
    version: str,
    revision: str,
) -> TrialRecord:
    """The ``trials.csv`` row of one anticipation call."""
    return TrialRecord(
        household=household,
        scenario=sid,
        kind=config.kind,
        repetition=repetition,
        llm=config.llm,
        model=result.model,
        prompting=config.prompting,
        k=config.k,
        status=result.status.value,
        fallback=result.fallback,
        predicted=_SEP.join(t.instance for t in result.tasks),
        hallucinations=_SEP.join(result.hallucinations),
        ground_truth=_SEP.join(t.instance for t in expected),
        ground_truth_source=GROUND_TRUTH_SOURCE,
        overlap=overlap(result.tasks, expected),
        attempts=result.attempts,
        total_s=round(result.timings.total_s, 6),
        env_version=version,
        git_revision=revision,
    )


def _household_summaries(
    config: H1Config,
    predictions: Sequence[Prediction],
    truth: dict[str, list[list[TaskRef]]],
    trials: Sequence[TrialRecord],
    household_of: dict[str, str],
    revision: str,
) -> list[HouseholdSummary]:
    """The ``top4`` figures of each household, in sweep order."""
    by_household = []
    model = trials[0].model if len({t.model for t in trials}) == 1 else "mixed"
    for name in dict.fromkeys(household_of.values()):
        mine = [p for p in predictions if household_of[p.scenario] == name]
        s = score_top4(mine, truth, k=config.k).summary
        by_household.append(
            HouseholdSummary(
                household=name,
                kind=config.kind,
                llm=config.llm,
                model=model,
                prompting=config.prompting,
                n=s.n,
                mean_overlap=s.mean_overlap,
                overlap_ge_50=s.overlap_ge_50,
                overlap_ge_75=s.overlap_ge_75,
                parse_failures=s.parse_failures,
                hallucinations=s.hallucinations,
                errors=s.errors,
                fallbacks=sum(t.fallback for t in trials if t.household == name),
                git_revision=revision,
            )
        )
    return by_household
