"""Executors behind the simulator seam (:mod:`dataplan_env.sim.base`): ``symbolic`` and ``mujoco``."""

from dataplan_env.sim.base import ActionEnd, ActionStart, Executor, Outcome

__all__ = ["ActionEnd", "ActionStart", "Executor", "Outcome"]
