"""Demonstrations: the open-loop planner's episodes as (observation, mask, action, return-to-go) arrays.

The open-loop robot (:class:`~dataplan_agent.policies.open_loop.OpenLoopRobot`) plans once at reset with
Fast Downward and executes its part; it reads every cycle's events, so it runs on the cycle-by-cycle env.
Only *decisions* are kept: cycles where the robot has more than one legal action (while its action runs,
``wait`` is its only choice; the learner's env skips those cycles, ``skip_busy=True``).  The reward of
the skipped cycles is added to the decision before them, so the returns are those the learner sees.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from dataplan_agent.rl.config import TrainConfig, make_env, planner_actors
from dataplan_env.constants import ROBOT


@dataclass(frozen=True)
class Demonstrations:
    observations: np.ndarray  # float32 (n, obs_size)
    masks: np.ndarray  # bool (n, n_actions)
    actions: np.ndarray  # int64 (n,)
    returns: np.ndarray  # float32 (n,) discounted return-to-go from each decision
    episodes: int
    successes: int

    def __len__(self) -> int:
        return len(self.actions)


def collect(config: TrainConfig, episodes: int, seed0: int,
            progress: Callable[[int], None] | None = None) -> Demonstrations:
    """``episodes`` planner episodes with seeds ``seed0, seed0 + 1, ...`` (successful ones only are kept)."""
    from dataplan_agent.policies.open_loop import OpenLoopRobot
    from dataplan_env.env.runner import policy_rngs

    env = make_env(config, skip_busy=False)
    raw = env.unwrapped
    obs_rows: list[np.ndarray] = []
    mask_rows: list[np.ndarray] = []
    action_rows: list[int] = []
    return_rows: list[float] = []
    successes = 0
    for i in range(episodes):
        obs, _ = env.reset(seed=seed0 + i)
        aec = raw.aec
        robot = OpenLoopRobot(aec.config.tasks, actors=planner_actors(config.human), alias="lama-first")
        robot.reset(policy_rngs(seed0 + i)[ROBOT], aec.view(ROBOT))
        episode_obs, episode_masks, episode_actions, rewards = [], [], [], []
        done = False
        while not done:
            mask = raw.action_masks()
            action = int(robot.act(aec.observe(ROBOT), aec.infos[ROBOT]))
            decision = int(mask.sum()) > 1
            if decision:
                episode_obs.append(obs)
                episode_masks.append(mask)
                episode_actions.append(action)
                rewards.append(0.0)
            obs, reward, terminated, truncated, _ = env.step(action)
            if rewards:
                rewards[-1] += float(reward)
            done = terminated or truncated
        if terminated:  # a demonstration that failed teaches nothing
            successes += 1
            obs_rows += episode_obs
            mask_rows += episode_masks
            action_rows += episode_actions
            return_rows += discounted(rewards, config.gamma)
        if progress is not None:
            progress(1)
    env.close()
    n_actions = raw.action_space.n
    return Demonstrations(
        np.asarray(obs_rows, dtype=np.float32).reshape(len(action_rows), -1),
        np.asarray(mask_rows, dtype=bool).reshape(len(action_rows), n_actions),
        np.asarray(action_rows, dtype=np.int64), np.asarray(return_rows, dtype=np.float32), episodes, successes)


def discounted(rewards: list[float], gamma: float) -> list[float]:
    """The discounted return-to-go of each step: ``G_t = r_t + gamma * G_{t+1}``."""
    out, total = [0.0] * len(rewards), 0.0
    for t in range(len(rewards) - 1, -1, -1):
        total = rewards[t] + gamma * total
        out[t] = total
    return out
