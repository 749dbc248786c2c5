"""The outcome of one planner call: :class:`PlanStatus` and the immutable :class:`PlanResult`."""

from __future__ import annotations

from dataclasses import dataclass
from enum import Enum

__all__ = ["PlanResult", "PlanStatus"]


class PlanStatus(str, Enum):
    """How a planner call ended.

    * ``solved``: a plan was found (for anytime ``lama``, possibly cut short by the time limit: the
      best plan found so far is returned).
    * ``unsolvable``: no plan exists (proved by the search or by a cheap pre-check), or the search
      space was exhausted without one.
    * ``timeout``: the time limit ran out before any plan was found.
    * ``error``: anything else (bad input, out of memory, crash); ``message`` says what and how to fix.
    """

    SOLVED = "solved"
    UNSOLVABLE = "unsolvable"
    TIMEOUT = "timeout"
    ERROR = "error"

    def __str__(self) -> str:
        return self.value


@dataclass(frozen=True, slots=True)
class PlanResult:
    """Result of a planner call.  Never raised; inspect :attr:`status` / :attr:`solved`.

    Attributes:
        status: how the call ended.
        steps: operator names in plan order (``("pick robot egg fridge h2 h1", ...)``); empty unless solved.
        cost: total plan cost in tenths of a second (the operators' integer costs), ``None`` unless solved.
        translate_s: seconds spent producing the SAS task (our own ``write_sas`` on the ground-task
            route, ``0.0`` when SAS text was handed in, Fast Downward's translator on the PDDL route).
        search_s: wall-clock seconds of the search process.
        total_s: wall-clock seconds of the whole call (including temp files and parsing).
        operators: number of ground operators handed to the search (after static pruning).
        alias: the search configuration, ``"lama-first"`` or ``"lama"``.
        message: empty when solved cleanly; otherwise a human-readable reason with a hint how to fix it
            (e.g. raise ``--time-limit``).
        exit_code: the search's (or driver's) exit code, ``None`` if it never ran or was killed.
        first_plan_s: seconds from the search's start to its first plan (its own log), ``None`` if unknown.
        first_cost: the first plan's cost (tenths), ``None`` unless solved.
        plans: how many plans the search wrote (anytime LAMA: one per improvement).
        earlier: the plans before the last one, as (steps, cost), in the order written (an earlier plan
            can be the better one once detours are eliminated).
    """

    status: PlanStatus
    steps: tuple[str, ...]
    cost: int | None
    translate_s: float
    search_s: float
    total_s: float
    operators: int
    alias: str
    message: str = ""
    exit_code: int | None = None
    first_plan_s: float | None = None
    first_cost: int | None = None
    plans: int = 0
    earlier: tuple[tuple[tuple[str, ...], int], ...] = ()

    @property
    def solved(self) -> bool:
        """True iff a plan was found (``status is PlanStatus.SOLVED``)."""
        return self.status is PlanStatus.SOLVED
