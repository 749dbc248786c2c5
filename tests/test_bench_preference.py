"""`dataplan bench preference` on one scenario: the command, its columns, the summary recomputed from the trials,
and resuming (the env, Fast Downward, the offline anticipator, the collaborative human)."""

from __future__ import annotations

import statistics
from pathlib import Path

import pytest
from test_bench_h2_h4 import check_files, close, resumes, run

from dataplan_agent.bench import preference


def test_bench_preference_one_scenario(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "pref"
    argv = ["bench", "preference", "--out", str(out), "--households", "household-1", "--limit", "1",
            "--executor", "serial", "--no-progress"]
    text = run(argv, capsys)
    assert "overlap_first" in text and "collaborative" in text
    fields = tuple(preference.PrefTrial.__dataclass_fields__)
    trials, summary = check_files(out, fields, preference.SUMMARY_HEADER)
    (trial,) = trials
    assert trial["household"] == "household-1" and trial["human"] == "collaborative"
    assert trial["utterance"] and trial["reanticipated_first"] and int(trial["reanticipations"]) >= 1
    k = len(trial["expected"].split(";")) if ";" in trial["expected"] else None
    for column in ("overlap_first", "overlap_last"):
        value = float(trial[column])
        assert 0.0 <= value <= 1.0
        if k:  # a share of the k expected tasks
            assert value * k == pytest.approx(round(value * k), abs=1e-3)
    if trial["revised_goal_reached"] == "True":
        assert float(trial["makespan_s"]) == float(trial["end_s"]) <= 3600.0
    else:
        assert trial["makespan_s"] == "" and float(trial["end_s"]) == 3600.0
    (row,) = summary
    close(row["overlap_first"], statistics.fmean([float(trial["overlap_first"])]))
    close(row["revised_goal_reached"], float(trial["revised_goal_reached"] == "True"))
    resumes(argv, out, capsys)


def test_bench_preference_refuses_a_bad_limit(tmp_path: Path) -> None:
    from dataplan_agent.cli import main

    assert main(["bench", "preference", "--out", str(tmp_path), "--limit", "0"]) != 0


def test_preference_summary_and_differences_from_rows() -> None:
    trial = {"household": "household-1", "llm": "offline", "human": "collaborative"}
    rows = [{**trial, "overlap_first": "1.0", "overlap_last": "0.5", "revised_goal_reached": "True"},
            {**trial, "overlap_first": "0.5", "overlap_last": "0.0", "revised_goal_reached": "False"}]
    (summary,) = preference.summarise_preference(rows)
    assert (summary.n, summary.overlap_first, summary.overlap_first_std) == (2, 0.75, 0.25)
    assert (summary.overlap_last, summary.revised_goal_reached) == (0.25, 0.5)
    cells = {k: "" if v is None else str(v) for k, v in vars(summary).items()}
    (line,) = preference.differences([cells])
    assert "first re-anticipation overlap 0.75 against the paper's 0.98" in line and "50%" in line
    title, header, table_rows = preference.section([cells])
    assert "first after the utterance" in title
    assert header[4:6] == ["overlap first", "overlap last"] and table_rows[0][4] == "0.750 ± 0.250"
