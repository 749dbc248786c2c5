"""The H1 anticipation scores of the DaTAPlan paper, plus a per-respondent variant.

Paper (Sec. "Experimental Setup"): for scenario *i*, the ground truth g_i is the four tasks most frequent
across all human respondents' answers, l_i is the set of tasks the LLM predicted, and over the n = scenarios
× repetitions response pairs

* Mean Overlap = Σ |g_i ∩ l_i| / n, reported as a fraction of the 4 tasks (the paper's table shows 0.86),
  so here ``mean_overlap`` = Σ |g_i ∩ l_i| / (4 n) ∈ [0, 1];
* ≥50% / ≥75% Overlap = the share of responses with |g_i ∩ l_i| ≥ 2 / ≥ 3.

Definitions made precise here:

* **Frequency**: each respondent counts each distinct task (family + params) once. Ties for the top 4 are
  broken by higher count, then earliest first appearance (respondents in file order, then position within
  the answer), then (family, params) in lexicographic order.
* **Matching**: a predicted and a true task match when the families are equal and, where both give
  params, the params are equal: ("serve a drink", ("coke",)) matches ("serve a drink", ()) but not
  ("serve a drink", ("juice",)). |g ∩ l| is a maximum bipartite matching, so one predicted task never
  matches two truths (nor one truth two predictions).
* **Failures count**: a response with status ``parse_failure`` or ``error`` has no tasks and overlap 0; it
  stays in n and is also counted in ``parse_failures`` / ``errors``.
* **Per respondent** (``mode="per_respondent"``): each response against each respondent's own first 4
  distinct tasks, n = responses × respondents, same formulas.

``k`` (4 in the paper) is a parameter; the thresholds are ceil(k/2) and ceil(3k/4). All functions are
pure except :func:`write_score_csvs`.
"""

from __future__ import annotations

import csv
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from enum import Enum
from pathlib import Path
from typing import TypeVar

from .base import AnticipationResult, AnticipationStatus, TaskRef

__all__ = [
    "RESPONSES_HEADER",
    "SUMMARY_HEADER",
    "GroundTruth",
    "OverlapRow",
    "OverlapSummary",
    "Prediction",
    "ScoreMode",
    "ScoreReport",
    "overlap",
    "score_per_respondent",
    "score_top4",
    "tasks_match",
    "top_k_tasks",
    "write_score_csvs",
]

_T = TypeVar("_T")

GroundTruth = Mapping[str, Sequence[Sequence[TaskRef]]]
"""Scenario id → the respondents' answers in file order, each a sequence of tasks."""


class ScoreMode(str, Enum):
    """Which ground truth a response is compared with."""

    TOP4 = "top4"
    PER_RESPONDENT = "per_respondent"


@dataclass(frozen=True)
class Prediction:
    """One anticipation response to score (one scenario, one repetition)."""

    scenario: str
    repetition: int
    tasks: tuple[TaskRef, ...]
    hallucinations: tuple[str, ...] = ()
    status: AnticipationStatus = AnticipationStatus.OK

    @classmethod
    def from_result(cls, scenario: str, repetition: int, result: AnticipationResult) -> Prediction:
        """The prediction carried by an anticipator's result."""
        return cls(scenario, repetition, result.tasks, result.hallucinations, result.status)


@dataclass(frozen=True)
class OverlapRow:
    """One response compared with one ground truth (``respondent`` is None in ``top4`` mode)."""

    mode: ScoreMode
    scenario: str
    repetition: int
    respondent: int | None
    predicted: tuple[TaskRef, ...]
    ground_truth: tuple[TaskRef, ...]
    overlap: int
    hallucinations: tuple[str, ...]
    status: AnticipationStatus


@dataclass(frozen=True)
class OverlapSummary:
    """The H1 figures over all rows of one mode.

    Attributes:
        mode: ``top4`` or ``per_respondent``.
        n: number of (response, ground truth) pairs.
        mean_overlap: Σ overlap / (k n), in [0, 1].
        overlap_ge_50: share of pairs with overlap ≥ ceil(k/2) (2 of 4).
        overlap_ge_75: share of pairs with overlap ≥ ceil(3k/4) (3 of 4).
        parse_failures: responses (not pairs) with status ``parse_failure``.
        hallucinations: hallucinated strings summed over responses (not pairs).
        errors: responses with status ``error``.
        k: tasks per answer.
    """

    mode: ScoreMode
    n: int
    mean_overlap: float
    overlap_ge_50: float
    overlap_ge_75: float
    parse_failures: int
    hallucinations: int
    errors: int = 0
    k: int = 4


@dataclass(frozen=True)
class ScoreReport:
    """Rows and their summary for one mode."""

    rows: tuple[OverlapRow, ...]
    summary: OverlapSummary


# ----------------------------------------------------------------------------------------------- matching


def tasks_match(predicted: TaskRef, truth: TaskRef) -> bool:
    """Same family, and the same value for every parameter both sides state.

    Parameters are compared position by position; an empty string (or a missing trailing position)
    means "not stated", so "prepare food (breakfast)" matches "prepare food (breakfast, toast)" but
    not "prepare food (dinner)".
    """
    if predicted.family != truth.family:
        return False
    return all(not a or not b or a == b for a, b in zip(predicted.params, truth.params))


def overlap(predicted: Sequence[TaskRef], truth: Sequence[TaskRef]) -> int:
    """|g ∩ l| as the size of a maximum matching under :func:`tasks_match` (Kuhn's augmenting paths)."""
    edges = [[j for j, t in enumerate(truth) if tasks_match(p, t)] for p in predicted]
    owner: list[int | None] = [None] * len(truth)

    def augment(i: int, visited: set[int]) -> bool:
        for j in edges[i]:
            if j in visited:
                continue
            visited.add(j)
            current = owner[j]
            if current is None or augment(current, visited):
                owner[j] = i
                return True
        return False

    return sum(augment(i, set()) for i in range(len(predicted)))


def _key(task: TaskRef) -> tuple[str, tuple[str, ...]]:
    return task.family, task.params


def _distinct(tasks: Sequence[TaskRef]) -> list[TaskRef]:
    seen: set[tuple[str, tuple[str, ...]]] = set()
    out = []
    for task in tasks:
        if _key(task) not in seen:
            seen.add(_key(task))
            out.append(task)
    return out


def top_k_tasks(respondents: Sequence[Sequence[TaskRef]], k: int = 4) -> tuple[TaskRef, ...]:
    """The ``k`` tasks most frequent across respondents (tie-break: see the module docstring)."""
    count: dict[tuple[str, tuple[str, ...]], int] = {}
    first: dict[tuple[str, tuple[str, ...]], tuple[int, TaskRef]] = {}
    order = 0
    for answer in respondents:
        for task in _distinct(answer):
            key = _key(task)
            count[key] = count.get(key, 0) + 1
            if key not in first:
                first[key] = (order, task)
            order += 1
    ranked = sorted(count, key=lambda key: (-count[key], first[key][0], key))
    return tuple(first[key][1] for key in ranked[:k])


# ----------------------------------------------------------------------------------------------- scoring


def score_top4(predictions: Sequence[Prediction], ground_truth: GroundTruth, *, k: int = 4) -> ScoreReport:
    """Score each response against its scenario's top-k tasks (the paper's H1 measure)."""
    truths = {scenario: top_k_tasks(answers, k) for scenario, answers in ground_truth.items()}
    rows = []
    for p in predictions:
        truth = _lookup(truths, p.scenario)
        rows.append(_row(ScoreMode.TOP4, p, None, truth))
    return ScoreReport(tuple(rows), _summarize(ScoreMode.TOP4, rows, predictions, k))


def score_per_respondent(
    predictions: Sequence[Prediction], ground_truth: GroundTruth, *, k: int = 4
) -> ScoreReport:
    """Score each response against every respondent's own first ``k`` distinct tasks."""
    rows = []
    for p in predictions:
        answers = _lookup(ground_truth, p.scenario)
        for index, answer in enumerate(answers):
            rows.append(_row(ScoreMode.PER_RESPONDENT, p, index, tuple(_distinct(answer)[:k])))
    return ScoreReport(tuple(rows), _summarize(ScoreMode.PER_RESPONDENT, rows, predictions, k))


def _lookup(table: Mapping[str, _T], scenario: str) -> _T:
    if scenario not in table:
        raise ValueError(
            f"no ground truth for scenario {scenario!r}; scenarios with ground truth: {sorted(table)}"
        )
    return table[scenario]


def _row(mode: ScoreMode, p: Prediction, respondent: int | None, truth: tuple[TaskRef, ...]) -> OverlapRow:
    return OverlapRow(
        mode=mode,
        scenario=p.scenario,
        repetition=p.repetition,
        respondent=respondent,
        predicted=p.tasks,
        ground_truth=truth,
        overlap=overlap(p.tasks, truth),
        hallucinations=p.hallucinations,
        status=p.status,
    )


def _summarize(
    mode: ScoreMode, rows: Sequence[OverlapRow], predictions: Sequence[Prediction], k: int
) -> OverlapSummary:
    if k < 1:
        raise ValueError(f"k (tasks per answer) must be >= 1, got {k}")
    if not rows:
        raise ValueError("nothing to score: no predictions (or no respondents) were given")
    n = len(rows)
    half, three_quarters = math.ceil(k / 2), math.ceil(3 * k / 4)
    return OverlapSummary(
        mode=mode,
        n=n,
        mean_overlap=sum(r.overlap for r in rows) / (k * n),
        overlap_ge_50=sum(r.overlap >= half for r in rows) / n,
        overlap_ge_75=sum(r.overlap >= three_quarters for r in rows) / n,
        parse_failures=sum(p.status == AnticipationStatus.PARSE_FAILURE for p in predictions),
        hallucinations=sum(len(p.hallucinations) for p in predictions),
        errors=sum(p.status == AnticipationStatus.ERROR for p in predictions),
        k=k,
    )


# ----------------------------------------------------------------------------------------------- CSV

RESPONSES_HEADER = (
    "scenario",
    "repetition",
    "predicted",
    "ground_truth",
    "overlap",
    "hallucinations",
    "mode",
    "respondent",
    "status",
)
SUMMARY_HEADER = (
    "mode",
    "n",
    "mean_overlap",
    "overlap_ge_50",
    "overlap_ge_75",
    "parse_failures",
    "hallucinations",
    "errors",
    "k",
)
_SEP = "; "


def write_score_csvs(directory: str | Path, *reports: ScoreReport) -> tuple[Path, Path]:
    """Write ``responses.csv`` (every row of every report) and ``summary.csv`` (one line per report).

    Task lists are instance names joined by ``"; "``; ``respondent`` is empty in ``top4`` rows.
    Returns the two paths.
    """
    out = Path(directory)
    out.mkdir(parents=True, exist_ok=True)
    responses, summary = out / "responses.csv", out / "summary.csv"
    with responses.open("w", newline="", encoding="utf-8") as handle:
        writer = csv.writer(handle)
        writer.writerow(RESPONSES_HEADER)
        for report in reports:
            for r in report.rows:
                writer.writerow(
                    [
                        r.scenario,
                        r.repetition,
                        _SEP.join(t.instance for t in r.predicted),
                        _SEP.join(t.instance for t in r.ground_truth),
                        r.overlap,
                        _SEP.join(r.hallucinations),
                        r.mode.value,
                        "" if r.respondent is None else r.respondent,
                        r.status.value,
                    ]
                )
    with summary.open("w", newline="", encoding="utf-8") as handle:
        writer = csv.writer(handle)
        writer.writerow(SUMMARY_HEADER)
        for report in reports:
            s = report.summary
            writer.writerow(
                [
                    s.mode.value,
                    s.n,
                    f"{s.mean_overlap:.6g}",
                    f"{s.overlap_ge_50:.6g}",
                    f"{s.overlap_ge_75:.6g}",
                    s.parse_failures,
                    s.hallucinations,
                    s.errors,
                    s.k,
                ]
            )
    return responses, summary
