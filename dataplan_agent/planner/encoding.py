"""A multi-valued SAS encoding of a :class:`~dataplan_env.symbolic.task.GroundTask`, pruned to the goal.

:func:`~dataplan_agent.planner.sas.write_sas` writes one binary variable per fact.  That is exact but
weak: LAMA's landmarks and FF heuristic do not know that an item is in one place at a time.  This
writer uses mutex groups (:mod:`dataplan_agent.planner.invariants`) as multi-valued variables
(values: the group's atoms plus ``<none of those>``) and keeps only the operators relevant to the goal.

Soundness (the plans of the SAS task are exactly plans of the ground task, up to dropped operators):

* A group is used only if every operator keeps it a group: no operator adds two of its atoms, none
  has a negative precondition on one of its atoms, and an operator that deletes one of its atoms
  without adding another requires the deleted atom (so "set to none" is the STRIPS effect).  Facts that
  no operator changes are static (as in ``write_sas``) and leave the groups.
* Per task, a group with two true atoms in the initial state, or with an atom in a negative goal,
  falls back to binary variables (:attr:`SasTask.fallback_groups` counts them).
* Backward relevance: a variable is relevant if the goal mentions it or a precondition of an operator
  that changes a relevant variable does; operators that change no relevant variable are dropped
  (removing them from any plan leaves a plan: no kept precondition and no goal reads what they change).

Costs are written as given (integers, tenths of a second), ``begin_metric 1``.  Fast Downward is GPL;
this module only produces text for it.
"""

from __future__ import annotations

import threading
from collections.abc import Iterable, Sequence
from dataclasses import dataclass

from dataplan_agent.planner.sas import SAS_VERSION, atom_name
from dataplan_env.symbolic.task import GroundOperator, GroundTask

__all__ = ["SasTask", "usable_groups", "write_sas_mv"]

Groups = tuple[tuple[int, ...], ...]


@dataclass(frozen=True, slots=True)
class SasTask:
    """SAS text and what went into it: variables, operators kept, groups used and fallen back."""

    text: str
    variables: int
    operators: int
    groups: int
    fallback_groups: int


@dataclass(frozen=True, slots=True)
class _Op:
    text: str
    pre_vars: tuple[int, ...]
    eff_vars: tuple[int, ...]
    static_pos: tuple[int, ...]
    static_neg: tuple[int, ...]
    pre_facts: tuple[int, ...]  # dynamic positive preconditions (fact ids)
    add_facts: tuple[int, ...]


@dataclass(frozen=True, slots=True)
class _Encoding:
    n_vars: int
    fact_var: tuple[int, ...]  # fact -> variable, -1 for static facts
    fact_val: tuple[int, ...]  # fact -> its value when true (binary variables: 0)
    none_val: dict[int, int]  # group variable -> index of <none of those>
    var_facts: tuple[tuple[int, ...], ...]  # variable -> its atoms (one for a binary variable)
    variables_text: str
    ops: tuple[_Op, ...]
    changers: tuple[tuple[int, ...], ...]  # variable -> operators that change it
    users: dict[int, tuple[int, ...]]  # fact -> operators with it as a dynamic positive precondition
    need: tuple[int, ...]  # operator -> number of distinct dynamic positive preconditions
    conditional: tuple[int, ...]  # operators with static preconditions (checked against each init)
    groups: int


def usable_groups(facts_n: int, ops: Sequence[GroundOperator], groups: Groups) -> Groups:
    """The groups every operator keeps intact (see the module docstring), without static facts."""
    changed: set[int] = set()
    for op in ops:
        changed.update(op.add)
        changed.update(op.delete)
    seen: set[int] = set()  # a fact in two groups stays in the first (a subset of an invariant is one)
    kept_groups = []
    for g in groups:
        t = tuple(f for f in dict.fromkeys(g) if f in changed and 0 <= f < facts_n and f not in seen)
        if len(t) >= 2:
            seen.update(t)
            kept_groups.append(t)
    groups = tuple(kept_groups)
    group_of = {f: k for k, g in enumerate(groups) for f in g}
    bad: set[int] = set()
    for op in ops:
        for f in op.pre_neg:
            if f in group_of:
                bad.add(group_of[f])
        added = [group_of[f] for f in op.add if f in group_of]
        if len(added) != len(set(added)):
            bad.update(added)
        pre = set(op.pre_pos)
        for f in op.delete:
            k = group_of.get(f)
            if k is not None and f not in pre and k not in added:
                bad.add(k)
    return tuple(g for k, g in enumerate(groups) if k not in bad)


def _variables(n_facts: int, ops: Sequence[GroundOperator], facts: Sequence[str], groups: Groups,
               order: tuple[int, ...]):
    """Variables (groups, then binary facts) sorted by ``order`` (fact ids; the translator's variable
    order, which follows its causal graph), the rest after them in fact order."""
    changed = sorted({f for op in ops for f in (*op.add, *op.delete)})
    rank = {f: i for i, f in enumerate(order)}
    in_group = {f for g in groups for f in g}
    members = [*groups, *((f,) for f in changed if f not in in_group)]
    members.sort(key=lambda m: min(rank.get(f, len(rank) + m[0]) for f in m))
    fact_var, fact_val = [-1] * n_facts, [0] * n_facts
    var_facts: list[tuple[int, ...]] = []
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


def _operator(op: GroundOperator, fact_var: list[int], fact_val: list[int], none_val: dict[int, int]
              ) -> _Op | None:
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
    pre_vars = tuple(sorted(conditioned))
    pre_facts = tuple(f for f in op.pre_pos if fact_var[f] >= 0)
    return _Op(text, pre_vars, tuple(sorted(post)), tuple(static_pos), tuple(static_neg), pre_facts, op.add)


def _encode(task: GroundTask, groups: Groups, order: tuple[int, ...]) -> _Encoding:
    n = len(task.facts)
    fact_var, fact_val, none_val, var_facts, variables_text = _variables(n, task.operators, task.facts, groups,
                                                                         order)
    # Operators in name order, as Fast Downward's translator writes them: LAMA's tie-breaking follows the
    # operator order, and with it the plans an iteration finds (measured: the same costs as the driver's).
    by_name = sorted(task.operators, key=lambda op: op.name)
    ops = tuple(o for o in (_operator(op, fact_var, fact_val, none_val) for op in by_name) if o is not None)
    changers: list[list[int]] = [[] for _ in var_facts]
    users: dict[int, list[int]] = {}
    for i, o in enumerate(ops):
        for v in o.eff_vars:
            changers[v].append(i)
        for f in set(o.pre_facts):
            users.setdefault(f, []).append(i)
    return _Encoding(len(var_facts), tuple(fact_var), tuple(fact_val), none_val, tuple(var_facts),
                     variables_text, ops, tuple(tuple(c) for c in changers),
                     {f: tuple(u) for f, u in users.items()},
                     tuple(len(set(o.pre_facts)) for o in ops),
                     tuple(i for i, o in enumerate(ops) if o.static_pos or o.static_neg), len(groups))


_CACHE_SIZE = 16
_entries: list[tuple[tuple[str, ...], tuple[GroundOperator, ...], Groups, tuple[int, ...], _Encoding]] = []
_lock = threading.Lock()


def _encoding(task: GroundTask, groups: Groups, order: tuple[int, ...]) -> _Encoding:
    with _lock:
        for facts, ops, grp, ordr, enc in reversed(_entries):
            if facts is task.facts and ops is task.operators and (grp is groups or grp == groups) and (
                    ordr is order or ordr == order):
                return enc
    enc = _encode(task, groups, order)
    with _lock:
        _entries.append((task.facts, task.operators, groups, order, enc))
        del _entries[:-_CACHE_SIZE]
    return enc


def _reachable_ops(enc: _Encoding, init: frozenset[int]) -> set[int]:
    """Operators whose static preconditions hold and whose positive preconditions are reachable from
    ``init`` ignoring deletes and negative preconditions (an over-approximation: never drops a usable one)."""
    ops = enc.ops
    missing = list(enc.need)
    blocked = {i for i in enc.conditional
               if not all(f in init for f in ops[i].static_pos) or any(f in init for f in ops[i].static_neg)}
    reached: set[int] = set()
    todo: list[int] = []
    out: set[int] = set()

    def reach(facts: Iterable[int]) -> None:
        for f in facts:
            if f not in reached:
                reached.add(f)
                todo.append(f)

    reach(init)
    for i, n in enumerate(missing):
        if n == 0 and i not in blocked:
            out.add(i)
            reach(ops[i].add_facts)
    users = enc.users
    while todo:
        for i in users.get(todo.pop(), ()):
            missing[i] -= 1
            if missing[i] == 0 and i not in blocked:
                out.add(i)
                reach(ops[i].add_facts)
    return out


def _relevant_ops(enc: _Encoding, goal_vars: set[int], init: frozenset[int]) -> list[int]:
    """Relaxed-reachable operators (indices, in order) that change a relevant variable."""
    ops = enc.ops
    reachable = _reachable_ops(enc, init)
    relevant = set(goal_vars)
    todo = list(goal_vars)
    kept: set[int] = set()
    while todo:
        v = todo.pop()
        for i in enc.changers[v]:
            if i in kept or i not in reachable:
                continue
            o = ops[i]
            kept.add(i)
            for w in o.pre_vars:
                if w not in relevant:
                    relevant.add(w)
                    todo.append(w)
    return sorted(kept)


def _mutex_section(enc: _Encoding, mutexes: Groups, init: frozenset[int]) -> tuple[str, int]:
    """Mutex groups over the task's variables; one that the initial state violates is left out."""
    blocks = []
    for m in mutexes:
        if sum(f in init for f in m) > 1:
            continue
        pairs = sorted({(enc.fact_var[f], enc.fact_val[f]) for f in m if enc.fact_var[f] >= 0})
        if len(pairs) >= 2:
            blocks.append(f"begin_mutex_group\n{len(pairs)}\n" + "".join(f"{v} {x}\n" for v, x in pairs)
                          + "end_mutex_group\n")
    return "".join(blocks), len(blocks)


def write_sas_mv(task: GroundTask, groups: Groups, mutexes: Groups = (), *, prune: bool = True,
                 order: tuple[int, ...] = ()) -> SasTask:
    """``task`` as multi-valued SAS text (version 3); ``groups`` as from :func:`usable_groups`, ``mutexes``
    as fact-id sets of which at most one holds in any reachable state (written when the initial state agrees),
    ``order`` as fact ids in the order the variables should take (the translator's).

    Groups that the initial state or the negative goals violate fall back to binary variables.  A goal
    asking for two atoms of one group is unsolvable; it is written with a never-true goal variable.
    """
    init = task.init
    bad = {k for k, g in enumerate(groups)
           if sum(f in init for f in g) > 1 or any(f in task.goal_neg for f in g)}
    use = groups if not bad else tuple(g for k, g in enumerate(groups) if k not in bad)
    enc = _encoding(task, use, order)
    fv, fval = enc.fact_var, enc.fact_val
    n_vars = enc.n_vars
    extra: list[tuple[str, str]] = []  # goal atoms that no operator changes: (atom, initial value)
    extra_var: dict[int, int] = {}
    goal: dict[int, int] = {}
    contradictory = False
    for f, want_true in [*((f, False) for f in task.goal_neg), *((f, True) for f in task.goal_pos)]:
        v = fv[f]
        if v < 0 and f in extra_var:
            v = extra_var[f]
        elif v < 0:
            v = extra_var[f] = n_vars + len(extra)
            extra.append((task.facts[f], "0" if f in init else "1"))
        val = (fval[f] if want_true else 1) if v < n_vars else (0 if want_true else 1)
        if goal.setdefault(v, val) != val:
            contradictory = True
    total = n_vars + len(extra) + contradictory
    if contradictory:
        goal[total - 1] = 0
    state = []
    for v, atoms in enumerate(enc.var_facts):
        if v in enc.none_val:
            true = [i for i, f in enumerate(atoms) if f in init]
            state.append(f"{true[0] if true else enc.none_val[v]}\n")
        else:
            state.append("0\n" if atoms[0] in init else "1\n")
    kept = _relevant_ops(enc, {v for v in goal if v < n_vars}, init) if prune else [
        i for i, o in enumerate(enc.ops)
        if all(f in init for f in o.static_pos) and not any(f in init for f in o.static_neg)]
    out = [f"begin_version\n{SAS_VERSION}\nend_version\nbegin_metric\n1\nend_metric\n{total}\n", enc.variables_text]
    for k, (fact, _) in enumerate(extra):
        a = atom_name(fact)
        out.append(f"begin_variable\nvar{n_vars + k}\n-1\n2\nAtom {a}\nNegatedAtom {a}\nend_variable\n")
    if contradictory:
        out.append(f"begin_variable\nvar{total - 1}\n-1\n2\nAtom contradictory-goal()\n"
                   "NegatedAtom contradictory-goal()\nend_variable\n")
    mutex_text, n_mutex = _mutex_section(enc, mutexes, init)
    out.append(f"{n_mutex}\n{mutex_text}begin_state\n")
    out.extend(state)
    out.extend(f"{val}\n" for _, val in extra)
    if contradictory:
        out.append("1\n")
    out.append(f"end_state\nbegin_goal\n{len(goal)}\n")
    out.extend(f"{v} {goal[v]}\n" for v in sorted(goal))
    out.append(f"end_goal\n{len(kept)}\n")
    out.extend(enc.ops[i].text for i in kept)
    out.append("0\n")
    return SasTask("".join(out), total, len(kept), enc.groups, len(bad))
