"""A scenario's ``situation``: extra facts that hold when the scenario is posed.

A scenario in a household file states its facts twice: as free text (``requirements``, shown to the
model) and as a ``situation`` table of state changes, e.g. ``{ dirty = ["office_clothes"] }``. Keys:

* ``dirty``: dishes or clothes that are dirty (``(clean x)`` becomes ``(dirty x)``);
* ``uncharged``: electronic devices that are flat (``(charged x)`` is dropped);
* ``leftover``: food left over, to be thrown away;
* ``dirty_rooms``: rooms that need cleaning;
* ``unavailable``: objects the house does not have right now; they disappear from the state and the
  tasks that need them disappear from the task list offered to the model.

The values add to the household's ``[initial]`` situation (a situation never makes something clean).
Two pure functions apply them: :func:`apply_situation` to a set of fluents (e.g. the state observed in an
episode) and :func:`situated_household` to a :class:`~dataplan_env.household.Household`, whose
``initial`` then includes the situation, so that the task catalogue, the goal mapping and
``initial_fluents`` all see it.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import replace
from typing import Any

from dataplan_env.household import Household
from dataplan_env.household.model import SITUATION_KEYS, Situation
from dataplan_env.symbolic.facts import fact, split_fact

__all__ = ["SITUATION_KEYS", "Situation", "apply_situation", "situated_household"]

def _removed(household: Household, unavailable: Iterable[str]) -> set[str]:
    """The unavailable objects plus everything inside an unavailable container."""
    gone = set(unavailable)
    gone |= {i.name for i in household.items if i.inside in gone}
    return gone


def apply_situation(
    household: Household, fluents: Iterable[str], situation: Situation | Mapping[str, Any] | None
) -> frozenset[str]:
    """The fluents with the situation applied (a pure function).

    ``dirty`` replaces ``(clean x)`` by ``(dirty x)``; ``uncharged`` drops ``(charged x)``; ``unavailable``
    drops every fact that mentions the object (or something inside it). ``leftover`` and ``dirty_rooms``
    have no fluent in the domain (leftovers are a static fact, a dirty room is one not yet vacuumed or
    mopped); they drop ``(disposed x)`` / ``(vacuumed r)`` / ``(mopped r)`` so the state does not claim
    the opposite, and otherwise live in :func:`situated_household`'s ``initial``.
    """
    s = Situation.from_mapping(situation, household)
    out = set(fluents)
    for name in s.dirty:
        out.discard(fact("clean", name))
        out.add(fact("dirty", name))
    for name in s.uncharged:
        out.discard(fact("charged", name))
    for name in s.leftover:
        out.discard(fact("disposed", name))
    for room in s.dirty_rooms:
        out.discard(fact("vacuumed", room))
        out.discard(fact("mopped", room))
    gone = _removed(household, s.unavailable)
    if gone:
        out = {f for f in out if not gone.intersection(split_fact(f)[1:])}
    return frozenset(out)


def _union(first: Iterable[str], second: Iterable[str], gone: set[str]) -> tuple[str, ...]:
    return tuple(n for n in dict.fromkeys((*first, *second)) if n not in gone)


def situated_household(household: Household, situation: Situation | Mapping[str, Any] | None) -> Household:
    """A copy of ``household`` whose ``initial`` includes the situation and without unavailable objects.

    The copy keeps the name, routines and scenarios; ``initial_fluents`` of it equals
    :func:`apply_situation` of the original's initial fluents (for the fluents the situation touches),
    and the task catalogue of it no longer offers tasks that need an unavailable object (a dish without
    its ingredient, a drink without its bottle).
    """
    s = Situation.from_mapping(situation, household)
    if s.empty:
        return household
    gone = _removed(household, s.unavailable)
    ini = household.initial
    dirty = _union(ini.dirty, s.dirty, gone)
    initial = replace(
        ini,
        dirty=dirty,
        uncharged=_union(ini.uncharged, s.uncharged, gone),
        leftover=_union(ini.leftover, s.leftover, gone),
        remaining=_union(ini.remaining, (), gone),
        dusty=_union(ini.dusty, (), gone),
        dirty_rooms=_union(ini.dirty_rooms, s.dirty_rooms, set()),
        decorations={d: p for d, p in ini.decorations.items() if d not in gone},
    )
    items = tuple(i for i in household.items if i.name not in gone)
    return replace(household, items=items, initial=initial)
