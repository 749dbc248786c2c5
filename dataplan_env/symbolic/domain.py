"""The joint PDDL domain, parsed once into plain action schemas.

Parsing uses the `pddl` library.  It insists on ``:numeric-fluents`` for the per-actor cost
functions that ``:action-costs`` (IPC 2008, and Fast Downward) allows without it, so the text handed
to the parser gains that requirement; the file on disk stays exactly what Fast Downward reads.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

from dataplan_env import paths

Atom = tuple[str, tuple[str, ...]]  # (predicate, argument variables or constants)


@dataclass(frozen=True)
class Schema:
    name: str
    params: tuple[tuple[str, str], ...]  # (variable, type)
    pre_pos: tuple[Atom, ...]
    pre_neg: tuple[Atom, ...]
    not_equal: tuple[tuple[str, str], ...]
    add: tuple[Atom, ...]
    delete: tuple[Atom, ...]
    cost: Atom  # (function name, arguments)


@dataclass(frozen=True)
class Domain:
    name: str
    types: dict[str, str]  # type -> parent type
    predicates: dict[str, tuple[str, ...]]  # predicate -> parameter types
    functions: dict[str, tuple[str, ...]]
    schemas: tuple[Schema, ...]
    text: str

    @property
    def fluents(self) -> frozenset[str]:
        """Predicates some action changes; all others are static."""
        return frozenset(a[0] for s in self.schemas for a in s.add + s.delete)

    def schema(self, name: str) -> Schema:
        for s in self.schemas:
            if s.name == name:
                return s
        raise KeyError(f"no action '{name}' in the domain; actions: {', '.join(s.name for s in self.schemas)}")

    def supertypes(self, t: str) -> tuple[str, ...]:
        chain = [t]
        while chain[-1] in self.types and self.types[chain[-1]] != chain[-1]:
            chain.append(self.types[chain[-1]])
        return tuple(chain)


def _atom(p) -> Atom:
    return p.name, tuple(t.name for t in p.terms)


@lru_cache(maxsize=4)
def load_domain(path: Path | None = None) -> Domain:
    """Parse ``pddl/household/domain.pddl`` (or another domain in the same PDDL subset)."""
    from pddl.logic.base import And, Not
    from pddl.logic.functions import Increase
    from pddl.logic.predicates import EqualTo, Predicate
    from pddl.parser.domain import DomainParser

    path = path or paths.domain_path()
    text = path.read_text()
    parsed = DomainParser()(text.replace(":action-costs)", ":action-costs :numeric-fluents)", 1))

    schemas = []
    for action in parsed.actions:
        pre_pos, pre_neg, neq, add, delete = [], [], [], [], []
        cost: Atom | None = None
        pre = action.precondition
        for lit in (pre.operands if isinstance(pre, And) else (pre,)):
            if isinstance(lit, Predicate):
                pre_pos.append(_atom(lit))
            elif isinstance(lit, Not) and isinstance(lit.argument, EqualTo):
                neq.append((lit.argument.left.name, lit.argument.right.name))
            elif isinstance(lit, Not) and isinstance(lit.argument, Predicate):
                pre_neg.append(_atom(lit.argument))
            else:
                raise ValueError(f"action {action.name}: unsupported precondition {lit}")  # noqa: TRY004
        eff = action.effect
        for lit in (eff.operands if isinstance(eff, And) else (eff,)):
            if isinstance(lit, Predicate):
                add.append(_atom(lit))
            elif isinstance(lit, Not) and isinstance(lit.argument, Predicate):
                delete.append(_atom(lit.argument))
            elif isinstance(lit, Increase):
                fn = lit.operands[1]
                cost = (fn.name, tuple(t.name for t in fn.terms))
            else:
                raise ValueError(f"action {action.name}: unsupported effect {lit}")  # noqa: TRY004
        if cost is None:
            raise ValueError(f"action {action.name} has no (increase (total-cost) ...) effect")
        params = tuple((v.name, next(iter(v.type_tags))) for v in action.parameters)
        schemas.append(Schema(action.name, params, tuple(pre_pos), tuple(pre_neg), tuple(neq),
                              tuple(add), tuple(delete), cost))

    types = {str(t): (str(parent) if parent else "object") for t, parent in parsed.types.items()}
    predicates = {p.name: tuple(next(iter(t.type_tags)) for t in p.terms) for p in parsed.predicates}
    functions = {f.name: tuple(next(iter(t.type_tags)) for t in f.terms) for f in parsed.functions
                 if f.name != "total-cost"}
    order = {name: n for n, name in enumerate(_action_order(text))}
    schemas.sort(key=lambda s: order.get(s.name, len(order)))
    return Domain(str(parsed.name), types, predicates, functions, tuple(schemas), text)


def schema_names(text: str) -> tuple[str, ...]:
    """The action schemas of a domain text in file order, without parsing it (as :func:`load_domain`
    orders them; the env's tables need only the names)."""
    return tuple(_action_order(text))


def _action_order(text: str) -> list[str]:
    """Actions in file order (the parser returns a set)."""
    out = []
    for part in text.split("(:action")[1:]:
        out.append(part.split()[0].strip())
    return out
