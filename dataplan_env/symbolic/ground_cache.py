"""The grounding on disk: JSON keyed by the domain text, the household fingerprint and the actor set.

A fresh process that finds its grounding here skips the PDDL parse and the grounding (about 0.5 s for
household-1).  The file stores its own key and is checked on read; a file that cannot be read, does not
parse, or was computed from other content is reported (with its path) and recomputed.  JSON, not
pickle: a cache file is data, never code.
"""

from __future__ import annotations

import hashlib
import json
import logging
import os
from pathlib import Path
from typing import Any

from dataplan_env import paths
from dataplan_env.household import Household
from dataplan_env.symbolic.grounding import GroundAction, Grounding

log = logging.getLogger(__name__)

FORMAT = 1
"""Bumped when the file layout or the grounding code changes what it produces."""


def cache_dir() -> Path:
    """The cache folder, :func:`dataplan_env.paths.cache_dir`."""
    return paths.cache_dir()


def _key(domain_text: str, fingerprint: str, actors: tuple[str, ...]) -> str:
    h = hashlib.sha256()
    for part in (f"grounding format {FORMAT}", domain_text, fingerprint, " ".join(actors)):
        h.update(part.encode())
        h.update(b"\0")
    return h.hexdigest()


def _path(key: str) -> Path:
    return cache_dir() / f"grounding-{key[:32]}.json"


def _decode(data: Any, key: str, household: Household, actors: tuple[str, ...], domain_text: str) -> Any:
    if not isinstance(data, dict) or data.get("key") != key:
        raise ValueError("computed from other content (key mismatch)")
    facts = tuple(str(f) for f in data["facts"])
    n = len(facts)
    rows = data["actions"]
    ids = [i for row in rows for part in row[2:6] for i in part]
    if ids and not (all(type(i) is int for i in ids) and min(ids) >= 0 and max(ids) < n):
        raise ValueError("a fact index is out of range or not an integer")
    actions = [GroundAction(" ".join((schema, *args)), schema, tuple(args), tuple(pp), tuple(pn), tuple(ad),
                            tuple(de), (fn, tuple(fargs))) for schema, args, pp, pn, ad, de, fn, fargs in rows]
    objects = {str(k): str(v) for k, v in data["objects"].items()}
    return Grounding(household.name, actors, facts, {f: i for i, f in enumerate(facts)}, tuple(actions),
                     frozenset(str(s) for s in data["statics"]), objects, domain_text)


def load(household: Household, actors: tuple[str, ...]) -> Any:
    """The cached :class:`~dataplan_env.symbolic.ground.Grounding`, or ``None`` (absent or unusable)."""
    domain_text = paths.domain_path().read_text()
    key = _key(domain_text, household.fingerprint, actors)
    path = _path(key)
    if not path.is_file():
        return None
    try:
        return _decode(json.loads(path.read_text(encoding="utf-8")), key, household, actors, domain_text)
    except (OSError, ValueError, KeyError, TypeError, UnicodeDecodeError) as err:
        log.warning("ignoring grounding cache %s (%s); recomputing", path, err)
        return None


def store(household: Household, g: Any) -> None:
    """Write ``g`` (a Grounding of the default domain) atomically; a failure only logs a warning."""
    if not g.domain_text or g.domain_text != paths.domain_path().read_text():
        return  # grounded from another domain: not what the key would say
    key = _key(g.domain_text, household.fingerprint, g.actors)
    path = _path(key)
    data = {"key": key, "facts": list(g.facts), "statics": sorted(g.statics), "objects": g.objects,
            "actions": [[a.schema, list(a.args), list(a.pre_pos), list(a.pre_neg), list(a.add), list(a.delete),
                         a.cost_term[0], list(a.cost_term[1])] for a in g.actions]}
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_suffix(f".tmp{os.getpid()}")
        tmp.write_text(json.dumps(data, separators=(",", ":")), encoding="utf-8")
        tmp.replace(path)
    except OSError as err:
        log.warning("cannot write grounding cache %s (%s)", path, err)


def costs_key(grounding_key_parts: tuple[str, ...], setting: str, distances: Any) -> str:
    """SHA-256 of what integer costs depend on: the grounding, the setting, the travel distances, the cost
    factors file and the cost model's source (so editing either recomputes)."""
    from dataplan_env import costs

    h = hashlib.sha256()
    table = sorted((a, o, t, round(float(d), 9)) for a, m in distances.items() for (o, t), d in m.items())
    for part in (f"costs format {FORMAT}", *grounding_key_parts, setting, repr(table),
                 (paths.assets_dir() / "costs.toml").read_text(), Path(costs.__file__).read_text()):
        h.update(part.encode())
        h.update(b"\0")
    return h.hexdigest()


def load_costs(key: str, count: int) -> list[int] | None:
    """Cached integer costs (one per operator, ``count`` of them), or ``None``."""
    path = cache_dir() / f"costs-{key[:32]}.json"
    if not path.is_file():
        return None
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
        costs = data["costs"] if isinstance(data, dict) and data.get("key") == key else None
        if not (isinstance(costs, list) and len(costs) == count and all(type(c) is int and c >= 1 for c in costs)):
            raise ValueError("computed from other content, or not one positive integer per operator")
        return costs
    except (OSError, ValueError, KeyError, UnicodeDecodeError) as err:
        log.warning("ignoring cost cache %s (%s); recomputing", path, err)
        return None


def store_costs(key: str, costs: list[int]) -> None:
    path = cache_dir() / f"costs-{key[:32]}.json"
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_suffix(f".tmp{os.getpid()}")
        tmp.write_text(json.dumps({"key": key, "costs": costs}), encoding="utf-8")
        tmp.replace(path)
    except OSError as err:
        log.warning("cannot write cost cache %s (%s)", path, err)
