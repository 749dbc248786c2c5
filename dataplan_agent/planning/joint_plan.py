"""The result of :func:`~dataplan_agent.planning.plan_joint`: a validated, scheduled plan for both actors."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from dataplan_agent.fast_downward.result import PlanResult, PlanStatus
from dataplan_agent.planning.schedule import Schedule, ScheduledStep
from dataplan_env.plan_channel import PlanStep, SharedPlan
from dataplan_env.symbolic.replay import ReplayResult
from dataplan_env.tasks import Goal, TaskInstance

__all__ = ["JointPlan"]


@dataclass(frozen=True)
class JointPlan:
    """A plan for both actors (or one), validated and scheduled; durations and times in seconds."""

    status: PlanStatus
    household: str
    tasks: tuple[TaskInstance, ...]
    actors: tuple[str, ...]
    setting: str
    goal: Goal
    steps: tuple[ScheduledStep, ...]
    operators: int
    timings: dict[str, float]
    message: str = ""
    validation: ReplayResult | None = None
    planner: PlanResult | None = field(default=None, repr=False)
    candidates: tuple[tuple[str, float, float], ...] = ()  # (what, C(pi) [s], makespan [s]) of each valid one

    @property
    def solved(self) -> bool:
        return self.status is PlanStatus.SOLVED

    @property
    def length(self) -> int:
        return len(self.steps)

    @property
    def schedule(self) -> Schedule:
        return Schedule(self.steps)

    @property
    def cost_s(self) -> float:
        """The paper's objective C(pi): the sum of all action durations [s]."""
        return round(sum(s.duration for s in self.steps), 1)

    @property
    def makespan(self) -> float:
        """[s] both actors working at once, each one action at a time."""
        return round(self.schedule.makespan, 1)

    def shared_plan(self, revision: int = 0) -> SharedPlan:
        """The plan for the shared-plan channel, saying which tasks it achieves (its goal's tasks)."""
        return SharedPlan(tuple(PlanStep(s.index, s.actor, s.action.name, s.predecessors, s.start, s.duration)
                                for s in self.steps), revision, tuple(t for t, _ in self.goal.per_task))

    def to_json(self) -> dict[str, Any]:
        return {
            "status": self.status.value,
            "household": self.household,
            "tasks": [t.instance for t in self.tasks],
            "actors": list(self.actors),
            "setting": self.setting,
            "cost": self.cost_s,
            "makespan": self.makespan,
            "length": self.length,
            "plan": [{"actor": s.actor, "action": s.action.schema, "args": list(s.action.args[1:]),
                      "start": round(s.start, 1), "duration": s.duration} for s in self.steps],
            "goal": list(self.goal.facts),
            "timings": {k: round(v, 4) for k, v in self.timings.items()},
            "operators": self.operators,
            "message": self.message,
            "candidates": [{"what": w, "cost": c, "makespan": m} for w, c, m in self.candidates],
        }
