"""Tests of dataplan_agent.anticipation.scoring against hand-computed figures."""

from __future__ import annotations

import csv
from pathlib import Path

import pytest

from dataplan_agent.anticipation import scoring
from dataplan_agent.anticipation.base import AnticipationResult, AnticipationStatus, Prompt, TaskRef
from dataplan_agent.anticipation.scoring import (
    Prediction,
    ScoreMode,
    overlap,
    score_per_respondent,
    score_top4,
    tasks_match,
    top_k_tasks,
    write_score_csvs,
)


def t(family: str, *params: str) -> TaskRef:
    return TaskRef(family, tuple(params), f"{family}({','.join(params)})" if params else family)


A, B, C, D, E, F = (t(x) for x in ("a", "b", "c", "d", "e", "f"))
COKE, JUICE, DRINK = t("serve a drink", "coke"), t("serve a drink", "juice"), t("serve a drink")


def test_tasks_match_on_family_and_params_where_both_give_them() -> None:
    assert tasks_match(COKE, DRINK) and tasks_match(DRINK, COKE)
    assert tasks_match(COKE, t("serve a drink", "coke"))
    assert not tasks_match(COKE, JUICE)
    assert not tasks_match(A, B)


def test_overlap_is_a_maximum_matching() -> None:
    assert overlap([DRINK], [COKE, JUICE]) == 1  # one prediction never matches two truths
    assert overlap([COKE, JUICE], [DRINK]) == 1  # nor one truth two predictions
    assert overlap([DRINK, COKE], [COKE, JUICE]) == 2  # greedy (DRINK→COKE) would find only 1
    assert overlap([A, B, C, D], [D, C, B, A]) == 4
    assert overlap([], [A]) == 0


def test_top_k_counts_each_respondent_once_and_breaks_ties_by_first_appearance() -> None:
    respondents = [
        [A, B, C, D],
        [A, E, F, B],
        [A, F, C, E, E],  # the repeated E counts once for this respondent
    ]
    # counts: A 3; B, C, E, F 2; D 1. Four-way tie at 2 for three places: first appearances are
    # B (respondent 0, position 1), C (0, 2), E (1, 1), F (1, 2) -> F is out.
    assert top_k_tasks(respondents) == (A, B, C, E)
    assert top_k_tasks([[F, E], [E, F]]) == (F, E)  # equal counts: F appeared first
    assert top_k_tasks([[A]], k=4) == (A,)


GROUND_TRUTH = {
    "s1": [[A, B, C, D], [A, B, C, D], [A, B, E, F]],  # top4: A, B, C, D
    "s2": [[COKE, A], [COKE, B], [JUICE, A]],  # top4: COKE, A, B, JUICE
}


def predictions() -> list[Prediction]:
    return [
        Prediction("s1", 0, (A, B, C, D)),  # top4 overlap 4; respondents 4, 4, 2
        Prediction("s1", 1, (A, B, E), ("fly a kite",), AnticipationStatus.PARTIAL),  # 2; 2, 2, 3
        Prediction("s2", 0, (DRINK, A, C)),  # DRINK matches COKE or JUICE once -> 2; 2, 1, 2
        Prediction("s2", 1, (), ("x", "y"), AnticipationStatus.PARSE_FAILURE),  # 0; 0, 0, 0
    ]


def test_top4_figures() -> None:
    report = score_top4(predictions(), GROUND_TRUTH)
    assert [r.overlap for r in report.rows] == [4, 2, 2, 0]
    assert report.rows[2].ground_truth == (COKE, A, B, JUICE)
    s = report.summary
    assert s.mode is ScoreMode.TOP4 and s.n == 4
    assert s.mean_overlap == pytest.approx(8 / 16)
    assert s.overlap_ge_50 == pytest.approx(3 / 4)
    assert s.overlap_ge_75 == pytest.approx(1 / 4)
    assert s.parse_failures == 1 and s.errors == 0
    assert s.hallucinations == 3


def test_per_respondent_figures() -> None:
    report = score_per_respondent(predictions(), GROUND_TRUTH)
    assert [r.overlap for r in report.rows] == [4, 4, 2, 2, 2, 3, 2, 1, 2, 0, 0, 0]
    assert [r.respondent for r in report.rows[:3]] == [0, 1, 2]
    s = report.summary
    assert s.mode is ScoreMode.PER_RESPONDENT and s.n == 12
    assert s.mean_overlap == pytest.approx(22 / 48)
    assert s.overlap_ge_50 == pytest.approx(8 / 12)
    assert s.overlap_ge_75 == pytest.approx(3 / 12)
    assert s.parse_failures == 1 and s.hallucinations == 3  # per response, not per pair


def test_paper_sized_perfect_run() -> None:
    truth = {f"s{i}": [[A, B, C, D]] * 11 for i in range(5)}
    preds = [Prediction(f"s{i}", r, (D, C, B, A)) for i in range(5) for r in range(25)]
    s = score_top4(preds, truth).summary
    assert (s.n, s.mean_overlap, s.overlap_ge_50, s.overlap_ge_75) == (125, 1.0, 1.0, 1.0)


def test_prediction_from_result() -> None:
    result = AnticipationResult((A,), ("kite",), "raw", Prompt("s", "u"), "m", AnticipationStatus.PARTIAL)
    assert Prediction.from_result("s1", 3, result) == Prediction(
        "s1", 3, (A,), ("kite",), AnticipationStatus.PARTIAL
    )


def test_unknown_scenario_names_the_valid_ones() -> None:
    with pytest.raises(ValueError, match=r"no ground truth for scenario 's9'.*\['s1', 's2'\]"):
        score_top4([Prediction("s9", 0, (A,))], GROUND_TRUTH)


def test_nothing_to_score_raises() -> None:
    with pytest.raises(ValueError, match="nothing to score"):
        score_top4([], GROUND_TRUTH)


def test_write_score_csvs(tmp_path: Path) -> None:
    top = score_top4(predictions(), GROUND_TRUTH)
    per = score_per_respondent(predictions(), GROUND_TRUTH)
    responses, summary = write_score_csvs(tmp_path / "out", top, per)
    with responses.open(newline="", encoding="utf-8") as handle:
        rows = list(csv.DictReader(handle))
    assert tuple(rows[0]) == scoring.RESPONSES_HEADER
    assert len(rows) == 4 + 12
    assert rows[1] == {
        "scenario": "s1",
        "repetition": "1",
        "predicted": "a; b; e",
        "ground_truth": "a; b; c; d",
        "overlap": "2",
        "hallucinations": "fly a kite",
        "mode": "top4",
        "respondent": "",
        "status": "partial",
    }
    assert rows[4]["respondent"] == "0" and rows[4]["mode"] == "per_respondent"
    with summary.open(newline="", encoding="utf-8") as handle:
        lines = list(csv.DictReader(handle))
    assert [line["mode"] for line in lines] == ["top4", "per_respondent"]
    assert lines[0]["mean_overlap"] == "0.5" and lines[0]["n"] == "4" and lines[0]["parse_failures"] == "1"
    assert tuple(lines[0]) == scoring.SUMMARY_HEADER


def test_public_names_resolve() -> None:
    for name in scoring.__all__:
        assert hasattr(scoring, name), name
