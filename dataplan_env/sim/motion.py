"""Motions as functions of time: a base along a polyline, arm keyframes in joint space.

Everything here is pure (numpy only): an action's motion is built once at its start and evaluated at
any time in ``[start, end]``, so advancing to the next event costs one evaluation, not a frame loop.
Units: metres [m], seconds [s], radians.
"""

from __future__ import annotations

import bisect
import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

TURN_DISTANCE = 0.4  # [m] over which the heading blends in at the start and out at the end of a path

Point = tuple[float, float]


def _wrap(a: float) -> float:
    return (a + math.pi) % (2 * math.pi) - math.pi


@dataclass(frozen=True)
class BasePath:
    """A base moving along ``points`` at constant speed from ``yaw0`` to the final heading ``yaw1``.

    The heading follows the path direction, blended in from ``yaw0`` over the first ``TURN_DISTANCE``
    and out to ``yaw1`` over the last, within the same time (no turning on the spot: that flings held
    items).  ``progress`` in [0, 1] is the fraction of the path length covered.
    """

    points: tuple[Point, ...]
    yaw0: float
    yaw1: float

    def __post_init__(self) -> None:
        cum = [0.0]
        for a, b in itertools.pairwise(self.points):
            cum.append(cum[-1] + math.dist(a, b))
        object.__setattr__(self, "_cum", tuple(cum))

    @property
    def length(self) -> float:
        """[m]"""
        return self._cum[-1]  # type: ignore[attr-defined, no-any-return]

    def at_distance(self, s: float) -> tuple[float, float, float]:
        """(x, y, yaw) after ``s`` [m] along the path."""
        cum: tuple[float, ...] = self._cum  # type: ignore[attr-defined]
        total = cum[-1]
        if total <= 1e-9:
            return (self.points[-1][0], self.points[-1][1], self.yaw1)
        s = min(max(s, 0.0), total)
        k = min(max(bisect.bisect_right(cum, s) - 1, 0), len(self.points) - 2)
        (x0, y0), (x1, y1) = self.points[k], self.points[k + 1]
        seg = cum[k + 1] - cum[k]
        u = 0.0 if seg <= 1e-12 else (s - cum[k]) / seg
        x, y = x0 + u * (x1 - x0), y0 + u * (y1 - y0)
        heading = math.atan2(y1 - y0, x1 - x0) if seg > 1e-12 else self.yaw1
        blend = min(TURN_DISTANCE, total / 2)
        yaw = heading
        if s < blend:
            first = self.points[1]
            h0 = math.atan2(first[1] - self.points[0][1], first[0] - self.points[0][0])
            yaw = self.yaw0 + _wrap(h0 - self.yaw0) * (s / blend)
        elif s > total - blend:
            last = self.points[-2]
            h1 = math.atan2(self.points[-1][1] - last[1], self.points[-1][0] - last[0])
            w = (s - (total - blend)) / blend
            yaw = h1 + _wrap(self.yaw1 - h1) * w
        return (x, y, _wrap(yaw))

    def at(self, progress: float) -> tuple[float, float, float]:
        return self.at_distance(progress * self.length)


def smoothstep(u: float) -> float:
    """0 -> 0, 1 -> 1 with zero slope at both ends."""
    u = min(max(u, 0.0), 1.0)
    return u * u * (3 - 2 * u)


@dataclass(frozen=True)
class Keyframes:
    """Joint vectors ``q[k]`` reached at fractions ``f[k]`` of an action (held between), eased in between."""

    f: tuple[float, ...]
    q: tuple[np.ndarray, ...]

    def at(self, u: float) -> np.ndarray:
        f = self.f
        if u <= f[0]:
            return self.q[0]
        if u >= f[-1]:
            return self.q[-1]
        k = bisect.bisect_right(f, u) - 1
        span = f[k + 1] - f[k]
        w = smoothstep((u - f[k]) / span) if span > 0 else 1.0
        return self.q[k] + w * (self.q[k + 1] - self.q[k])  # type: ignore[no-any-return]


def hold(q: np.ndarray) -> Keyframes:
    return Keyframes((0.0, 1.0), (q, q))


def sequence(points: Sequence[tuple[float, np.ndarray]]) -> Keyframes:
    return Keyframes(tuple(p[0] for p in points), tuple(p[1] for p in points))


# Phases of a reach (fractions of the action's duration): go above, descend, close/open, rise, retract.
ABOVE, DOWN, ACT, UP, BACK = 0.3, 0.45, 0.5, 0.65, 0.95
