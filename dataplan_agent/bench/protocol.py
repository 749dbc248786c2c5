"""The benchmark protocol: what one benchmark module declares, so that ``dataplan bench NAME``, ``bench all``,
``bench report`` and the figures can iterate the registry (:mod:`dataplan_agent.bench.registry`).

A benchmark module ends with ``BENCHMARK = Benchmark(...)``: its name (the CLI sub-command, the folder under
``bench all --out`` and the key in ``run.json``), its sweep (``run``: config, output folder and run options
in, summary rows out; its trial function and summary sit beside it in the module), its CLI arguments
(``add_arguments`` and ``from_args``), its part of ``bench all`` (``suite``), its report section and its
figures. Households arrive as :class:`~dataplan_env.household.Household` values, resolved once where they
enter (the CLI's ``--households``); a benchmark never looks one up by name. ``docs/benchmarks.md`` shows a
whole benchmark in one file.

This module stays light (no numpy, no planner): the CLI imports a benchmark only when it runs it.
"""

from __future__ import annotations

import argparse
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from dataplan_agent.bench.runner import RunOptions
    from dataplan_agent.fast_downward.driver import Alias
    from dataplan_env.household import Household

__all__ = ["Benchmark", "Figure", "Households", "Rows", "SuiteContext", "Table", "add_sweep_arguments", "num", "pm",
           "read_summary"]

Rows = list[dict[str, str]]
"""Rows of a CSV file, as :func:`~dataplan_agent.bench.records.read_rows` gives them."""
Table = tuple[str, list[str], list[list[str]]]
"""A report table: title, header, rows of cells."""
Figure = Callable[[Rows, Path], "Path | None"]
"""Draws a figure from the summary rows into the figures folder; returns its path (None: nothing to draw)."""


@dataclass(frozen=True)
class Households:
    """The households of one command, resolved once at the CLI entry.

    ``chosen``: those of ``--households`` (or the benchmark's default); ``every``: every bundled household
    file (where scenario ids are looked up across households).
    """

    chosen: tuple[Household, ...]
    every: tuple[Household, ...]


@dataclass(frozen=True)
class SuiteContext:
    """What ``bench all`` hands each benchmark's ``suite`` hook."""

    households: tuple[Household, ...]
    quick: bool  # a smoke run: a few trials of each part
    alias: Alias  # the Fast Downward configuration
    time_limit_s: float  # the planner's budget per call [s]
    llm: str  # the anticipator of the parts that anticipate
    options: RunOptions


@dataclass(frozen=True)
class Benchmark:
    """One benchmark: every hook the CLI, ``bench all``, the report and the plots call.

    Attributes:
        name: the CLI sub-command, ``run.json``'s key and (by default) the folder under ``bench all --out``.
        run: ``run(config, out_dir, options)``: the missing trials into ``out_dir/trials.csv``, the summary
            into ``out_dir/summary.csv``; returns the summary rows (the sweep the generic CLI command runs).
        summary_header: the columns of ``summary.csv`` (the report refuses a file with others).
        add_arguments: adds the CLI options of ``dataplan bench NAME``; None: no sub-command of its own.
        from_args: the config from the parsed options and the resolved households.
        title: the line printed above the summary table, from the parsed options.
        format: the printed summary from its rows and title (default: one table of ``summary_header``).
        default_households: the CLI's households without ``--households`` (``()``: every household file).
        command: replaces the generic run-and-print of the CLI (for a benchmark with other outputs).
        suite: its part of ``bench all``: ``suite(context, out_dir)``; None: not part of it.
        extra: not one of the paper's experiments: ``bench all`` runs it only when asked (``extras``).
        folder: its folder under ``bench all --out`` (default: ``name``).
        load: the summary rows the report reads from its folder (default: ``summary.csv``, checked).
        section: its report table from the summary rows; None: no section.
        differences: plain statements of where the rows agree with the paper and where not.
        figures: figure functions, drawn into ``figures/`` and shown under its section.
    """

    name: str
    run: Callable[[Any, Path, RunOptions | None], Sequence[Any]] | None = None
    summary_header: tuple[str, ...] = ()
    add_arguments: Callable[[argparse.ArgumentParser], None] | None = None
    from_args: Callable[[argparse.Namespace, tuple[Household, ...]], Any] | None = None
    title: Callable[[argparse.Namespace], str] = lambda args: ""
    format: Callable[[Sequence[Any], str], str] | None = None
    default_households: tuple[str, ...] = ()
    command: Callable[[argparse.Namespace, Households], int] | None = None
    suite: Callable[[SuiteContext, Path], object] | None = None
    extra: bool = False
    folder: str = ""
    load: Callable[[Path], Rows] | None = None
    section: Callable[[Rows], Table] | None = None
    differences: Callable[[Rows], list[str]] | None = None
    figures: tuple[Figure, ...] = field(default=())

    def __post_init__(self) -> None:
        if not self.name or not self.name.replace("_", "").replace("-", "").isalnum():
            raise ValueError(f"a benchmark name is a word (letters, digits, '-', '_'), got {self.name!r}")
        if self.add_arguments is not None and self.command is None and (self.from_args is None or self.run is None):
            raise ValueError(f"benchmark {self.name!r} has CLI arguments but no command, nor from_args and run")

    @property
    def directory(self) -> str:
        """Its folder under ``bench all --out``."""
        return self.folder or self.name

    def render(self, summary: Sequence[Any], title: str) -> str:
        """The summary as the CLI prints it."""
        if self.format is not None:
            return self.format(summary, title)
        from dataplan_agent.bench.records import table

        return table(self.summary_header, summary, title)

    def summary_rows(self, root: Path) -> Rows:
        """The summary rows the report shows, read from ``root`` (the ``bench all --out`` folder)."""
        folder = root / self.directory
        if self.load is not None:
            return self.load(folder)
        return read_summary(folder / "summary.csv", self.summary_header)


def read_summary(path: Path, header: Sequence[str]) -> Rows:
    """A summary file's rows, refusing one written by another version (other columns)."""
    from dataplan_agent.bench.records import read_rows

    rows = read_rows(path)
    if rows and tuple(rows[0]) != tuple(header):
        part = path.parent.name
        raise ValueError(f"{path} has the columns of another version of the benchmark; re-run it "
                         f"(`dataplan bench {part} --out {path.parent}` summarises the existing trials.csv)")
    return rows


def num(text: str | float | None, digits: int = 3) -> str:
    """A number cell of a report table: ``-`` for missing."""
    if text in ("", None):
        return "-"
    return f"{float(text):.{digits}f}"


def pm(mean: str | float | None, std: str | float | None) -> str:
    """``mean ± std`` cell (``-`` for a missing mean)."""
    return "-" if mean in ("", None) else f"{num(mean)} ± {num(std)}"


def add_sweep_arguments(p: argparse.ArgumentParser, time_limit: float | None, out: bool = True) -> None:
    """The options every sweep shares: ``--out``, ``--alias``, ``--time-limit``, ``--json``, ``--households``
    and how trials run (``--jobs``, ``--executor``, ``--ray-address``, ``--no-progress``)."""
    if out:
        p.add_argument("--out", required=True,
                       help="directory for trials.csv and summary.csv (resumed if present)")
    p.add_argument("--alias", choices=("lama-first", "lama"), default="lama-first",
                   help="Fast Downward configuration (default %(default)s)")
    if time_limit is not None:
        p.add_argument("--time-limit", type=float, default=time_limit,
                       help=f"planner time budget per call [s] (default {time_limit:g})")
    p.add_argument("--json", action="store_true", help="print one JSON document")
    p.add_argument("--households", "--household", nargs="+", action="extend", metavar="HOUSEHOLD",
                   help="one or more household names or .toml files")
    p.add_argument("--jobs", type=int, default=1, help="parallel worker processes (or Ray CPUs; default 1)")
    p.add_argument("--executor", choices=("processes", "serial", "ray"), default="processes",
                   help="where trials run: local processes (default), this process, or Ray")
    p.add_argument("--ray-address", help="a running Ray cluster (with --executor ray; default: start one locally)")
    p.add_argument("--no-progress", action="store_true", help="no progress bar on stderr")
