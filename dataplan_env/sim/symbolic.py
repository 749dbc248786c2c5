"""Today's behaviour behind the seam: every action ends exactly at its nominal end, as intended."""

from __future__ import annotations

import math
from typing import Any

from dataplan_env.sim.base import ActionEnd, ActionStart

_ORDER = ("robot", "human")


class SymbolicExecutor:
    """No bodies: an action lasts its cost-model duration and ends with the outcome the episode intended."""

    def __init__(self) -> None:
        self._running: dict[str, ActionStart | None] = {a: None for a in _ORDER}

    def reset(self, seed: int | None, facts: tuple[str, ...], starts: dict[str, str]) -> None:
        self._running = {a: None for a in _ORDER}

    def start(self, start: ActionStart) -> None:
        self._running[start.actor] = start

    def next_end(self) -> float:
        nxt = math.inf
        for r in self._running.values():
            if r is not None and r.nominal_end < nxt:
                nxt = r.nominal_end
        return nxt

    def end_of(self, actor: str) -> float:
        r = self._running[actor]
        return math.inf if r is None else r.nominal_end

    def advance(self, t: float) -> list[ActionEnd]:
        ended = []
        for actor in _ORDER:
            r = self._running[actor]
            if r is not None and r.nominal_end <= t:
                ended.append(ActionEnd(actor, r.nominal_end, r.intended))
                self._running[actor] = None
        return ended

    def cut(self, t: float) -> None:
        self._running = {a: None for a in _ORDER}

    def poses(self) -> dict[str, Any]:
        return {}

    def stats(self) -> dict[str, float]:
        return {}

    def close(self) -> None:
        pass
