"""The env's configuration: one frozen dataclass, validated where it is built.

Every keyword of :func:`dataplan_env.make` that changes the symbolic episode lives here (the human
model and the render mode are not: they do not change what happens, only who acts and what is drawn).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from dataplan_env.names import did_you_mean

DEFAULT_TASKS = ("prepare_food/breakfast/boiled_eggs", "serve_drink/juice")
ILLEGAL_ACTION_MODES = ("raise", "wait")
SIMS = ("symbolic", "mujoco")
AGENTS = ("robot", "human")


@dataclass(frozen=True)
class Interrupt:
    """A preference change: at ``time_s`` the human says ``utterance`` and its true tasks become ``tasks``."""

    time_s: float  # [s] from the start of the episode
    utterance: str
    tasks: tuple[str, ...]

    def __post_init__(self) -> None:
        if not (isinstance(self.time_s, int | float) and math.isfinite(self.time_s) and self.time_s >= 0):
            raise ValueError(f"interrupt time must be a number of seconds >= 0, got {self.time_s!r}")
        if not isinstance(self.utterance, str) or not self.utterance.strip():
            raise ValueError(f"interrupt utterance must be a non-empty string, got {self.utterance!r}")
        if isinstance(self.tasks, str) or not self.tasks:
            raise ValueError(f"interrupt at {self.time_s} s: 'tasks' must be a non-empty list of task ids, "
                             f"got {self.tasks!r}")
        object.__setattr__(self, "time_s", float(self.time_s))
        object.__setattr__(self, "tasks", tuple(self.tasks))

    @classmethod
    def coerce(cls, value: Any) -> Interrupt:
        """Accept an :class:`Interrupt`, a ``(time_s, utterance, tasks)`` tuple or a mapping."""
        if isinstance(value, Interrupt):
            return value
        if isinstance(value, Mapping):
            unknown = set(value) - {"time_s", "time", "utterance", "tasks"}
            if unknown:
                raise ValueError(f"unknown interrupt keys {sorted(unknown)}; valid: time_s, utterance, tasks")
            return cls(value.get("time_s", value.get("time")), value.get("utterance"),  # type: ignore[arg-type]
                       value.get("tasks", ()))
        if isinstance(value, tuple | list) and len(value) == 3:
            return cls(value[0], value[1], value[2])  # a bare string for tasks is rejected, not split
        raise ValueError(f"an interrupt is (time_s, utterance, [task ids]), got {value!r}")


@dataclass(frozen=True)
class EnvConfig:
    """What decides a symbolic episode.  Times in seconds, rewards per task and per second."""

    household: str = "household-1"
    tasks: tuple[str, ...] = DEFAULT_TASKS  # task instance ids (validated against the household)
    scenario: str | None = None
    setting: str = "HFAS"
    max_time: float = 3600.0  # [s] truncation
    max_cycles: int | None = None  # truncation after this many cycles (both agents stepped once)
    pickup_failures: int = 0  # the human's first K pick-up attempts fail
    pickup_failure_prob: float = 0.0  # each human pick-up attempt fails with this probability (seeded)
    pickup_failure_at: tuple[int, ...] = ()  # these human pick-up attempts (1 = the first) fail
    interrupts: tuple[Interrupt, ...] = ()
    illegal_action: str = "raise"
    time_cost: float = 0.001  # reward per second elapsed (subtracted)
    starts: Mapping[str, str] = field(default_factory=dict)  # actor -> start place
    wait_s: float = 1.0  # [s] the clock tick when both actors wait and nothing runs
    sim: str = "symbolic"

    def __post_init__(self) -> None:
        if isinstance(self.tasks, str) or not self.tasks:
            raise ValueError(f"tasks must be a non-empty list of task ids, got {self.tasks!r}")
        object.__setattr__(self, "tasks", tuple(self.tasks))
        object.__setattr__(self, "interrupts",
                           tuple(sorted((Interrupt.coerce(i) for i in self.interrupts), key=lambda i: i.time_s)))
        object.__setattr__(self, "starts", dict(self.starts or {}))
        if self.illegal_action not in ILLEGAL_ACTION_MODES:
            raise ValueError(f"illegal_action must be one of {', '.join(ILLEGAL_ACTION_MODES)}, "
                             f"got {self.illegal_action!r}")
        if self.sim not in SIMS:
            raise ValueError(f"unknown sim '{self.sim}'.{did_you_mean(str(self.sim), SIMS)}")
        _positive(self.max_time, "max_time")
        _positive(self.wait_s, "wait_s")
        if self.max_cycles is not None and (not isinstance(self.max_cycles, int) or self.max_cycles < 1):
            raise ValueError(f"max_cycles must be a positive integer or None, got {self.max_cycles!r}")
        if not isinstance(self.pickup_failures, int) or self.pickup_failures < 0:
            raise ValueError(f"pickup_failures must be an integer >= 0, got {self.pickup_failures!r}")
        object.__setattr__(self, "pickup_failure_at", tuple(self.pickup_failure_at))
        if any(isinstance(n, bool) or not isinstance(n, int) or n < 1 for n in self.pickup_failure_at):
            raise ValueError(f"pickup_failure_at must be attempt numbers >= 1, got {self.pickup_failure_at!r}")
        if not (isinstance(self.pickup_failure_prob, int | float) and 0.0 <= self.pickup_failure_prob <= 1.0):
            raise ValueError(f"pickup_failure_prob must be in [0, 1], got {self.pickup_failure_prob!r}")
        if not (isinstance(self.time_cost, int | float) and math.isfinite(self.time_cost)):
            raise ValueError(f"time_cost must be a finite number (reward per second), got {self.time_cost!r}")
        for actor in self.starts:
            if actor not in AGENTS:
                raise ValueError(f"starts: unknown actor '{actor}'.{did_you_mean(actor, AGENTS)}")


def _positive(value: object, name: str) -> None:
    if not (isinstance(value, int | float) and math.isfinite(value) and value > 0):
        raise ValueError(f"{name} must be a positive number of seconds, got {value!r}")
