"""The grounded domain as values: ground actions (operators without costs) and a household's grounding."""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, field

from dataplan_env.symbolic.facts import Atom, split_fact


@dataclass(frozen=True)
class GroundAction:
    """An operator without its cost: the schema, its arguments and its cost-function term."""

    name: str
    schema: str
    args: tuple[str, ...]
    pre_pos: tuple[int, ...]
    pre_neg: tuple[int, ...]
    add: tuple[int, ...]
    delete: tuple[int, ...]
    cost_term: tuple[str, tuple[str, ...]]

    @property
    def actor(self) -> str:
        return self.args[0]


@dataclass(frozen=True)
class Grounding:
    household: str
    actors: tuple[str, ...]
    facts: tuple[str, ...]
    index: dict[str, int]
    actions: tuple[GroundAction, ...]
    statics: frozenset[str]
    objects: dict[str, str]
    domain_text: str = field(default="", repr=False, compare=False)

    def is_place(self, name: str) -> bool:
        """Places and rooms are shared: two actors can be at the fridge at once; items are locked."""
        return self.objects.get(name) in ("place", "appliance", "room")

    def action(self, name: str) -> GroundAction:
        """The ground action called ``name`` (``"pick robot egg fridge"``, parentheses optional)."""
        key = name.strip().strip("()").lower()
        found = self._by_name.get(key)
        if found is None:
            raise KeyError(f"'{name}' is not a ground action of {self.household} for actors "
                           f"{', '.join(self.actors)}")
        return found

    @property
    def _by_name(self) -> dict[str, GroundAction]:
        cached = self.__dict__.get("_names")
        if cached is None:
            cached = {a.name: a for a in self.actions}
            object.__setattr__(self, "_names", cached)
        return cached

    @property
    def atoms(self) -> tuple[Atom, ...]:
        """Per fact id, its tokens (``("on", "egg", "fridge")``), split once."""
        cached = self.__dict__.get("_atoms")
        if cached is None:
            cached = tuple(split_fact(f) for f in self.facts)
            object.__setattr__(self, "_atoms", cached)
        return cached

    def fact_id(self, f: str) -> int:
        try:
            return self.index[f]
        except KeyError:
            raise KeyError(f"{f} is not a fluent of {self.household}") from None

    def state_of(self, fluents: Iterable[str]) -> frozenset[int]:
        return frozenset(self.index[f] for f in fluents if f in self.index)
