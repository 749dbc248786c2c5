"""The one explicit channel between the robot and a plan-following human: the shared joint plan.

A robot policy publishes the joint plan it computed (its own steps and the human steps it expects)
with ``env.unwrapped.publish_plan(plan)``; a plan-following human model reads it.  Nothing else
passes between the two actors (the paper's "no communication" setting).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, replace


@dataclass(frozen=True)
class PlanStep:
    index: int  # position in the joint plan
    actor: str
    action: str  # ground action name, "pick human pot kitchen_cabinet"
    predecessors: tuple[int, ...]  # steps that must have ended before this one starts
    start: float = 0.0  # planned start [s] from the plan's publication
    duration: float = 0.0  # [s]
    action_index: int | None = None  # the actor's env action index (>= 1); set when the plan is published

    @property
    def schema(self) -> str:
        return self.action.split(" ", 1)[0]


@dataclass(frozen=True)
class SharedPlan:
    steps: tuple[PlanStep, ...]
    revision: int = 0  # bumped every time the robot replans
    tasks: tuple[str, ...] = ()  # the task instance ids the plan is made to achieve (() when not said)

    def for_actor(self, actor: str) -> tuple[PlanStep, ...]:
        return tuple(s for s in self.steps if s.actor == actor)

    def indexed(self, names: Mapping[str, Mapping[str, int]]) -> SharedPlan:
        """This plan with every step's ``action_index`` from ``names`` (actor -> action name -> index);
        a name the env does not know keeps ``None`` (the follower then reports it when it gets there)."""
        return SharedPlan(tuple(replace(s, action_index=names.get(s.actor, {}).get(s.action)) for s in self.steps),
                          self.revision, self.tasks)
