"""What each agent observes and is told: the observation vector and the info dict of an episode.

The vector is ``[facts | time | busy | remaining | other's schema one-hot | other's remaining |
utterance slots]`` (see ``HouseholdAEC.observation_layout``).  "Remaining" is the fraction of an action
still to run, measured against the end the executor currently expects (a yielding robot's action
lasts longer than its nominal duration).

The observer reads the episode through :class:`ObservedEpisode` (so it never imports the episode
module) and writes both vectors in place, touching only the features that changed: the facts the
episode reports changed since the last cycle, and the scalar features through ``memoryview`` s of the
buffers (a memoryview item write costs a third of a numpy scalar write).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Protocol

import numpy as np

from dataplan_env.constants import ACTORS
from dataplan_env.env.compiled import AGENTS, Compiled
from dataplan_env.env.config import EnvConfig
from dataplan_env.sim.base import Executor

_PAIRS = (ACTORS, ACTORS[::-1])


class RunningAction(Protocol):
    """What the observer reads of an action in progress."""

    @property
    def action(self) -> int: ...  # internal action id
    @property
    def start(self) -> float: ...  # [s]
    @property
    def end(self) -> float: ...  # [s] the executor's current expected end


class ObservedEpisode(Protocol):
    """What the observer reads of an episode (:class:`~dataplan_env.env.episode.Episode` is one)."""

    @property
    def compiled(self) -> Compiled: ...
    @property
    def config(self) -> EnvConfig: ...
    @property
    def executor(self) -> Executor: ...
    @property
    def t(self) -> float: ...  # [s]
    @property
    def cycle(self) -> int: ...
    @property
    def truth(self) -> np.ndarray: ...
    @property
    def changed_facts(self) -> list[int]: ...  # fact ids set since the cycle began (repeats allowed)
    @property
    def running(self) -> Mapping[str, RunningAction | None]: ...
    @property
    def completed(self) -> tuple[str, ...]: ...
    @property
    def events(self) -> tuple[dict[str, Any], ...]: ...
    @property
    def utterance(self) -> str | None: ...
    @property
    def utterance_slot(self) -> int | None: ...
    @property
    def tasks(self) -> tuple[str, ...]: ...

    def fluents(self) -> tuple[str, ...]: ...

    def mask(self, agent: str) -> np.ndarray: ...

    def action_mask(self, agent: str) -> np.ndarray: ...  # the mask as int8 (0/1)


class Observer:
    """Observation buffers and infos of one :class:`ObservedEpisode`."""

    def __init__(self, episode: ObservedEpisode):
        self.episode = episode
        c = episode.compiled
        n_facts, n_schemas = c.n_facts, len(c.schemas)
        self.i_time, self.i_busy, self.i_remaining = n_facts, n_facts + 1, n_facts + 2
        self.i_other = n_facts + 3
        self.i_other_remaining = self.i_other + n_schemas
        self.i_utterance = self.i_other_remaining + 1
        self.obs_size = self.i_utterance + len(episode.config.interrupts)
        self._obs = {a: np.zeros(self.obs_size, dtype=np.float32) for a in AGENTS}
        self._fact_views = tuple(o[:n_facts] for o in self._obs.values())
        # the same memory as float32 cells (format "f"): cheap item writes
        self._cells: dict[str, Any] = {a: o.data for a, o in self._obs.items()}
        self._action_names = tuple(a.name for a in c.actions)
        self._schema_id = c.schema_id.tolist()
        self._max_time = episode.config.max_time
        self._shown: dict[str, int | None] = {a: None for a in AGENTS}  # schema shown as the other's action
        self.infos: dict[str, dict[str, Any]] = {}
        self._facts_shown: tuple[str, ...] | None = None
        self._slot_shown: int | None = None

    def reset(self) -> None:
        for o in self._obs.values():
            o[:] = 0.0
        self._shown = {a: None for a in AGENTS}
        self._facts_shown, self._slot_shown = None, None

    def observation(self, agent: str) -> dict[str, np.ndarray]:
        """A fresh copy (never aliases the buffers)."""
        return {"observation": self._obs[agent].copy(), "action_mask": self.episode.action_mask(agent).copy()}

    def update(self) -> None:
        """Refresh both observations and infos after the episode's state changed (once per cycle)."""
        e = self.episode
        t, running = e.t, e.running
        facts = e.fluents()
        if facts is not self._facts_shown:  # a new tuple exactly when a fact changed
            truth = e.truth
            if self._facts_shown is None:  # after reset: every fact
                for view in self._fact_views:
                    view[:] = truth
            else:
                robot, human = self._cells["robot"], self._cells["human"]
                for f in e.changed_facts:
                    robot[f] = human[f] = 1.0 if truth.item(f) else 0.0
            self._facts_shown = facts
        slot = e.utterance_slot
        if slot != self._slot_shown:
            for o in self._obs.values():
                o[self.i_utterance: self.obs_size] = 0.0
                if slot is not None:
                    o[self.i_utterance + slot] = 1.0
            self._slot_shown = slot
        time_feature = min(t / self._max_time, 1.0)
        current: dict[str, str | None] = {}
        i_busy, i_remaining, i_other = self.i_busy, self.i_remaining, self.i_other
        for agent, other in _PAIRS:
            o = self._cells[agent]
            o[self.i_time] = time_feature
            r, ro = running[agent], running[other]
            if r is None:
                current[agent] = None
                o[i_busy] = 0.0
                o[i_remaining] = 0.0
            else:
                current[agent] = self._action_names[r.action]
                o[i_busy] = 1.0
                o[i_remaining] = (r.end - t) / (r.end - r.start)
            shown = None if ro is None else self._schema_id[ro.action]
            before = self._shown[agent]
            if shown != before:
                if before is not None:
                    o[i_other + before] = 0.0
                if shown is not None:
                    o[i_other + shown] = 1.0
                self._shown[agent] = shown
            o[self.i_other_remaining] = 0.0 if ro is None else (ro.end - t) / (ro.end - ro.start)
        base = {"time": t, "cycle": e.cycle, "facts": facts, "completed_tasks": e.completed,
                "current_actions": current, "events": e.events, "utterance": e.utterance}
        sim = e.executor.stats()  # empty for the default symbolic executor: its infos stay as they were
        if sim:
            base["sim"] = sim  # e.g. min_separation [m], robot_yield_s [s], pose checks
            poses = e.executor.poses()
            if poses:
                base["poses"] = poses  # robot base/gripper, human root/hand, held items [m]
        self.infos = {"robot": base, "human": dict(base, current_actions=dict(current), tasks=e.tasks)}
