"""Run one episode with a policy per agent and summarise it as an :class:`EpisodeRecord`."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from dataplan_env.env.compiled import AGENTS
from dataplan_env.env.episode import Episode
from dataplan_env.env.events import Event
from dataplan_env.env.records import Executed
from dataplan_env.policy import Policy


@dataclass(frozen=True)
class EpisodeRecord:
    """One episode.  Times [s]; ``sum_cost`` is the paper's C(pi), the sum of executed durations."""

    success: bool  # the episode finished: every goal task held and no preference change was still to come
    makespan: float | None  # [s] when it finished (None exactly when success is False)
    sum_cost: float  # [s] sum of the durations of every action started (cut ones up to the end)
    both_busy_s: float  # [s] time both actors were executing an action at once
    human_pickups: int  # pick-up attempts the human started
    pickup_failures: int  # of which failed (outcome model)
    events: tuple[Event, ...]  # failures, conflicts, illegal actions, utterances
    timeline: tuple[Executed, ...]
    time: float  # [s] the clock at the end
    cycles: int
    tasks: tuple[str, ...]  # the human's true tasks at the end
    completed_tasks: tuple[str, ...]
    episode_return: float  # the shared reward summed over the episode
    seed: int | None = None
    extras: Mapping[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        if self.success != (self.makespan is not None):
            raise ValueError(f"inconsistent episode record: success={self.success} with makespan={self.makespan}")

    def as_dict(self) -> dict[str, Any]:
        return {
            "success": self.success, "makespan": self.makespan, "sum_cost": self.sum_cost,
            "both_busy_s": self.both_busy_s, "human_pickups": self.human_pickups,
            "pickup_failures": self.pickup_failures, "events": [e.to_dict() for e in self.events],
            "timeline": [e.as_dict() for e in self.timeline], "time": self.time, "cycles": self.cycles,
            "tasks": list(self.tasks), "completed_tasks": list(self.completed_tasks),
            "episode_return": self.episode_return, "seed": self.seed, **dict(self.extras),
        }


def overlap_s(timeline: Sequence[Executed]) -> float:
    """[s] total time during which both actors were executing (each actor runs one action at a time)."""
    robot = sorted((e.start, e.end) for e in timeline if e.actor == "robot")
    human = sorted((e.start, e.end) for e in timeline if e.actor == "human")
    total, j = 0.0, 0
    for start, end in robot:
        while j < len(human) and human[j][1] <= start:
            j += 1
        k = j
        while k < len(human) and human[k][0] < end:
            total += max(0.0, min(end, human[k][1]) - max(start, human[k][0]))
            k += 1
    return total


def record_of(episode: Episode, episode_return: float = 0.0, seed: int | None = None,
              extras: Mapping[str, Any] | None = None) -> EpisodeRecord:
    timeline = tuple(episode.timeline)
    # success and makespan agree by construction: the goal time is set only when the episode finished
    # (the tasks done with no change of mind pending); all tasks done at a truncation is not a success
    finished = episode.all_done and episode.goal_time is not None
    return EpisodeRecord(
        success=finished, makespan=episode.goal_time if finished else None,
        sum_cost=round(sum(e.end - e.start for e in timeline), 6), both_busy_s=round(overlap_s(timeline), 6),
        human_pickups=episode.human_pickups, pickup_failures=episode.pickup_failures,
        events=tuple(episode.history), timeline=timeline, time=episode.t, cycles=episode.cycle,
        tasks=episode.tasks, completed_tasks=episode.completed, episode_return=episode_return, seed=seed,
        extras=dict(extras or {}))


def run_episode(env: Any, policies: Mapping[str, Policy] | None = None, seed: int | None = 0,
                max_cycles: int | None = None) -> EpisodeRecord:
    """Reset ``env`` (a ``dataplan_env.make`` AEC env) with ``seed`` and run it to its end.

    ``policies`` maps agents to objects with ``reset(rng, env_view)`` and ``act(observation, info)``;
    a missing human uses the env's ``human=`` model, a missing robot waits.  Each policy's generator
    is spawned from ``seed``.  ``max_cycles`` stops early (the record then reports the state so far).
    """
    from dataplan_env.humans.idle import IdleHuman

    if seed is not None and (isinstance(seed, bool) or not isinstance(seed, int | np.integer) or seed < 0):
        raise ValueError(f"seed must be an integer >= 0 or None, got {seed!r}")
    raw = env.unwrapped
    chosen: dict[str, Policy] = dict(policies or {})
    chosen.setdefault("human", raw.human_model if raw.human_model is not None else IdleHuman())
    chosen.setdefault("robot", IdleHuman())
    unknown = set(chosen) - set(AGENTS)
    if unknown:
        raise KeyError(f"policies for unknown agents {sorted(unknown)}; agents: robot, human")
    env.reset(seed=seed)
    for agent, rng in policy_rngs(raw.np_random_seed).items():
        chosen[agent].reset(rng, raw.view(agent))
    total = 0.0
    for agent in env.agent_iter():
        observation, reward, terminated, truncated, info = env.last()
        if agent == "robot":
            total += reward  # the reward is shared: count it once
        if terminated or truncated:
            env.step(None)
            continue
        if max_cycles is not None and raw.episode.cycle >= max_cycles:
            break
        env.step(int(chosen[agent].act(observation, info)))
    return record_of(raw.episode, total, seed)


def policy_rngs(episode_seed: int | None) -> dict[str, np.random.Generator]:
    """The generators the policies of an episode get: one independent stream per agent, derived from
    the episode's seed (the same in :func:`run_episode` and the Gymnasium robot env)."""
    streams = np.random.SeedSequence(episode_seed).spawn(len(AGENTS))
    return {agent: np.random.default_rng(stream) for agent, stream in zip(AGENTS, streams, strict=True)}
