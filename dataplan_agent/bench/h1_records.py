"""H1's records and its printed summary: the sweep's configuration, trial rows and per-household figures."""

from __future__ import annotations

import csv
from collections.abc import Sequence
from dataclasses import asdict, dataclass, field, fields
from pathlib import Path
from typing import Any

from dataplan_agent.anticipation.base import DEFAULT_MODEL, check_k
from dataplan_agent.anticipation.factory import LLM_CHOICES
from dataplan_agent.anticipation.prompts import PROMPTING_MODES
from dataplan_agent.anticipation.scoring import SUMMARY_HEADER, OverlapSummary, ScoreReport
from dataplan_env.household import Household
from dataplan_env.names import did_you_mean

__all__ = [
    "GROUND_TRUTH_SOURCE",
    "KINDS",
    "TRIALS_HEADER",
    "H1Config",
    "H1Run",
    "HouseholdSummary",
    "ResponsesRun",
    "TrialRecord",
    "format_summary",
    "write_rows",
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
        households: the households whose scenarios to use (resolved at the CLI entry).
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
    households: tuple[Household, ...] = ()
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
    """What :func:`~dataplan_agent.bench.h1.run_h1` produced."""

    config: H1Config
    reports: tuple[ScoreReport, ...]
    trials: tuple[TrialRecord, ...]
    by_household: tuple[HouseholdSummary, ...]
    paths: tuple[Path, ...]


@dataclass(frozen=True)
class ResponsesRun:
    """What :func:`~dataplan_agent.bench.h1.score_responses` produced; ``unresolved`` lists ground-truth strings that were dropped."""

    reports: tuple[ScoreReport, ...]
    paths: tuple[Path, ...]
    unresolved: tuple[tuple[str, str, str], ...] = field(default=())  # (scenario, respondent, text)


def write_rows(path: Path, header: Sequence[str], rows: Sequence[Any]) -> Path:
    """Write ``rows`` (dataclasses) as CSV with ``header`` (their field names); floats to 6 digits."""
    with path.open("w", newline="", encoding="utf-8") as handle:
        writer = csv.writer(handle)
        writer.writerow(header)
        for row in rows:
            values = asdict(row)
            writer.writerow(
                [f"{values[h]:.6g}" if isinstance(values[h], float) else values[h] for h in header]
            )
    return path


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
