"""The episode's records of actions: one in progress (:class:`Running`) and one done (:class:`Executed`)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, NamedTuple

import numpy as np

from dataplan_env.sim.base import Outcome


@dataclass(slots=True)
class Running:
    """An action in progress; ``end`` is the executor's current expected end (it may be postponed)."""

    action: int  # internal action id
    start: float  # [s]
    end: float  # [s]
    nominal_end: float  # [s] start + the cost model's duration
    intended: Outcome


class Executed(NamedTuple):
    """One action in the episode's timeline (a named tuple: the episode creates one per action)."""

    actor: str
    action: str
    start: float  # [s]
    end: float  # [s] (the cut time for an action still running when the episode ended)
    outcome: str  # "done", "pickup_failed" or "cut"

    def as_dict(self) -> dict[str, Any]:
        return {"actor": self.actor, "action": self.action, "start": self.start, "end": self.end,
                "outcome": self.outcome}


def fact_set(goal: tuple[tuple[str, tuple[np.ndarray, ...]], ...]) -> frozenset[int]:
    """The fact ids the goal's literal sets mention (a change to any other fact cannot complete a task)."""
    return frozenset(int(f) for _, options in goal for ids in options for f in ids)
