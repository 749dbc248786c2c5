"""Scoring recorded raw responses (``DIR/<scenario>/<repetition>.txt``) against a JSON ground truth."""

from __future__ import annotations

import json
from collections.abc import Mapping, Sequence
from pathlib import Path

from dataplan_agent.anticipation.base import Prompt, Resolver, TaskRef, Timings, bounded_response, check_k
from dataplan_agent.anticipation.catalogue import resolver_for
from dataplan_agent.anticipation.normalize import assess, conclude
from dataplan_agent.anticipation.prompts import scenario_context
from dataplan_agent.anticipation.scoring import Prediction, score_per_respondent, score_top4, write_score_csvs
from dataplan_agent.bench.h1_records import ResponsesRun
from dataplan_env.household import Household

__all__ = ["score_responses"]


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
    household: Household,
    households: Sequence[Household],
    k: int = 4,
) -> ResponsesRun:
    """Score raw response texts against a respondents' ground truth; write the CSVs to ``out_dir``.

    A scenario key that is a scenario id of one of ``households`` (``h1-evening``, ``h2-lunch``) resolves
    tasks in that scenario's household (its situation applied, as in its prompt); any other key in
    ``household``.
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
    default = household
    project = {s.id: h for h in households for s in h.scenarios}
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
            truth[scenario] = _resolve_truth(scenario, truth_text[scenario], truth_resolve, unresolved)
        for repetition, path in files.get(scenario, ()):
            predictions.append(_predict(scenario, repetition, path, answer_resolve, k))
    reports = (score_top4(predictions, truth, k=k), score_per_respondent(predictions, truth, k=k))
    written = write_score_csvs(Path(out_dir), *reports)
    return ResponsesRun(reports, written, tuple(unresolved))


def _resolve_truth(
    scenario: str,
    respondents: Mapping[str, Sequence[str]],
    resolve: Resolver,
    unresolved: list[tuple[str, str, str]],
) -> list[list[TaskRef]]:
    """Each respondent's tasks; strings that name no task are appended to ``unresolved``."""
    out = []
    for respondent, texts in respondents.items():
        refs = []
        for text in texts:
            ref = resolve(text)
            if ref is None:
                unresolved.append((scenario, respondent, text))
            else:
                refs.append(ref)
        out.append(refs)
    return out


def _predict(scenario: str, repetition: int, path: Path, resolve: Resolver, k: int) -> Prediction:
    """One recorded response, parsed and resolved as an anticipator's answer would be."""
    text = bounded_response(path.read_text(encoding="utf-8", errors="replace"))
    assessment = assess(text, resolve, k)
    result = conclude(
        Prompt("", "", scenario),
        "responses",
        k,
        [assessment],
        error=None,
        timings=Timings(),
        attempts=1,
    )
    return Prediction.from_result(scenario, repetition, result)
