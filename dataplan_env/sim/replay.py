"""Replay a finished episode's timeline into an executor (the standalone check of an embodiment).

Starts each action of ``record.timeline`` at its start time and advances to every start and end, as
the episode does, and compares the executor's ends and outcomes with the timeline's.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

from dataplan_env.sim.base import ActionStart, Executor, Outcome

if TYPE_CHECKING:
    from dataplan_env.env.compiled import Compiled
    from dataplan_env.env.records import Executed


@dataclass(frozen=True)
class ReplayResult:
    """``mismatches`` lists every action whose end or outcome differs (empty when they all agree)."""

    actions: int
    mismatches: tuple[str, ...]
    stats: dict[str, float]


def replay(executor: Executor, compiled: Compiled, timeline: Sequence[Executed], facts: tuple[str, ...],
           starts: dict[str, str],
           seed: int | None = 0) -> ReplayResult:
    """Drive ``executor`` through ``timeline`` (a sequence of engine ``Executed`` entries)."""
    by_name = {a.name: a for a in compiled.actions}
    pending = sorted((e for e in timeline if e.outcome != "cut"), key=lambda e: (e.start, e.actor != "robot"))
    executor.reset(seed, facts, starts)
    mismatches: list[str] = []
    expected: dict[str, Executed] = {}
    i = 0
    t = 0.0
    while i < len(pending) or math.isfinite(executor.next_end()):
        t_start = pending[i].start if i < len(pending) else math.inf
        t_end = executor.next_end()
        t = min(t_start, t_end)
        for end in executor.advance(t):
            e = expected.pop(end.actor)
            if abs(end.end - e.end) > 1e-6 or end.outcome != Outcome(e.outcome):
                mismatches.append(f"{e.action}: ended {end.end:.3f} s '{end.outcome}', timeline {e.end:.3f} s "
                                  f"'{e.outcome}'")
        while i < len(pending) and pending[i].start <= t:  # exact, as the episode starts them
            e = pending[i]
            action = by_name[e.action]
            duration = compiled.duration[compiled.actions.index(action)]
            executor.start(ActionStart(e.actor, action, e.start, e.start + float(duration), Outcome(e.outcome)))
            expected[e.actor] = e
            i += 1
    return ReplayResult(len(pending), tuple(mismatches), executor.stats())
