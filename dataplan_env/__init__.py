"""dataplan_env: the DaTAPlan household as a PettingZoo AEC environment.

``dataplan_env.make("household-v0")`` builds the env (PettingZoo and Gymnasium are imported then, not
when this package is imported).  The single-agent Gymnasium robot env is registered as
``dataplan_env/HouseholdRobot-v0`` when :mod:`dataplan_env.wrappers` is imported, which this package
does for you if Gymnasium is already imported; otherwise use
``gymnasium.make("dataplan_env.wrappers:dataplan_env/HouseholdRobot-v0")``.
"""

from __future__ import annotations

import importlib
import sys
from typing import Any

from dataplan_env.env.registry import ENV_IDS, MAKE_KWARGS, env_id_for, make, make_raw

_LAZY = {
    "HUMAN_MODELS": "dataplan_env.humans.base",
    "make_human": "dataplan_env.humans.base",
    "run_episode": "dataplan_env.env.runner",
    "EpisodeRecord": "dataplan_env.env.runner",
    "HouseholdRobotEnv": "dataplan_env.wrappers",
    "parallel_env": "dataplan_env.wrappers",
    "IllegalActionError": "dataplan_env.env.aec",
    "Interrupt": "dataplan_env.env.config",
    "Policy": "dataplan_env.policy",
}

__all__ = [
    "ENV_IDS",
    "HUMAN_MODELS",
    "MAKE_KWARGS",
    "EpisodeRecord",
    "HouseholdRobotEnv",
    "IllegalActionError",
    "Interrupt",
    "Policy",
    "env_id_for",
    "make",
    "make_human",
    "make_raw",
    "parallel_env",
    "run_episode",
]


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        return getattr(importlib.import_module(_LAZY[name]), name)
    raise AttributeError(f"module 'dataplan_env' has no attribute '{name}'")


if "gymnasium" in sys.modules:  # register the Gymnasium robot env when Gymnasium is already loaded
    importlib.import_module("dataplan_env.wrappers")
