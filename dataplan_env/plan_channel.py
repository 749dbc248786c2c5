"""The one explicit channel between the robot and a plan-following human: the shared joint plan.

A robot policy publishes the joint plan it computed (its own steps and the human steps it expects)
with ``env.unwrapped.publish_plan(plan)``; a plan-following human model reads it.  Nothing else
passes between the two actors (the paper's "no communication" setting).
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class PlanStep:
    index: int  # position in the joint plan
    actor: str
    action: str  # ground action name, "pick human pot kitchen_cabinet"
    predecessors: tuple[int, ...]  # steps that must have ended before this one starts
    start: float = 0.0  # planned start [s] from the plan's publication
    duration: float = 0.0  # [s]


@dataclass(frozen=True)
class SharedPlan:
    steps: tuple[PlanStep, ...]
    revision: int = 0  # bumped every time the robot replans

    def for_actor(self, actor: str) -> tuple[PlanStep, ...]:
        return tuple(s for s in self.steps if s.actor == actor)
