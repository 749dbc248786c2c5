"""The goal-independent half of the multi-valued SAS encoding: variables and rendered operator blocks.

:func:`~dataplan_agent.fast_downward.encoding.write_sas_mv` writes a task as the variables and operators that
depend only on the operator set, the mutex groups used as variables and the variable order, plus the
initial state, the goal and the operators relevant to it.  This module builds the first part once per
(facts, operators, groups, order), as plain values (``str``, ``int``, tuples, dicts of ints) so that a
planning-state file (:mod:`dataplan_agent.planning.state`) can store it and a fresh process reads it
instead of re-rendering ~13,000 operators (:meth:`OperatorEncoding.to_plain` / :meth:`from_plain`).

Operators are rendered in name order, as Fast Downward's translator writes them: LAMA's tie-breaking
follows the operator order, and with it the plans an iteration finds.  Fast Downward is GPL; this module
only produces text for it.
"""

from __future__ import annotations

import threading
from collections.abc import Sequence
from dataclasses import dataclass, fields

from dataplan_agent.fast_downward.sas import atom_name
from dataplan_env.symbolic.task import GroundOperator, GroundTask

__all__ = ["Groups", "OperatorEncoding", "encode_operators", "operator_encoding", "remember"]

Groups = tuple[tuple[int, ...], ...]
Ints = tuple[int, ...]


@dataclass(frozen=True, slots=True)
class OperatorEncoding:
    """Variables and operators of one operator set under one choice of group variables (plain values).

    Operator ``i`` (kept operators only, in name order) has ``op_text[i]`` (its SAS block),
    ``op_pre_vars[i]`` (variables with a precondition) and ``op_add[i]`` (fact ids it adds).
    ``conditions`` lists each distinct pair of static preconditions (true facts, false facts) with the
    operators that carry it: they are applicable in a task only if its initial state agrees.
    """

    n_vars: int
    fact_var: Ints  # fact -> variable, -1 for static facts
    fact_val: Ints  # fact -> its value when true (binary variables: 0)
    none_val: dict[int, int]  # group variable -> index of <none of those>
    var_facts: tuple[Ints, ...]  # variable -> its atoms (one for a binary variable)
    variables_text: str
    op_text: tuple[str, ...]
    op_pre_vars: tuple[Ints, ...]
    op_add: tuple[Ints, ...]
    changers: tuple[Ints, ...]  # variable -> operators that change it
    users: dict[int, Ints]  # fact -> operators with it as a dynamic positive precondition
    need: Ints  # operator -> number of distinct dynamic positive preconditions
    conditions: tuple[tuple[Ints, Ints, Ints], ...]  # (static true, static false, operators)
    groups: int
    op_args: tuple[tuple[str, ...], ...] = ()  # operator -> its name's arguments ("pick robot egg ..." -> robot, egg, ...)
    op_pre: tuple[Ints, ...] = ()  # operator -> its distinct dynamic positive preconditions (fact ids)

    def to_plain(self) -> tuple[object, ...]:
        """The fields as a tuple of plain values (for ``marshal``)."""
        return tuple(getattr(self, f.name) for f in fields(self))

    @classmethod
    def from_plain(cls, plain: object) -> OperatorEncoding:
        """Inverse of :meth:`to_plain`; ``ValueError`` if ``plain`` does not have its shape."""
        names = [f.name for f in fields(cls)]
        if not (isinstance(plain, tuple) and len(plain) == len(names)):
            raise ValueError("not an operator encoding (wrong number of fields)")
        enc = cls(*plain)
        n_ops = len(enc.op_text)
        if not (isinstance(enc.n_vars, int) and len(enc.var_facts) == enc.n_vars and len(enc.fact_var) ==
                len(enc.fact_val) and len(enc.op_pre_vars) == len(enc.op_add) == len(enc.need) == n_ops
                and len(enc.changers) == enc.n_vars and isinstance(enc.variables_text, str)
                and isinstance(enc.none_val, dict) and isinstance(enc.users, dict)
                and len(enc.op_args) == len(enc.op_pre) == n_ops):
            raise ValueError("not an operator encoding (inconsistent sizes)")
        return enc


def _variables(n_facts: int, ops: Sequence[GroundOperator], facts: Sequence[str], groups: Groups,
               order: Ints) -> tuple[list[int], list[int], dict[int, int], list[Ints], str]:
    """Variables (groups, then binary facts) sorted by ``order`` (fact ids; the translator's variable
    order, which follows its causal graph), the rest after them in fact order."""
    changed = sorted({f for op in ops for f in (*op.add, *op.delete)})
    rank = {f: i for i, f in enumerate(order)}
    in_group = {f for g in groups for f in g}
    members = [*groups, *((f,) for f in changed if f not in in_group)]
    members.sort(key=lambda m: min(rank.get(f, len(rank) + m[0]) for f in m))
    fact_var, fact_val = [-1] * n_facts, [0] * n_facts
    var_facts: list[Ints] = []
    none_val: dict[int, int] = {}
    blocks: list[str] = []
    for m in members:
        v = len(var_facts)
        var_facts.append(m)
        for i, f in enumerate(m):
            fact_var[f], fact_val[f] = v, i
        if len(m) >= 2:
            none_val[v] = len(m)
            atoms = "".join(f"Atom {atom_name(facts[f])}\n" for f in m)
            blocks.append(f"begin_variable\nvar{v}\n-1\n{len(m) + 1}\n{atoms}<none of those>\nend_variable\n")
        else:
            atom = atom_name(facts[m[0]])
            blocks.append(f"begin_variable\nvar{v}\n-1\n2\nAtom {atom}\nNegatedAtom {atom}\nend_variable\n")
    return fact_var, fact_val, none_val, var_facts, "".join(blocks)


_Rendered = tuple[str, Ints, Ints, Ints, Ints, Ints, Ints]
"""(text, pre_vars, eff_vars, static_pos, static_neg, dynamic positive pre facts, add facts)"""


def _operator(op: GroundOperator, fact_var: list[int], fact_val: list[int], none_val: dict[int, int]
              ) -> _Rendered | None:
    pre: dict[int, int] = {}
    static_pos, static_neg = [], []
    for f in op.pre_pos:
        v = fact_var[f]
        if v < 0:
            static_pos.append(f)
        elif pre.setdefault(v, fact_val[f]) != fact_val[f]:
            return None  # two values of one variable required: never applicable
    for f in op.pre_neg:
        v = fact_var[f]
        if v < 0:
            static_neg.append(f)
        elif pre.setdefault(v, 1) != 1:  # only binary variables have negative preconditions
            return None
    if set(static_pos) & set(static_neg):
        return None
    post: dict[int, int] = {}
    for f in op.delete:
        v = fact_var[f]
        post[v] = none_val.get(v, 1)
    for f in op.add:  # add wins over delete, as in PDDL
        post[fact_var[f]] = fact_val[f]
    effects = []
    conditioned = list(pre)  # every variable with a precondition (prevail or pre_post)
    for v in sorted(post):
        p = pre.pop(v, -1)
        if p == post[v]:
            pre[v] = p  # unchanged: a prevail condition
        else:
            effects.append(f"0 {v} {p} {post[v]}\n")
    if not effects:
        return None  # changes nothing
    prevail = "".join(f"{v} {pre[v]}\n" for v in sorted(pre))
    text = f"begin_operator\n{op.name}\n{len(pre)}\n{prevail}{len(effects)}\n{''.join(effects)}{op.cost}\nend_operator\n"
    pre_facts = tuple(f for f in op.pre_pos if fact_var[f] >= 0)
    return (text, tuple(sorted(conditioned)), tuple(sorted(post)), tuple(static_pos), tuple(static_neg),
            pre_facts, op.add)


def encode_operators(task: GroundTask, groups: Groups, order: Ints) -> OperatorEncoding:
    """Build the encoding of ``task.operators`` (its init and goal are not read)."""
    n = len(task.facts)
    fact_var, fact_val, none_val, var_facts, variables_text = _variables(n, task.operators, task.facts, groups,
                                                                         order)
    by_name = sorted(task.operators, key=lambda op: op.name)
    rendered = ((op, _operator(op, fact_var, fact_val, none_val)) for op in by_name)
    kept = [(op, o) for op, o in rendered if o is not None]
    ops = [o for _, o in kept]
    changers: list[list[int]] = [[] for _ in var_facts]
    users: dict[int, list[int]] = {}
    conditions: dict[tuple[Ints, Ints], list[int]] = {}
    for i, (_text, _pre, eff_vars, static_pos, static_neg, pre_facts, _add) in enumerate(ops):
        for v in eff_vars:
            changers[v].append(i)
        for f in set(pre_facts):
            users.setdefault(f, []).append(i)
        if static_pos or static_neg:
            conditions.setdefault((static_pos, static_neg), []).append(i)
    return OperatorEncoding(
        len(var_facts), tuple(fact_var), tuple(fact_val), none_val, tuple(var_facts), variables_text,
        tuple(o[0] for o in ops), tuple(o[1] for o in ops), tuple(o[6] for o in ops),
        tuple(tuple(c) for c in changers), {f: tuple(u) for f, u in users.items()},
        tuple(len(set(o[5])) for o in ops), tuple((p, q, tuple(i)) for (p, q), i in conditions.items()),
        len(groups), tuple(tuple(op.name.split(" ")[1:]) for op, _ in kept),
        tuple(tuple(dict.fromkeys(o[5])) for o in ops))


_CACHE_SIZE = 16
_entries: list[tuple[tuple[str, ...], tuple[GroundOperator, ...], Groups, Ints, OperatorEncoding]] = []
_lock = threading.Lock()


def remember(task: GroundTask, groups: Groups, order: Ints, enc: OperatorEncoding) -> None:
    """Serve ``enc`` for this task's (facts, operators) objects, ``groups`` and ``order`` from now on."""
    with _lock:
        _entries.append((task.facts, task.operators, groups, order, enc))
        del _entries[:-_CACHE_SIZE]


def operator_encoding(task: GroundTask, groups: Groups, order: Ints) -> OperatorEncoding:
    """The encoding for ``task``'s facts and operators (the same objects: identity, then equal groups)."""
    with _lock:
        for facts, ops, grp, ordr, enc in reversed(_entries):
            if facts is task.facts and ops is task.operators and (grp is groups or grp == groups) and (
                    ordr is order or ordr == order):
                return enc
    enc = encode_operators(task, groups, order)
    remember(task, groups, order, enc)
    return enc
