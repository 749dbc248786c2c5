"""A grounded planning task: the shared currency of the symbolic core, the planner and the env.

Facts are indexed by position in ``facts``; every operator lists fact indices.  The env executes
operators on this representation and the planner hands the very same operators to Fast Downward, so
a plan that the planner returns is, by construction, a sequence of these operators.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True, slots=True)
class GroundOperator:
    """One ground action, e.g. ``name="pick robot egg fridge h2 h1"`` (schema then arguments).

    ``pre_pos`` must hold and ``pre_neg`` must be false when the action starts; ``delete`` is applied
    before ``add`` when it ends.  ``cost`` is the duration in tenths of a second (an integer, as Fast
    Downward requires).
    """

    name: str
    pre_pos: tuple[int, ...]
    pre_neg: tuple[int, ...]
    add: tuple[int, ...]
    delete: tuple[int, ...]
    cost: int

    @property
    def schema(self) -> str:
        return self.name.split(" ", 1)[0]

    @property
    def args(self) -> tuple[str, ...]:
        return tuple(self.name.split(" ")[1:])


@dataclass(frozen=True, slots=True)
class GroundTask:
    """Facts as PDDL atoms (``"(at robot fridge)"``), an initial state, a goal and the operators."""

    facts: tuple[str, ...]
    init: frozenset[int]
    goal_pos: tuple[int, ...]
    goal_neg: tuple[int, ...]
    operators: tuple[GroundOperator, ...]
