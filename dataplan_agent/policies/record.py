"""What the DaTAPlan robot did in one episode: its anticipations and (re)plans, frozen for benchmarks."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

REASONS = ("initial", "pickup_failed", "unexpected_action", "utterance", "wrong_anticipation", "human_idle",
           "robot_blocked")
"""Why a plan was made: at reset, a failed human pick-up, the human starting an unplanned action, a
preference change, evidence that the anticipated tasks were wrong, a human idle while the robot waits
for its planned steps, the robot's own next step not allowed for a while (the human changed the state)."""


@dataclass(frozen=True)
class AnticipationRecord:
    """One call of the anticipator.  ``time`` is the episode clock [s]; ``elapsed_s`` is wall time."""

    time: float
    utterance: str | None
    tasks: tuple[str, ...]
    status: str
    elapsed_s: float


@dataclass(frozen=True)
class PlanRecord:
    """One joint plan the robot computed (the initial one or a replan)."""

    time: float  # [s] episode clock when it was computed
    reason: str  # one of REASONS
    revision: int  # the SharedPlan revision it was published as
    tasks: tuple[str, ...]  # the anticipated tasks it plans for
    status: str  # PlanStatus value
    length: int
    makespan: float  # [s] planned
    cost_s: float  # [s] planned sum of durations
    planning_s: float  # wall time of plan_joint


@dataclass(frozen=True)
class PolicyRecord:
    """What the policy did in one episode (frozen; ``as_dict`` for CSV/JSON rows)."""

    anticipated: tuple[str, ...]  # the tasks anticipated at reset
    final_tasks: tuple[str, ...]  # the tasks the last plan was for
    anticipations: tuple[AnticipationRecord, ...]
    plans: tuple[PlanRecord, ...]  # plans[0] is the initial plan, the rest are replans
    deviations: int  # deviations observed (several may lead to one replan)

    @property
    def replans(self) -> tuple[PlanRecord, ...]:
        return self.plans[1:]

    @property
    def n_replans(self) -> int:
        return len(self.plans) - 1 if self.plans else 0

    @property
    def planning_s(self) -> float:
        """Total planning wall time [s], the initial plan included."""
        return round(sum(p.planning_s for p in self.plans), 6)

    @property
    def anticipation_s(self) -> float:
        return round(sum(a.elapsed_s for a in self.anticipations), 6)

    def as_dict(self) -> dict[str, Any]:
        return {
            "anticipated": list(self.anticipated), "final_tasks": list(self.final_tasks),
            "replans": self.n_replans, "replan_reasons": [p.reason for p in self.replans],
            "planning_s": self.planning_s, "anticipation_s": self.anticipation_s, "deviations": self.deviations,
            "plans": [dict(p.__dict__, tasks=list(p.tasks)) for p in self.plans],
            "anticipations": [dict(a.__dict__, tasks=list(a.tasks)) for a in self.anticipations],
        }
