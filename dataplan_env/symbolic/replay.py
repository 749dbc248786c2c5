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
