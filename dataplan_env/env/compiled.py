"""Static tables of the event-clock engine, built once per (household, situation, speed setting).

Actions are stored in *internal order*: the robot's ground actions, then the human's, each in
grounding order, so an agent's slice of every per-action array is a contiguous view.  Agent action
``k >= 1`` is internal action ``offset[agent] + k - 1``; ``k == 0`` is ``wait``.

Preconditions are kept as per-fact user lists: when a fact becomes true, the "unsatisfied" count of
every action with it as a positive precondition drops by one and that of every action with it as a
negative precondition rises by one.  An action is applicable exactly when its count is zero, so the
per-step work is proportional to the facts that changed, not to the number of actions.  Each fact's
change is one in-place numpy add per actor reading it (:attr:`Compiled.fact_change`), and each
action's effects are stored net of its own delete-then-add (:attr:`Compiled.effects`).  Counts are
int8 (:data:`NEED_DTYPE`; an action has far fewer than 127 preconditions, checked when the tables are
built): a quarter of the memory traffic of int32 for the per-cycle adds and mask tests over thousands
of actions.

:func:`build_tables` computes the flat arrays, :func:`from_tables` the :class:`Compiled` value the
episode indexes; :func:`compiled_for` keeps the arrays on disk (:mod:`dataplan_env.env.compiled_cache`),
so a fresh process reads them instead of grounding, costing and building again.
"""

from __future__ import annotations

import gc
import itertools
import logging
from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from dataplan_env import paths
from dataplan_env.constants import ACTORS
from dataplan_env.env import compiled_cache
from dataplan_env.env.compiled_cache import (
    grounding_arrays,
    grounding_from,
    lines_of,
    ragged,
    text_array,
    unragged,
)
from dataplan_env.errors import BadInputError
from dataplan_env.household import Household
from dataplan_env.symbolic import durations, ground
from dataplan_env.symbolic.domain import load_domain, schema_names
from dataplan_env.symbolic.durations import Durations, durations_for
from dataplan_env.symbolic.ground import GroundAction, Grounding
from dataplan_env.symbolic.interference import InterferenceIndex, lockable_sets, spacing_locks
from dataplan_env.symbolic.pickups import is_pickup

log = logging.getLogger(__name__)

AGENTS = ACTORS
NEED_DTYPE = np.int8  # unsatisfied precondition counts


@dataclass(frozen=True, eq=False)
class Compiled:
    household: Household
    setting: str
    grounding: Grounding
    actions: tuple[GroundAction, ...]  # internal order
    offset: Mapping[str, int]
    count: Mapping[str, int]
    duration: np.ndarray  # [s] per internal action, from the durations table the planner reads
    pos_flat: np.ndarray  # (fact id, action id) pairs of positive preconditions, as two arrays
    pos_owner: np.ndarray
    neg_flat: np.ndarray
    neg_owner: np.ndarray
    pos_users: tuple[np.ndarray, ...]  # per fact: internal actions needing it true
    neg_users: tuple[np.ndarray, ...]  # per fact: internal actions needing it false
    fact_change: tuple[tuple[tuple[slice, np.ndarray], ...], ...]  # per fact: see _fact_changes
    adds: tuple[tuple[int, ...], ...]
    deletes: tuple[tuple[int, ...], ...]
    effects: tuple[tuple[tuple[int, bool], ...], ...]  # per action: (fact, value) as its end leaves them
    locks: tuple[tuple[int, ...], ...]  # lockable object ids per internal action
    objects: tuple[str, ...]  # lockable objects (items, containers, tools)
    schemas: tuple[str, ...]  # the domain's action schemas, in file order
    schema_id: np.ndarray  # per internal action
    pickup: np.ndarray  # bool per internal action
    names: Mapping[str, Mapping[str, int]]  # agent -> ground action name -> agent action index (>= 1)
    fact_names: np.ndarray  # the grounding's facts as an object array (fast boolean indexing)
    interference_index: InterferenceIndex = field(repr=False)
    _blocked_slots: dict[tuple[int, str], np.ndarray] = field(default_factory=dict, repr=False)

    @property
    def n_facts(self) -> int:
        return len(self.grounding.facts)

    def internal(self, agent: str, k: int) -> int:
        return self.offset[agent] + k - 1

    def need_for(self, truth: np.ndarray) -> np.ndarray:
        """Unsatisfied precondition counts for a truth vector (vectorised, used at reset)."""
        n = len(self.actions)
        unsat = np.bincount(self.pos_owner[~truth[self.pos_flat]], minlength=n)
        unsat += np.bincount(self.neg_owner[truth[self.neg_flat]], minlength=n)
        return unsat.astype(NEED_DTYPE)

    def interference(self, running: int, agent: str) -> np.ndarray:
        """``agent``'s actions (0-based local indices) that may not start while ``running`` runs:
        :func:`~dataplan_env.symbolic.interference.interferes` (shared locks, or one changes what the
        other needs or changes: closing the fridge while the other actor takes the egg out of it)."""
        return self.blocked_slots(running, agent) - 1

    def blocked_slots(self, running: int, agent: str) -> np.ndarray:
        """:meth:`interference` as ``agent``'s action indices (local + 1: slot 0 is ``wait``), for masks.

        Cached per pair and shared by every episode of this grounding, so each is computed once."""
        key = (running, agent)
        cached = self._blocked_slots.get(key)
        if cached is None:
            blocked = self.interference_index.blocked(running, self.offset[agent], self.count[agent])
            cached = np.flatnonzero(blocked) + 1
            self._blocked_slots[key] = cached
        return cached

    def conflict(self, i: int, j: int) -> bool:
        """Two actions of different actors that may not start together (the same rule as :meth:`interference`)."""
        agent = self.actions[j].actor
        slots = self.blocked_slots(i, agent)
        k = j - self.offset[agent] + 1
        at = int(slots.searchsorted(k))  # the method: np.searchsorted's dispatch costs more than the search
        return at < slots.size and slots.item(at) == k


def _users(facts: np.ndarray, owners: np.ndarray, n_facts: int) -> tuple[np.ndarray, ...]:
    """Per fact, the actions of the (fact, action) pairs naming it, in pair order."""
    order = np.argsort(facts, kind="stable")
    bounds = np.searchsorted(facts[order], np.arange(n_facts + 1)).tolist()
    owned = owners[order]
    return tuple(owned[a:b] for a, b in itertools.pairwise(bounds))


def _fact_change_arrays(pos_users: tuple[np.ndarray, ...], neg_users: tuple[np.ndarray, ...]
                        ) -> dict[str, np.ndarray]:
    """Per fact, its distinct readers and how each one's unsatisfied count changes when the fact becomes
    true (-1 per positive precondition, +1 per negative one; an action reading it both ways is summed),
    stored flat."""
    readers, signs = [], []
    for pos, neg in zip(pos_users, neg_users, strict=True):
        ids = np.concatenate((pos, neg))
        sign = np.concatenate((np.full(pos.size, -1, dtype=NEED_DTYPE), np.ones(neg.size, dtype=NEED_DTYPE)))
        where, inverse = np.unique(ids, return_inverse=True)
        row = np.zeros(where.size, dtype=NEED_DTYPE)
        np.add.at(row, inverse, sign)
        readers.append(where.tolist())
        signs.append(row)
    flat, starts = ragged(readers, len(readers))
    return {"fc_reader": flat, "fc_start": starts,
            "fc_sign": np.concatenate(signs) if signs else np.zeros(0, NEED_DTYPE)}


def _fact_changes(t: Mapping[str, np.ndarray], n_robot: int, n_actions: int
                  ) -> tuple[tuple[tuple[slice, np.ndarray], ...], ...]:
    """Per fact, ``(where, row)`` segments, one per actor whose actions read it: the unsatisfied counts
    ``need[where]`` change by ``row`` when the fact becomes true and by ``-row`` when it becomes false.
    Each is a slice over the readers' span, so the update is an in-place add on a contiguous view: about
    twice as fast as scattering into the readers' indices, for rows of a few kilobytes (3.3 MB in all
    for household-1)."""
    reader, sign, starts = t["fc_reader"].astype(np.intp), t["fc_sign"], t["fc_start"].tolist()
    if sign.dtype != NEED_DTYPE or sign.shape != reader.shape or (
            reader.size and not 0 <= int(reader.min()) <= int(reader.max()) < n_actions):
        raise ValueError("the fact-change table does not fit the actions")
    out = []
    for a, b in itertools.pairwise(starts):
        ids, row = reader[a:b], sign[a:b]
        k = int(ids.searchsorted(n_robot))  # ids are sorted: the robot's readers, then the human's
        segments = []
        for part, signs in ((ids[:k], row[:k]), (ids[k:], row[k:])):
            if part.size:
                lo, hi = int(part[0]), int(part[-1]) + 1
                dense = np.zeros(hi - lo, dtype=NEED_DTYPE)
                dense[part - lo] = signs
                segments.append((slice(lo, hi), dense))
        out.append(tuple(segments))
    return tuple(out)


def _net_effects(action: GroundAction) -> tuple[tuple[int, bool], ...]:
    """What the end of ``action`` leaves: its deletes then its adds, a fact in both ending true."""
    added = set(action.add)
    return tuple((f, False) for f in dict.fromkeys(action.delete) if f not in added) + tuple(
        (f, True) for f in dict.fromkeys(action.add))


def build_tables(household: Household, grounding: Grounding) -> dict[str, np.ndarray]:
    """The setting-independent tables of ``grounding`` as flat arrays (what the disk cache stores)."""
    order = [i for agent in AGENTS for i, a in enumerate(grounding.actions) if a.actor == agent]
    actions = [grounding.actions[i] for i in order]
    n, n_facts = len(actions), len(grounding.facts)
    most = max((len(set(a.pre_pos)) + len(set(a.pre_neg)) for a in actions), default=0)
    if most > np.iinfo(NEED_DTYPE).max:
        raise BadInputError(f"a ground action of {household.name} has {most} preconditions; the env counts at most "
                            f"{np.iinfo(NEED_DTYPE).max}. Fix: split that action schema into smaller ones")
    pos_flat, pos_start = ragged([tuple(dict.fromkeys(a.pre_pos)) for a in actions], n)
    neg_flat, neg_start = ragged([tuple(dict.fromkeys(a.pre_neg)) for a in actions], n)
    pos_owner = np.repeat(np.arange(n), np.diff(pos_start))
    neg_owner = np.repeat(np.arange(n), np.diff(neg_start))
    held = lockable_sets(actions, grounding.is_place, grounding.objects)
    if household.spacing > 0:  # two bodies need room: places as resources (symbolic/interference.py)
        held = [h | extra for h, extra in zip(held, spacing_locks(household, actions, household.spacing), strict=True)]
    objects = sorted({o for h in held for o in h})
    object_id = {o: k for k, o in enumerate(objects)}
    lock_ids, lock_start = ragged([sorted(object_id[o] for o in h) for h in held], n)
    effects = [_net_effects(a) for a in actions]
    eff_fact, eff_start = ragged([[f for f, _ in e] for e in effects], n)
    eff_value = np.fromiter((v for e in effects for _, v in e), dtype=bool, count=eff_fact.size)
    # the names only: reading them off the grounding's domain text skips a 0.2-s parse in a fresh process
    schemas = schema_names(grounding.domain_text) if grounding.domain_text else tuple(
        s.name for s in load_domain().schemas)
    schema_index = {s: k for k, s in enumerate(schemas)}
    pos_users = _users(pos_flat, pos_owner, n_facts)
    neg_users = _users(neg_flat, neg_owner, n_facts)
    return {
        "order": np.array(order, dtype=np.int64), "n_robot": np.array(sum(a.actor == "robot" for a in actions)),
        "pos_flat": pos_flat, "pos_owner": pos_owner, "neg_flat": neg_flat, "neg_owner": neg_owner,
        **_fact_change_arrays(pos_users, neg_users),
        "lock_ids": lock_ids, "lock_start": lock_start, "lockables": text_array(objects), "n_lockables": np.array(len(objects)),
        "eff_fact": eff_fact, "eff_value": eff_value, "eff_start": eff_start,
        "schemas": text_array(schemas), "n_schemas": np.array(len(schemas)),
        "schema_id": np.array([schema_index[a.schema] for a in actions], dtype=np.int64),
        "pickup": np.array([is_pickup(a.schema) for a in actions], dtype=bool),
    }


def from_tables(household: Household, setting: str, grounding: Grounding, table: Durations,
                t: Mapping[str, np.ndarray]) -> Compiled:
    """The :class:`Compiled` tables of ``grounding`` from :func:`build_tables`' arrays (fresh or read back)."""
    n, n_facts = len(grounding.actions), len(grounding.facts)
    order = t["order"]
    if order.shape != (n,) or not np.array_equal(np.sort(order), np.arange(n)):
        raise ValueError("the action order is not a permutation of the grounding's actions")
    for flat, owner in ((t["pos_flat"], t["pos_owner"]), (t["neg_flat"], t["neg_owner"])):
        if flat.shape != owner.shape or (flat.size and not (0 <= flat.min() and flat.max() < n_facts
                                                              and 0 <= owner.min() and owner.max() < n)):
            raise ValueError("a precondition pair is out of range")
    acts = grounding.actions
    actions = tuple(acts[i] for i in order.tolist())
    n_robot = int(t["n_robot"])
    offset, count = {"robot": 0, "human": n_robot}, {"robot": n_robot, "human": n - n_robot}
    objects = tuple(lines_of(t["lockables"], int(t["n_lockables"])))
    locks = unragged(t["lock_ids"], t["lock_start"])
    schemas = tuple(lines_of(t["schemas"], int(t["n_schemas"])))
    pairs = list(zip(t["eff_fact"].tolist(), t["eff_value"].tolist(), strict=True))  # (fact, value) per effect
    starts = t["eff_start"].tolist()
    effects = tuple(tuple(pairs[a:b]) for a, b in itertools.pairwise(starts))
    if len(locks) != n or len(effects) != n or any(o >= len(objects) for lock in locks for o in lock):
        raise ValueError("the lock or effect lists do not fit the actions")
    pos_flat, pos_owner = t["pos_flat"].astype(np.intp), t["pos_owner"].astype(np.intp)
    neg_flat, neg_owner = t["neg_flat"].astype(np.intp), t["neg_owner"].astype(np.intp)
    held = [frozenset(objects[o] for o in lock) for lock in locks]
    names = {agent: {a.name: k + 1 for k, a in enumerate(actions[offset[agent]: offset[agent] + count[agent]])}
             for agent in AGENTS}
    return Compiled(
        household=household, setting=setting, grounding=grounding, actions=actions, offset=offset, count=count,
        duration=np.array(table.seconds, dtype=np.float64)[order],
        pos_flat=pos_flat, pos_owner=pos_owner, neg_flat=neg_flat, neg_owner=neg_owner,
        pos_users=_users(pos_flat, pos_owner, n_facts), neg_users=_users(neg_flat, neg_owner, n_facts),
        fact_change=_fact_changes(t, n_robot, n),
        adds=tuple(a.add for a in actions), deletes=tuple(a.delete for a in actions), effects=effects,
        locks=tuple(locks), objects=objects, schemas=schemas, schema_id=t["schema_id"].astype(np.intp),
        pickup=t["pickup"].astype(bool), names=names, fact_names=np.array(grounding.facts, dtype=object),
        interference_index=InterferenceIndex(actions, n_facts, grounding.is_place, held),
    )


def compile_household(household: Household, grounding: Grounding, setting: str) -> Compiled:
    return from_tables(household, setting, grounding, durations_for(household, grounding, setting),
                       build_tables(household, grounding))


_COMPILED: dict[tuple[str, str, str], Compiled] = {}


def compiled_for(household: Household, setting: str) -> Compiled:
    """Cached tables for ``household`` (a scenario's situation already applied, if any) and ``setting``:
    from memory, else the disk cache (:mod:`dataplan_env.env.compiled_cache`), else built (and stored).

    Keyed by the household's content fingerprint (and its name, which the tables carry for messages),
    never re-loaded by name.
    """
    key = (household.fingerprint, household.name, setting)
    found = _COMPILED.get(key)
    if found is None:
        found = _load_or_build(household, setting)
        if len(_COMPILED) >= 16:
            _COMPILED.pop(next(iter(_COMPILED)))
        _COMPILED[key] = found
    return found


def _load_or_build(household: Household, setting: str) -> Compiled:
    """The garbage collector is paused meanwhile: the ~100,000 objects read or built are all kept, and
    collections triggered by their allocation would only traverse them."""
    paused = gc.isenabled()
    gc.disable()
    try:
        return _read_or_build(household, setting)
    finally:
        if paused:
            gc.enable()


def _read_or_build(household: Household, setting: str) -> Compiled:
    domain_text = paths.domain_path().read_text()
    cache_key = compiled_cache.key(household, setting, AGENTS, domain_text)
    stored = compiled_cache.load(cache_key)
    if stored is not None:
        try:
            g = ground.remembered(household, AGENTS) or grounding_from(stored, household, domain_text)
            table = Durations(g, setting, tuple(stored["tenths"].tolist()))
            found = from_tables(household, setting, g, table, stored)
        except (ValueError, KeyError, IndexError, TypeError) as err:
            log.warning("ignoring compiled-table cache %s (%s); rebuilding", compiled_cache.path_for(cache_key), err)
        else:  # later groundings and duration look-ups in this process (the planner's) reuse these
            ground.remember(household, g)
            durations.remember(household, table)
            return found
    g = ground.grounding_of(household, AGENTS)
    table = durations_for(household, g, setting)
    tables = build_tables(household, g)
    if g.domain_text == domain_text:  # grounded from the default domain: what the key says
        compiled_cache.store(cache_key, {**grounding_arrays(g), **tables, "tenths": np.array(table.tenths)})
    return from_tables(household, setting, g, table, tables)
