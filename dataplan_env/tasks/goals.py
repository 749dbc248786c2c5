"""Task instances -> PDDL goal literals, given the household and its current state.

Each family has a small goal function.  Goals are computed from the state at the time the tasks are
posed (the dishes that are dirty now, the devices that are not charged now); containers a goal needs
(a plate to serve on, a glass to pour into) are allocated once per goal so that two tasks never
claim the same glass, and the same dish shares its bowl between "prepare" and "serve".
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from dataclasses import dataclass

from dataplan_env.household import Household
from dataplan_env.symbolic.facts import fact
from dataplan_env.tasks.catalogue import TaskError, TaskInstance, task_data


@dataclass(frozen=True)
class Goal:
    """Ground goal literals, plus ``incidents``: facts that posing the tasks makes true (a fire)."""

    facts: tuple[str, ...]
    incidents: tuple[str, ...] = ()
    per_task: tuple[tuple[str, tuple[str, ...]], ...] = ()  # (instance id, its literals)

    def satisfied_tasks(self, state: frozenset[str]) -> tuple[str, ...]:
        return tuple(inst for inst, lits in self.per_task if all(f in state for f in lits))


class _Allocator:
    """Hands out containers for one goal: clean, empty ones first, each to one purpose."""

    def __init__(self, household: Household, state: frozenset[str]):
        self.household, self.state = household, state
        self.taken: dict[str, str] = {}

    def take(self, kinds: tuple[str, ...], purpose: str) -> str:
        if purpose in self.taken:
            return self.taken[purpose]
        used = set(self.taken.values())
        candidates = [c for c in self.household.containers() if c.kind in kinds and c.name not in used]
        if not candidates:
            raise TaskError(f"{self.household.name} has no free {' or '.join(kinds)} for {purpose}")

        def rank(c):
            dirty = fact("dirty", c.name) in self.state
            full = "drink" in c.holds and fact("empty", c.name) not in self.state
            return (dirty or full, full)

        choice = min(candidates, key=rank).name
        self.taken[purpose] = choice
        return choice


def _place_of_kind(household: Household, kind: str) -> str:
    for p in household.places:
        if p.kind == kind:
            return p.name
    raise TaskError(f"{household.name} has no {kind.replace('_', ' ')}")


def _dish(household: Household, dish: str, alloc: _Allocator, serve: bool) -> list[str]:
    spec = task_data()["dishes"][dish]
    method, ingredients = spec["method"], spec["ingredients"]
    table = _place_of_kind(household, "dining_table")
    out: list[str] = []
    if method in ("boil", "fry", "toast"):
        done = {"boil": "boiled", "fry": "fried", "toast": "toasted"}[method]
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
    brewed = "brewable" in household.item(drink).props
    cup = alloc.take(("mug",) if brewed else ("glass", "mug"), f"{purpose}:{drink}")
    return [fact("poured", drink, cup), fact("on", cup, where or _place_of_kind(household, "dining_table"))]


def _items(household: Household, test: Callable[[object], bool]) -> list[str]:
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
        table = _place_of_kind(h, "dining_table")
        meds = [fact("on", m, table) for m in _items(h, lambda i: i.type == "medicine")]
        return meds + (_drink(h, "water", alloc, task.instance) if "water" in h.item_names else []), []
    if f == "wash_dishes":
        return [fact("clean", d) for d in _items(h, lambda i: fact("dirty", i.name) in state
                                                 and "tableware" in i.flags)], []
    if f == "do_laundry":
        dirty = _items(h, lambda i: i.type == "clothes" and (fact("dirty", i.name) in state
                                                              or fact("wet", i.name) in state))
        return [g for c in dirty for g in (fact("clean", c), fact("dry", c))], []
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
        return [fact("vacuumed" if p[1] == "vacuum" else "mopped", p[0])], []
    if f == "setup_office_table":
        desk = _place_of_kind(h, "working_table")
        out = [fact("on", d, desk) for d in ("laptop",) if d in h.item_names]
        coffee = [d for d in ("coffee",) if d in h.item_names]
        return out + (_drink(h, coffee[0], alloc, task.instance, where=desk) if coffee else []), []
    if f == "throw_leftovers":
        return [fact("disposed", i) for i in h.initial.leftover], []
    if f == "store_remaining_food":
        fridge = _place_of_kind(h, "fridge")
        return [fact("on", i, fridge) for i in h.initial.remaining], []
    if f == "decorate":
        return [fact("on", d, target) for d, target in h.initial.decorations.items()], []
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
    alloc = _Allocator(household, state)
    literals: list[str] = []
    incidents: list[str] = []
    per_task = []
    for task in tasks:
        lits, inc = _task_goal(household, task, state, alloc)
        per_task.append((task.instance, tuple(lits)))
        literals += [x for x in lits if x not in literals]
        incidents += [x for x in inc if x not in incidents]
    return Goal(tuple(literals), tuple(incidents), tuple(per_task))
