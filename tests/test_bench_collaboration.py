"""The collaboration sweep follows the benchmark convention: trials.csv with provenance, resume, summary from CSV."""

from __future__ import annotations

import csv
import statistics
from pathlib import Path

import pytest

from dataplan_agent.bench import collaboration
from dataplan_agent.bench.records import PROVENANCE
from dataplan_agent.cli import main


def test_collaboration_rows_resume_and_summary(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    argv = ["bench", "collaboration", "--out", str(tmp_path), "--households", "household-1", "--limit", "2",
            "--objectives", "makespan", "--no-progress"]
    assert main(argv) == 0
    with (tmp_path / "trials.csv").open(newline="") as handle:
        reader = csv.DictReader(handle)
        assert tuple(reader.fieldnames or ()) == tuple(collaboration.CollabTrial.__dataclass_fields__)
        rows = list(reader)
    assert set(PROVENANCE) <= set(rows[0]) and all(r["git_revision"] and r["env_version"] for r in rows)
    assert len(rows) == 2 * 2  # pairs x settings
    for r in rows:
        if r["zeta"]:
            best = min(float(r[c]) for c in ("robot_makespan_s", "human_makespan_s") if r[c])
            assert float(r["best_single_makespan_s"]) == best
            assert float(r["zeta"]) == pytest.approx(float(r["joint_makespan_s"]) / best, abs=1e-4)
    before = (tmp_path / "trials.csv").read_bytes()
    assert main(argv) == 0  # resumed: nothing re-run
    assert (tmp_path / "trials.csv").read_bytes() == before
    summary = list(csv.DictReader((tmp_path / "summary.csv").open(newline="")))
    for s in summary:
        z = [float(r["zeta"]) for r in rows if r["setting"] == s["setting"] and r["zeta"]]
        assert float(s["zeta_median"]) == pytest.approx(statistics.median(z), rel=1e-5)
    assert "zeta_median" in capsys.readouterr().out
