"""The arm's keyframes for one action of the MuJoCo embodiment: reach and grasp, reach and release, or a
gesture over the place (wiping, switching, ...), solved with the actor's IK at the action's start.
Units: metres [m], radians."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from dataplan_env.sim.motion import hold
from dataplan_env.sim.mujoco import acting
from dataplan_env.sim.mujoco.acting import Act
from dataplan_env.sim.mujoco.ik import CARRY, ArmIK
from dataplan_env.sim.mujoco.scene import Scene
from dataplan_env.sim.mujoco.world import Placements


def item_position(data: Any, scene: Scene, item: str) -> np.ndarray:
    return data.xpos[scene.item_body[item]].copy()  # type: ignore[no-any-return]


def plan_arm(act: Act, ik: ArmIK, q_now: np.ndarray, data: Any, scene: Scene, placements: Placements,
             stand: Any) -> None:
    """Set ``act.keys`` (and its IK error) for ``act``, the arm starting at ``q_now``; ``stand``: the
    actor's base (x, y) (a release picks the free slot nearest it)."""
    actor, base = act.actor, act.base
    up = np.array([0.0, 0.0, acting.APPROACH_HEIGHT])
    if act.kind == "grasp" and act.item is not None:
        target = item_position(data, scene, act.item)
        act.start_z = float(target[2])
        if act.fail:
            c, s = math.cos(base[2]), math.sin(base[2])
            target = target + acting.MISS_OFFSET * np.array([-s, c, 0.0])
        above, at = ik.solve(base, target + up, q_now), ik.solve(base, target, q_now)
        high = target[2] + 0.08 > CARRY[actor][2]  # a high shelf: carry the item where it was lifted to
        back = ik.rest if act.fail else above.q if high else ik.carry
        act.keys = acting.reach_keys(q_now, above.q, at.q, back)
        act.ik_error = max(above.error, at.error)
    elif act.kind == "release" and act.item is not None:
        target = release_target(act, data, scene, placements, stand)
        grip = data.site_xpos[scene.grip_site[actor]]
        target = target + (grip - item_position(data, scene, act.item))
        above, at = ik.solve(base, target + up, q_now), ik.solve(base, target, q_now)
        act.keys = acting.reach_keys(q_now, above.q, at.q, ik.rest)
        act.ik_error = max(above.error, at.error)
    elif not placements.held_by(actor):
        info = scene.places[act.place]
        x, y = info.slots[0]
        over = ik.solve(base, np.array([x, y, info.shape.height + acting.GESTURE_HEIGHT]), q_now)
        act.keys = acting.gesture_keys(q_now, over.q) if over.ok else hold(q_now)


def release_target(act: Act, data: Any, scene: Scene, placements: Placements, stand: Any) -> np.ndarray:
    """Where the released item goes: inside its container, or on the place's free slot nearest ``stand``."""
    assert act.item is not None
    kind, where = act.dest if act.dest is not None else ("place", act.place)
    if kind == "in":
        index = len(placements.contents(where))
        return item_position(data, scene, where) + placements.inside_offset(act.item, where, index)
    slot = placements.free_slot(where, stand)
    act.extra["slot"] = slot
    return placements.slot_pose(act.item, where, slot)
