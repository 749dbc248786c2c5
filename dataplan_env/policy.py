"""The policy protocol: what drives an agent of the env, robot or human, scripted or learned.

A policy is two methods::

    class MyPolicy:
        def reset(self, rng: np.random.Generator, env_view: EnvView) -> None: ...
        def act(self, observation: dict, info: dict) -> int: ...

``reset`` is called after every ``env.reset`` with a generator seeded from the episode seed and the
agent's :class:`~dataplan_env.env.view.EnvView` (static description, action vocabulary, the shared
plan channel).  ``act`` is called once per cycle, also while the agent is busy (its mask then allows
only ``wait``, index 0), so that it sees every cycle's ``info["events"]``; it returns an action index.
The scripted humans (:mod:`dataplan_env.humans`) and the robots of :mod:`dataplan_agent` implement it,
and :func:`dataplan_env.env.runner.run_episode` runs any pair of them.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, Protocol, runtime_checkable

import numpy as np

if TYPE_CHECKING:
    from dataplan_env.env.view import EnvView


@runtime_checkable
class Policy(Protocol):
    def reset(self, rng: np.random.Generator, env_view: EnvView) -> None: ...

    def act(self, observation: dict[str, np.ndarray], info: dict[str, Any]) -> int: ...
