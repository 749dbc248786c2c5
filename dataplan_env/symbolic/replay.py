"""The project's own state semantics: apply ground actions to a state and check plans step by step."""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass

from dataplan_env.symbolic.ground import GroundAction, Grounding


def applicable(action: GroundAction, state: frozenset[int]) -> bool:
    return all(f in state for f in action.pre_pos) and not any(f in state for f in action.pre_neg)


def apply(action: GroundAction, state: frozenset[int]) -> frozenset[int]:
    """Delete then add, as in PDDL (a fact both deleted and added stays true)."""
    return (state - frozenset(action.delete)) | frozenset(action.add)


@dataclass(frozen=True)
class ReplayResult:
    valid: bool  # every step applicable and the goal true at the end
    steps_ok: int  # how many steps applied before the first failure
    final_state: frozenset[int]
    failure: str | None  # why it failed, naming the step and the missing facts

    def __bool__(self) -> bool:
        return self.valid


def replay(grounding: Grounding, init: frozenset[int], steps: Sequence[GroundAction],
           goal: Iterable[int] = ()) -> ReplayResult:
    state = init
    for n, action in enumerate(steps):
        if not applicable(action, state):
            missing = [grounding.facts[f] for f in action.pre_pos if f not in state]
            present = [grounding.facts[f] for f in action.pre_neg if f in state]
            why = "; ".join(filter(None, [f"missing {', '.join(missing)}" if missing else "",
                                          f"must be false: {', '.join(present)}" if present else ""]))
            return ReplayResult(False, n, state, f"step {n} ({action.name}) not applicable: {why}")
        state = apply(action, state)
    unmet = [grounding.facts[g] for g in goal if g not in state]
    if unmet:
        return ReplayResult(False, len(steps), state, f"goal not reached: {', '.join(unmet)} false at the end")
    return ReplayResult(True, len(steps), state, None)


def eliminate_redundant(init: frozenset[int], steps: Sequence[GroundAction], goal: Iterable[int]
                        ) -> tuple[GroundAction, ...]:
    """Greedy action elimination (Nakhost & Mueller 2010): drop a step and every later step that is no
    longer applicable; keep the shorter plan when the goal still holds.  Satisficing planners leave
    detours (a last walk back to the charger); this removes them without changing what is achieved.
    """
    goal = tuple(goal)
    plan = list(steps)
    prefix_state = init
    i = 0
    while i < len(plan):
        state, kept = prefix_state, []
        for action in plan[i + 1:]:
            if applicable(action, state):
                state = apply(action, state)
                kept.append(action)
        if all(g in state for g in goal):
            plan = plan[:i] + kept  # step i (and the steps that needed it) were not needed
        else:
            prefix_state = apply(plan[i], prefix_state)
            i += 1
    return tuple(plan)
