"""Ground the joint domain for one household, once.

Objects are fixed per household, so grounding happens once per (household, actors) and is cached:
in memory, and on disk as JSON keyed by the domain text, the household fingerprint and the actor set
(:mod:`dataplan_env.symbolic.ground_cache`), so a fresh process skips both the PDDL parse and the
grounding.  Static preconditions are checked while parameters are bound (so the join stays small) and
then compiled away.  The result lists every operator with its fact indices; costs are attached
separately (they depend on the speed setting): the durations table, :mod:`dataplan_env.symbolic.durations`.

Grounding is bounded: more than ``max_operators`` operators, or past ``deadline_s`` seconds, raises
:class:`GroundingLimitError` (a household with 20,000 objects fails in seconds, not gigabytes).  The
time bound is its own setting, never the planner's search limit (:func:`grounding_limit_s`): none for
the bundled households, which always ground; for a user's file ``$DATAPLAN_GROUNDING_LIMIT_S``, else
10 s + 0.5 s per item (at most 600 s), an order of magnitude above what grounding needs on 2 cores.
"""

from __future__ import annotations

import math
import os
import time
from collections.abc import Iterable

from dataplan_env import paths
from dataplan_env.constants import ACTORS
from dataplan_env.errors import BadInputError
from dataplan_env.household import Household, load_household
from dataplan_env.progress import first_run_notice
from dataplan_env.symbolic import facts as F
from dataplan_env.symbolic import ground_cache
from dataplan_env.symbolic.domain import Domain, Schema, load_domain
from dataplan_env.symbolic.grounding import GroundAction, Grounding

MAX_OPERATORS = 200_000
"""Default cap on ground operators (household-1 with both actors has about 13,000)."""
GROUNDING_LIMIT_ENV = "DATAPLAN_GROUNDING_LIMIT_S"
"""Environment variable: the time bound [s] on grounding a user's household file (0: none)."""
LIMIT_BASE_S = 10.0
"""The default bound on grounding a user's household [s], plus :data:`LIMIT_PER_ITEM_S` per item."""
LIMIT_PER_ITEM_S = 0.5
LIMIT_MAX_S = 600.0


class GroundingLimitError(BadInputError, ValueError):
    """Grounding would exceed its operator cap or its time limit; the message names the fix."""


def _bind(atom: tuple[str, tuple[str, ...]], env: dict[str, str]) -> str:
    return F.fact(atom[0], *(env.get(v, v) for v in atom[1]))


def _ground_schema(schema: Schema, domain: Domain, by_type: dict[str, list[str]],
                   statics: frozenset[str], static_preds: frozenset[str]) -> Iterable[dict[str, str]]:
    """Yield parameter bindings whose static preconditions hold, checking each as early as possible."""
    variables = [v for v, _ in schema.params]
    static_pos = [a for a in schema.pre_pos if a[0] in static_preds]
    static_neg = [a for a in schema.pre_neg if a[0] in static_preds]
    # checks[k]: static atoms whose variables are all bound once variables[:k+1] are bound
    def ready(atom, k):
        return all(v in variables[: k + 1] or v not in variables for v in atom[1]) and any(
            v == variables[k] for v in atom[1])
    checks = [([a for a in static_pos if ready(a, k)], [a for a in static_neg if ready(a, k)])
              for k in range(len(variables))]
    neq = [(variables.index(a), variables.index(b), a, b) for a, b in schema.not_equal]

    env: dict[str, str] = {}

    def rec(k: int) -> Iterable[dict[str, str]]:
        if k == len(variables):
            yield dict(env)
            return
        var, typ = schema.params[k]
        pos, neg = checks[k]
        for obj in by_type.get(typ, ()):
            env[var] = obj
            if any(max(i, j) == k and env[a] == env[b] for i, j, a, b in neq):
                continue
            if all(_bind(a, env) in statics for a in pos) and not any(_bind(a, env) in statics for a in neg):
                yield from rec(k + 1)
        env.pop(var, None)

    yield from rec(0)


def _limit_error(household: Household, what: str) -> GroundingLimitError:
    return GroundingLimitError(
        f"grounding {household.name} {what}; the household has {len(household.items)} items. Fix: use "
        f"fewer objects or places in the household file, or raise the bound with ${GROUNDING_LIMIT_ENV} "
        "(seconds, 0 for none)")


def is_bundled(household: Household) -> bool:
    """Whether ``household`` was read from the package's own households folder."""
    if household.source is None:
        return False
    return household.source.resolve().parent == (paths.assets_dir() / "households").resolve()


def grounding_limit_s(household: Household) -> float | None:
    """The wall-clock bound [s] on grounding ``household`` afresh, ``None`` for no bound: none for a
    bundled household; else ``$DATAPLAN_GROUNDING_LIMIT_S`` (0 for none) if set, else
    :data:`LIMIT_BASE_S` + :data:`LIMIT_PER_ITEM_S` per item, at most :data:`LIMIT_MAX_S`."""
    if is_bundled(household):
        return None
    configured = os.environ.get(GROUNDING_LIMIT_ENV, "").strip()
    if configured:
        try:
            value = float(configured)
        except ValueError:
            value = math.nan
        if not math.isfinite(value) or value < 0:
            raise ValueError(f"${GROUNDING_LIMIT_ENV}={configured!r} is not a number of seconds >= 0; "
                             "set it to e.g. 120, or 0 for no bound")
        return value or None
    return min(LIMIT_MAX_S, LIMIT_BASE_S + LIMIT_PER_ITEM_S * len(household.items))


def ground(household: Household, actors: tuple[str, ...] = ACTORS,
           domain: Domain | None = None, *, deadline_s: float | None = None,
           max_operators: int = MAX_OPERATORS) -> Grounding:
    """Ground the domain for ``household`` and ``actors``; ``deadline_s`` is a wall-clock limit [s]."""
    t0 = time.perf_counter()
    domain = domain or load_domain()
    objects = F.objects(household, actors)
    by_type: dict[str, list[str]] = {}
    for name, typ in objects.items():
        for t in domain.supertypes(typ):
            by_type.setdefault(t, []).append(name)
    statics = F.static_facts(household, actors)
    static_preds = frozenset(domain.predicates) - domain.fluents

    index: dict[str, int] = {}
    facts: list[str] = []

    def fid(f: str) -> int:
        if f not in index:
            index[f] = len(facts)
            facts.append(f)
        return index[f]

    # Every initial fluent gets an index even if no action mentions it (the env reports them).
    for f in sorted(F.initial_fluents(household, actors)):
        fid(f)
    actions: list[GroundAction] = []
    for schema in domain.schemas:
        for env in _ground_schema(schema, domain, by_type, statics, static_preds):
            if len(actions) >= max_operators:
                raise _limit_error(household, f"needs more than {max_operators:,} operators")
            if deadline_s is not None and len(actions) % 512 == 0 and time.perf_counter() - t0 > deadline_s:
                raise _limit_error(household, f"took more than {deadline_s:g} s")
            args = tuple(env[v] for v, _ in schema.params)

            def dyn(atoms: tuple, binding: dict[str, str] = env) -> tuple[int, ...]:
                """Fact ids of the bound dynamic atoms (statics were checked while binding)."""
                return tuple(fid(_bind(a, binding)) for a in atoms if a[0] not in static_preds)

            actions.append(GroundAction(
                name=" ".join((schema.name, *args)), schema=schema.name, args=args,
                pre_pos=dyn(schema.pre_pos), pre_neg=dyn(schema.pre_neg), add=dyn(schema.add),
                delete=dyn(schema.delete),
                cost_term=(schema.cost[0], tuple(env.get(v, v) for v in schema.cost[1]))))
    return Grounding(household.name, actors, tuple(facts), index, tuple(actions), statics, objects, domain.text)


_CACHE: dict[tuple[str, tuple[str, ...]], Grounding] = {}


def grounding_of(household: Household, actors: tuple[str, ...] = ACTORS, *,
                 deadline_s: float | None = None) -> Grounding:
    """The household grounded for ``actors``: from memory, else the disk cache, else grounded now (and
    stored).  Keyed by the household's fingerprint, so a scenario's situated household gets its own
    grounding; ``deadline_s`` [s] bounds a fresh grounding (default :func:`grounding_limit_s`)."""

    key = (household.fingerprint, tuple(actors))
    if key not in _CACHE:
        found = ground_cache.load(household, tuple(actors))
        if found is None:
            limit = grounding_limit_s(household) if deadline_s is None else deadline_s
            with first_run_notice(f"building the grounding cache for {household.name}"):
                found = ground(household, tuple(actors), deadline_s=limit)
                ground_cache.store(household, found)
        _CACHE[key] = found
    return _CACHE[key]


def remembered(household: Household, actors: tuple[str, ...] = ACTORS) -> Grounding | None:
    """The grounding held in memory for ``household`` and ``actors``, if any (nothing is read or built)."""
    return _CACHE.get((household.fingerprint, tuple(actors)))


def remember(household: Household, g: Grounding) -> None:
    """Serve ``g`` as this household's grounding for ``g.actors`` from now on (``g`` read from another
    cache that holds the same grounding, e.g. the planner's planning-state file)."""
    _CACHE[(household.fingerprint, tuple(g.actors))] = g


def grounding_for(household_name: str, actors: tuple[str, ...] = ACTORS) -> Grounding:
    """Cached grounding of a named household."""
    return grounding_of(load_household(household_name), actors)
