"""Robots side by side on the same held-out seeds: random, trained, the open-loop planner and DaTAPlan.

Every robot plays the same episodes (the seed draws the goal's start places and failure probability), on
the sparse, paper-faithful reward.  The learned robot and the random one act once per decision
(``skip_busy=True``, the training env, at most ``max_episode_steps`` decisions); the planner robots read
every cycle's events, so they run cycle by cycle (the 3,600 s clock and the 500-cycle limit bound them).
Both planners plan for the actors :func:`~dataplan_agent.rl.config.planner_actors` names, and DaTAPlan is
told the goal (its anticipator answers the episode's tasks), as the learned robot is.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from dataplan_agent.rl import RLConfigError
from dataplan_agent.rl.config import HELD_OUT_SEED0, TrainConfig, make_env, planner_actors
from dataplan_env.constants import ROBOT

ROBOTS = ("random", "trained", "open-loop", "dataplan")
TRIAL_HEADER = ("robot", "task", "seed", "success", "makespan_s", "episode_return", "decisions", "robot_actions",
                "cpu_s")


def evaluate(robot: str, config: TrainConfig, task: str, seeds: Sequence[int], model: Any = None,
             progress: Callable[[int], None] | None = None) -> list[dict[str, Any]]:
    """One row per seed (:data:`TRIAL_HEADER`) of ``robot`` on ``task`` (``model``: for ``"trained"``)."""
    if robot not in ROBOTS:
        raise RLConfigError(f"unknown robot {robot!r}; choose from {', '.join(ROBOTS)}")
    if robot == "trained" and model is None:
        raise RLConfigError("the trained robot needs a model (MaskablePPO.load of a model.zip)")
    stepwise = robot in ("random", "trained")
    env = make_env(config, tasks=(task,), reward="sparse", skip_busy=stepwise)
    rows = []
    for seed in seeds:
        t0 = time.process_time()
        row = (_run_stepwise(env, robot, seed, model) if stepwise else _run_planner(env, robot, seed, config))
        row.update(robot=robot, task=task, seed=seed, cpu_s=round(time.process_time() - t0, 4))
        rows.append({k: row[k] for k in TRIAL_HEADER})
        if progress is not None:
            progress(1)
    env.close()
    return rows


def _run_stepwise(env: Any, robot: str, seed: int, model: Any) -> dict[str, Any]:
    obs, _ = env.reset(seed=seed)
    raw, rng = env.unwrapped, np.random.default_rng(seed)
    total, decisions, done = 0.0, 0, False
    while not done:
        mask = raw.action_masks()
        if robot == "random":
            action = int(rng.choice(np.flatnonzero(mask)))
        else:
            action = int(model.predict(obs, action_masks=mask, deterministic=True)[0])
        obs, reward, terminated, truncated, _ = env.step(action)
        total, decisions, done = total + float(reward), decisions + 1, terminated or truncated
    return _outcome(raw, total, decisions)


def _run_planner(env: Any, robot: str, seed: int, config: TrainConfig) -> dict[str, Any]:
    from dataplan_env.env.runner import policy_rngs

    env.reset(seed=seed)
    raw = env.unwrapped
    aec = raw.aec
    policy = _planner_robot(robot, aec.config.tasks, planner_actors(config.human))
    policy.reset(policy_rngs(seed)[ROBOT], aec.view(ROBOT))
    total, decisions, done = 0.0, 0, False
    while not done:
        decisions += int(raw.action_masks().sum()) > 1
        action = int(policy.act(aec.observe(ROBOT), aec.infos[ROBOT]))
        _, reward, terminated, truncated, _ = env.step(action)
        total, done = total + float(reward), terminated or truncated
    return _outcome(raw, total, decisions)


def _planner_robot(robot: str, tasks: tuple[str, ...], actors: tuple[str, ...]) -> Any:
    if robot == "open-loop":
        from dataplan_agent.policies.open_loop import OpenLoopRobot

        return OpenLoopRobot(tasks, actors=actors, alias="lama-first")
    from dataplan_agent.bench.h4 import GoalAnticipator
    from dataplan_agent.policies.dataplan import DaTAPlanRobot

    return DaTAPlanRobot(GoalAnticipator(tasks), k=len(tasks), actors=actors, alias="lama-first")


def _outcome(raw: Any, total: float, decisions: int) -> dict[str, Any]:
    episode = raw.aec.episode
    success = bool(episode.all_done and episode.goal_time is not None)
    return {"success": int(success), "makespan_s": round(episode.goal_time, 3) if success else "",
            "episode_return": round(total, 6), "decisions": decisions,
            "robot_actions": sum(1 for e in episode.timeline if e.actor == ROBOT)}


def held_out_seeds(n: int) -> list[int]:
    return [HELD_OUT_SEED0 + i for i in range(n)]


def success_rate(model: Any, config: TrainConfig, seeds: Sequence[int]) -> tuple[float, float]:
    """The trained robot's success share and mean training-reward return over ``seeds`` (tasks drawn)."""
    env = make_env(config)
    raw, wins, returns = env.unwrapped, 0, []
    for seed in seeds:
        obs, _ = env.reset(seed=seed)
        total, done, terminated = 0.0, False, False
        while not done:
            action = int(model.predict(obs, action_masks=raw.action_masks(), deterministic=True)[0])
            obs, reward, terminated, truncated, _ = env.step(action)
            total, done = total + float(reward), terminated or truncated
        wins += int(terminated)
        returns.append(total)
    env.close()
    return wins / len(seeds), float(np.mean(returns))
