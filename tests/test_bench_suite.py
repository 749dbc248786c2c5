"""`dataplan bench all --quick` end to end: CSVs, report.md whose tables match the summaries (recomputed here
from trials.csv), PNG figures with real content, and `bench report` re-drawing the same report from the CSVs."""

from __future__ import annotations

import csv
import json
import statistics
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from dataplan_agent.bench import paper
from dataplan_agent.bench.report import parse_markdown_tables
from dataplan_agent.cli import main


def read(path: Path) -> list[dict[str, str]]:
    with path.open(newline="") as handle:
        return list(csv.DictReader(handle))


def mean_pm(values: list[float]) -> str:
    return f"{statistics.fmean(values):.3f} ± {statistics.pstdev(values):.3f}"


@pytest.fixture(scope="module")
def suite(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("all")
    assert main(["bench", "all", "--out", str(out), "--quick", "--households", "household-1", "--jobs", "2",
                 "--no-progress"]) == 0
    return out


def table(report: Path, prefix: str) -> list[dict[str, str]]:
    tables = parse_markdown_tables(report.read_text())
    title = next(t for t in tables if t.startswith(prefix))
    header, *rows = tables[title]  # (the |---| rule is not a row)
    return [dict(zip(header, r, strict=True)) for r in rows]


def test_every_part_wrote_trials_and_summary(suite: Path) -> None:
    for part in ("h2", "h3", "h4", "preference", "collision"):
        assert read(suite / part / "trials.csv") and read(suite / part / "summary.csv"), part
    assert read(suite / "h1" / "cot" / "summary_by_household.csv")
    run = json.loads((suite / "run.json").read_text())
    assert run["machine"]["cores"] and len(run["git_revision"]) >= 7 and "numpy" in run["versions"]
    text = (suite / "report.md").read_text()
    assert run["git_revision"] in text and "cores" in text and "## Where we differ from the paper" in text


def test_h3_table_matches_the_trials(suite: Path) -> None:
    trials = read(suite / "h3" / "trials.csv")
    rows = table(suite / "report.md", "H3")
    assert len(rows) == 2 * 2 * 2 * 2  # objectives x settings x robot rooms x human rooms (quick)
    assert {r["objective"] for r in rows} == {"cost", "makespan"}
    for r in rows:
        mine = [t for t in trials if (t["objective"], t["setting"], t["robot_room"], t["human_room"]) ==
                (r["objective"], r["setting"], r["robot room"], r["human room"])]
        assert mine, r
        for column, cell in (("zeta_best", "zeta best assignment"), ("zeta_fixed", "zeta fixed assignment"),
                             ("zeta_cost_best", "cost zeta best")):
            values = [float(t[column]) for t in mine if t[column]]
            assert r[cell] == (mean_pm(values) if values else "-"), (column, r)
        for t in mine:  # each zeta is the ratio of its own row's makespans
            if t["zeta_best"]:
                assert float(t["zeta_best"]) == pytest.approx(
                    float(t["joint_makespan_s"]) / float(t["best_makespan_s"]), abs=1e-4)
                assert float(t["best_makespan_s"]) <= float(t["single_makespan_s"]) + 1e-6
        assert r["paper zeta"] == f"{paper.H3[(r['human room'], r['robot room'], r['setting'])]:.3f}"


def test_h4_and_h2_tables_match_the_trials(suite: Path) -> None:
    trials = read(suite / "h4" / "trials.csv")
    for r in table(suite / "report.md", "H4"):
        every = [t for t in trials if t["n_tasks"] == r["tasks"] and r["errors"] in ("all", t["errors"])]
        mine = [t for t in every if t["adaptive_success"] == "True"]  # the fraction needs the adaptive run's time
        assert int(r["n"]) == len(mine) and int(r["adaptive failed"]) == len(every) - len(mine)
        assert r["fraction (ours)"] == (mean_pm([float(t["fraction"]) for t in mine]) if mine else "-")
        for t in mine:
            assert float(t["fraction"]) == pytest.approx(int(t["baseline_completed"]) / int(t["n_tasks"]), abs=1e-4)
            assert len(t["failure_attempts"].split("; ")) == int(t["errors"])
    h2 = read(suite / "h2" / "trials.csv")
    for r in table(suite / "report.md", "H2"):
        mine = [t for t in h2 if t["level"] == r["level"] and t["cost_ratio"]]
        assert r["cost"] == mean_pm([float(t["cost_ratio"]) for t in mine])
        assert int(r["cost > chained"]) == sum(t["cost_le_baseline"] == "False" for t in h2 if t["level"] == r["level"])
    assert {t["budget_s"] for t in h2} == {"20"}  # one total budget for every level


def test_collision_table_matches_the_trials(suite: Path) -> None:
    trials = read(suite / "collision" / "trials.csv")
    for r in table(suite / "report.md", "Collision"):
        mine = [t for t in trials if t["setting"] == r["setting"]]
        potential = [t for t in mine if t["potential_collision"] == "True"]
        assert int(r["n"]) == len(mine) and int(r["potential collisions"]) == len(potential)
        assert int(r["of which kept clearance"]) == sum(t["clearance_kept"] == "True" for t in potential)
        for t in mine:  # a potential collision is exactly a watched separation below the clearance
            sep = t["watch_min_separation_m"]
            assert (t["potential_collision"] == "True") == (sep != "" and float(sep) < float(t["clearance_m"]))


def test_figures_have_real_content(suite: Path) -> None:
    for name in ("h1_table", "h2_ratios", "h3_zeta", "h4_fraction"):
        image = np.asarray(Image.open(suite / "figures" / f"{name}.png").convert("RGB"))
        assert image.shape[0] > 200 and image.shape[1] > 300, name
        colours = len(np.unique(image.reshape(-1, 3), axis=0))
        non_white = float((image.min(axis=2) < 200).mean())
        assert colours > 30 and 0.01 < non_white < 0.9, (name, colours, non_white)
        assert f"figures/{name}.png" in (suite / "report.md").read_text()


def test_report_redraws_the_same_from_the_csvs(suite: Path, capsys: pytest.CaptureFixture[str]) -> None:
    before = (suite / "report.md").read_text()
    (suite / "report.md").unlink()
    for png in (suite / "figures").glob("*.png"):
        png.unlink()
    assert main(["bench", "report", str(suite)]) == 0
    assert (suite / "report.md").read_text() == before
    assert len(list((suite / "figures").glob("*.png"))) == 4
    assert "from the CSV files" in capsys.readouterr().out


def test_report_of_a_missing_directory_is_a_one_line_error(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["bench", "report", str(tmp_path / "nope")]) == 2
    assert "is not a directory" in capsys.readouterr().err
