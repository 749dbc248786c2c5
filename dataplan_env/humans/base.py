"""The human-model protocol, and the registry of scripted humans by name.

A human model (or any policy, for either agent) is two methods::

    class MyHuman:
        def reset(self, rng: np.random.Generator, env_view: EnvView) -> None: ...
        def act(self, observation: dict, info: dict) -> int: ...

``reset`` is called after every ``env.reset`` with a generator seeded from the episode seed and the
agent's :class:`~dataplan_env.env.view.EnvView` (static description, action vocabulary, the shared
plan channel).  ``act`` is called once per cycle, also while the agent is busy (its mask then allows
only ``wait``, index 0), so that it sees every cycle's ``info["events"]``.  It returns an action
index; the human's info also carries its true current ``tasks``, which the robot never sees.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any, Protocol, runtime_checkable

import numpy as np

from dataplan_env.names import did_you_mean

if TYPE_CHECKING:
    from dataplan_env.env.view import EnvView

HUMAN_MODELS = {
    "plan-following": "dataplan_env.humans.plan_following:PlanFollowingHuman",
    "independent": "dataplan_env.humans.independent:IndependentHuman",
    "random": "dataplan_env.humans.random:RandomHuman",
    "idle": "dataplan_env.humans.idle:IdleHuman",
}
"""Registered names -> ``module:class`` (imported when first used)."""


@runtime_checkable
class HumanModel(Protocol):
    def reset(self, rng: np.random.Generator, env_view: EnvView) -> None: ...

    def act(self, observation: dict[str, np.ndarray], info: dict[str, Any]) -> int: ...


def human_class(name: str) -> type:
    if name not in HUMAN_MODELS:
        raise ValueError(f"unknown human model '{name}'.{did_you_mean(name, HUMAN_MODELS)} "
                         "Or pass an object with reset(rng, env_view) and act(observation, info).")
    module, cls = HUMAN_MODELS[name].split(":")
    return getattr(importlib.import_module(module), cls)


def make_human(spec: str | HumanModel, **kwargs: Any) -> HumanModel:
    """A human model from a registered name (with constructor ``kwargs``) or an object (returned as is)."""
    if isinstance(spec, str):
        return human_class(spec)(**kwargs)
    if kwargs:
        raise TypeError("keyword arguments configure a registered human model; got an object and "
                        f"{', '.join(sorted(kwargs))}")
    if not isinstance(spec, HumanModel):
        raise TypeError(f"a human model needs reset(rng, env_view) and act(observation, info); got "
                        f"{type(spec).__name__}. Registered names: {', '.join(HUMAN_MODELS)}")
    return spec
