"""The durations table: each ground action's duration for one cost model, built once.

Operator index ``i`` (the position in ``grounding.actions``) -> ``tenths[i]``, the integer cost Fast
Downward minimises, and ``seconds[i] = tenths[i] / 10``, the duration the env's clock, the schedules
and the benchmarks use.  The env (:mod:`dataplan_env.env.compiled`), the planner's costed operators,
the PDDL writer and the benchmarks all read this one table, so they agree by construction.

Tables are kept per (household fingerprint, actors, setting) in memory and their integer costs on disk
(:func:`~dataplan_env.symbolic.ground_cache.load_costs`, keyed by the travel distances); a caller that
read the same costs from another cache (the planner's planning-state file) hands them over with
:func:`remember`, so the geometry is never looked up for durations already known.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

from dataplan_env.costs import CostModel, cost_model_for
from dataplan_env.household import Household
from dataplan_env.symbolic import ground_cache
from dataplan_env.symbolic.grounding import GroundAction, Grounding

__all__ = ["Durations", "durations_for", "remember"]


@dataclass(frozen=True, eq=False)
class Durations:
    """Durations of one grounding's actions under one speed setting, indexed like ``grounding.actions``."""

    grounding: Grounding
    setting: str
    tenths: tuple[int, ...]  # [0.1 s] integer costs, each >= 1
    seconds: tuple[float, ...] = field(init=False, repr=False)  # [s] exactly tenths / 10

    def __post_init__(self) -> None:
        if len(self.tenths) != len(self.grounding.actions):
            raise ValueError(f"{len(self.tenths)} durations for {len(self.grounding.actions)} ground actions "
                             f"of {self.grounding.household}; rebuild the table from its grounding")
        object.__setattr__(self, "seconds", tuple(t / 10 for t in self.tenths))

    @classmethod
    def from_model(cls, model: CostModel, grounding: Grounding) -> Durations:
        """The table computed from the cost model (travel distances looked up as needed)."""
        return cls(grounding, model.setting, tuple(model.tenths(a.schema, a.args) for a in grounding.actions))

    def index(self, action: GroundAction | str) -> int:
        """The operator index of a ground action of this grounding (or its name)."""
        name = action if isinstance(action, str) else action.name
        found = self._indices.get(name)
        if found is None:
            raise KeyError(f"'{name}' is not a ground action of {self.grounding.household} for actors "
                           f"{', '.join(self.grounding.actors)}")
        return found

    @property
    def _indices(self) -> dict[str, int]:
        cached = self.__dict__.get("_by_name")
        if cached is None:
            cached = {a.name: i for i, a in enumerate(self.grounding.actions)}
            object.__setattr__(self, "_by_name", cached)
        return cached

    def seconds_of(self, steps: Sequence[GroundAction]) -> list[float]:
        """Each step's duration [s]."""
        seconds, index = self.seconds, self._indices
        return [seconds[index[a.name]] for a in steps]

    def tenths_of(self, steps: Sequence[GroundAction]) -> int:
        """The steps' summed integer cost [0.1 s]: the paper's C(pi) in Fast Downward's units."""
        tenths, index = self.tenths, self._indices
        return sum(tenths[index[a.name]] for a in steps)


_Key = tuple[str, tuple[str, ...], str]
_TABLES: dict[_Key, Durations] = {}


def _key(household: Household, grounding: Grounding, setting: str) -> _Key:
    return household.fingerprint, tuple(grounding.actors), setting


def durations_for(household: Household, grounding: Grounding, setting: str) -> Durations:
    """The table of ``grounding`` (of ``household``) under ``setting``: from memory, else the disk cache of
    integer costs, else computed from :func:`~dataplan_env.costs.cost_model_for` (and stored)."""
    key = _key(household, grounding, setting)
    found = _TABLES.get(key)
    if found is None:
        model = cost_model_for(household, setting)  # geometry seed 0, as everywhere
        ckey = ground_cache.costs_key((household.fingerprint, "\n".join(a.name for a in grounding.actions)),
                                      setting, model.distances)
        costs = ground_cache.load_costs(ckey, len(grounding.actions))
        if costs is None:
            found = Durations.from_model(model, grounding)
            ground_cache.store_costs(ckey, list(found.tenths))
        else:
            found = Durations(grounding, setting, tuple(costs))
        _TABLES[key] = found
    return found


def remember(household: Household, table: Durations) -> None:
    """Serve ``table`` (integer costs read from another cache of the same numbers) from now on."""
    _TABLES[_key(household, table.grounding, table.setting)] = table
