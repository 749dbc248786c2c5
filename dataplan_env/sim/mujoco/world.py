"""Where every item physically is: on a slot of a place, in a hand, or inside a container.

The executor changes placements only at physical events (a grasp closes within tolerance, a hand
opens); poses of items follow from placements (kinematic mode) or from the simulation (hybrid mode,
for items lying free).  Units: metres [m]; quaternions are MuJoCo's (w, x, y, z).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from dataplan_env.sim.mujoco.scene import WALL_HALF_THICKNESS, Scene
from dataplan_env.symbolic.facts import split_fact

STACK_STEP = 0.12  # [m] height of a second layer when a place has more items than slots


@dataclass(frozen=True)
class OnSlot:
    place: str
    slot: int


@dataclass(frozen=True)
class InHand:
    actor: str
    rel_pos: tuple[float, float, float]  # item frame in the hand body's frame
    rel_quat: tuple[float, float, float, float]


@dataclass(frozen=True)
class Inside:
    container: str
    index: int


Placement = OnSlot | InHand | Inside


def _quat_mul(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    w1, x1, y1, z1 = a
    w2, x2, y2, z2 = b
    return np.array([w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2, w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
                     w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2, w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2])


def _quat_conj(q: np.ndarray) -> np.ndarray:
    return np.array([q[0], -q[1], -q[2], -q[3]])


def _rotate(q: np.ndarray, v: np.ndarray) -> np.ndarray:
    p = np.concatenate([[0.0], v])
    return _quat_mul(_quat_mul(q, p), _quat_conj(q))[1:]  # type: ignore[no-any-return]


def relative(hand_pos: np.ndarray, hand_quat: np.ndarray, pos: np.ndarray, quat: np.ndarray
             ) -> tuple[np.ndarray, np.ndarray]:
    """``pos, quat`` expressed in the hand frame."""
    inv = _quat_conj(hand_quat)
    return _rotate(inv, pos - hand_pos), _quat_mul(inv, quat)


def compose(hand_pos: np.ndarray, hand_quat: np.ndarray, rel_pos: np.ndarray, rel_quat: np.ndarray
            ) -> tuple[np.ndarray, np.ndarray]:
    return hand_pos + _rotate(hand_quat, rel_pos), _quat_mul(hand_quat, rel_quat)


def _clamp(v: float, centre: float, reach: float) -> float:
    """``v`` moved into ``centre ± reach`` (the centre itself if ``reach`` is negative)."""
    reach = max(0.0, reach)
    return min(max(v, centre - reach), centre + reach)


class Placements:
    """Item -> :data:`Placement`, with slot bookkeeping per place."""

    def __init__(self, scene: Scene) -> None:
        self.scene = scene
        self.where: dict[str, Placement] = {}
        self.used: dict[str, set[int]] = {p: set() for p in scene.places}

    def reset(self, facts: tuple[str, ...]) -> None:
        """From the true PDDL atoms: ``(on i p)``, ``(in i c)``, ``(holding a i)``."""
        self.where = {}
        self.used = {p: set() for p in self.scene.places}
        inside: dict[str, list[str]] = {}
        on: list[tuple[str, str]] = []
        for fact in facts:
            parts = split_fact(fact)
            if parts[0] == "on" and parts[1] in self.scene.shapes and parts[2] in self.scene.places:
                on.append((parts[1], parts[2]))
            elif parts[0] == "in" and parts[1] in self.scene.shapes:
                inside.setdefault(parts[2], []).append(parts[1])
            elif parts[0] == "holding":
                self.where[parts[2]] = InHand(parts[1], (0.0, 0.0, -0.02), (1.0, 0.0, 0.0, 0.0))
        # the widest items take the first-layer slots: what does not fit is small and rests on top
        for item, place in sorted(on, key=lambda ip: (-self.scene.shapes[ip[0]].radius, ip[0])):
            self.put_on(item, place)
        for container, items in inside.items():
            for item in sorted(items):
                self.put_in(item, container)

    def free_slot(self, place: str, near: tuple[float, float] | None = None) -> int:
        """The first unused slot (front row first; nearest to ``near`` among the front row when given)."""
        info = self.scene.places[place]
        n = len(info.slots)
        k = 0
        while True:
            free = [s for s in range(k * n, (k + 1) * n) if s not in self.used[place]]
            if free:
                if near is None:
                    return free[0]
                return min(free, key=lambda s: math.dist(info.slots[s % n], near) + 0.3 * (s % n >= n // 2))
            k += 1

    def put_on(self, item: str, place: str, slot: int | None = None) -> None:
        self.release_slot(item)
        slot = self.free_slot(place) if slot is None else slot
        self.used[place].add(slot)
        self.where[item] = OnSlot(place, slot)

    def put_in(self, item: str, container: str) -> None:
        self.release_slot(item)
        index = sum(1 for p in self.where.values() if isinstance(p, Inside) and p.container == container)
        self.where[item] = Inside(container, index)

    def hold(self, item: str, actor: str, rel_pos: np.ndarray, rel_quat: np.ndarray) -> None:
        self.release_slot(item)
        px, py, pz = (float(v) for v in rel_pos)
        qw, qx, qy, qz = (float(v) for v in rel_quat)
        self.where[item] = InHand(actor, (px, py, pz), (qw, qx, qy, qz))

    def release_slot(self, item: str) -> None:
        p = self.where.get(item)
        if isinstance(p, OnSlot):
            self.used[p.place].discard(p.slot)

    def facts(self) -> frozenset[str]:
        """Where the items are, as PDDL atoms: ``(on i p)``, ``(in i c)``, ``(holding a i)``."""
        out = set()
        for item, p in self.where.items():
            if isinstance(p, OnSlot):
                out.add(f"(on {item} {p.place})")
            elif isinstance(p, Inside):
                out.add(f"(in {item} {p.container})")
            else:
                out.add(f"(holding {p.actor} {item})")
        return frozenset(out)

    def held_by(self, actor: str) -> list[str]:
        return [i for i, p in self.where.items() if isinstance(p, InHand) and p.actor == actor]

    def contents(self, container: str) -> list[str]:
        return sorted((i for i, p in self.where.items() if isinstance(p, Inside) and p.container == container),
                      key=lambda i: self.where[i].index)  # type: ignore[union-attr]

    def slot_pose(self, item: str, place: str, slot: int) -> np.ndarray:
        """Centre [m] of ``item`` resting on ``slot`` of ``place``."""
        info, shape = self.scene.places[place], self.scene.shapes[item]
        n = len(info.slots)
        x, y = info.slots[slot % n]
        if info.shape.open:  # inside the walls: the item's footprint may not reach into them
            x, y = (_clamp(v, c, half - 2 * WALL_HALF_THICKNESS - shape.radius)
                    for v, c, half in ((x, info.center[0], info.size[0] / 2), (y, info.center[1], info.size[1] / 2)))
        if slot < n:
            return np.array([x, y, info.rest_z + shape.half_height])
        below = next((i for i, p in self.where.items() if p == OnSlot(place, slot - n)), None)
        if below is None:  # nothing under this slot (it was taken away): a layer up, as before
            return np.array([x, y, info.rest_z + shape.half_height + STACK_STEP * (slot // n)])
        top = self.slot_pose(below, place, slot - n)[2] + self.scene.shapes[below].half_height
        return np.array([x, y, top + shape.half_height])  # on top of the item below it

    def inside_offset(self, item: str, container: str, index: int) -> np.ndarray:
        """Offset [m] of an item inside a container from the container's centre (container frame)."""
        c, s = self.scene.shapes[container], self.scene.shapes[item]
        r = max(0.0, c.radius - s.radius) * 0.5
        angle = index * 2.399963  # golden angle: contents spread without overlap
        dx, dy = (r * math.cos(angle), r * math.sin(angle)) if index else (0.0, 0.0)
        return np.array([dx, dy, c.half_height + s.half_height - 0.6 * c.half_height + 0.02 * index])
