"""Executors behind the simulator seam (:mod:`dataplan_env.sim.base`): ``symbolic`` and ``mujoco``."""

from typing import Any

from dataplan_env.sim.base import ActionEnd, ActionStart, Executor, Outcome

__all__ = ["ActionEnd", "ActionStart", "Executor", "Outcome", "make_executor"]


def make_executor(compiled: Any, config: Any) -> Executor:
    """The executor for ``config.sim`` (``"symbolic"`` or ``"mujoco"``) over ``compiled``'s household."""
    if config.sim == "symbolic":
        from dataplan_env.sim.symbolic import SymbolicExecutor

        return SymbolicExecutor()
    raise NotImplementedError("sim='mujoco': the MuJoCo embodiment plugs in next; use sim='symbolic'")
