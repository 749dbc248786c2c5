"""Running a benchmark's independent work units serially, in local processes, or on Ray, with a progress bar.

A *unit* is a picklable argument for a module-level function that returns a list of trial records (for
example one H3 goal in one speed setting: its 16 start-room pairs). :func:`run_units` yields each unit's
records **in submission order** whatever the executor, so the caller appends them to ``trials.csv`` in
the same order as a serial run: the files differ only in timing columns.

* ``serial``: in this process.
* ``processes``: ``jobs`` worker processes on this machine (``concurrent.futures``, spawned, so each
  worker grounds the household once and keeps its caches).
* ``ray``: Ray tasks; ``ray_address`` names a running cluster (``ray start --head`` prints it), else a
  local instance with ``jobs`` CPUs is started (or the one already initialised in this process is used).
  Ray is an optional dependency: ``pip install "dataplan[ray]"``.

Progress goes to stderr with tqdm (one bar per sweep; ``progress=False`` turns it off).
"""

from __future__ import annotations

import multiprocessing
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from typing import Any, TypeVar

from tqdm import tqdm

from dataplan_agent.bench.records import TrialLog, read_rows, write_rows

__all__ = ["EXECUTORS", "RunOptions", "run_sweep", "run_units"]

EXECUTORS = ("serial", "processes", "ray")
U = TypeVar("U")
R = TypeVar("R")


@dataclass(frozen=True)
class RunOptions:
    """How a sweep runs: executor, parallel jobs (processes or Ray CPUs), Ray cluster address, progress bar."""

    executor: str = "processes"
    jobs: int = 1
    ray_address: str | None = None
    progress: bool = True

    def __post_init__(self) -> None:
        if self.executor not in EXECUTORS:
            raise ValueError(f"unknown executor '{self.executor}'; valid: {', '.join(EXECUTORS)}")
        if not isinstance(self.jobs, int) or self.jobs < 1:
            raise ValueError(f"jobs must be a positive integer, got {self.jobs!r}")
        if self.ray_address is not None and self.executor != "ray":
            raise ValueError("--ray-address needs --executor ray")


def _serial(fn: Callable[[U], R], units: Sequence[U]) -> Iterator[R]:
    for unit in units:
        yield fn(unit)


def _processes(fn: Callable[[U], R], units: Sequence[U], jobs: int) -> Iterator[R]:
    with ProcessPoolExecutor(max_workers=jobs, mp_context=multiprocessing.get_context("spawn")) as pool:
        yield from pool.map(fn, units)  # in submission order


def _ray(fn: Callable[[U], R], units: Sequence[U], jobs: int, address: str | None) -> Iterator[R]:
    try:
        import ray
    except ImportError:
        raise ValueError('--executor ray needs Ray: pip install "dataplan[ray]" (or use --executor processes)'
                         ) from None
    if not ray.is_initialized():
        if address:
            _check_reachable(address)
            ray.init(address=address, log_to_driver=False)
        else:  # a local instance on the loopback interface only
            ray.init(num_cpus=jobs, include_dashboard=False, log_to_driver=False, _node_ip_address="127.0.0.1")
    remote = ray.remote(num_cpus=1)(fn)
    refs = [remote.remote(u) for u in units]
    for ref in refs:  # in submission order
        yield ray.get(ref)


def _check_reachable(address: str, timeout_s: float = 3.0) -> None:
    """Fail fast, with the fix, when ``HOST:PORT`` does not accept connections (Ray itself retries for minutes)."""
    import socket

    target = address.split("://", 1)[-1]
    host, _, port = target.rpartition(":")
    if not host or not port.isdigit():
        return  # "auto" and other forms Ray resolves itself
    try:
        socket.create_connection((host, int(port)), timeout=timeout_s).close()
    except OSError as error:
        raise ValueError(f"cannot reach the Ray cluster at {address} ({error.strerror or error}); start it with "
                         "`ray start --head` there, or leave out --ray-address for a local instance") from None


def run_units(fn: Callable[[U], R], units: Sequence[U], options: RunOptions, desc: str = "") -> Iterator[R]:
    """``fn(unit)`` for every unit, yielded in the order of ``units``, with a progress bar."""
    if not units:
        return
    if options.executor == "serial" or (options.executor == "processes" and (options.jobs == 1 or len(units) == 1)):
        results: Iterator[Any] = _serial(fn, units)
    elif options.executor == "processes":
        results = _processes(fn, units, options.jobs)
    else:
        results = _ray(fn, units, options.jobs, options.ray_address)
    with tqdm(total=len(units), desc=desc, unit="unit", disable=not options.progress, leave=False) as bar:
        for result in results:
            bar.update(1)
            yield result


def run_sweep(fn: Callable[[U], Any], units: Sequence[U], options: RunOptions | None, desc: str, log: TrialLog,
              summarise: Callable[[list[dict[str, str]]], list[Any]], header: Sequence[str]) -> list[Any]:
    """The tail every benchmark shares: run ``units`` (each gives one record or a list of them), append the
    records ``log`` does not hold yet to its ``trials.csv`` in submission order, then write ``summary.csv``
    beside it from the whole file (old rows included) and return that summary."""
    for result in run_units(fn, units, options or RunOptions(executor="serial"), desc):
        for row in result if isinstance(result, list) else [result]:
            if not log.has(**{k: getattr(row, k) for k in log.key}):
                log.append(row)
    summary = summarise(read_rows(log.path))
    write_rows(log.path.parent / "summary.csv", header, summary)
    return summary
