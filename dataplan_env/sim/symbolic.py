"""Today's behaviour behind the seam: every action ends exactly at its nominal end, as intended.

With an :class:`~dataplan_env.sim.avoidance.Avoidance` (``make(..., avoidance=True)``) the robot's moves
follow the same path geometry as in the MuJoCo embodiment and end later by the time the robot waits
for a passing human, exactly as there.  Without one (the default) nothing changes.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

from dataplan_env.constants import ACTORS
from dataplan_env.sim.base import ActionEnd, ActionStart
from dataplan_env.symbolic.facts import actor_places

if TYPE_CHECKING:
    from dataplan_env.household import Household
    from dataplan_env.plan_channel import SharedPlan
    from dataplan_env.sim.avoidance import Avoidance, Point

_ORDER = ACTORS


class SymbolicExecutor:
    """No bodies: an action lasts its cost-model duration and ends with the outcome the episode intended."""

    def __init__(self, avoidance: Avoidance | None = None, household: Household | None = None) -> None:
        if avoidance is not None and household is None:
            raise ValueError("SymbolicExecutor(avoidance, household): avoidance needs the household's paths")
        self._running: dict[str, ActionStart | None] = {a: None for a in _ORDER}
        self._avoid = avoidance
        self._household = household
        self._paths: dict[str, dict[tuple[str, str], tuple[Point, ...]]] | None = None

    def reset(self, seed: int | None, facts: tuple[str, ...], starts: dict[str, str]) -> None:
        self._running = {a: None for a in _ORDER}
        if self._avoid is not None:
            from dataplan_env.layout import approach_points
            from dataplan_env.sim.avoidance_setup import household_paths

            h = self._household
            assert h is not None  # checked in __init__
            self._paths = self._paths or household_paths(h)
            at = actor_places(facts, {a: starts.get(a) or h.actors[a].start for a in _ORDER})
            self._avoid.reset({a: approach_points(h, h.actors[a].radius, a)[at[a]] for a in _ORDER})

    def start(self, start: ActionStart) -> None:
        self._running[start.actor] = start
        if self._avoid is not None:
            from dataplan_env.sim.motion import BasePath

            a = start.action
            path = None
            if a.schema == "move":
                assert self._paths is not None  # read at reset
                path = BasePath(self._paths[start.actor][(a.args[1], a.args[2])], 0.0, 0.0)
            self._avoid.start(start.actor, start.start, path, start.nominal_end - start.start,
                              a.args[2] if path is not None else None, a.name)

    def plan_published(self, plan: SharedPlan, t: float) -> None:
        if self._avoid is not None:
            self._avoid.expect(plan, t)

    def next_end(self) -> float:
        if self._avoid is not None:
            return min(self.end_of(a) for a in _ORDER)
        nxt = math.inf  # the hot path of the default env: no method calls, no list
        for r in self._running.values():
            if r is not None and r.nominal_end < nxt:
                nxt = r.nominal_end
        return nxt

    def end_of(self, actor: str) -> float:
        r = self._running[actor]
        if r is None:
            return math.inf
        return r.nominal_end if self._avoid is None else self._avoid.end_of(actor, r.nominal_end)

    def advance(self, t: float) -> list[ActionEnd]:
        if self._avoid is not None:
            self._avoid.advance(t)
        ended = []
        for actor in _ORDER:
            r = self._running[actor]
            if r is None:
                continue
            if self._avoid is None:  # the default env's hot path: the nominal end, no calls
                if r.nominal_end <= t:
                    ended.append(ActionEnd(actor, r.nominal_end, r.intended, 0.0))
                    self._running[actor] = None
            elif self.end_of(actor) <= t:  # exact, as in the MuJoCo executor
                yielded = self._avoid.finish(actor)
                ended.append(ActionEnd(actor, r.nominal_end + yielded, r.intended, yielded))
                self._running[actor] = None
        return ended

    def cut(self, t: float) -> None:
        self._running = {a: None for a in _ORDER}

    def poses(self) -> dict[str, Any]:
        return {}

    def stats(self) -> dict[str, float]:
        return {} if self._avoid is None else self._avoid.stats()

    def close(self) -> None:
        pass
