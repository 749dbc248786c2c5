"""How one ground action is acted out: its base motion, arm keyframes and physical event.

The kind of act follows from the action's effects, so every schema of the domain is covered:

- ``move``: the base follows the stored OMPL polyline (time-scaled to the duration; the arm holds);
- an action that adds ``(holding a i)`` (pick, take-out): a top-down *grasp* (go above the item, descend,
  close, rise, retract), the weld switching on at close time only if the hand is within tolerance;
- an action that deletes ``(holding a i)`` (place, put-in, throw-away, ...): a *release* over the
  destination its effects name (a free slot of the place, the inside of a container, else the place
  the actor stands at);
- an action that deletes ``(in i c)`` without a hand (scrape): the item drops to the actor's place;
- any other action: a *gesture* over the place (or the held item stays in the carry pose).

Phases are fractions of the action's nominal duration (:mod:`dataplan_env.sim.motion`).  Units: metres.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from dataplan_env.sim.motion import ABOVE, ACT, BACK, DOWN, UP, BasePath, Keyframes, hold, sequence
from dataplan_env.symbolic.facts import Atom

APPROACH_HEIGHT = 0.15  # [m] above the grasp or release point
GESTURE_HEIGHT = 0.3  # [m] above the surface for a gesture
MISS_OFFSET = 0.08  # [m] sideways: where the hand closes when a pick-up fails (the item is not in it)


@dataclass
class Act:
    """One running action of one actor, in the MuJoCo executor."""

    actor: str
    name: str
    kind: str  # "move", "grasp", "release", "drop", "gesture", "hold"
    start: float  # [s]
    duration: float  # [s] nominal
    place: str  # where the actor is (the target place for a move)
    base: tuple[float, float, float]  # (x, y, yaw) fixed for non-moves
    keys: Keyframes
    path: BasePath | None = None
    item: str | None = None
    dest: tuple[str, str] | None = None  # ("place", p) or ("in", c)
    pickup: bool = False  # a pick-up (dataplan_env.symbolic.pickups): the only kind of act that may fail
    fail: bool = False  # an injected pick-up failure: the hand closes beside the item
    fired: bool = False  # the physical event (close/open/drop) has happened
    start_z: float = 0.0  # [m] the item's height at the start (a pick must lift it)
    ik_error: float = 0.0  # [m] worst IK error of the reach
    extra: dict[str, float] = field(default_factory=dict)
    nominal_end: float = math.nan  # [s] exactly the episode's (start + duration may differ in the last bit)
    stand: tuple[float, float] | None = None  # a move's end when the robot takes another slot (sim/avoidance.py)
    shift: tuple[float, float] = (0.0, 0.0)  # [m] the base's step toward an item out of the arm's reach (arm_plan.py)

    @property
    def event_time(self) -> float | None:
        """[s] when the hand closes or opens (None for moves, gestures and holds)."""
        if self.kind in ("grasp", "release", "drop"):
            return self.start + ACT * self.duration
        return None

    def fraction(self, t: float) -> float:
        return 0.0 if self.duration <= 0 else min(max((t - self.start) / self.duration, 0.0), 1.0)


def event_at(act: Act, wall_time: Callable[[str, float], float]) -> float | None:
    """When ``act``'s hand event happens [s]: at its own clock's event time, later by the robot's pauses
    (a working robot stepping aside, :meth:`dataplan_env.sim.avoidance.Avoidance.wall_time`)."""
    e = act.event_time
    return None if e is None else wall_time(act.actor, e)


def shift_weight(f: float) -> float:
    """How much of an act's base shift applies at fraction ``f`` of its own clock: the base slides over while
    the arm goes above the item (0 to ABOVE), stays through the grasp or release, and slides back with the arm
    (BACK to 1)."""
    if f <= 0.0 or f >= 1.0:
        return 0.0
    return min(f / ABOVE, 1.0, (1.0 - f) / (1.0 - BACK))


def own_clock(act: Act, t: float, away_s: Callable[[float], float]) -> float:
    """``act``'s own clock at ``t`` [s]: a working robot's arm pauses while it steps aside."""
    return t - away_s(t) if act.actor == "robot" and act.kind != "move" else t


def effects_of(atoms: tuple[Atom, ...], add: tuple[int, ...], delete: tuple[int, ...]
               ) -> tuple[list[Atom], list[Atom]]:
    """The action's added and deleted atoms (``Grounding.atoms``: predicate then arguments)."""
    return [atoms[f] for f in add], [atoms[f] for f in delete]


def classify(schema: str, adds: list[Atom], dels: list[Atom]
             ) -> tuple[str, str | None, tuple[str, str] | None]:
    """(kind, item, destination) of an action from its effects (see the module docstring)."""
    if schema == "move":
        return "move", None, None
    for a in adds:
        if a[0] == "holding":
            return "grasp", a[2], None
    for d in dels:
        if d[0] == "holding":
            item = d[2]
            for a in adds:
                if a[0] == "on" and a[1] == item:
                    return "release", item, ("place", a[2])
                if a[0] == "in" and a[1] == item:
                    return "release", item, ("in", a[2])
            return "release", item, None
    for d in dels:
        if d[0] == "in":
            return "drop", d[1], None
    return "gesture", None, None


def reach_keys(q_now: np.ndarray, q_above: np.ndarray, q_at: np.ndarray, q_back: np.ndarray) -> Keyframes:
    """Above, down, act, up, back (joint-space easing between IK keyframes)."""
    return sequence([(0.0, q_now), (ABOVE, q_above), (DOWN, q_at), (ACT, q_at), (UP, q_above), (BACK, q_back),
                     (1.0, q_back)])


def gesture_keys(q_now: np.ndarray, q_over: np.ndarray) -> Keyframes:
    return sequence([(0.0, q_now), (ABOVE, q_over), (0.7, q_over), (BACK, q_now), (1.0, q_now)])


__all__ = ["APPROACH_HEIGHT", "GESTURE_HEIGHT", "MISS_OFFSET", "Act", "classify", "effects_of", "gesture_keys",
           "hold", "reach_keys", "shift_weight"]
