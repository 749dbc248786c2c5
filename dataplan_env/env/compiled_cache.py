"""The env's compiled tables on disk: one numpy ``.npz`` per (household content, speed setting, actors).

A fresh process that finds its tables here skips the grounding's JSON, the travel distances and the
table building (about 0.45 s CPU for household-1): ``make("household-v0")`` then reads flat arrays and
rebuilds the Python tuples the hot path indexes.  The file holds only numbers and UTF-8 text (read
with ``allow_pickle=False``: a cache file is data, never code) and stores its own key, checked on read.

The key covers everything the tables are computed from: the household's content fingerprint, the
setting, the actors, the domain text, the cost factors file and the source of every module that grounds,
costs (travel distances included: they are deterministic for the geometry and its code) or compiles.
A file written from other content, or one that cannot be read, is reported (a warning naming its path)
and rebuilt.
"""

from __future__ import annotations

import hashlib
import itertools
import logging
import os
import zipfile
from functools import cache
from pathlib import Path
from typing import Any

import numpy as np

from dataplan_env import paths
from dataplan_env.household import Household
from dataplan_env.symbolic.grounding import GroundAction, Grounding

log = logging.getLogger(__name__)

FORMAT = 1
"""Bumped when the file layout changes (the sources digest covers changes of the code)."""

_PACKAGE = Path(__file__).resolve().parents[1]
# the code the tables depend on: grounding, costs and geometry (travel distances), the household model
# and this module's neighbours that build the tables
_SOURCES = ("symbolic", "geometry", "household", "costs.py", "layout.py", "env/compiled.py", "env/compiled_cache.py")


@cache
def _sources_digest() -> str:
    h = hashlib.sha256()
    for entry in _SOURCES:
        path = _PACKAGE / entry
        for f in sorted(path.rglob("*.py")) if path.is_dir() else [path]:
            h.update(str(f.relative_to(_PACKAGE)).encode())
            h.update(f.read_bytes())
    return h.hexdigest()


def key(household: Household, setting: str, actors: tuple[str, ...], domain_text: str) -> str:
    h = hashlib.sha256()
    for part in (f"compiled format {FORMAT}", household.fingerprint, household.name, setting, " ".join(actors),
                 domain_text, (paths.assets_dir() / "costs.toml").read_text(), _sources_digest()):
        h.update(part.encode())
        h.update(b"\0")
    return h.hexdigest()


def path_for(cache_key: str) -> Path:
    return paths.cache_dir() / f"compiled-{cache_key[:32]}.npz"


# ---------------------------------------------------------------------------------------- text and ragged lists
def text_array(lines: Any) -> np.ndarray:
    return np.frombuffer("\n".join(lines).encode(), dtype=np.uint8)


def lines_of(data: np.ndarray, n: int) -> list[str]:
    out = data.tobytes().decode().split("\n") if n else []
    if len(out) != n:
        raise ValueError(f"{len(out)} text lines where {n} were expected")
    return out


def starts_of(parts: Any, n: int) -> np.ndarray:
    """Where each of ``n`` sequences starts in their concatenation (``n + 1`` offsets)."""
    starts = np.zeros(n + 1, dtype=np.int64)
    np.cumsum(np.fromiter(map(len, parts), dtype=np.int64, count=n), out=starts[1:])
    return starts


def ragged(parts: Any, n: int) -> tuple[np.ndarray, np.ndarray]:
    """``n`` integer sequences as one flat int32 array and ``n + 1`` start offsets."""
    starts = starts_of(parts, n)
    flat = np.fromiter((x for p in parts for x in p), dtype=np.int32, count=int(starts[-1]))
    return flat, starts


def unragged(flat: np.ndarray, starts: np.ndarray) -> list[tuple[int, ...]]:
    """The inverse of :func:`ragged`, as tuples of Python ints."""
    values, bounds = flat.tolist(), starts.tolist()
    return [tuple(values[a:b]) for a, b in itertools.pairwise(bounds)]


# ---------------------------------------------------------------------------------------- the grounding
def grounding_arrays(g: Grounding) -> dict[str, np.ndarray]:
    acts, n = g.actions, len(g.actions)
    out = {"facts": text_array(g.facts), "n_facts": np.array(len(g.facts)), "n_actions": np.array(n),
           "action_names": text_array(a.name for a in acts), "action_schemas": text_array(a.schema for a in acts),
           "action_args": text_array(x for a in acts for x in a.args),
           "action_args_start": starts_of([a.args for a in acts], n),
           "cost_fns": text_array(a.cost_term[0] for a in acts),
           "cost_args": text_array(x for a in acts for x in a.cost_term[1]),
           "cost_args_start": starts_of([a.cost_term[1] for a in acts], n),
           "statics": text_array(sorted(g.statics)), "n_statics": np.array(len(g.statics)),
           "objects": text_array(f"{k}\t{v}" for k, v in g.objects.items()), "n_objects": np.array(len(g.objects)),
           "actors": text_array(g.actors), "n_actors": np.array(len(g.actors))}
    for field in ("pre_pos", "pre_neg", "add", "delete"):
        out[f"g_{field}"], out[f"g_{field}_start"] = ragged([getattr(a, field) for a in acts], n)
    return out


def grounding_from(data: Any, household: Household, domain_text: str) -> Grounding:
    n_facts, n = int(data["n_facts"]), int(data["n_actions"])
    facts = tuple(lines_of(data["facts"], n_facts))
    lists = {}
    for field in ("pre_pos", "pre_neg", "add", "delete"):
        flat = data[f"g_{field}"]
        if flat.size and not (0 <= int(flat.min()) and int(flat.max()) < n_facts):
            raise ValueError(f"a fact index of {field} is out of range")
        lists[field] = unragged(flat, data[f"g_{field}_start"])
        if len(lists[field]) != n:
            raise ValueError(f"{field} lists {len(lists[field])} actions, not {n}")

    def words(name: str) -> list[tuple[str, ...]]:  # per action, its slice of one flat list of names
        starts = data[f"{name}_start"].tolist()
        flat = lines_of(data[name], starts[-1])
        return [tuple(flat[a:b]) for a, b in itertools.pairwise(starts)]

    rows = zip(lines_of(data["action_names"], n), lines_of(data["action_schemas"], n), words("action_args"),
               lists["pre_pos"], lists["pre_neg"], lists["add"], lists["delete"], lines_of(data["cost_fns"], n),
               words("cost_args"), strict=True)
    actions = _actions(rows)
    objects = dict(line.split("\t", 1) for line in lines_of(data["objects"], int(data["n_objects"])))
    return Grounding(household.name, tuple(lines_of(data["actors"], int(data["n_actors"]))), facts,
                     {f: i for i, f in enumerate(facts)}, actions,
                     frozenset(lines_of(data["statics"], int(data["n_statics"]))), objects, domain_text)


def _actions(rows: Any) -> tuple[GroundAction, ...]:
    """Ground actions from (name, schema, args, pre_pos, pre_neg, add, delete, cost fn, cost args) rows.

    :class:`GroundAction` is a plain frozen dataclass (no slots, no ``__post_init__``), so its fields can
    be set as the instance dictionary, as ``pickle`` and ``copy`` do (and the planner's state file,
    :mod:`dataplan_agent.planning.state`): half the time of calling the frozen ``__init__`` 13,000 times.
    Should the class gain slots or a ``__post_init__``, the constructor is used."""
    if hasattr(GroundAction, "__slots__") or hasattr(GroundAction, "__post_init__"):
        return tuple(GroundAction(name, schema, args, pp, pn, ad, de, (fn, fargs))
                     for name, schema, args, pp, pn, ad, de, fn, fargs in rows)
    new = object.__new__
    out = []
    for name, schema, args, pp, pn, ad, de, fn, fargs in rows:
        action = new(GroundAction)
        action.__dict__.update(name=name, schema=schema, args=args, pre_pos=pp, pre_neg=pn, add=ad, delete=de,
                               cost_term=(fn, fargs))
        out.append(action)
    return tuple(out)


# ---------------------------------------------------------------------------------------- files
def load(cache_key: str) -> dict[str, np.ndarray] | None:
    """The arrays stored under ``cache_key``, or ``None`` (absent, unreadable or from other content)."""
    path = path_for(cache_key)
    if not path.is_file():
        return None
    try:
        with np.load(path, allow_pickle=False) as data:
            arrays = {name: data[name] for name in data.files}
        if lines_of(arrays.get("key", np.zeros(0, np.uint8)), 1) != [cache_key]:
            raise ValueError("computed from other content (key mismatch)")
        return arrays
    except (OSError, ValueError, KeyError, EOFError, zipfile.BadZipFile, UnicodeDecodeError) as err:
        log.warning("ignoring compiled-table cache %s (%s); rebuilding", path, err)
        return None


def store(cache_key: str, arrays: dict[str, np.ndarray]) -> None:
    """Write ``arrays`` atomically under ``cache_key``; a failure only logs a warning."""
    path = path_for(cache_key)
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_name(f"{path.stem}.tmp{os.getpid()}.npz")
        np.savez(tmp, allow_pickle=False, key=text_array([cache_key]), **arrays)  # type: ignore[arg-type]
        tmp.replace(path)
    except OSError as err:
        log.warning("cannot write compiled-table cache %s (%s)", path, err)
