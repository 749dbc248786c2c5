"""Body-surface separation between the robot and the human, from MuJoCo's geom distances.

Centre distances say little about bodies: an arm reaching sideways, or a gripper over a table, can
touch a person whose base is 0.8 m away.  :class:`GeomSeparation` measures the smallest signed
distance between any robot geom and any human geom with :func:`mujoco.mj_geomDistance` (negative:
they interpenetrate by that much), after a broad phase on the geoms' bounding spheres.  The executor
samples it on the avoidance grid whenever the centres are closer than :data:`WATCH_WITHIN` (farther
apart the bodies cannot be close: the Fetch and the CMU humanoid reach less than 1 m from their base).
Units: metres [m].
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

WATCH_WITHIN = 2.0  # [m] centre distance below which body separations are sampled


class GeomSeparation:
    """The minimum robot-human geom distance over an episode (``min_geom_separation``)."""

    def __init__(self, model: Any, robot_root: int, human_root: int) -> None:
        roots = model.body_rootid[model.geom_bodyid]
        self.model = model
        self.robot = np.flatnonzero(roots == robot_root)
        self.human = np.flatnonzero(roots == human_root)
        if not (self.robot.size and self.human.size):
            raise ValueError("the scene has no robot or no human geoms to measure")
        self._fromto = np.zeros(6)
        self.reset()

    def reset(self) -> None:
        self.min_separation = math.inf
        self.samples = 0

    def measure(self, data: Any) -> float:
        """The smallest signed distance [m] between the two bodies now (positions from ``data``)."""
        import mujoco

        m = self.model
        pr, ph = data.geom_xpos[self.robot], data.geom_xpos[self.human]
        rr, rh = m.geom_rbound[self.robot], m.geom_rbound[self.human]
        gap = np.linalg.norm(pr[:, None, :] - ph[None, :, :], axis=2) - rr[:, None] - rh[None, :]
        best = math.inf
        for i, j in zip(*np.nonzero(gap < min(float(gap.min()) + 0.5, 1.0)), strict=True):
            bound = best if math.isfinite(best) else 10.0
            d = mujoco.mj_geomDistance(m, data, int(self.robot[i]), int(self.human[j]), bound, self._fromto)
            best = min(best, float(d))
        if not math.isfinite(best):  # no pair within the broad phase: the bounding-sphere gap is a lower bound
            best = float(gap.min())
        return best

    def sample(self, data: Any) -> float:
        d = self.measure(data)
        self.samples += 1
        self.min_separation = min(self.min_separation, d)
        return d

    def stats(self) -> dict[str, float]:
        sep = round(self.min_separation, 4) if math.isfinite(self.min_separation) else math.inf
        return {"min_geom_separation": sep, "geom_samples": float(self.samples)}
