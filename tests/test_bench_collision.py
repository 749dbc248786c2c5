"""``dataplan bench collision``: the summary's distribution figures against hand-computed values, and the
command through the registry."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from dataplan_agent.bench.collision import CollisionConfig, percentile, summarise_collision
from dataplan_env.household import load_household

ROOT = Path(__file__).resolve().parents[1]


def row(trial: int, watch: float, avoid: float, body: float, ratio: float, kept_body: bool = True) -> dict[str, str]:
    return {"household": "h", "setting": "HFAS", "trial": str(trial), "watch_min_separation_m": str(watch),
            "avoid_min_separation_m": str(avoid), "avoid_min_body_separation_m": str(body),
            "potential_collision": str(watch < 0.8), "clearance_kept": str(avoid >= 0.8),
            "body_clearance_kept": str(kept_body), "robot_yield_s": "1.0", "makespan_ratio": str(ratio),
            "both_succeeded": "True"}


def test_the_summary_reports_medians_tenth_percentiles_and_kept_shares() -> None:
    rows = [row(0, 0.05, 0.81, 0.26, 1.0), row(1, 0.05, 0.90, 0.35, 1.1), row(2, 1.20, 1.30, 0.75, 0.9),
            row(3, 0.30, 0.50, -0.05, 1.3), row(4, 0.70, 0.85, 0.30, 1.0, kept_body=False)]
    (s,) = summarise_collision(rows)
    assert (s.n, s.potential_collisions, s.kept_clearance, s.kept_body_clearance) == (5, 4, 3, 2)
    assert s.kept_share == 0.75
    assert s.watch_median_m == 0.3 and s.avoid_median_m == 0.85  # sorted: .05 .05 .3 .7 1.2 / .5 .81 .85 .9 1.3
    assert s.avoid_p10_m == pytest.approx(0.5 + 0.4 * (0.81 - 0.5), abs=1e-4)  # numpy's linear rule
    assert s.avoid_body_median_m == 0.3 and s.makespan_ratio_median == 1.0
    assert s.makespan_ratio == pytest.approx(1.06)
    assert percentile([], 10) is None and percentile([2.0], 10) == 2.0


def test_bad_configurations_name_the_fix() -> None:
    h = load_household("household-1")
    with pytest.raises(ValueError, match="sim must be one of symbolic, mujoco"):
        CollisionConfig(households=(h,), sim="physics")
    with pytest.raises(ValueError, match="clearance_m must be a distance > 0 m"):
        CollisionConfig(households=(h,), clearance_m=0.0)


def test_the_command_runs_through_the_registry(tmp_path) -> None:
    out = subprocess.run([sys.executable, "-m", "dataplan_agent.cli", "bench", "collision", "--out", str(tmp_path),
                          "--households", "household-1", "--trials", "1", "--settings", "HFAS", "--executor",
                          "serial", "--no-progress"], check=False, capture_output=True, text=True, cwd=ROOT,
                         timeout=600)
    assert out.returncode == 0, out.stderr
    assert "Collision avoidance (1 goals per household and setting" in out.stdout
    lines = (tmp_path / "summary.csv").read_text().splitlines()
    assert lines[0].startswith("household,setting,n,potential_collisions,kept_clearance,kept_body_clearance")
    assert lines[1].startswith("household-1,HFAS,1,")
