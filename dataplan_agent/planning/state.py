"""What a plan call sets up before its first search, for one (household, actors, speed setting): one file.

A plan call needs the household grounded (facts, ground actions), each operator's integer cost, the
mutex groups as fact ids and the goal-independent half of the SAS text (variables, ~13,000 rendered
operator blocks; :mod:`dataplan_agent.fast_downward.operator_encoding`).  Each has its own cache, but a
fresh process that rebuilds them from those caches spends ~0.5 s (JSON decoding, OMPL travel
distances for the cost key, rendering the operators).  This module keeps the finished products in one
``marshal`` file per (household fingerprint, actors, setting) under the cache directory
(``$DATAPLAN_CACHE_DIR``, see :func:`~dataplan_env.symbolic.ground_cache.cache_dir`) and primes the
in-memory caches from it in ~30 ms (the durations table among them, so the travel distances are not
looked up at all); :func:`~dataplan_agent.planning.durations.costed_operators` reads it first.

``marshal`` holds only plain values here (strings, ints, tuples, dicts): reading a file never runs
code.  The file stores its key, a SHA-256 of everything the products depend on: the domain text, the
household fingerprint, the actors, the setting, ``costs.toml``, the geometry code version and the
source text of the modules that compute them (so editing any of them recomputes).  A file that cannot
be read or was computed from other content is reported with its path and rewritten.
"""

from __future__ import annotations

import gc
import hashlib
import logging
import marshal
import os
import sys
from pathlib import Path
from sys import intern
from typing import Any

from dataplan_agent.fast_downward.operator_encoding import OperatorEncoding, operator_encoding, remember
from dataplan_agent.planning import search as plan_search
from dataplan_env import paths
from dataplan_env.household import Household
from dataplan_env.symbolic import durations, ground_cache
from dataplan_env.symbolic.ground import grounding_of
from dataplan_env.symbolic.ground import remember as remember_grounding
from dataplan_env.symbolic.grounding import GroundAction, Grounding
from dataplan_env.symbolic.task import GroundOperator, GroundTask

__all__ = ["FORMAT", "load", "state_key", "store"]

log = logging.getLogger(__name__)

FORMAT = 2
"""Bumped when the file's layout changes."""

_SOURCES = ("dataplan_env.symbolic.ground", "dataplan_env.symbolic.grounding", "dataplan_env.symbolic.facts",
            "dataplan_env.symbolic.domain", "dataplan_env.costs", "dataplan_env.symbolic.durations", "dataplan_agent.fast_downward.operator_encoding",
            "dataplan_agent.fast_downward.encoding", "dataplan_agent.fast_downward.invariants", "dataplan_agent.planning.search",
            __name__)
"""Modules whose code decides what the file holds (their source text is part of the key)."""

_Key = tuple[str, tuple[str, ...], str]
_ON_DISK: set[_Key] = set()  # loaded from or written to disk in this process
_CODE: list[str] = []


def _code_digest() -> str:
    if not _CODE:
        from dataplan_env.geometry import CODE_VERSION

        h = hashlib.sha256(CODE_VERSION.encode())
        for name in _SOURCES:
            h.update(Path(sys.modules[name].__file__ or "").read_bytes())
        _CODE.append(h.hexdigest())
    return _CODE[0]


def state_key(household: Household, actors: tuple[str, ...], setting: str) -> str:
    """SHA-256 of what the planning state depends on (see the module docstring)."""
    h = hashlib.sha256()
    for part in (f"plan state format {FORMAT}", _code_digest(), paths.domain_path().read_text(),
                 household.fingerprint, " ".join(actors), setting,
                 (paths.assets_dir() / "costs.toml").read_text()):
        h.update(part.encode())
        h.update(b"\0")
    return h.hexdigest()


def _path(key: str) -> Path:
    return ground_cache.cache_dir() / f"planstate-{key[:32]}.marshal"


def load(household: Household, actors: tuple[str, ...], setting: str) -> tuple[GroundOperator, ...] | None:
    """Prime every in-memory cache from the planning-state file and return the costed operators; ``None``
    if there is no usable file.

    The garbage collector is paused meanwhile: the ~100,000 objects read are all kept, and collections
    triggered by their allocation only traverse them (about a third of the reading time)."""
    paused = gc.isenabled()
    gc.disable()
    try:
        return _read(household, actors, setting)
    finally:
        if paused:
            gc.enable()


def _read(household: Household, actors: tuple[str, ...], setting: str) -> tuple[GroundOperator, ...] | None:
    key = state_key(household, actors, setting)
    path = _path(key)
    try:
        data = marshal.loads(path.read_bytes())
    except FileNotFoundError:
        return None
    except (OSError, ValueError, EOFError, TypeError) as err:
        log.warning("ignoring planning-state cache %s (%s); recomputing", path, err)
        return None
    try:
        g, costs, inv, enc = _decode(data, key, household, actors)
    except (ValueError, KeyError, TypeError, IndexError) as err:
        log.warning("ignoring planning-state cache %s (%s); recomputing", path, err)
        return None
    ops = tuple(GroundOperator(a.name, a.pre_pos, a.pre_neg, a.add, a.delete, c) for a, c in zip(g.actions, costs))
    remember_grounding(household, g)
    durations.remember(household, durations.Durations(g, setting, costs))
    plan_search.remember_invariants(household, actors, inv)
    if enc is not None:
        remember(GroundTask(g.facts, frozenset(), (), (), ops), inv[0], inv[2], enc)
    _ON_DISK.add((household.fingerprint, actors, setting))
    return ops


def _ids(data: Any) -> tuple[tuple[int, ...], ...]:
    if not (isinstance(data, tuple) and all(isinstance(t, tuple) for t in data)):
        raise ValueError("fact-id groups are not tuples")
    return data


def _actions(rows: tuple[Any, ...]) -> tuple[GroundAction, ...]:
    """Ground actions from (schema, args, pre_pos, pre_neg, add, delete, cost_term) rows.

    :class:`GroundAction` is a plain frozen dataclass (no slots, no ``__post_init__``), so its fields can
    be set as the instance dictionary, as ``pickle`` and ``copy`` do: half the time of calling the
    frozen ``__init__`` 13,000 times.  Should the class gain slots or a ``__post_init__``, the
    constructor is used."""
    if hasattr(GroundAction, "__slots__") or hasattr(GroundAction, "__post_init__"):
        return tuple(GroundAction(" ".join((schema, *args)), schema, args, pp, pn, ad, de, cost_term)
                     for schema, args, pp, pn, ad, de, cost_term in rows)
    new = object.__new__
    out = []
    for schema, args, pp, pn, ad, de, cost_term in rows:
        action = new(GroundAction)
        action.__dict__.update(name=" ".join((schema, *args)), schema=schema, args=args, pre_pos=pp, pre_neg=pn,
                               add=ad, delete=de, cost_term=cost_term)
        out.append(action)
    return tuple(out)


def _decode(data: Any, key: str, household: Household, actors: tuple[str, ...]
            ) -> tuple[Grounding, tuple[int, ...], plan_search.Invariants, OperatorEncoding | None]:
    if not isinstance(data, dict) or data.get("key") != key:
        raise ValueError("computed from other content (key mismatch)")
    facts, rows, costs = data["facts"], data["actions"], data["costs"]
    if not (isinstance(facts, tuple) and isinstance(rows, tuple) and isinstance(costs, tuple)
            and len(costs) == len(rows) and all(type(c) is int and c >= 1 for c in costs)):
        raise ValueError("not one positive integer cost per ground action")
    actions = _actions(rows)
    g = Grounding(household.name, actors, facts, {f: i for i, f in enumerate(facts)}, actions,
                  frozenset(data["statics"]), dict(data["objects"]), data["domain"])
    inv = (_ids(data["groups"]), _ids(data["mutexes"]), tuple(data["order"]))
    enc = None if data["encoding"] is None else OperatorEncoding.from_plain(data["encoding"])
    if enc is not None and len(enc.fact_var) != len(facts):
        raise ValueError("the encoding does not match the facts")
    return g, costs, inv, enc


def _name(text: str) -> str:
    """One shared string object per name (``marshal`` then writes each name once, and reads it once)."""
    return intern(str(text))


def store(household: Household, actors: tuple[str, ...], setting: str, ops: tuple[GroundOperator, ...], *,
          multi_valued: bool = True) -> None:
    """Write the planning state of this household, actors and setting (``ops``: its costed operators) if
    this process has not read or written it yet (the rest comes from the in-memory caches; the mutex
    groups must be known when ``multi_valued``).  A failure to write only logs a warning."""
    mkey = (household.fingerprint, actors, setting)
    if mkey in _ON_DISK:
        return
    _ON_DISK.add(mkey)
    g = grounding_of(household, actors)
    if not g.domain_text or g.domain_text != paths.domain_path().read_text():
        return  # grounded from another domain: not what the key would say
    inv = plan_search.known_invariants(household, actors)
    if inv is None or not inv[0]:
        return  # no mutex groups (the translator failed): nothing worth keeping beyond the other caches
    enc = operator_encoding(GroundTask(g.facts, frozenset(), (), (), ops), inv[0], inv[2]) if multi_valued else None
    key = state_key(household, actors, setting)
    data = {"key": key, "facts": g.facts, "domain": g.domain_text, "statics": tuple(sorted(g.statics)),
            "objects": tuple(g.objects.items()), "costs": tuple(o.cost for o in ops),
            "actions": tuple((_name(a.schema), tuple(map(_name, a.args)), a.pre_pos, a.pre_neg, a.add, a.delete,
                              (_name(a.cost_term[0]), tuple(map(_name, a.cost_term[1])))) for a in g.actions),
            "groups": inv[0], "mutexes": inv[1], "order": inv[2],
            "encoding": None if enc is None else enc.to_plain()}
    path = _path(key)
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_suffix(f".tmp{os.getpid()}")
        tmp.write_bytes(marshal.dumps(data))
        tmp.replace(path)  # atomic: a concurrent reader sees the old file or the new one
    except (OSError, ValueError) as err:
        log.warning("cannot write planning-state cache %s (%s)", path, err)
