"""Mutex groups of the household domain, found once by Fast Downward's translator and cached on disk.

The translator's invariant synthesis proves which sets of atoms can never hold two at a time (an item
is on one place, in one container or held; an actor is at one place; an actor has one count of free
hands, ``(hands-free a h0|h1|h2)``).  These
invariants depend on the domain and the objects, not on the goal, so they are computed once per
(domain text, household fingerprint, actor set) by running the translator **as a separate process**
(Fast Downward is GPL; it is executed, never imported) on a representative problem (the household's
initial state), reading the multi-valued variables of its ``output.sas``, and storing them as JSON
under the cache directory (:func:`dataplan_env.paths.cache_dir`).

The groups are only as good as that initial state: :mod:`dataplan_agent.fast_downward.encoding` checks
each new initial state against them and encodes a violated group (two atoms true) as binary
variables.  A cache file that cannot be read, or that was computed from other content, is reported
with its path and recomputed.
"""

from __future__ import annotations

import hashlib
import json
import logging
import os
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

from dataplan_agent.fast_downward.install import locate_fast_downward
from dataplan_env.errors import ToolError
from dataplan_env.progress import first_run_notice

__all__ = ["CACHE_FORMAT", "InvariantError", "Invariants", "mutex_groups", "parse_groups", "translate_groups"]

log = logging.getLogger(__name__)

CACHE_FORMAT = 2
"""Bumped when the cached JSON changes shape (old files are then recomputed)."""

_TRANSLATE_LIMIT_S = 120.0  # wall seconds for the one translator run per household and actor set


class InvariantError(ToolError, RuntimeError):
    """The translator could not produce mutex groups (the caller falls back to binary variables)."""


def _atom_to_pddl(atom: str) -> str:
    """``'at(robot, fridge)'`` -> ``'(at robot fridge)'``; ``'hands-free(robot, h2)'`` ->
    ``'(hands-free robot h2)'``."""
    name, _, rest = atom.partition("(")
    args = [a.strip() for a in rest.rstrip(")").split(",") if a.strip()]
    return "(" + " ".join([name, *args]) + ")"


@dataclass(frozen=True)
class Invariants:
    """What the translator proved: ``groups`` (its multi-valued variables, as PDDL atoms) and
    ``mutexes`` (its mutex groups: sets of atoms of which at most one holds in any reachable state)."""

    groups: tuple[tuple[str, ...], ...]
    mutexes: tuple[tuple[str, ...], ...]
    order: tuple[str, ...] = ()  # each translator variable's first atom, in its (causal graph) order


def parse_groups(sas_text: str) -> Invariants:
    """The multi-valued variables and mutex groups of a translator ``output.sas``, as PDDL atoms.

    Only variables with two or more ``Atom`` values are groups (binary ``Atom``/``NegatedAtom``
    variables carry no mutex information); ``NegatedAtom`` and ``<none of those>`` values are skipped.
    """
    values: list[list[str | None]] = []
    groups = []
    order = []
    for block in sas_text.split("begin_variable\n")[1:]:
        lines = block.split("end_variable", 1)[0].strip().splitlines()
        vals = [_atom_to_pddl(line[5:]) if line.startswith("Atom ") else None for line in lines[3:]]
        values.append(vals)
        atoms = tuple(a for a in vals if a is not None)
        if atoms:
            order.append(atoms[0])
        if len(atoms) >= 2:
            groups.append(atoms)
    mutexes = []
    for block in sas_text.split("begin_mutex_group\n")[1:]:
        lines = block.split("end_mutex_group", 1)[0].strip().splitlines()[1:]
        members: list[str] = []
        for line in lines:
            var, val = (int(x) for x in line.split())
            atom = values[var][val]
            if atom is not None:
                members.append(atom)
        if len(members) >= 2:
            mutexes.append(tuple(members))
    return Invariants(tuple(groups), tuple(mutexes), tuple(order))


def translate_groups(domain_text: str, problem_text: str, timeout_s: float = _TRANSLATE_LIMIT_S
                     ) -> Invariants:
    """Run ``python -m fast_downward.translate`` on the PDDL in a temp directory; its groups.

    Raises:
        InvariantError: the translator failed or ran past ``timeout_s`` wall seconds.
    """
    locate_fast_downward()  # a clear error naming the install fix if Fast Downward is missing
    with tempfile.TemporaryDirectory(prefix="dataplan-inv-") as tmp:
        work = Path(tmp)
        (work / "domain.pddl").write_text(domain_text)
        (work / "problem.pddl").write_text(problem_text)
        cmd = [sys.executable, "-m", "fast_downward.translate", "domain.pddl", "problem.pddl",
               "--sas-file", "output.sas", "--keep-unimportant-variables"]
        try:
            run = subprocess.run(cmd, cwd=work, capture_output=True, text=True, timeout=timeout_s, check=False)
        except subprocess.TimeoutExpired:
            raise InvariantError(f"Fast Downward's translator ran past {timeout_s:g} s") from None
        sas = work / "output.sas"
        if run.returncode != 0 or not sas.is_file():
            tail = "\n".join((run.stderr or run.stdout).strip().splitlines()[-5:])
            raise InvariantError(f"Fast Downward's translator failed (exit code {run.returncode}): {tail}")
        return parse_groups(sas.read_text())


def cache_key(domain_text: str, fingerprint: str, actors: Sequence[str]) -> str:
    """SHA-256 of what the groups are computed from: domain text, household fingerprint, actors."""
    h = hashlib.sha256()
    for part in (f"format {CACHE_FORMAT}", domain_text, fingerprint, " ".join(actors)):
        h.update(part.encode())
        h.update(b"\0")
    return h.hexdigest()


def _atom_lists(data: object, field: str) -> tuple[tuple[str, ...], ...]:
    if not (isinstance(data, list) and all(isinstance(g, list) and all(isinstance(a, str) for a in g)
                                           for g in data)):
        raise ValueError(f"'{field}' is not a list of lists of atoms")
    return tuple(tuple(g) for g in data)


def _read(path: Path, key: str) -> Invariants | None:
    if not path.is_file():
        return None
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
        if not isinstance(data, dict) or data.get("key") != key:
            raise ValueError("computed from other content (key mismatch)")
        order = data["order"]
        if not (isinstance(order, list) and all(isinstance(a, str) for a in order)):
            raise ValueError("'order' is not a list of atoms")
        return Invariants(_atom_lists(data["groups"], "groups"), _atom_lists(data["mutexes"], "mutexes"),
                          tuple(order))
    except (OSError, ValueError, KeyError, UnicodeDecodeError) as err:
        log.warning("ignoring mutex-group cache %s (%s); recomputing", path, err)
        return None


def _write(path: Path, key: str, found: Invariants, seconds: float) -> None:
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_suffix(f".tmp{os.getpid()}")
        tmp.write_text(json.dumps({"key": key, "translate_s": round(seconds, 3),
                                   "groups": [list(g) for g in found.groups],
                                   "mutexes": [list(m) for m in found.mutexes],
                                   "order": list(found.order)}), encoding="utf-8")
        tmp.replace(path)  # atomic: a concurrent reader sees the old file or the new one
    except OSError as err:
        log.warning("cannot write mutex-group cache %s (%s); it will be recomputed next time", path, err)


_MEMORY: dict[str, Invariants] = {}


def mutex_groups(domain_text: str, problem: Callable[[], str], fingerprint: str, actors: Sequence[str],
                 cache_dir: Path | None) -> Invariants:
    """Mutex groups for this domain, household and actor set: memory, then disk, then the translator.

    ``problem()`` writes the representative problem (only called on a cache miss); ``cache_dir=None``
    keeps the result in memory only.
    """
    key = cache_key(domain_text, fingerprint, actors)
    if key in _MEMORY:
        return _MEMORY[key]
    path = None if cache_dir is None else cache_dir / f"mutex-{key[:32]}.json"
    groups = _read(path, key) if path is not None else None
    if groups is None:
        t0 = time.perf_counter()
        with first_run_notice("running the Fast Downward translator for the mutex groups"):
            groups = translate_groups(domain_text, problem())
        if path is not None:
            _write(path, key, groups, time.perf_counter() - t0)
    _MEMORY[key] = groups
    return groups
