"""`dataplan bench h2|h3|h4` on tiny configurations: headers, rows, summaries recomputed from trials.csv,
resuming, and a hand-checked H4 case (Fast Downward, the env, the offline anticipator)."""

from __future__ import annotations

import csv
import statistics
from pathlib import Path

import pytest

from dataplan_agent.bench import h2, h3, h4
from dataplan_agent.bench.records import PROVENANCE
from dataplan_agent.cli import main
from dataplan_env.household import load_household

HOUSEHOLD_1 = (load_household("household-1"),)


def rows(path: Path) -> tuple[list[str], list[dict[str, str]]]:
    with path.open(newline="") as f:
        reader = csv.DictReader(f)
        return list(reader.fieldnames or []), list(reader)


def run(argv: list[str], capsys: pytest.CaptureFixture[str]) -> str:
    assert main(argv) == 0
    return capsys.readouterr().out


def check_files(out: Path, trials_header: tuple[str, ...], summary_header: tuple[str, ...]
                ) -> tuple[list[dict[str, str]], list[dict[str, str]]]:
    head, trials = rows(out / "trials.csv")
    assert tuple(head) == trials_header and set(PROVENANCE) <= set(head)
    assert trials and all(r["git_revision"] and r["env_version"] for r in trials)
    shead, summary = rows(out / "summary.csv")
    assert tuple(shead) == summary_header and summary
    return trials, summary


def close(cell: str, value: float | None, abs_tol: float = 1e-6) -> None:
    """A CSV cell equals a recomputed value (cells hold 6 significant digits; ratios are rounded to 4)."""
    assert (cell == "") if value is None else float(cell) == pytest.approx(value, rel=1e-5, abs=abs_tol)


def resumes(argv: list[str], out: Path, capsys: pytest.CaptureFixture[str]) -> None:
    before = (out / "trials.csv").read_text()
    run(argv, capsys)
    assert (out / "trials.csv").read_text() == before  # nothing re-run, nothing added


def test_h2(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "h2"
    argv = ["bench", "h2", "--out", str(out), "--household", "household-1", "--scenario", "h1-morning-office",
            "--levels", "0", "1", "4", "--no-progress"]
    text = run(argv, capsys)
    assert "cost_ratio" in text and "household-1" in text
    trials, summary = check_files(out, h2.TRIALS_HEADER, h2.SUMMARY_HEADER)
    assert [int(r["level"]) for r in trials] == [0, 1, 4]
    level = {int(r["level"]): r for r in trials}
    assert level[0]["chunks"] == "1+1+1+1" and level[4]["chunks"] == "4"
    assert len(level[4]["tasks"].split("; ")) == 4 and level[0]["status"] == "solved"
    assert level[0]["cost_ratio"] == "1" and level[1]["cost_s"] == level[0]["cost_s"]  # 1 at a time, both
    for r in trials:
        close(r["cost_ratio"], float(r["cost_s"]) / float(r["baseline_cost_s"]), 1e-4)
        close(r["makespan_ratio"], float(r["makespan_s"]) / float(r["baseline_makespan_s"]), 1e-4)
        assert r["cost_le_baseline"] == str(float(r["cost_s"]) <= float(r["baseline_cost_s"]))
        assert float(r["budget_s"]) == 20 and float(r["planning_s"]) < 20 + 5  # within the level's budget
    for s in summary:
        mine = [r for r in trials if r["household"] == s["household"] and r["level"] == s["level"]]
        close(s["cost_ratio"], statistics.fmean(float(r["cost_ratio"]) for r in mine))
        close(s["length_ratio"], statistics.fmean(float(r["length_ratio"]) for r in mine))
        assert int(s["n"]) == len(mine)
    resumes(argv, out, capsys)


def test_h3(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "h3"
    argv = ["bench", "h3", "--out", str(out), "--trials", "2", "--robot-rooms", "kitchen",
            "--human-rooms", "storeroom", "--objectives", "cost", "makespan", "--no-progress"]
    text = run(argv, capsys)
    assert "mean zeta_best (paper's baseline, best assignment), joint objective cost" in text
    trials, summary = check_files(out, tuple(h3.H3Trial.__dataclass_fields__), h3.SUMMARY_HEADER)
    assert len(trials) == 2 * 2 * 2  # trials x settings x objectives
    assert {(r["robot_start"], r["human_start"]) for r in trials} == {("fridge", "storage_shelf")}
    for r in trials:
        assert r["fixed_assignment"].startswith("robot: " + r["tasks"].split("; ")[1])  # human: the first task
        if r["zeta_best"]:
            close(r["zeta_best"], float(r["joint_makespan_s"]) / float(r["best_makespan_s"]), 1e-4)
            if r["objective"] == "makespan":  # every assignment is one of its candidates
                assert float(r["joint_makespan_s"]) <= float(r["best_makespan_s"]) + 1e-9
            # the best assignment is at least as fast as the fixed one and as one actor doing everything
            assert float(r["best_makespan_s"]) <= float(r["single_makespan_s"]) + 1e-6
            if r["fixed_makespan_s"]:
                assert float(r["best_makespan_s"]) <= float(r["fixed_makespan_s"]) + 1e-6
    assert len(summary) == 4  # objectives x settings x 1 x 1
    for s in summary:
        z = [float(r["zeta_best"]) for r in trials if r["zeta_best"] and (r["objective"], r["setting"]) ==
             (s["objective"], s["setting"])]
        assert int(s["n"]) == len(z)
        close(s["zeta_best"], statistics.fmean(z))
        close(s["zeta_best_below_1"], sum(v < 1 for v in z) / len(z), 5e-4)
        close(s["zeta_best_max"], max(z))
    assert len({r["tasks"] for r in trials if r["trial"] == "0"}) == 1  # paired: same goal in every cell
    resumes(argv, out, capsys)


GOALS = ["do_laundry", "serve_drink/juice,prepare_food/breakfast/toast,do_laundry"]


def test_h4_hand_checked(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "h4"
    argv = ["bench", "h4", "--out", str(out), "--errors", "1", *(a for g in GOALS for a in ("--goal", g))]
    text = run(argv, capsys)
    assert "fraction" in text
    trials, summary = check_files(out, tuple(h4.H4Trial.__dataclass_fields__), h4.SUMMARY_HEADER)
    by_n = {int(r["n_tasks"]): r for r in trials}
    # hand-checked: the laundry's plan has 2 human pick-ups and the drawn one (the 2nd) fails; the human
    # does not retry. The adaptive robot replans at once and reaches the goal. The paper's non-adaptive
    # robot keeps following the same plan until it is stuck, then replans once: the same remaining work,
    # started later, cannot end by the adaptive run's makespan, so the laundry is not done (fraction 0).
    laundry = by_n[1]
    assert laundry["failure_attempts"] == "2" and laundry["adaptive_failures"] == "1"
    assert laundry["adaptive_success"] == "True" and laundry["adaptive_replans"] == "1"
    assert laundry["baseline_replans"] == "1" and laundry["baseline_failures"] == "1"
    assert laundry["baseline_time_s"] == laundry["adaptive_makespan_s"] and laundry["fraction"] == "0"
    three = by_n[3]
    assert three["adaptive_success"] == "True" and int(three["baseline_replans"]) >= 1
    assert float(three["fraction"]) == pytest.approx(int(three["baseline_completed"]) / 3, abs=1e-4)
    for s in summary:
        every = [r for r in trials if r["n_tasks"] == s["n_tasks"] and s["errors"] in ("all", r["errors"])]
        mine = [r for r in every if r["adaptive_success"] == "True"]
        assert int(s["n"]) == len(mine) and int(s["adaptive_failed"]) == len(every) - len(mine)
        close(s["fraction"], statistics.fmean(float(r["fraction"]) for r in mine))
        close(s["fraction_std"], statistics.pstdev(float(r["fraction"]) for r in mine))
        close(s["adaptive_success"], statistics.fmean(r["adaptive_success"] == "True" for r in every))
    resumes(argv, out, capsys)


def test_h4_seeded_goals_are_eligible_and_reproducible() -> None:
    config = h4.H4Config(HOUSEHOLD_1, task_counts=(2,), goals_per_count=2)
    goals = h4.goals_h4(config)
    assert goals == h4.goals_h4(config) and [(n, j) for n, j, _, _ in goals] == [(2, 0), (2, 1)]
    assert all(len(set(t)) == 2 and pickups >= 1 for _, _, t, pickups in goals)


def test_failing_attempts_are_random_seeded_and_distinct() -> None:
    draws = {h4.failure_attempts(seed, 3, 0, 3, pickups=6) for seed in range(20)}
    assert len(draws) > 5  # random, not always the first K
    for attempts in draws:
        assert len(set(attempts)) == 3 and all(1 <= a <= 6 + 3 - 1 for a in attempts)
    assert h4.failure_attempts(4, 3, 0, 3, 6) == h4.failure_attempts(4, 3, 0, 3, 6)
    assert h4.failure_attempts(0, 1, 0, 0, 5) == ()


def test_the_non_adaptive_robot_never_replans_without_errors(tmp_path: Path) -> None:
    h4.run_h4(h4.H4Config(HOUSEHOLD_1, goals=(("serve_drink/juice", "do_laundry"),), errors=(0,)), tmp_path)
    (row,) = rows(tmp_path / "trials.csv")[1]
    assert row["adaptive_success"] == "True" and row["baseline_success"] == "True"
    assert row["baseline_replans"] == "0" and row["adaptive_replans"] == "0" and row["fraction"] == "1"


def test_a_trials_file_of_another_benchmark_is_refused(tmp_path: Path) -> None:
    (tmp_path / "trials.csv").write_text("a,b\n1,2\n")
    with pytest.raises(ValueError, match="another header"):
        h4.run_h4(h4.H4Config(HOUSEHOLD_1, goals=(("do_laundry",),), errors=(1,)), tmp_path)


def test_h4_resume_keys_on_the_goal_tasks(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """Two different explicit goals into one directory are two trials, not one skipped as done."""
    out = tmp_path / "h4"
    for goal in ("do_laundry", "throw_leftovers"):
        run(["bench", "h4", "--out", str(out), "--errors", "1", "--goal", goal], capsys)
    _, trials = rows(out / "trials.csv")
    assert sorted(r["tasks"] for r in trials) == ["do_laundry", "throw_leftovers"]


def test_a_torn_last_row_is_rerun_by_the_benchmark(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """A crash mid-row: the next run warns once, drops the torn row and runs that trial again."""
    argv = ["bench", "h4", "--out", str(tmp_path), "--errors", "1", "--goal", "do_laundry", "--goal",
            "throw_leftovers", "--no-progress"]
    run(argv, capsys)
    whole = (tmp_path / "trials.csv").read_bytes()
    (tmp_path / "trials.csv").write_bytes(whole[:-25])
    assert main(argv) == 0
    err = capsys.readouterr().err  # the CLI prints warnings as one `dataplan: warning:` line
    assert err.count("dataplan: warning:") == 1 and "dropped an unterminated last line" in err
    _, trials = rows(tmp_path / "trials.csv")
    assert [r["tasks"] for r in trials] == ["do_laundry", "throw_leftovers"]  # none lost, none twice
    before = list(csv.DictReader(whole.decode().splitlines()))  # the file as it was before the crash

    def strip(rs: list[dict[str, str]]) -> list[dict[str, str]]:
        return [{k: v for k, v in r.items() if k not in h4.TIMING_COLUMNS} for r in rs]

    assert strip(trials) == strip(before)  # the re-run trial has the same outcome
