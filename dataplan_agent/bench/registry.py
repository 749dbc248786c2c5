"""The registered benchmarks, in the order ``bench all`` runs them and the report shows them.

A benchmark is registered by name, with its one-line help and where it is declared: the module whose
``BENCHMARK`` it is (``"module:NAME"`` for another attribute) (imported only when it is used, so that ``dataplan plan`` does not pay for every
benchmark's imports), or the :class:`~dataplan_agent.bench.protocol.Benchmark` value itself. Adding a
benchmark is one new module (see ``docs/benchmarks.md``) plus one :func:`register` line below.
"""

from __future__ import annotations

import importlib
from collections.abc import Iterator
from dataclasses import dataclass

from dataplan_agent.bench.protocol import Benchmark

__all__ = ["BENCHMARKS", "Registry", "register"]


@dataclass
class _Entry:
    help: str
    cli: bool  # has `dataplan bench NAME` (its declaration has add_arguments)
    source: str | Benchmark  # "module" or "module:ATTRIBUTE", or the declaration


class Registry:
    """Benchmarks by name, in registration order; a module is imported when its benchmark is first read."""

    def __init__(self) -> None:
        self._entries: dict[str, _Entry] = {}

    def register(self, name: str, help: str, source: str | Benchmark, *, cli: bool = True) -> None:
        """Add ``name`` (declared by module ``source``'s ``BENCHMARK``, or ``source`` itself) at the end;
        ``cli=False`` for one without a ``dataplan bench NAME`` sub-command (only part of ``bench all``)."""
        if name in self._entries:
            raise ValueError(f"a benchmark named '{name}' is already registered; choose another name")
        if isinstance(source, Benchmark) and source.name != name:
            raise ValueError(f"benchmark '{source.name}' registered as '{name}'; use its own name")
        self._entries[name] = _Entry(help, cli, source)

    def unregister(self, name: str) -> None:
        """Remove ``name`` (for tests and examples that register a benchmark of their own)."""
        self._entries.pop(self._known(name))

    def names(self) -> tuple[str, ...]:
        return tuple(self._entries)

    def commands(self) -> tuple[str, ...]:
        """The names with a ``dataplan bench NAME`` sub-command, in order (without importing them)."""
        return tuple(name for name, entry in self._entries.items() if entry.cli)

    def help(self, name: str) -> str:
        """The one-line help of ``name`` (without importing its module)."""
        return self._entries[self._known(name)].help

    def __getitem__(self, name: str) -> Benchmark:
        entry = self._entries[self._known(name)]
        if isinstance(entry.source, str):
            module, _, attribute = entry.source.partition(":")
            declared = getattr(importlib.import_module(module), attribute or "BENCHMARK", None)
            if not isinstance(declared, Benchmark) or declared.name != name:
                raise TypeError(f"{module}.{attribute or 'BENCHMARK'} is not the Benchmark '{name}'; declare "
                                f"BENCHMARK = Benchmark(name='{name}', ...) at the end of the module")
            entry.source = declared
        if entry.cli != (entry.source.add_arguments is not None):
            raise TypeError(f"benchmark '{name}' is registered with cli={entry.cli} but its declaration "
                            f"{'lacks' if entry.cli else 'has'} add_arguments; make the two agree")
        return entry.source

    def __iter__(self) -> Iterator[Benchmark]:
        return (self[name] for name in self._entries)

    def __contains__(self, name: object) -> bool:
        return name in self._entries

    def __len__(self) -> int:
        return len(self._entries)

    def _known(self, name: str) -> str:
        if name not in self._entries:
            from dataplan_env.names import did_you_mean

            raise KeyError(f"unknown benchmark '{name}'.{did_you_mean(name, self._entries)}")
        return name


BENCHMARKS = Registry()
register = BENCHMARKS.register

register("h1", "H1: anticipation overlap with the expected tasks (or score recorded responses)",
         "dataplan_agent.bench.h1_cli")
register("h2", "H2: execution cost, plan length, makespan, anticipating 0-4 tasks", "dataplan_agent.bench.h2")
register("h3", "H3: zeta, makespan with collaboration / without, 16 initial conditions", "dataplan_agent.bench.h3")
register("h4", "H4: adaptation to failed human pick-ups vs the paper's non-adaptive agent",
         "dataplan_agent.bench.h4")
register("preference", "preference change: re-anticipation overlap (first and last) and the revised goal",
         "dataplan_agent.bench.preference")
register("preference_anticipation", "re-anticipation overlap after a preference change (H1's sweep)",
         "dataplan_agent.bench.preference:ANTICIPATION", cli=False)
register("collision", "collision avoidance: potential collisions and whether the robot keeps its distance",
         "dataplan_agent.bench.collision")
register("collaboration", "joint vs best single actor over every pair of default tasks",
         "dataplan_agent.bench.collaboration")
register("rl", "RL baseline: a trained robot beside random, open-loop and DaTAPlan (needs the [rl] extra)",
         "dataplan_agent.bench.rl")
