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

import csv
import json
from collections.abc import Sequence
from dataclasses import asdict, dataclass, field, fields
from pathlib import Path
from typing import Any

from tqdm import tqdm

from dataplan_agent.anticipation.base import (
    DEFAULT_MODEL,
    Prompt,
    TaskRef,
    Timings,
    bounded_response,
    check_k,
)
from dataplan_agent.anticipation.catalogue import resolver_for
from dataplan_agent.anticipation.factory import LLM_CHOICES, make_anticipator
from dataplan_agent.anticipation.normalize import assess, conclude
from dataplan_agent.anticipation.prompts import PROMPTING_MODES, build_prompt, scenario_context, scenarios_of
from dataplan_agent.anticipation.scoring import (
    SUMMARY_HEADER,
    OverlapSummary,
    Prediction,
    ScoreReport,
    overlap,
    score_per_respondent,
    score_top4,
    write_score_csvs,
)
from dataplan_agent.bench.provenance import git_revision, package_version
from dataplan_env import paths
from dataplan_env.household import Household, Scenario, load_household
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

KINDS = ("anticipation", "preference-change")
"""Scenario kinds: H1 anticipation, and re-anticipation after a preference change (H4)."""
GROUND_TRUTH_SOURCE = "authored"


# ----------------------------------------------------------------------------------------------- records


@dataclass(frozen=True)
class H1Config:
    """One sweep.

    Attributes:
        llm: ``offline``, ``claude`` or ``replay``.
        prompting: ``few-shot`` or ``cot``.
        repetitions: anticipation calls per scenario (the paper used 25).
        k: tasks per answer (the paper used 4).
        kind: ``anticipation`` (H1) or ``preference-change`` (H4's re-anticipation).
        households: the households to use (default: every household file).
        model: the Claude model id (claude and replay).
        recordings_dir: where claude records and replay reads (default: see the anticipation factory).
        base_url: the Anthropic API root (default: ``$ANTHROPIC_BASE_URL`` or the SDK's).
        timeout_s: per-request timeout for claude [s].
    """

    llm: str = "offline"
    prompting: str = "few-shot"
    repetitions: int = 1
    k: int = 4
    kind: str = "anticipation"
    households: tuple[str, ...] = ()
    model: str = DEFAULT_MODEL
    recordings_dir: Path | None = None
    base_url: str | None = None
    timeout_s: float = 30.0

    def __post_init__(self) -> None:
        if self.llm not in LLM_CHOICES:
            raise ValueError(f"unknown anticipator '{self.llm}'.{did_you_mean(self.llm, LLM_CHOICES)}")
        if self.prompting not in PROMPTING_MODES:
            raise ValueError(
                f"unknown prompting mode '{self.prompting}'.{did_you_mean(self.prompting, PROMPTING_MODES)}"
            )
        if self.kind not in KINDS:
            raise ValueError(f"unknown scenario kind '{self.kind}'.{did_you_mean(self.kind, KINDS)}")
        if (
            isinstance(self.repetitions, bool)
            or not isinstance(self.repetitions, int)
            or self.repetitions < 1
        ):
            raise ValueError(f"repetitions must be an int >= 1, got {self.repetitions!r}")
        check_k(self.k)


@dataclass(frozen=True)
class TrialRecord:
    """One anticipation call of a sweep; the field names are the ``trials.csv`` header."""

    household: str
    scenario: str
    kind: str
    repetition: int
    llm: str
    model: str
    prompting: str
    k: int
    status: str
    fallback: bool
    predicted: str
    hallucinations: str
    ground_truth: str
    ground_truth_source: str
    overlap: int
    attempts: int
    total_s: float
    env_version: str
    git_revision: str


TRIALS_HEADER = tuple(f.name for f in fields(TrialRecord))


@dataclass(frozen=True)
class HouseholdSummary:
    """The ``top4`` figures of one household (a row of ``summary_by_household.csv``)."""

    household: str
    kind: str
    llm: str
    model: str
    prompting: str
    n: int
    mean_overlap: float
    overlap_ge_50: float
    overlap_ge_75: float
    parse_failures: int
    hallucinations: int
    errors: int
    fallbacks: int
    git_revision: str


@dataclass(frozen=True)
class H1Run:
    """What :func:`run_h1` produced."""

    config: H1Config
    reports: tuple[ScoreReport, ...]
    trials: tuple[TrialRecord, ...]
    by_household: tuple[HouseholdSummary, ...]
    paths: tuple[Path, ...]


@dataclass(frozen=True)
class ResponsesRun:
    """What :func:`score_responses` produced; ``unresolved`` lists ground-truth strings that were dropped."""

    reports: tuple[ScoreReport, ...]
    paths: tuple[Path, ...]
    unresolved: tuple[tuple[str, str, str], ...] = field(default=())  # (scenario, respondent, text)


_SEP = "; "


def _write_rows(path: Path, header: Sequence[str], rows: Sequence[Any]) -> Path:
    with path.open("w", newline="", encoding="utf-8") as handle:
        writer = csv.writer(handle)
        writer.writerow(header)
        for row in rows:
            values = asdict(row)
            writer.writerow(
                [f"{values[h]:.6g}" if isinstance(values[h], float) else values[h] for h in header]
            )
    return path


# ----------------------------------------------------------------------------------------------- the sweep


def project_scenarios(
    kind: str = "anticipation", households: Sequence[str] = ()
) -> list[tuple[Household, Scenario]]:
    """(household, scenario) pairs of one kind, households in name order; ids must be unique."""
    if kind not in KINDS:
        raise ValueError(f"unknown scenario kind '{kind}'.{did_you_mean(kind, KINDS)}")
    out: list[tuple[Household, Scenario]] = []
    seen: dict[str, str] = {}
    for name in households or paths.household_names():
        household = load_household(name)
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
        raise ValueError(f"no {kind} scenarios in {', '.join(households or paths.household_names())}")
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
    import os

    from dataplan_agent.anticipation.base import API_KEY_ENV
    from dataplan_agent.anticipation.claude import ClaudeConfig

    if config.llm == "claude" and not os.environ.get(API_KEY_ENV):
        raise ValueError(f"bench h1 --llm claude needs {API_KEY_ENV}: export {API_KEY_ENV}=<your key>, or "
                         "score offline (--llm offline) or recorded answers (--llm replay)")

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
            prediction = Prediction.from_result(sid, repetition, result)
            predictions.append(prediction)
            trials.append(
                TrialRecord(
                    household=household.name,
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
            )
    reports = (
        score_top4(predictions, truth, k=config.k),
        score_per_respondent(predictions, truth, k=config.k),
    )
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
    bar.close()
    out = Path(out_dir)
    written = write_score_csvs(out, *reports)
    extra = (
        _write_rows(out / "trials.csv", TRIALS_HEADER, trials),
        _write_rows(
            out / "summary_by_household.csv", tuple(f.name for f in fields(HouseholdSummary)), by_household
        ),
    )
    return H1Run(config, reports, tuple(trials), tuple(by_household), (*written, *extra))


# ------------------------------------------------------------------------------------------ recorded responses


def _load_ground_truth(path: Path) -> dict[str, dict[str, list[str]]]:
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except json.JSONDecodeError as exc:
        raise ValueError(
            f"{path}: not valid JSON ({exc}); expected {{scenario: {{respondent: [tasks]}}}}"
        ) from exc
    except (UnicodeDecodeError, RecursionError) as exc:
        what = f"not UTF-8 text (byte {exc.start})" if isinstance(exc, UnicodeDecodeError) else "nested too deeply"
        raise ValueError(f"{path}: {what}; expected a JSON object {{scenario: {{respondent: [tasks]}}}}") from None
    if not isinstance(data, dict):
        raise ValueError(  # noqa: TRY004 - bad file content is bad input (exit code 2), not a type error
            f"{path}: expected a JSON object {{scenario: {{respondent: [task strings]}}}}"
        )
    for scenario, respondents in data.items():
        if not isinstance(respondents, dict) or not all(
            isinstance(v, list) and all(isinstance(t, str) for t in v) for v in respondents.values()
        ):
            raise ValueError(
                f"{path}: scenario '{scenario}' must map respondent names to lists of task strings"
            )
    return data


def _response_files(directory: Path) -> dict[str, list[tuple[int, Path]]]:
    if not directory.is_dir():
        raise FileNotFoundError(
            f"responses directory {directory} does not exist (expected DIR/<scenario>/<repetition>.txt)"
        )
    out: dict[str, list[tuple[int, Path]]] = {}
    for scenario_dir in sorted(p for p in directory.iterdir() if p.is_dir()):
        files = sorted(
            scenario_dir.glob("*.txt"),
            key=lambda p: (not p.stem.isdigit(), int(p.stem) if p.stem.isdigit() else 0, p.stem),
        )
        if files:
            out[scenario_dir.name] = [
                (int(p.stem) if p.stem.isdigit() else n, p) for n, p in enumerate(files)
            ]
    if not out:
        raise ValueError(f"no responses in {directory}: expected files DIR/<scenario>/<repetition>.txt")
    return out


def score_responses(
    responses_dir: str | Path,
    ground_truth_file: str | Path,
    out_dir: str | Path,
    *,
    household: str = "household-1",
    k: int = 4,
) -> ResponsesRun:
    """Score raw response texts against a respondents' ground truth; write the CSVs to ``out_dir``.

    A scenario key that is a project scenario id (``h1-evening``, ``h2-lunch``) resolves tasks in that
    scenario's household (its situation applied, as in its prompt); any other key in ``household``.
    Ground-truth strings that name no task of the household are dropped and listed in ``unresolved``.
    """
    check_k(k)
    files = _response_files(Path(responses_dir))
    truth_text = _load_ground_truth(Path(ground_truth_file))
    missing = sorted(set(files) - set(truth_text))
    if missing:
        raise ValueError(
            f"no ground truth for scenario(s) {', '.join(missing)} in {ground_truth_file}; "
            f"scenarios with ground truth: {', '.join(sorted(truth_text)) or 'none'}"
        )
    default = load_household(household)
    project: dict[str, Household] = {}
    for name in paths.household_names():
        h = load_household(name)
        project.update({s.id: h for s in h.scenarios})
    truth: dict[str, list[list[TaskRef]]] = {}
    unresolved: list[tuple[str, str, str]] = []
    predictions: list[Prediction] = []
    for scenario in sorted(set(files) | set(truth_text)):
        home = project.get(scenario, default)
        truth_resolve = resolver_for(home)
        answer_resolve = truth_resolve
        if scenario in project:
            answer_resolve = resolver_for(scenario_context(home, scenario).household)
        if scenario in truth_text:
            truth[scenario] = []
            for respondent, texts in truth_text[scenario].items():
                refs = []
                for text in texts:
                    ref = truth_resolve(text)
                    if ref is None:
                        unresolved.append((scenario, respondent, text))
                    else:
                        refs.append(ref)
                truth[scenario].append(refs)
        for repetition, path in files.get(scenario, ()):
            text = bounded_response(path.read_text(encoding="utf-8", errors="replace"))
            assessment = assess(text, answer_resolve, k)
            result = conclude(
                Prompt("", "", scenario),
                "responses",
                k,
                [assessment],
                error=None,
                timings=Timings(),
                attempts=1,
            )
            predictions.append(Prediction.from_result(scenario, repetition, result))
    reports = (score_top4(predictions, truth, k=k), score_per_respondent(predictions, truth, k=k))
    written = write_score_csvs(Path(out_dir), *reports)
    return ResponsesRun(reports, written, tuple(unresolved))


# ----------------------------------------------------------------------------------------------- printing

_COLUMNS = tuple(c for c in SUMMARY_HEADER if c not in ("mode", "k"))  # the figures, printed per mode


def _cells(s: OverlapSummary | HouseholdSummary) -> list[str]:
    return [
        f"{getattr(s, c):.3f}" if isinstance(getattr(s, c), float) else str(getattr(s, c)) for c in _COLUMNS
    ]


def format_summary(
    reports: Sequence[ScoreReport], by_household: Sequence[HouseholdSummary] = (), title: str = ""
) -> str:
    """The summary table (one line per mode, then the ``top4`` figures per household) as text."""
    width = max([len("per_respondent"), *(len(h.household) for h in by_household)]) + 2
    head = "mode".ljust(width) + "  ".join(c.rjust(len(c)) for c in _COLUMNS)
    lines = [title] if title else []
    lines.append(head)
    for report in reports:
        cells = _cells(report.summary)
        lines.append(
            report.summary.mode.value.ljust(width)
            + "  ".join(v.rjust(len(c)) for v, c in zip(cells, _COLUMNS))
        )
    if by_household:
        lines.append("top4 by household:")
        for h in by_household:
            cells = _cells(h)
            lines.append(
                h.household.ljust(width) + "  ".join(v.rjust(len(c)) for v, c in zip(cells, _COLUMNS))
            )
    return "\n".join(lines)
