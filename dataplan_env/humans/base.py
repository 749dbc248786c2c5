"""The scripted humans by name, behind the :class:`~dataplan_env.policy.Policy` protocol.

Any policy can drive the human (or the robot): two methods, ``reset(rng, env_view)`` and
``act(observation, info)`` (see :mod:`dataplan_env.policy`).  The human's info also carries its true
current ``tasks``, which the robot never sees.
"""

from __future__ import annotations

import importlib
from typing import Any

from dataplan_env.names import did_you_mean
from dataplan_env.policy import Policy

HUMAN_MODELS = {
    "plan-following": "dataplan_env.humans.plan_following:PlanFollowingHuman",
    "independent": "dataplan_env.humans.independent:IndependentHuman",
    "collaborative": "dataplan_env.humans.collaborative:CollaborativeHuman",
    "random": "dataplan_env.humans.random:RandomHuman",
    "idle": "dataplan_env.humans.idle:IdleHuman",
}
"""Registered names -> ``module:class`` (imported when first used)."""


def human_class(name: str) -> type:
    if name not in HUMAN_MODELS:
        raise ValueError(f"unknown human model '{name}'.{did_you_mean(name, HUMAN_MODELS)} "
                         "Or pass an object with reset(rng, env_view) and act(observation, info).")
    module, cls = HUMAN_MODELS[name].split(":")
    return getattr(importlib.import_module(module), cls)


def make_human(spec: str | Policy, **kwargs: Any) -> Policy:
    """A human model from a registered name (with constructor ``kwargs``) or an object (returned as is)."""
    if isinstance(spec, str):
        return human_class(spec)(**kwargs)
    if kwargs:
        raise TypeError("keyword arguments configure a registered human model; got an object and "
                        f"{', '.join(sorted(kwargs))}")
    if not isinstance(spec, Policy):
        raise TypeError(f"a human model needs reset(rng, env_view) and act(observation, info); got "
                        f"{type(spec).__name__}. Registered names: {', '.join(HUMAN_MODELS)}")
    return spec
