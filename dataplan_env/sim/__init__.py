"""Executors behind the simulator seam (:mod:`dataplan_env.sim.base`), registered by name in
:mod:`dataplan_env.sim.registry`: ``symbolic`` and ``mujoco``."""

from dataplan_env.sim.base import (
           ActionEnd,
           ActionStart,
           Executor,
           ExecutorSettings,
           Outcome,
           Records,
           Renders,
)
from dataplan_env.sim.outcomes import FAILURE_SOURCES
from dataplan_env.sim.registry import executor_names, make_executor, register_executor

__all__ = ["FAILURE_SOURCES", "ActionEnd", "ActionStart", "Executor", "ExecutorSettings", "Outcome", "Records",
           "Renders", "executor_names", "make_executor", "register_executor"]
