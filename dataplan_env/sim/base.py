"""The simulator seam: what the episode asks of whatever acts its actions out.

The *episode* (:mod:`dataplan_env.env.episode`) owns the symbolic truth: facts, locks, goals,
interrupts, reward and termination.  An *executor* owns the bodies and the clock of each running
action: the episode tells it that an actor starts a ground action at time ``t`` (with the duration the
cost model gives and the outcome the episode's outcome model intends), asks when the next running
action ends, and advances it to a time, getting back the actions that ended there with their outcome.

An executor may end an action *later* than its nominal end (the robot yielding to the human), never
earlier; the episode re-reads :meth:`Executor.next_end` after every start, so an end may be postponed
by an action the other actor starts later.  Outcomes are reported, not applied: the episode applies
effects (``done``) or not (``pickup_failed``).

Implementations: :class:`dataplan_env.sim.symbolic.SymbolicExecutor` (fixed durations, no bodies) and
the MuJoCo embodiment in :mod:`dataplan_env.sim.mujoco`, registered by name in
:mod:`dataplan_env.sim.registry`.  An executor that draws frames also implements :class:`Renders`
(``render_mode="rgb_array"`` shows its frames) and one that films an episode :class:`Records` (videos).
"""

from __future__ import annotations

import os
from enum import StrEnum
from pathlib import Path
from typing import Any, NamedTuple, Protocol, runtime_checkable

import numpy as np

from dataplan_env.plan_channel import SharedPlan
from dataplan_env.symbolic.ground import GroundAction


class Outcome(StrEnum):
    """How an action ended."""

    DONE = "done"  # its effects apply
    PICKUP_FAILED = "pickup_failed"  # a pick-up that did not lift the item: no effects
    CUT = "cut"  # still running when the episode ended (only in the timeline)


class ActionStart(NamedTuple):
    """One action starting: who, what, when, for how long nominally, and what should come of it.

    (Named tuples: the episode creates one per action on its hot path.)"""

    actor: str  # "robot" or "human"
    action: GroundAction
    start: float  # [s]
    nominal_end: float  # [s] start + the cost model's duration (exactly the planner's tenths / 10)
    intended: Outcome  # what the episode's outcome model decided (DONE, or PICKUP_FAILED when injected)


class ActionEnd(NamedTuple):
    """One action that ended at ``end`` [s] with ``outcome``; ``yielded`` [s] = end - nominal end."""

    actor: str
    end: float
    outcome: Outcome
    yielded: float = 0.0


@runtime_checkable
class Executor(Protocol):
    """Acts actions out.  All times in seconds of episode time."""

    def reset(self, seed: int | None, facts: tuple[str, ...], starts: dict[str, str]) -> None:
        """A new episode from ``facts`` (true PDDL atoms) with actors at ``starts`` (actor -> place)."""

    def start(self, start: ActionStart) -> None:
        """``start.actor`` (idle) begins ``start.action`` at ``start.start`` (the current time)."""

    def next_end(self) -> float:
        """The earliest end among running actions [s] (``inf`` when nothing runs)."""

    def end_of(self, actor: str) -> float:
        """When ``actor``'s running action is now expected to end [s] (``inf`` when idle)."""

    def advance(self, t: float) -> list[ActionEnd]:
        """Move every body to time ``t`` (never past :meth:`next_end`) and report the actions that
        ended at ``t``, robot before human."""

    def cut(self, t: float) -> None:
        """The episode ended at ``t``: stop whatever runs (no outcomes)."""

    def poses(self) -> dict[str, Any]:
        """Poses for ``info`` and rendering (empty for an executor without bodies)."""

    def stats(self) -> dict[str, float]:
        """Episode statistics for ``info`` (e.g. ``min_separation`` [m], ``robot_yield_s`` [s])."""

    def close(self) -> None:
        """Release simulator resources (renderers, ...)."""


@runtime_checkable
class ReadsPlan(Protocol):
    """An executor whose robot reads the published joint plan (the human's next walk, reserved)."""

    def plan_published(self, plan: SharedPlan, t: float) -> None:
        """The robot published ``plan`` at ``t`` [s] (:meth:`~dataplan_env.env.episode.Episode.publish_plan`)."""


class ExecutorSettings(Protocol):
    """What an executor factory reads of the env's settings (:class:`~dataplan_env.env.config.EnvConfig`)."""

    @property
    def sim(self) -> str: ...  # the registered executor name
    @property
    def mode(self) -> str: ...  # "kinematic" or "hybrid" (embodiments)
    @property
    def failure_source(self) -> str: ...  # "episode" or "physics" (see dataplan_env.sim.outcomes)
    @property
    def camera(self) -> str: ...
    @property
    def avoidance(self) -> bool | str: ...  # True, False or "watch" (see dataplan_env.sim.avoidance)
    @property
    def clearance(self) -> float: ...  # [m]


@runtime_checkable
class Renders(Protocol):
    """An executor with its own pictures: ``render_mode="rgb_array"`` returns its frames."""

    def render(self, camera: str | None = None) -> np.ndarray:
        """An RGB frame (H, W, 3) uint8 of the current state from ``camera`` (default: the executor's)."""


class FrameRecorder(Protocol):
    """Frames collected while an executor advances (see :class:`Records`)."""

    frames: list[np.ndarray]

    def write(self, path: str | os.PathLike[str], playback_fps: float | None = None) -> Path:
        """Write the frames as a video (``.mp4``) or ``.gif``; returns the path written."""


@runtime_checkable
class Records(Protocol):
    """An executor that films an episode: frames at ``fps`` [1/s of episode time] while advancing."""

    def record(self, fps: float = 10.0, camera: str | None = None) -> FrameRecorder:
        """Start collecting frames; returns the recorder (its first frame is taken at the next reset)."""
