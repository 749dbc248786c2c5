"""Static tables of the event-clock engine, built once per (household, situation, speed setting).

Actions are stored in *internal order*: the robot's ground actions, then the human's, each in
grounding order, so an agent's slice of every per-action array is a contiguous view.  Agent action
``k >= 1`` is internal action ``offset[agent] + k - 1``; ``k == 0`` is ``wait``.

Preconditions are kept as per-fact user lists: when a fact becomes true, the "unsatisfied" count of
every action with it as a positive precondition drops by one and that of every action with it as a
negative precondition rises by one.  An action is applicable exactly when its count is zero, so the
per-step work is proportional to the facts that changed, not to the number of actions.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from dataplan_env.constants import ACTORS
from dataplan_env.household import Household
from dataplan_env.symbolic.domain import load_domain, schema_names
from dataplan_env.symbolic.durations import durations_for
from dataplan_env.symbolic.ground import GroundAction, Grounding, grounding_of
from dataplan_env.symbolic.interference import InterferenceIndex, lockable_sets, spacing_locks
from dataplan_env.symbolic.pickups import is_pickup

AGENTS = ACTORS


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
    dense_change: tuple[tuple[int, np.ndarray] | None, ...]  # per fact with many users: see _dense_changes
    adds: tuple[tuple[int, ...], ...]
    deletes: tuple[tuple[int, ...], ...]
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
        return unsat.astype(np.int32)

    def update_need(self, need: np.ndarray, f: int, value: bool) -> None:
        """Update unsatisfied counts ``need`` in place for fact ``f`` becoming ``value`` (it was not)."""
        dense = self.dense_change[f]
        if dense is not None:  # many readers close together: one contiguous add
            lo, row = dense
            users = need[lo: lo + row.size]
            if value:
                users += row
            else:
                users -= row
            return
        pos, neg = self.pos_users[f], self.neg_users[f]
        step = -1 if value else 1
        if pos.size:
            need[pos] += step
        if neg.size:
            need[neg] -= step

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
        at = int(np.searchsorted(slots, k))
        return at < slots.size and int(slots[at]) == k


def _users(pairs_fact: list[int], pairs_action: list[int], n_facts: int) -> tuple[np.ndarray, ...]:
    buckets: list[list[int]] = [[] for _ in range(n_facts)]
    for f, a in zip(pairs_fact, pairs_action, strict=True):
        buckets[f].append(a)
    return tuple(np.asarray(b, dtype=np.intp) for b in buckets)


def _dense_changes(pos_users: tuple[np.ndarray, ...], neg_users: tuple[np.ndarray, ...], n_actions: int
                   ) -> tuple[tuple[int, np.ndarray] | None, ...]:
    """Per fact read by many actions close together (the hand counts, an actor's place): ``(lo, row)``,
    the change of the unsatisfied counts of actions ``lo, lo + 1, ...`` when the fact becomes true
    (-1 per positive user, +1 per negative one).  Adding a contiguous row is about ten times faster
    than scattering into thousands of indices; other facts keep the scatter (``None``)."""
    out: list[tuple[int, np.ndarray] | None] = []
    for pos, neg in zip(pos_users, neg_users, strict=True):
        users = pos.size + neg.size
        if users < 64:
            out.append(None)
            continue
        lo = int(min(pos.min(initial=n_actions), neg.min(initial=n_actions)))
        hi = int(max(pos.max(initial=-1), neg.max(initial=-1))) + 1
        if hi - lo > 16 * users:
            out.append(None)
            continue
        row = np.zeros(hi - lo, dtype=np.int32)
        np.subtract.at(row, pos - lo, 1)
        np.add.at(row, neg - lo, 1)
        out.append((lo, row))
    return tuple(out)


def compile_household(household: Household, grounding: Grounding, setting: str) -> Compiled:
    table = durations_for(household, grounding, setting)
    by_actor = {agent: [a for a in grounding.actions if a.actor == agent] for agent in AGENTS}
    actions = tuple(by_actor["robot"] + by_actor["human"])
    offset = {"robot": 0, "human": len(by_actor["robot"])}
    count = {agent: len(by_actor[agent]) for agent in AGENTS}
    n_facts = len(grounding.facts)

    pos_f, pos_a, neg_f, neg_a = [], [], [], []
    for n, a in enumerate(actions):
        for f in dict.fromkeys(a.pre_pos):
            pos_f.append(f)
            pos_a.append(n)
        for f in dict.fromkeys(a.pre_neg):
            neg_f.append(f)
            neg_a.append(n)

    pos_users, neg_users = _users(pos_f, pos_a, n_facts), _users(neg_f, neg_a, n_facts)
    held = lockable_sets(actions, grounding.is_place, grounding.objects)
    if household.spacing > 0:  # two bodies need room: places as resources (symbolic/interference.py)
        held = [h | extra for h, extra in zip(held, spacing_locks(household, actions, household.spacing), strict=True)]
    objects = tuple(sorted({o for h in held for o in h}))
    object_id = {o: n for n, o in enumerate(objects)}
    locks = tuple(tuple(sorted(object_id[o] for o in h)) for h in held)

    # the names only: reading them off the grounding's domain text skips a 0.2-s parse in a fresh process
    schemas = schema_names(grounding.domain_text) if grounding.domain_text else tuple(
        s.name for s in load_domain().schemas)
    schema_index = {s: n for n, s in enumerate(schemas)}
    names = {agent: {a.name: k + 1 for k, a in enumerate(by_actor[agent])} for agent in AGENTS}
    return Compiled(
        household=household, setting=setting, grounding=grounding, actions=actions, offset=offset, count=count,
        duration=np.array(table.seconds_of(actions), dtype=np.float64),
        pos_flat=np.asarray(pos_f, dtype=np.intp), pos_owner=np.asarray(pos_a, dtype=np.intp),
        neg_flat=np.asarray(neg_f, dtype=np.intp), neg_owner=np.asarray(neg_a, dtype=np.intp),
        pos_users=pos_users, neg_users=neg_users, dense_change=_dense_changes(pos_users, neg_users, len(actions)),
        adds=tuple(a.add for a in actions), deletes=tuple(a.delete for a in actions), locks=locks,
        objects=objects, schemas=schemas,
        schema_id=np.array([schema_index[a.schema] for a in actions], dtype=np.intp),
        pickup=np.array([is_pickup(a.schema) for a in actions], dtype=bool), names=names,
        fact_names=np.array(grounding.facts, dtype=object),
        interference_index=InterferenceIndex(actions, n_facts, grounding.is_place, held),
    )


_COMPILED: dict[tuple[str, str, str], Compiled] = {}


def compiled_for(household: Household, setting: str) -> Compiled:
    """Cached tables for ``household`` (a scenario's situation already applied, if any) and ``setting``.

    Keyed by the household's content fingerprint (and its name, which the tables carry for messages),
    never re-loaded by name.
    """
    key = (household.fingerprint, household.name, setting)
    found = _COMPILED.get(key)
    if found is None:
        found = compile_household(household, grounding_of(household, AGENTS), setting)
        if len(_COMPILED) >= 16:
            _COMPILED.pop(next(iter(_COMPILED)))
        _COMPILED[key] = found
    return found
