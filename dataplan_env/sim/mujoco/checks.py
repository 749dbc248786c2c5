"""Physical outcome checks at the end of every action (read from the simulation, not the bookkeeping).

- pick / take-out: the item is held (welded), within ``GRASP_TOLERANCE`` of the grip site and lifted at
  least ``LIFT_MIN`` above where it was; otherwise the pick-up failed (another grasp, unload-washer,
  that does not hold is inconsistent: only pick-ups fail);
- place / put-in / throw-away / scrape: the item is not held and lies on its place (inside the footprint,
  at the surface height within ``PLACE_TOLERANCE``) or within its container's rim;
- move: the base is within ``BASE_TOLERANCE`` of the destination's approach point;
- every action: whatever the actor still holds is within ``GRASP_TOLERANCE`` of its hand.

Units: metres [m].
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any, Protocol

import numpy as np

from dataplan_env.errors import InternalError
from dataplan_env.sim.base import Outcome
from dataplan_env.sim.mujoco.world import InHand, Placements

if TYPE_CHECKING:
    from dataplan_env.sim.mujoco.acting import Act
    from dataplan_env.sim.mujoco.scene import Scene

GRASP_TOLERANCE = 0.03  # [m] hand-to-item distance for a grasp to close and for a held item
LIFT_MIN = 0.02  # [m] a pick must raise the item at least this much
PLACE_TOLERANCE = 0.03  # [m] height tolerance of a placed item
BASE_TOLERANCE = 0.01  # [m] a moved base must end this close to its destination


class EmbodimentMismatch(InternalError, RuntimeError):
    """The physical outcome of an action disagrees with the symbolic episode."""


class Embodiment(Protocol):
    """What the checks read of the executor (a protocol, so that they do not import it back)."""

    @property
    def data(self) -> Any: ...  # mujoco.MjData
    @property
    def scene(self) -> Scene: ...
    @property
    def placements(self) -> Placements: ...


def physical_check(ex: Embodiment, act: Act) -> tuple[bool, Outcome, str]:
    """``(consistent, outcome, explanation)`` for ``act`` at the current time."""
    d, sc = ex.data, ex.scene
    grip = d.site_xpos[sc.grip_site[act.actor]]
    for item in ex.placements.held_by(act.actor):
        gap = float(np.linalg.norm(d.xpos[sc.item_body[item]] - grip))
        if gap > GRASP_TOLERANCE and item != act.item:
            return False, Outcome.DONE, f"the held '{item}' is {gap:.3f} m from the hand"
    if act.kind == "move":
        x, y = d.qpos[sc.actor_qadr[act.actor][:2]]
        gx, gy, _ = sc.places[act.place].approach[act.actor]
        if act.stand is not None:  # a robot standing slot chosen away from the human (sim/avoidance.py)
            gx, gy = act.stand
        off = math.hypot(x - gx, y - gy)
        if off > BASE_TOLERANCE:
            return False, Outcome.DONE, f"the base is {off:.3f} m from the standing point of '{act.place}'"
        return True, Outcome.DONE, "arrived"
    if act.kind == "grasp" and act.item is not None:
        pos = d.xpos[sc.item_body[act.item]]
        gap = float(np.linalg.norm(pos - grip))
        held = isinstance(ex.placements.where.get(act.item), InHand)
        lifted = float(pos[2]) - act.start_z
        if held and gap <= GRASP_TOLERANCE and lifted >= LIFT_MIN:
            return True, Outcome.DONE, f"'{act.item}' held {gap:.3f} m from the hand, lifted {lifted:.2f} m"
        state = "welded to the hand" if held else "not welded"
        why = f"'{act.item}' {state}, {gap:.3f} m from the hand, lifted {lifted:.2f} m"
        # only a pick-up may fail (dataplan_env.symbolic.pickups); another grasp that did not hold is a fault
        return act.pickup, Outcome.PICKUP_FAILED if act.pickup else Outcome.DONE, why
    if act.kind in ("release", "drop") and act.item is not None:
        return _resting(ex, act)
    return True, Outcome.DONE, "pose held"


def _resting(ex: Embodiment, act: Act) -> tuple[bool, Outcome, str]:
    assert act.item is not None
    d, sc = ex.data, ex.scene
    pos = d.xpos[sc.item_body[act.item]]
    if isinstance(ex.placements.where.get(act.item), InHand):
        return False, Outcome.DONE, f"'{act.item}' is still in a hand"
    kind, where = act.dest if act.dest is not None else ("place", act.place)
    if kind == "in":
        c = d.xpos[sc.item_body[where]]
        gap = math.hypot(pos[0] - c[0], pos[1] - c[1])
        rim = sc.shapes[where].radius + 0.02
        if gap > rim:
            return False, Outcome.DONE, f"'{act.item}' is {gap:.3f} m from the centre of '{where}' (rim {rim:.3f} m)"
        return True, Outcome.DONE, f"'{act.item}' inside '{where}'"
    info = sc.places[where]
    if not info.contains_xy(float(pos[0]), float(pos[1])):
        return False, Outcome.DONE, f"'{act.item}' at ({pos[0]:.2f}, {pos[1]:.2f}) is off '{where}'"
    bottom = float(pos[2]) - sc.shapes[act.item].half_height
    if bottom < info.rest_z - PLACE_TOLERANCE or bottom > info.rest_z + 0.3:
        return False, Outcome.DONE, (f"'{act.item}' rests at {bottom:.3f} m, not on '{where}' "
                                     f"(surface at {info.rest_z:.3f} m)")
    return True, Outcome.DONE, f"'{act.item}' on '{where}'"
