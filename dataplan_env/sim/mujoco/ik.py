"""Reach targets with mink differential IK on actor-only models (the Fetch arm, the CMU right arm).

The base (x, y, yaw) is fixed during a reach; the arm joints are solved with a :class:`mink.FrameTask`
on the grip site (the Fetch: top-down, gripper pointing at the floor; the human: position only), a
:class:`mink.PostureTask` towards the rest pose and the joint limits.  Solutions are cached by target
expressed in the base frame (rounded to a millimetre), so a reach repeated at the same place and slot
is free.  Units: metres [m], radians.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from dataplan_env.sim.mujoco import models

DT = 0.05  # [s] integration step of the IK loop (not simulated time)
TOLERANCE = 0.005  # [m] position error accepted as reached
MAX_ITERS = 200
CARRY = {"robot": (0.45, 0.0, 1.1), "human": (0.35, -0.2, 1.15)}  # [m] grip in the base frame when carrying


@dataclass(frozen=True)
class Reach:
    """An IK result: joint values (by joint name, actor-only model order) and the remaining error [m]."""

    q: np.ndarray  # full qpos of the actor-only model
    error: float  # [m]

    @property
    def ok(self) -> bool:
        return self.error <= 2 * TOLERANCE


def _rotz(yaw: float) -> np.ndarray:
    c, s = math.cos(yaw), math.sin(yaw)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


class ArmIK:
    """IK for one actor.  ``actor`` is "robot" or "human"."""

    def __init__(self, actor: str) -> None:
        import mink

        self.actor = actor
        self._mink = mink
        if actor == "robot":
            model, _ = models.robot_only()
            site = models.ROBOT_PREFIX + models.ROBOT_GRIP_SITE
            moving: tuple[str, ...] = ("torso_lift", "shoulder", "upperarm", "elbow", "forearm", "wrist")
            orientation_cost = 0.5
        else:
            model, _ = models.human_only()
            site = models.HUMAN_PREFIX + models.HUMAN_HAND_SITE
            moving = ("cmu_rclavicle", "cmu_rhumerus", "cmu_rradius", "cmu_rwrist", "cmu_rhand", "cmu_lowerback", "cmu_upperback", "cmu_thorax")
            orientation_cost = 0.0
        self.model = model
        self.site = site
        self.site_id = model.site(site).id
        self.joint_names = tuple(model.joint(j).name for j in range(model.njnt))
        self.rest = self._rest_pose()
        free = [model.jnt_dofadr[j] for j in range(model.njnt) if any(k in self.joint_names[j] for k in moving)]
        frozen = [d for d in range(model.nv) if d not in set(free)]
        self.cfg = mink.Configuration(model, self.rest.copy())
        self.task = mink.FrameTask(site, "site", position_cost=1.0, orientation_cost=orientation_cost,
                                   lm_damping=1e-2)
        self.posture = mink.PostureTask(model, cost=1e-2)
        self.posture.set_target(self.rest)
        self.limits = [mink.ConfigurationLimit(model)]
        self.constraints = [mink.DofFreezingTask(model, dof_indices=frozen)]
        self._cache: dict[tuple[int, ...], Reach] = {}
        self._lo = model.jnt_range[:, 0].copy()
        self._hi = model.jnt_range[:, 1].copy()
        self._limited = model.jnt_limited.astype(bool)
        carry = CARRY[actor]
        self.carry = self.solve((0.0, 0.0, 0.0), np.array(carry)).q

    def _rest_pose(self) -> np.ndarray:
        q = self.model.qpos0.copy()
        names = self.joint_names
        if self.actor == "robot":
            values = {"torso_lift_joint": 0.2, "shoulder_pan_joint": 0.0, "shoulder_lift_joint": -0.6,
                      "elbow_flex_joint": 1.9, "wrist_flex_joint": 1.4, "upperarm_roll_joint": 0.0}
        else:  # arms down along the body
            values = {"cmu_lhumerusrz": 1.2, "cmu_rhumerusrz": -1.2, "cmu_lradiusrx": 0.3, "cmu_rradiusrx": 0.3,
                      "cmu_ltibiarx": 0.02, "cmu_rtibiarx": 0.02}
        for j, n in enumerate(names):
            for key, v in values.items():
                if n.endswith(key):
                    q[self.model.jnt_qposadr[j]] = v
        return self._clip(q) if hasattr(self, "_lo") else self._clip_static(q)

    def _clip_static(self, q: np.ndarray) -> np.ndarray:
        m = self.model
        for j in range(m.njnt):
            if m.jnt_limited[j] and m.jnt_type[j] in (2, 3):  # slide, hinge
                a = m.jnt_qposadr[j]
                q[a] = min(max(q[a], m.jnt_range[j, 0]), m.jnt_range[j, 1])
        return q

    def _clip(self, q: np.ndarray) -> np.ndarray:
        return self._clip_static(q)

    def solve(self, base: tuple[float, float, float], target: np.ndarray, seed_q: np.ndarray | None = None) -> Reach:
        """Arm joints putting the grip site at world ``target`` [m] with the base at ``base`` (x, y, yaw)."""
        x, y, yaw = base
        rel = _rotz(-yaw) @ (np.asarray(target, dtype=float) - np.array([x, y, 0.0]))
        key = tuple(round(float(v) * 1000) for v in rel)
        hit = self._cache.get(key)
        if hit is not None:
            return hit
        mink = self._mink
        q = self._clip((self.rest if seed_q is None else seed_q).copy())
        q[0:3] = 0.0  # solve in the base frame
        self.cfg.update(q)
        down = np.array([[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [-1.0, 0.0, 0.0]])  # gripper x axis -> -z
        self.task.set_target(mink.SE3.from_rotation_and_translation(mink.SO3.from_matrix(down), rel))
        err = math.inf
        for _ in range(MAX_ITERS):
            v = mink.solve_ik(self.cfg, [self.task, self.posture], DT, "daqp", damping=1e-3, limits=self.limits,
                              constraints=self.constraints)
            self.cfg.integrate_inplace(v, DT)
            err = float(np.linalg.norm(self.task.compute_error(self.cfg)[:3]))
            if err < TOLERANCE:
                break
        out = Reach(self.cfg.q.copy(), err)
        self._cache[key] = out
        return out

    def grip_position(self, base: tuple[float, float, float], q: np.ndarray) -> np.ndarray:
        """World position [m] of the grip site for arm joints ``q`` (forward kinematics)."""
        import mujoco

        data = mujoco.MjData(self.model)
        data.qpos[:] = q
        data.qpos[0:3] = base
        mujoco.mj_kinematics(self.model, data)
        return data.site_xpos[self.site_id].copy()


def arm_iks() -> dict[str, ArmIK]:
    """One solver per actor (each builds its actor-only model once per process)."""
    return {"robot": ArmIK("robot"), "human": ArmIK("human")}


def qpos_map(ik: ArmIK, scene_joints: tuple[str, ...]) -> np.ndarray:
    """Indices into the actor-only qpos for each of the scene's joints of that actor (same names)."""
    m: Any = ik.model
    index = {ik.joint_names[j]: int(m.jnt_qposadr[j]) for j in range(m.njnt)}
    return np.array([index[n] for n in scene_joints], dtype=np.intp)
