"""dataplan_env: the DaTAPlan household as a PettingZoo AEC environment.

``dataplan_env.make("household-v0")`` builds the env (PettingZoo and Gymnasium are imported then, not
when this package is imported).  ``import dataplan_env`` registers the Gymnasium robot ids
(:data:`dataplan_env.env.registry.GYM_IDS`, e.g. ``dataplan_env/HouseholdRobot-v0``) in either import
order: at once when Gymnasium is already imported, otherwise the moment Gymnasium finishes importing
(so ``import dataplan_env`` stays light and ``gym.register_envs(dataplan_env)`` works).
"""

from __future__ import annotations

import importlib
import importlib.abc
import importlib.machinery
import importlib.util
import sys
from typing import Any

from dataplan_env.env.registry import (
    ENV_IDS,
    GYM_IDS,
    MAKE_KWARGS,
    env_id_for,
    make,
    make_raw,
    register_gymnasium,
)

_LAZY = {
    "HUMAN_MODELS": "dataplan_env.humans.base",
    "make_human": "dataplan_env.humans.base",
    "run_episode": "dataplan_env.env.runner",
    "EpisodeRecord": "dataplan_env.env.runner",
    "HouseholdRobotEnv": "dataplan_env.wrappers",
    "parallel_env": "dataplan_env.wrappers",
    "padded_parallel_env": "dataplan_env.padded",
    "IllegalActionError": "dataplan_env.env.aec",
    "Interrupt": "dataplan_env.env.config",
    "Policy": "dataplan_env.policy",
}

__all__ = [
    "ENV_IDS",
    "GYM_IDS",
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
    "padded_parallel_env",
    "parallel_env",
    "run_episode",
]


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        return getattr(importlib.import_module(_LAZY[name]), name)
    raise AttributeError(f"module 'dataplan_env' has no attribute '{name}'")


class _RegisterAfterGymnasium(importlib.abc.MetaPathFinder):
    """Finds ``gymnasium`` as usual and registers the robot ids once its import has finished."""

    def find_spec(self, name: str, path: Any = None, target: Any = None) -> importlib.machinery.ModuleSpec | None:
        if name != "gymnasium":
            return None
        sys.meta_path.remove(self)
        spec = importlib.util.find_spec(name)  # whichever finder would have found it (self removed: once)
        if spec is not None and spec.loader is not None:
            spec.loader = _ThenRegister(spec.loader)
        return spec


class _ThenRegister(importlib.abc.Loader):
    """Gymnasium's own loader, followed by :func:`register_gymnasium`."""

    def __init__(self, loader: Any):
        self._loader = loader

    def create_module(self, spec: importlib.machinery.ModuleSpec) -> Any:
        return self._loader.create_module(spec)

    def exec_module(self, module: Any) -> None:
        self._loader.exec_module(module)
        register_gymnasium()

    def __getattr__(self, name: str) -> Any:  # resource readers, get_source, is_package...
        return getattr(self._loader, name)


if "gymnasium" in sys.modules:
    register_gymnasium()
elif not any(isinstance(f, _RegisterAfterGymnasium) for f in sys.meta_path):
    sys.meta_path.insert(0, _RegisterAfterGymnasium())
