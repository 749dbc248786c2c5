"""Confidence intervals for the benchmark summaries (SciPy's Student-t intervals and least squares).

:func:`mean_ci` is the 95 % interval of a mean (``scipy.stats.ttest_1samp(...).confidence_interval``);
:func:`slope_ci` the least-squares slope of ``y`` on ``x`` (``scipy.stats.linregress``) with its 95 % interval,
which says whether a measure falls with a factor (the whole interval below zero) or not.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

CONFIDENCE = 0.95


def mean_ci(values: Sequence[float], confidence: float = CONFIDENCE) -> tuple[float | None, float | None]:
    """The ``confidence`` interval of the mean of ``values`` (t distribution); ``(m, m)`` when they are all
    equal, ``(None, None)`` for fewer than two values."""
    from scipy import stats

    if len(values) < 2:
        return None, None
    if min(values) == max(values):
        return float(values[0]), float(values[0])
    ci = stats.ttest_1samp(values, 0.0).confidence_interval(confidence)
    return float(ci.low), float(ci.high)


@dataclass(frozen=True)
class Slope:
    slope: float  # change of y per unit of x
    low: float  # the confidence interval of the slope
    high: float
    n: int

    @property
    def verdict(self) -> str:
        """``falls`` / ``rises`` when the whole interval is below / above zero, else ``no trend shown``."""
        if self.high < 0:
            return "falls"
        if self.low > 0:
            return "rises"
        return "no trend shown"


def slope_ci(x: Sequence[float], y: Sequence[float], confidence: float = CONFIDENCE) -> Slope | None:
    """The least-squares slope of ``y`` on ``x`` with its ``confidence`` interval (t with n - 2 degrees of
    freedom); None with fewer than three points or a single ``x`` value."""
    from scipy import stats

    if len(x) != len(y):
        raise ValueError(f"x and y differ in length ({len(x)} and {len(y)})")
    if len(x) < 3 or min(x) == max(x):
        return None
    fit = stats.linregress(x, y)
    half = float(stats.t.ppf(0.5 + confidence / 2, len(x) - 2)) * float(fit.stderr)
    return Slope(float(fit.slope), float(fit.slope) - half, float(fit.slope) + half, len(x))
