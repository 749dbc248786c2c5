"""The env's configuration: one frozen dataclass, validated where it is built.

Every keyword of :func:`dataplan_env.make` that changes the symbolic episode lives here (the human
model and the render mode are not: they do not change what happens, only who acts and what is drawn).
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

from dataplan_env.constants import ACTORS, DEFAULT_CLEARANCE, DEFAULT_HOUSEHOLD, DEFAULT_SETTING
from dataplan_env.errors import BadInputError
from dataplan_env.names import did_you_mean

DEFAULT_TASKS = ("prepare_food/breakfast/boiled_eggs", "serve_drink/juice")
ILLEGAL_ACTION_MODES = ("raise", "wait")
AVOIDANCE_MODES = (True, False, "watch")  # see dataplan_env.sim.avoidance
SIMS = ("symbolic", "mujoco")  # the built-in executors (dataplan_env.sim.registry has them all)
AGENTS = ACTORS
MAX_TICKS = 1_000_000
"""The most ``wait_s`` clock ticks an episode may have (``max_time / wait_s``): bounds a waiting episode."""


class OptionError(BadInputError, ValueError, TypeError):
    """A bad option of :func:`dataplan_env.make` (a wrong value or type); one line naming the option.

    Both a ``ValueError`` and a ``TypeError``, so callers catching either see it.
    """


@dataclass(frozen=True)
class Interrupt:
    """A preference change: at ``time_s`` the human says ``utterance`` and its true tasks become ``tasks``."""

    time_s: float  # [s] from the start of the episode
    utterance: str
    tasks: tuple[str, ...]

    def __post_init__(self) -> None:
        time_s = _real(self.time_s, "interrupt time_s", "a number of seconds >= 0")
        if time_s < 0:
            raise OptionError(f"interrupt time_s must be a number of seconds >= 0, got {self.time_s!r}")
        if not isinstance(self.utterance, str) or not self.utterance.strip():
            raise OptionError(f"interrupt utterance must be a non-empty string, got {self.utterance!r}")
        tasks = _task_ids(self.tasks, f"interrupt at {time_s:g} s: 'tasks'")
        object.__setattr__(self, "time_s", time_s)
        object.__setattr__(self, "tasks", tasks)

    @classmethod
    def coerce(cls, value: Any) -> Interrupt:
        """Accept an :class:`Interrupt`, a ``(time_s, utterance, tasks)`` tuple or a mapping."""
        if isinstance(value, Interrupt):
            return value
        if isinstance(value, Mapping):
            unknown = set(value) - {"time_s", "time", "utterance", "tasks"}
            if unknown:
                raise OptionError(f"unknown interrupt keys {sorted(unknown)}; valid: time_s, utterance, tasks")
            return cls(value.get("time_s", value.get("time")), value.get("utterance"),  # type: ignore[arg-type]
                       value.get("tasks", ()))
        if isinstance(value, tuple | list) and len(value) == 3:
            return cls(value[0], value[1], value[2])  # a bare string for tasks is rejected, not split
        raise OptionError(f"an interrupt is (time_s, utterance, [task ids]), got {_short(value)}")


@dataclass(frozen=True)
class EnvConfig:
    """What decides a symbolic episode.  Times in seconds, rewards per task and per second."""

    household: str = DEFAULT_HOUSEHOLD
    tasks: tuple[str, ...] = DEFAULT_TASKS  # task instance ids (validated against the household)
    scenario: str | None = None
    setting: str = DEFAULT_SETTING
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
    mode: str = "kinematic"  # sim="mujoco": "kinematic" or "hybrid" (checked by the executor)
    failure_source: str = "episode"  # or "physics": the simulator's outcome decides
    camera: str = "overview"  # sim="mujoco" rgb_array camera
    avoidance: bool | str = False  # True: the robot keeps its distance (both sims); "watch": only measured
    clearance: float = DEFAULT_CLEARANCE  # [m] avoidance clearance

    def __post_init__(self) -> None:
        for name in ("household", "setting"):
            if not isinstance(getattr(self, name), str):
                raise OptionError(f"{name} must be a string, got {_short(getattr(self, name))}")
        if self.scenario is not None and not isinstance(self.scenario, str):
            raise OptionError(f"scenario must be a scenario id (a string) or None, got {_short(self.scenario)}")
        object.__setattr__(self, "tasks", _task_ids(self.tasks, "tasks"))
        if self.illegal_action not in ILLEGAL_ACTION_MODES:
            raise OptionError(f"illegal_action must be one of {', '.join(ILLEGAL_ACTION_MODES)}, "
                             f"got {_short(self.illegal_action)}")
        from dataplan_env.sim.registry import executor_names  # SIMS and any executor registered since

        if self.sim not in executor_names():
            raise OptionError(f"unknown sim {_short(self.sim)}.{did_you_mean(self.sim, executor_names())}")
        object.__setattr__(self, "max_time", _positive(self.max_time, "max_time"))
        object.__setattr__(self, "wait_s", _positive(self.wait_s, "wait_s"))
        if self.max_time / self.wait_s > MAX_TICKS:  # else waiting out the horizon takes forever
            raise OptionError(f"max_time / wait_s = {self.max_time / self.wait_s:.3g} clock ticks, more than "
                              f"{MAX_TICKS:.0e}; raise wait_s or lower max_time")
        if self.max_cycles is not None:
            object.__setattr__(self, "max_cycles", _integer(self.max_cycles, "max_cycles", 1, "or None"))
        object.__setattr__(self, "pickup_failures", _integer(self.pickup_failures, "pickup_failures", 0))
        prob = _real(self.pickup_failure_prob, "pickup_failure_prob", "a probability in [0, 1]")
        if not 0.0 <= prob <= 1.0:
            raise OptionError(f"pickup_failure_prob must be a probability in [0, 1], got {prob!r}")
        object.__setattr__(self, "pickup_failure_prob", prob)
        at = self.pickup_failure_at
        if isinstance(at, str | bytes | Mapping) or not isinstance(at, Sequence):
            raise OptionError(f"pickup_failure_at must be a list of attempt numbers >= 1, got {_short(at)}")
        object.__setattr__(self, "pickup_failure_at", tuple(_integer(n, "pickup_failure_at", 1) for n in at))
        object.__setattr__(self, "time_cost", _real(self.time_cost, "time_cost", "a finite number (reward "
                                                                              "per second)"))
        object.__setattr__(self, "starts", _starts(self.starts))
        object.__setattr__(self, "interrupts", self._interrupts())
        if not any(self.avoidance is m or (isinstance(m, str) and self.avoidance == m) for m in AVOIDANCE_MODES) \
                or _real(self.clearance, "clearance", "a distance [m]") <= 0:
            raise OptionError(f"avoidance must be True, False or 'watch' and clearance a distance > 0 m, got "
                              f"avoidance={_short(self.avoidance)}, clearance={_short(self.clearance)}")

    def _interrupts(self) -> tuple[Interrupt, ...]:
        """The interrupts, sorted by time; one at or after ``max_time`` could never happen: rejected."""
        raw = self.interrupts
        if isinstance(raw, str | bytes | Mapping) or not isinstance(raw, Sequence):
            raise OptionError(f"interrupts must be a list of (time_s, utterance, [task ids]), got {_short(raw)}")
        interrupts = tuple(sorted((Interrupt.coerce(i) for i in raw), key=lambda i: i.time_s))
        for i in interrupts:
            if i.time_s >= self.max_time:
                raise OptionError(f"interrupt {_short(i.utterance)} at {i.time_s:g} s is at or after max_time "
                                 f"{self.max_time:g} s, so it would never happen; move it before max_time or "
                                 f"raise max_time")
        return interrupts


def _short(value: object) -> str:
    text = repr(value)
    return text if len(text) <= 80 else text[:77] + "..."


def _real(value: object, name: str, what: str) -> float:
    """A finite real number (Python or NumPy; not a boolean) as a float."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real) or not math.isfinite(float(value)):
        raise OptionError(f"{name} must be {what}, got {_short(value)}")
    return float(value)


def _integer(value: object, name: str, minimum: int, alternative: str = "") -> int:
    """An integer >= ``minimum`` (Python or NumPy; not a boolean, not a float) as an int."""
    if isinstance(value, bool) or not isinstance(value, numbers.Integral) or int(value) < minimum:
        tail = f" {alternative}" if alternative else ""
        raise OptionError(f"{name} must be an integer >= {minimum}{tail}, got {_short(value)}")
    return int(value)


def _positive(value: object, name: str) -> float:
    number = _real(value, name, "a positive number of seconds")
    if number <= 0:
        raise OptionError(f"{name} must be a positive number of seconds, got {_short(value)}")
    return number


def _task_ids(value: object, name: str) -> tuple[str, ...]:
    """A non-empty list or tuple of non-empty task id strings (a dict, a set or a bare string is rejected)."""
    if isinstance(value, str | bytes | Mapping) or not isinstance(value, Sequence) or not value:
        raise OptionError(f"{name} must be a non-empty list of task ids, got {_short(value)}")
    for task in value:
        if not isinstance(task, str) or not task.strip():
            raise OptionError(f"{name} must be a list of task id strings; {_short(task)} is not one "
                             "(see `dataplan tasks`)")
    return tuple(str(t) for t in value)


def _starts(value: object) -> dict[str, str]:
    if value is None:
        return {}
    if not isinstance(value, Mapping):
        raise OptionError(f"starts must be a mapping {{actor: place}}, got {_short(value)}")
    for actor, place in value.items():
        if actor not in AGENTS:
            raise OptionError(f"starts: unknown actor {_short(actor)}.{did_you_mean(actor, AGENTS)}")
        if not isinstance(place, str):
            raise OptionError(f"starts: the start of '{actor}' must be a place name (a string), got {_short(place)}")
    return dict(value)
