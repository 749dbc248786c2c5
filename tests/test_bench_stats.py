"""The benchmark confidence intervals against hand-computed values."""

from __future__ import annotations

import pytest

from dataplan_agent.bench.stats import mean_ci, slope_ci


def test_mean_ci_is_the_student_t_interval() -> None:
    # mean 0.5, sample sd 0.57735, sem 0.288675, t(0.975, 3) = 3.182446: half width 0.918690
    low, high = mean_ci([0.0, 1.0, 1.0, 0.0])
    assert low == pytest.approx(0.5 - 0.918690, abs=1e-5) and high == pytest.approx(0.5 + 0.918690, abs=1e-5)
    assert mean_ci([0.75, 0.75, 0.75]) == (0.75, 0.75)
    assert mean_ci([0.5]) == (None, None)


def test_slope_ci_says_whether_y_falls_with_x() -> None:
    exact = slope_ci([1, 2, 3], [1.0, 0.5, 0.0])
    assert exact is not None and exact.slope == pytest.approx(-0.5) and exact.verdict == "falls"
    flat = slope_ci([1, 1, 2, 2, 3, 3], [1.0, 0.0, 1.0, 0.0, 1.0, 0.0])
    assert flat is not None and flat.slope == pytest.approx(0.0) and flat.verdict == "no trend shown"
    # x = 1,1,2,2,3,3; y = .95,.85,.85,.75,.75,.65: slope -0.1, residuals +-0.05 (SSE 0.015), residual sd
    # sqrt(0.015 / 4) = 0.061237, Sxx 4, se 0.030619, t(0.975, 4) = 2.776445: interval -0.1 +- 0.085011
    noisy = slope_ci([1, 1, 2, 2, 3, 3], [0.95, 0.85, 0.85, 0.75, 0.75, 0.65])
    assert noisy is not None and noisy.slope == pytest.approx(-0.1)
    assert noisy.low == pytest.approx(-0.185011, abs=1e-5) and noisy.high == pytest.approx(-0.014989, abs=1e-5)
    assert noisy.verdict == "falls"
    assert slope_ci([1, 1, 1], [0.0, 0.5, 1.0]) is None
    with pytest.raises(ValueError, match="length"):
        slope_ci([1, 2], [0.0])


def test_h4_summary_carries_the_cis_and_the_trend_over_errors() -> None:
    from dataplan_agent.bench.h4 import differences, summarise_h4

    fractions = {1: (1.0, 0.5, 0.5), 2: (0.5, 0.0, 0.5), 3: (0.0, 0.0, 0.5)}
    rows = [{"household": "household-1", "n_tasks": "2", "errors": str(k), "adaptive_success": "True",
             "fraction": str(f), "adaptive_makespan_s": "100.0", "adaptive_replans": "1", "baseline_replans": "1",
             "adaptive_planning_s": "0.5"} for k, fs in fractions.items() for f in fs]
    rows.append({**rows[0], "adaptive_success": "False", "fraction": "0.0"})  # left out of the fraction
    summary = {s.errors: s for s in summarise_h4(rows)}
    one = summary["1"]
    # mean 2/3, sd 0.288675, sem 1/6, t(0.975, 2) = 4.302653: 2/3 +- 0.717109
    assert one.n == 3 and one.adaptive_failed == 1 and one.fraction == pytest.approx(2 / 3)
    assert one.fraction_ci_low == pytest.approx(-0.050442, abs=1e-5)
    assert one.fraction_ci_high == pytest.approx(1.383776, abs=1e-5) and one.slope is None
    every = summary["all"]
    # 9 points: slope -1.5 / 6 = -0.25; SSE 0.513889, s 0.270949, se 0.110615, t(0.975, 7) = 2.364624
    assert every.slope == pytest.approx(-0.25)
    assert every.slope_ci_low == pytest.approx(-0.511563, abs=1e-5)
    assert every.slope_ci_high == pytest.approx(0.011563, abs=1e-5)
    text = differences([{k: "" if v is None else str(v) for k, v in vars(s).items()} for s in summarise_h4(rows)])
    assert len(text) == 1 and "shows no trend" in text[0] and "-0.250" in text[0]
