"""Task instances -> PDDL goal literals, given the household and its current state.

Each family has a small goal function.  Goals are computed from the state at the time the tasks are
posed (the dishes that are dirty now, the devices that are not charged now); containers a goal needs
(a plate to serve on, a glass to pour into) are allocated once per goal so that two tasks never
claim the same glass, and the same dish shares its bowl between "prepare" and "serve".

The allocation is the planner's choice, not the task's: a fruit salad made in another bowl is still a
fruit salad.  :attr:`Goal.accepted` lists, per task, every way of meeting it with other containers of
the kinds the task allows; the env counts a task done when any of them holds.
"""

from __future__ import annotations

import itertools
from collections.abc import Callable, Iterable
from dataclasses import dataclass

from dataplan_env.household import Household, Item
from dataplan_env.symbolic.facts import fact, split_fact
from dataplan_env.tasks.catalogue import TaskError, TaskInstance, task_data


@dataclass(frozen=True)
class Goal:
    """Ground goal literals, plus ``incidents``: facts that posing the tasks makes true (a fire)."""

    facts: tuple[str, ...]
    incidents: tuple[str, ...] = ()
    per_task: tuple[tuple[str, tuple[str, ...]], ...] = ()  # (instance id, its literals)
    # (instance id, literal sets that each meet the task: its literals first, then the same literals with
    # other containers of the allowed kinds); empty for a Goal built by hand: then only per_task counts
    accepted: tuple[tuple[str, tuple[tuple[str, ...], ...]], ...] = ()

    def accepted_for(self, task: str) -> tuple[tuple[str, ...], ...]:
        """The literal sets any one of which meets ``task`` (just its literals when none are listed)."""
        for name, options in self.accepted:
            if name == task:
                return options
        return (dict(self.per_task)[task],)



class _Allocator:
    """Hands out containers for one goal: clean, empty ones first, each to one purpose."""

    def __init__(self, household: Household, state: frozenset[str], laid_out: frozenset[str] = frozenset()):
        self.household, self.state = household, state
        self.taken: dict[str, str] = {}
        self.kinds: dict[str, tuple[str, ...]] = {}  # container -> the kinds its purpose allows
        self.laid_out = laid_out  # clothes a task of this goal lays out (so laundry does not put them away)

    def take(self, kinds: tuple[str, ...], purpose: str) -> str:
        """A container of one of ``kinds`` (clean and empty first, then in the order of ``kinds``)."""
        if purpose in self.taken:
            return self.taken[purpose]
        used = set(self.taken.values())
        candidates = [c for c in self.household.containers() if c.kind in kinds and c.name not in used]
        if not candidates:
            raise TaskError(f"{self.household.name} has no free {' or '.join(kinds)} for {purpose}")

        def rank(c):
            dirty = fact("dirty", c.name) in self.state
            full = "drink" in c.holds and fact("empty", c.name) not in self.state
            return (dirty or full, full, kinds.index(c.kind))

        choice = min(candidates, key=rank).name
        self.taken[purpose] = choice
        self.kinds[choice] = kinds
        return choice

    def substitutes(self, literals: tuple[str, ...], limit: int = 64) -> tuple[tuple[str, ...], ...]:
        """``literals`` and the same literals with each allocated container replaced by another container of
        an allowed kind (distinct containers within the task; at most ``limit`` sets, ``literals`` first)."""
        mentioned = {arg for lit in literals for arg in split_fact(lit)[1:]}
        slots = [c for c in self.kinds if c in mentioned]
        if not slots:
            return (literals,)
        choices = [[c] + [o.name for o in self.household.containers() if o.kind in self.kinds[c] and o.name != c]
                   for c in slots]
        out: list[tuple[str, ...]] = []
        for combo in itertools.product(*choices):
            if len(set(combo)) < len(combo):
                continue
            swap = dict(zip(slots, combo, strict=True))
            out.append(tuple(fact(*(swap.get(a, a) for a in split_fact(lit))) for lit in literals))
            if len(out) == limit:
                break
        return tuple(out)


def _place_of_kind(household: Household, kind: str) -> str:
    for p in household.places:
        if p.kind == kind:
            return p.name
    raise TaskError(f"{household.name} has no {kind.replace('_', ' ')}")


def _dish(household: Household, dish: str, alloc: _Allocator, serve: bool) -> list[str]:
    spec = task_data()["dishes"][dish]
    method, ingredients = spec["method"], spec["ingredients"]
    table = _place_of_kind(household, "dining_table")
    out: list[str] = [fact(state, i) for state in spec.get("also", ()) for i in ingredients]
    if method in ("boil", "fry", "bake", "toast", "heat"):
        done = {"boil": "boiled", "fry": "fried", "bake": "baked", "toast": "toasted", "heat": "heated"}[method]
        out += [fact(done, i) for i in ingredients]
        if serve:
            plate = alloc.take(("plate",), f"dish:{dish}")
            out += [fact("in", i, plate) for i in ingredients] + [fact("on", plate, table)]
    elif method == "slice":
        bowl = alloc.take(("bowl",), f"dish:{dish}")
        out += [fact("sliced", i) for i in ingredients] + [fact("in", i, bowl) for i in ingredients]
        if serve:
            out.append(fact("on", bowl, table))
    elif method == "cereal":
        bowl = alloc.take(("bowl",), f"dish:{dish}")
        solid, liquid = ingredients
        out += [fact("in", solid, bowl), fact("poured", liquid, bowl)]
        if serve:
            out.append(fact("on", bowl, table))
    return out


def _drink(household: Household, drink: str, alloc: _Allocator, purpose: str, where: str | None = None
           ) -> list[str]:
    """A cup of ``drink`` on a table; each task gets its own cup (``purpose`` is the task)."""
    props = household.item(drink).props
    kinds = ("mug",) if "brewable" in props else ("mug", "glass") if "steepable" in props else ("glass", "mug")
    cup = alloc.take(kinds, f"{purpose}:{drink}")  # coffee in a mug; tea in a mug if one is free
    return [fact("poured", drink, cup), fact("on", cup, where or _place_of_kind(household, "dining_table"))]


def _items(household: Household, test: Callable[[Item], bool]) -> list[str]:
    return [i.name for i in household.items if test(i)]


def _task_goal(h: Household, task: TaskInstance, state: frozenset[str], alloc: _Allocator
               ) -> tuple[list[str], list[str]]:
    f, p = task.family, task.params
    if f == "prepare_food":
        return _dish(h, p[1], alloc, serve=False), []
    if f == "serve_food":
        return _dish(h, p[1], alloc, serve=True), []
    if f == "serve_drink":
        return _drink(h, p[0], alloc, task.instance), []
    if f == "prepare_medicines":
        # the day's pills sorted into the pill box, on the table with a glass of water
        table = _place_of_kind(h, "dining_table")
        medicines = _items(h, lambda i: i.type == "medicine")
        if h.containers("pill_box"):
            box = alloc.take(("pill_box",), "pill box")
            meds = [fact("sorted", m, box) for m in medicines] + [fact("on", box, table)]
        else:
            meds = [fact("on", m, table) for m in medicines]
        return meds + (_drink(h, "water", alloc, task.instance) if "water" in h.item_names else []), []
    if f == "wash_dishes":
        return [fact("clean", d) for d in _items(h, lambda i: fact("dirty", i.name) in state
                                                 and "tableware" in i.flags)], []
    if f == "do_laundry":
        # washed, dried, folded and put away in the closet (unless another task lays them out)
        dirty = _items(h, lambda i: i.type == "clothes" and (fact("dirty", i.name) in state
                                                              or fact("wet", i.name) in state))
        closet = [p.name for p in h.places if p.kind == "closet"]
        out = []
        for c in dirty:
            out += [fact("clean", c), fact("dry", c), fact("folded", c)]
            if closet and c not in alloc.laid_out:
                out.append(fact("on", c, closet[0]))
        return out, []
    if f == "prepare_clothes":
        clothes, board = f"{p[0]}_clothes", _place_of_kind(h, "ironing_board")
        out = [fact("on", clothes, board), fact("clean", clothes), fact("dry", clothes)]
        return out + ([fact("ironed", clothes)] if p[0] in ("office", "party") else []), []
    if f == "charge_devices":
        return [fact("charged", d) for d in _items(h, lambda i: i.type == "electronics" and i.pickable
                                                   and fact("charged", i.name) not in state)], []
    if f == "prepare_office_bag":
        bag = alloc.take(("bag",), "office bag")
        return [fact("in", s, bag) for s in _items(h, lambda i: i.type == "stationery")], []
    if f == "clean_room":
        return [fact(task_data()["methods"][p[1]]["done"], p[0])], []
    if f == "setup_office_table":
        # the laptop and a coffee on the desk, and the curtains of the desk's room open for daylight
        desk = _place_of_kind(h, "working_table")
        out = [fact("on", d, desk) for d in ("laptop",) if d in h.item_names]
        out += [fact("curtains-open", w.name) for w in h.places_in(h.place(desk).room) if "window" in w.flags]
        coffee = [d for d in ("coffee",) if d in h.item_names]
        return out + (_drink(h, coffee[0], alloc, task.instance, where=desk) if coffee else []), []
    if f == "throw_leftovers":
        # thrown away, and the full bin bag taken out
        bins = [p.name for p in h.places if "dustbin" in p.flags]
        return [fact("disposed", i) for i in h.initial.leftover] + [fact("trash-out", b) for b in bins[:1]], []
    if f == "store_remaining_food":
        # covered with cling film (cooked food) and put in the fridge
        fridge = _place_of_kind(h, "fridge")
        film = any("cling-film" in i.props for i in h.items)
        return [g for i in h.initial.remaining for g in (
            [fact("wrapped", i)] if film and h.item(i).type == "food" else []) + [fact("on", i, fridge)]], []
    if f == "decorate":
        # decorations in place, flowers arranged in the (filled) vase, candles lit
        out = []
        flowers = _items(h, lambda i: i.type == "plant")
        for d, target in h.initial.decorations.items():
            out.append(fact("on", d, target))
            item = h.item(d)
            if "vase" in item.flags:
                out += [fact("in", fl, d) for fl in flowers[:1]]
            if "candle" in item.props:
                out.append(fact("lit", d))
        return out, []
    if f == "dust_electronics":
        return [fact("dusted", d) for d in h.initial.dusty if h.item(d).type == "electronics"], []
    if f == "extinguish_fire":
        place = h.initial.fire_hazard
        if place is None:
            raise TaskError(f"{h.name} has no fire hazard place ([initial] fire_hazard)")
        done = fact("extinguished", place)
        incident = [] if done in state or fact("on-fire", place) in state else [fact("on-fire", place)]
        return [done], incident
    raise TaskError(f"no goal mapping for task family '{f}'")


def goal_for(household: Household, tasks: Iterable[TaskInstance], state: frozenset[str]) -> Goal:
    """The conjunction of the tasks' goals in ``state`` (fluent fact strings)."""
    tasks = tuple(tasks)
    laid_out = frozenset(f"{t.params[0]}_clothes" for t in tasks if t.family == "prepare_clothes")
    alloc = _Allocator(household, state, laid_out)
    literals: list[str] = []
    incidents: list[str] = []
    per_task = []
    for task in tasks:
        lits, inc = _task_goal(household, task, state, alloc)
        per_task.append((task.instance, tuple(lits)))
        literals += [x for x in lits if x not in literals]
        incidents += [x for x in inc if x not in incidents]
    accepted = tuple((task, alloc.substitutes(lits)) for task, lits in per_task)
    return Goal(tuple(literals), tuple(incidents), tuple(per_task), accepted)
