"""Behaviour cloning of a MaskablePPO policy on planner demonstrations (a few lines of torch).

The actor learns the planner's action by masked cross-entropy (the log-likelihood under the masked
distribution, as PPO samples it) and the critic the demonstrations' return-to-go, so PPO fine-tuning
starts from a policy that already succeeds and a value function that already fits it.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from dataplan_agent.rl.demos import Demonstrations


def clone(policy: Any, data: Demonstrations, *, epochs: int, batch: int, lr: float, seed: int,
          on_epoch: Callable[[int, float, float], None] | None = None) -> float:
    """Train ``policy`` (a MaskableActorCriticPolicy) for ``epochs``; returns the final training accuracy.

    ``on_epoch(epoch, loss, accuracy)`` after each epoch (accuracy: the masked argmax equals the planner's
    action, on the training set).
    """
    import torch

    if len(data) == 0:
        raise ValueError("no demonstrations to clone (every planner episode failed)")
    device = policy.device
    obs = torch.as_tensor(data.observations, device=device)
    masks = torch.as_tensor(data.masks, device=device)
    actions = torch.as_tensor(data.actions, device=device)
    returns = torch.as_tensor(data.returns, device=device)
    optimiser = torch.optim.Adam(policy.parameters(), lr=lr)
    rng = np.random.default_rng(seed)
    accuracy = 0.0
    for epoch in range(1, epochs + 1):
        policy.set_training_mode(True)
        order = torch.as_tensor(rng.permutation(len(data)), device=device)
        total = 0.0
        for start in range(0, len(data), batch):
            idx = order[start: start + batch]
            values, log_prob, _ = policy.evaluate_actions(obs[idx], actions[idx], action_masks=masks[idx])
            loss = -log_prob.mean() + 0.5 * torch.nn.functional.mse_loss(values.flatten(), returns[idx])
            optimiser.zero_grad()
            loss.backward()
            optimiser.step()
            total += loss.item() * len(idx)
        accuracy = agreement(policy, data)
        if on_epoch is not None:
            on_epoch(epoch, total / len(data), accuracy)
    policy.set_training_mode(False)
    return accuracy


def agreement(policy: Any, data: Demonstrations) -> float:
    """The share of decisions where the policy's masked argmax is the planner's action."""
    import torch

    policy.set_training_mode(False)
    with torch.no_grad():
        obs = torch.as_tensor(data.observations, device=policy.device)
        chosen = policy.get_distribution(obs, action_masks=data.masks).get_actions(deterministic=True)
    return float((chosen.cpu().numpy() == data.actions).mean())
