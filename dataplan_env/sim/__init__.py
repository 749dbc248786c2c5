"""Executors behind the simulator seam (:mod:`dataplan_env.sim.base`): ``symbolic`` and ``mujoco``."""

from typing import Any

from dataplan_env.constants import DEFAULT_CLEARANCE
from dataplan_env.sim.base import ActionEnd, ActionStart, Executor, Outcome

__all__ = ["ActionEnd", "ActionStart", "Executor", "Outcome", "make_executor"]


FAILURE_SOURCES = ("episode", "physics")


def make_executor(compiled: Any, config: Any) -> Executor:
    """The executor for ``config.sim`` (``"symbolic"`` or ``"mujoco"``) over ``compiled``'s household.

    Both get the same :class:`~dataplan_env.sim.avoidance.Avoidance` when ``config.avoidance`` is on, so
    they report the same yields.  ``mode`` and ``camera`` only apply to ``sim="mujoco"``.
    """
    from dataplan_env.sim.avoidance import Avoidance

    source = getattr(config, "failure_source", "episode")
    if source not in FAILURE_SOURCES:
        raise ValueError(f"failure_source must be one of {', '.join(FAILURE_SOURCES)}, got {source!r}")
    avoid = bool(getattr(config, "avoidance", False))
    clearance = getattr(config, "clearance", DEFAULT_CLEARANCE)
    if config.sim == "symbolic":
        from dataplan_env.sim.symbolic import SymbolicExecutor

        for name, default in (("mode", "kinematic"), ("camera", "overview")):
            if getattr(config, name, default) != default:
                raise ValueError(f"{name}= applies to sim='mujoco' only (got {name}={getattr(config, name)!r} "
                                 "with sim='symbolic')")
        return SymbolicExecutor(Avoidance(avoid, clearance) if avoid else None, compiled.household)
    from dataplan_env.sim.mujoco.executor import MujocoExecutor, MujocoOptions

    options = MujocoOptions(mode=getattr(config, "mode", "kinematic"), failure_source=source,
                            camera=getattr(config, "camera", "overview"), avoidance=avoid, clearance=clearance)
    return MujocoExecutor(compiled, options)
