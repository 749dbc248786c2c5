"""Executors by name: ``make(..., sim=NAME)`` looks ``NAME`` up here.

An executor is added with one call, from the module that defines it (import that module before
``make``)::

    from dataplan_env.sim.registry import register_executor

    def make_tiny(compiled: Compiled, settings: ExecutorSettings) -> Executor:
        return TinyExecutor(compiled.household)

    register_executor("tiny", make_tiny)

Every factory has the same signature: the episode's static tables and its settings (an
:class:`~dataplan_env.env.config.EnvConfig`, read through :class:`~dataplan_env.sim.base.ExecutorSettings`).
The built-in ones are ``symbolic`` and ``mujoco`` (whose MuJoCo imports happen only when it is built).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING

from dataplan_env.names import did_you_mean
from dataplan_env.sim.base import Executor, ExecutorSettings
from dataplan_env.sim.outcomes import FAILURE_SOURCES

if TYPE_CHECKING:
    from dataplan_env.env.compiled import Compiled

ExecutorFactory = Callable[["Compiled", ExecutorSettings], Executor]
"""Builds the executor of one env from its static tables and settings."""

_FACTORIES: dict[str, ExecutorFactory] = {}


def register_executor(name: str, factory: ExecutorFactory, *, replace: bool = False) -> None:
    """Make ``factory`` the executor of ``make(..., sim=name)``; ``replace=True`` to overwrite a name."""
    if not isinstance(name, str) or not name.strip():
        raise ValueError(f"an executor name is a non-empty string, got {name!r}")
    if not callable(factory):
        raise TypeError(f"executor '{name}': the factory must be callable (compiled, settings) -> Executor, "
                        f"got {type(factory).__name__}")
    if name in _FACTORIES and not replace:
        raise ValueError(f"an executor named '{name}' is already registered; pass replace=True to overwrite it")
    _FACTORIES[name] = factory


def unregister_executor(name: str) -> None:
    """Remove ``name`` (tests use it to clean up); unknown names raise with the registered ones."""
    executor_factory(name)
    del _FACTORIES[name]


def executor_names() -> tuple[str, ...]:
    """The registered executor names, in registration order (the built-in ones first)."""
    return tuple(_FACTORIES)


def executor_factory(name: str) -> ExecutorFactory:
    found = _FACTORIES.get(name)
    if found is None:
        raise ValueError(f"unknown sim {name!r}.{did_you_mean(name, _FACTORIES, 'Registered executors')} "
                         "Add one with dataplan_env.sim.registry.register_executor(name, factory)")
    return found


def make_executor(compiled: Compiled, settings: ExecutorSettings) -> Executor:
    """The executor registered as ``settings.sim``, built over ``compiled``'s household."""
    factory = executor_factory(settings.sim)
    if settings.failure_source not in FAILURE_SOURCES:
        raise ValueError(f"failure_source must be one of {', '.join(FAILURE_SOURCES)}, "
                         f"got {settings.failure_source!r}")
    return factory(compiled, settings)


def _symbolic(compiled: Compiled, settings: ExecutorSettings) -> Executor:
    from dataplan_env.sim.symbolic import SymbolicExecutor

    for name, default in (("mode", "kinematic"), ("camera", "overview")):
        if getattr(settings, name) != default:
            raise ValueError(f"{name}= applies to sim='mujoco' only (got {name}={getattr(settings, name)!r} "
                             "with sim='symbolic')")
    if not settings.avoidance:
        return SymbolicExecutor(None, compiled.household)
    from dataplan_env.sim.avoidance_setup import avoidance_for  # path geometry: imported only when asked for

    return SymbolicExecutor(avoidance_for(compiled.household, settings.avoidance, settings.clearance),
                            compiled.household)


def _mujoco(compiled: Compiled, settings: ExecutorSettings) -> Executor:
    from dataplan_env.sim.mujoco.executor import MujocoExecutor, MujocoOptions

    options = MujocoOptions(mode=settings.mode, failure_source=settings.failure_source, camera=settings.camera,
                            avoidance=settings.avoidance, clearance=settings.clearance)
    return MujocoExecutor(compiled, options)


register_executor("symbolic", _symbolic)
register_executor("mujoco", _mujoco)

__all__ = ["ExecutorFactory", "executor_factory", "executor_names", "make_executor", "register_executor",
           "unregister_executor"]
