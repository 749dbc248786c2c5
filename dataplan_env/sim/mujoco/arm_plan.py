"""The arm's keyframes for one action of the MuJoCo embodiment: reach and grasp, reach and release, or a
gesture over the place (wiping, switching, ...), solved with the actor's IK at the action's start.

An item out of the arm's reach from where the actor stands (a robot slot kept aside for the human's
sake, :mod:`dataplan_env.household.standing`, is up to 0.85 m from the place's centre line) gets a
*reach shift*: the base slides toward the actor's centred point in front of the place, only as far as the
arm needs, for the reach and back (:func:`reach_shift`, :func:`dataplan_env.sim.mujoco.acting.shift_weight`).
The body separations the executor measures include it.  Units: metres [m], radians."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from dataplan_env import geometry
from dataplan_env.layout import floor_plan
from dataplan_env.sim.motion import hold
from dataplan_env.sim.mujoco import acting
from dataplan_env.sim.mujoco.acting import Act
from dataplan_env.sim.mujoco.ik import CARRY, ArmIK, Reach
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
        above, at = _reach(act, ik, q_now, scene, target, up)
        high = target[2] + 0.08 > CARRY[actor][2]  # a high shelf: carry the item where it was lifted to
        back = ik.rest if act.fail else above.q if high else ik.carry
        act.keys = acting.reach_keys(q_now, above.q, at.q, back)
        act.ik_error = max(above.error, at.error)
    elif act.kind == "release" and act.item is not None:
        target = release_target(act, data, scene, placements, stand)
        grip = data.site_xpos[scene.grip_site[actor]]
        target = target + (grip - item_position(data, scene, act.item))
        above, at = _reach(act, ik, q_now, scene, target, up)
        act.keys = acting.reach_keys(q_now, above.q, at.q, ik.rest)
        act.ik_error = max(above.error, at.error)
    elif not placements.held_by(actor):
        info = scene.places[act.place]
        x, y = info.slots[0]
        over = ik.solve(base, np.array([x, y, info.shape.height + acting.GESTURE_HEIGHT]), q_now)
        act.keys = acting.gesture_keys(q_now, over.q) if over.ok else hold(q_now)


ARM_REACH = 0.7  # [m] horizontal distance from the base centre within which the arms reach an item (probed)
_SHIFT_STEPS = 10  # candidate fractions of the way to the centred point


def reach_shift(act: Act, scene: Scene, target: np.ndarray) -> tuple[float, float]:
    """The smallest step [m] from ``act.base`` toward the actor's centred point at its place that brings
    ``target`` within :data:`ARM_REACH`, over free floor ((0, 0) if already in reach)."""
    x, y = act.base[0], act.base[1]
    info = scene.places.get(act.place)
    if info is None or math.dist((x, y), target[:2]) <= ARM_REACH:
        return 0.0, 0.0
    cx, cy = info.centred[act.actor]
    plan, radius = floor_plan(scene.household), scene.household.actors[act.actor].radius
    for k in range(1, _SHIFT_STEPS + 1):
        dx, dy = (cx - x) * k / _SHIFT_STEPS, (cy - y) * k / _SHIFT_STEPS
        if math.dist((x + dx, y + dy), target[:2]) <= ARM_REACH and geometry.is_free(plan, x + dx, y + dy, radius):
            return dx, dy
    return cx - x, cy - y


def _reach(act: Act, ik: ArmIK, q_now: np.ndarray, scene: Scene, target: np.ndarray, up: np.ndarray
           ) -> tuple[Reach, Reach]:
    """IK above and at ``target``, from the act's base or, if the arm does not reach from there, from the
    base shifted by :func:`reach_shift` (kept in ``act.shift`` when it reaches better)."""
    base = act.base
    above, at = ik.solve(base, target + up, q_now), ik.solve(base, target, q_now)
    if above.ok and at.ok:
        return above, at
    dx, dy = reach_shift(act, scene, target)
    if dx == 0.0 and dy == 0.0:
        return above, at
    moved = (base[0] + dx, base[1] + dy, base[2])
    above2, at2 = ik.solve(moved, target + up, q_now), ik.solve(moved, target, q_now)
    if max(above2.error, at2.error) >= max(above.error, at.error):
        return above, at
    act.shift = (dx, dy)
    return above2, at2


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
