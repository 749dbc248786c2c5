"""A household described in the domain's vocabulary: typed objects, static facts, initial fluents.

Facts are PDDL atoms written as strings, ``"(on egg fridge)"``; they are the join key between the
household file, the planner's problem text, the env's state and the infos researchers read.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping

from dataplan_env.constants import ACTORS
from dataplan_env.household import Household, Item

# Who can do the actions only one actor can: the knife (slice, peel), the iron and an open flame (light
# candles) are the human's; the robot's own suction unit (auto-vacuum) is the robot's.
CAPABILITIES = {"can-slice": ("human",), "can-iron": ("human",), "can-peel": ("human",), "can-light": ("human",),
                "can-auto-vacuum": ("robot",)}
HANDS = ("h0", "h1", "h2")
"""The count objects of ``(hands-free ?a ?n)``: no, one or both of an actor's two hands free."""
_PROP_PREDICATES = ("boilable", "fryable", "toastable", "bakeable", "sliceable", "peelable", "rinsable", "pourable",
                    "brewable", "steepable", "candle", "vacuum-cleaner", "mop-tool", "broom", "cloth", "duster",
                    "extinguisher", "lighter", "cling-film")


def fact(predicate: str, *args: str) -> str:
    return f"({predicate} {' '.join(args)})" if args else f"({predicate})"


Atom = tuple[str, ...]
"""A fact as its tokens, predicate first: ``("on", "egg", "fridge")``."""


def split_fact(f: str) -> Atom:
    """``"(on egg fridge)"`` -> ``("on", "egg", "fridge")``: the one parser of fact strings."""
    return tuple(f[1:-1].split(" "))


def actor_places(facts: Iterable[str], defaults: Mapping[str, str]) -> dict[str, str]:
    """Where each actor of ``defaults`` (actor -> place when no ``(at a p)`` fact says) stands."""
    at = dict(defaults)
    for f in facts:
        if f.startswith("(at "):
            p = split_fact(f)
            if p[1] in at:
                at[p[1]] = p[2]
    return at


def objects(household: Household, actors: tuple[str, ...] = ACTORS) -> dict[str, str]:
    """Object name -> most specific domain type, in a stable order."""
    out: dict[str, str] = {a: "actor" for a in actors}
    out.update({r.name: "room" for r in household.rooms})
    out.update({p.name: ("appliance" if p.appliance else "place") for p in household.places})
    out.update({i.name: i.type for i in household.items})
    out.update({n: "count" for n in HANDS})
    return out


def grip_facts(item: Item) -> tuple[str, ...]:
    """``(grip i n m)``: holding ``item`` turns ``n`` free hands into ``m`` (both for a two-handed one)."""
    if item.two_handed:
        return (fact("grip", item.name, "h2", "h0"),)
    return fact("grip", item.name, "h2", "h1"), fact("grip", item.name, "h1", "h0")


def static_facts(household: Household, actors: tuple[str, ...] = ACTORS) -> frozenset[str]:
    """Facts no action changes: the house layout, object properties and actor capabilities."""
    out: set[str] = {fact("some", "h1"), fact("some", "h2")}
    for p in household.places:
        out.add(fact("place-in", p.name, p.room))
        if p.openable:
            out.add(fact("openable", p.name))
        out.update(fact(flag, p.name) for flag in p.flags)
    holders: dict[str, list[str]] = {}  # item type or container kind -> containers that hold it
    for c in household.containers():
        for what in c.holds:
            holders.setdefault(what, []).append(c.name)
    for i in household.items:
        if i.pickable:
            out.add(fact("pickable", i.name))
        out.update(fact(prop, i.name) for prop in i.props if prop in _PROP_PREDICATES)
        out.update(fact(flag, i.name) for flag in i.flags)
        out.update(fact("can-place", i.name, p.name) for p in household.places if p.takes(i))
        kinds = (i.type,) if i.kind is None else (i.type, i.kind)
        out.update(fact("fits", i.name, c) for k in kinds for c in holders.get(k, ()) if c != i.name)
        out.update(grip_facts(i))
    out.update(fact("leftover", i) for i in household.initial.leftover)
    for capability, able in CAPABILITIES.items():
        out.update(fact(capability, a) for a in able if a in actors)
    return frozenset(out)


def hands_empty(actor: str) -> str:
    """The fact that holds exactly when ``actor`` holds nothing (both hands free)."""
    return fact("hands-free", actor, "h2")


def initial_fluents(household: Household, actors: tuple[str, ...] = ACTORS,
                    starts: dict[str, str] | None = None) -> frozenset[str]:
    """The household's initial situation, with actors at their start places (or ``starts``)."""
    starts = starts or {}
    ini = household.initial
    out: set[str] = set()
    for a in actors:
        out.add(fact("at", a, starts.get(a, household.actors[a].start)))
        out.add(hands_empty(a))
    for p in household.places:
        if not p.openable:
            out.add(fact("accessible", p.name))
    for i in household.items:
        out.add(fact("on", i.name, i.on) if i.on else fact("in", i.name, i.inside or ""))
        if i.type == "clothes":
            out.add(fact("dry", i.name))
        if i.type == "clothes" or "tableware" in i.flags:
            out.add(fact("dirty" if i.name in ini.dirty else "clean", i.name))
        if i.type == "electronics" and i.name not in ini.uncharged:
            out.add(fact("charged", i.name))
        if "peelable" in i.props:
            out.add(fact("unpeeled", i.name))
    holders = {i.inside for i in household.items if i.inside}
    for i in household.items:
        if i.type == "container" and "drink" in i.holds and i.name not in holders:
            out.add(fact("empty", i.name))
    return frozenset(out)
