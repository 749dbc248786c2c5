"""A multi-valued SAS encoding of a :class:`~dataplan_env.symbolic.task.GroundTask`, pruned to the goal.

:func:`~dataplan_agent.fast_downward.sas.write_sas` writes one binary variable per fact.  That is exact but
weak: LAMA's landmarks and FF heuristic do not know that an item is in one place at a time.  This
writer uses mutex groups (:mod:`dataplan_agent.fast_downward.invariants`) as multi-valued variables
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

* Focus (``focus=``, optional): the operators are further restricted to those that touch only the
  items a relaxed plan for the goal uses (plus the goal's items, the items of every operator that adds
  a goal fact, what the actors hold and what shares an initial fact with a focused item: a bowl's
  contents, the bowl an item is in).  Every plan of the
  restricted task is a plan of the full one; the restriction may lose the only plans (an item in the
  way that the relaxed plan ignores), so the caller replans without focus when the focused task has
  no plan (:attr:`SasTask.focused` says whether anything was cut).

The goal-independent part (variables, rendered operator blocks) is built once per operator set
(:mod:`dataplan_agent.fast_downward.operator_encoding`); per task this module only checks the groups against
the initial state, computes the relaxed reachability (remembered per initial state) and the goal
relevance, and joins the kept blocks.  Costs are written as given (integers, tenths of a second),
``begin_metric 1``.  Fast Downward is GPL; this module only produces text for it.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Sequence
from dataclasses import dataclass

from dataplan_agent.fast_downward.operator_encoding import Groups, OperatorEncoding, operator_encoding
from dataplan_agent.fast_downward.sas import SAS_VERSION, atom_name
from dataplan_env.symbolic.task import GroundOperator, GroundTask

__all__ = ["Focus", "SasTask", "usable_groups", "write_sas_mv"]



@dataclass(frozen=True, slots=True)
class SasTask:
    """SAS text and what went into it: variables, operators kept, groups used and fallen back."""

    text: str
    variables: int
    operators: int
    groups: int
    fallback_groups: int
    focused: bool = False  # operators were cut to the relaxed plan's items (see ``focus``)


@dataclass(frozen=True, slots=True)
class Focus:
    """What :func:`write_sas_mv` needs to focus a task on few items: the item and actor names."""

    items: frozenset[str]
    actors: frozenset[str]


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


_REACHABLE_SIZE = 8
_reachable: list[tuple[OperatorEncoding, frozenset[int], frozenset[int]]] = []  # most recent last


def _reachable_ops(enc: OperatorEncoding, init: frozenset[int]) -> frozenset[int]:
    """:func:`_reach` for this encoding and initial state, remembered for the last few (replanning
    for a new goal from the same state asks again; a frozenset keeps its hash, so a hit costs ~1 us)."""
    for entry in reversed(_reachable):
        if entry[0] is enc and entry[1] == init:
            return entry[2]
    found = frozenset(_reach(enc, init))
    _reachable.append((enc, init, found))
    del _reachable[:-_REACHABLE_SIZE]
    return found


def _reach(enc: OperatorEncoding, init: frozenset[int]) -> set[int]:
    """Operators whose static preconditions hold and whose positive preconditions are reachable from
    ``init`` ignoring deletes and negative preconditions (an over-approximation: never drops a usable one)."""
    blocked: set[int] = set()
    for static_pos, static_neg, members in enc.conditions:
        if not all(f in init for f in static_pos) or any(f in init for f in static_neg):
            blocked.update(members)
    missing = list(enc.need)
    op_add, users = enc.op_add, enc.users
    reached = set(init)
    todo = list(reached)
    out: set[int] = set()
    for i, n in enumerate(missing):
        if n == 0 and i not in blocked:
            out.add(i)
            for f in op_add[i]:
                if f not in reached:
                    reached.add(f)
                    todo.append(f)
    while todo:
        for i in users.get(todo.pop(), ()):
            missing[i] -= 1
            if missing[i] == 0 and i not in blocked:
                out.add(i)
                for f in op_add[i]:
                    if f not in reached:
                        reached.add(f)
                        todo.append(f)
    return out


def _relevant_ops(enc: OperatorEncoding, goal_vars: set[int], init: frozenset[int]) -> list[int]:
    """Relaxed-reachable operators (indices, in order) that change a relevant variable."""
    reachable = _reachable_ops(enc, init)
    pre_vars, changers = enc.op_pre_vars, enc.changers
    relevant = set(goal_vars)
    todo = list(goal_vars)
    kept: set[int] = set()
    while todo:
        for i in changers[todo.pop()]:
            if i in kept or i not in reachable:
                continue
            kept.add(i)
            for w in pre_vars[i]:
                if w not in relevant:
                    relevant.add(w)
                    todo.append(w)
    return sorted(kept)


_OP_ITEMS: list[tuple[OperatorEncoding, frozenset[str], tuple[frozenset[str], ...]]] = []


def _op_items(enc: OperatorEncoding, items: frozenset[str]) -> tuple[frozenset[str], ...]:
    """Per operator the items among its arguments; remembered for the last few encodings (the joint
    task and the one-actor chains)."""
    for enc_, items_, op_items in _OP_ITEMS:
        if enc_ is enc and items_ == items:
            return op_items
    op_items = tuple(frozenset(a for a in args if a in items) for args in enc.op_args)
    _OP_ITEMS.append((enc, items, op_items))
    del _OP_ITEMS[:-4]
    return op_items


def _relaxed_plan(enc: OperatorEncoding, init: frozenset[int], goal: Sequence[int], usable: frozenset[int]
                  ) -> set[int] | None:
    """Operators of a relaxed plan (deletes ignored; each fact by the operator that first reached it in
    breadth-first order); ``None`` if a goal fact is not relaxed-reachable."""
    missing = list(enc.need)
    achiever: dict[int, int] = {}
    queue = deque(init)
    for i in usable:
        if missing[i] == 0:
            for f in enc.op_add[i]:
                if f not in init and f not in achiever:
                    achiever[f] = i
                    queue.append(f)
    while queue:
        for i in enc.users.get(queue.popleft(), ()):
            missing[i] -= 1
            if missing[i] == 0 and i in usable:
                for f in enc.op_add[i]:
                    if f not in init and f not in achiever:
                        achiever[f] = i
                        queue.append(f)
    plan: set[int] = set()
    todo, seen = [f for f in goal if f not in init], set()
    while todo:
        f = todo.pop()
        if f in seen or f in init:
            continue
        seen.add(f)
        if f not in achiever:
            return None
        i = achiever[f]
        if i not in plan:
            plan.add(i)
            todo.extend(enc.op_pre[i])
    return plan


def _focus(enc: OperatorEncoding, task: GroundTask, kept: list[int], focus: Focus) -> list[int]:
    """``kept`` cut to the operators whose items all belong to the focus set (see the module docstring)."""
    items, actors = focus.items, focus.actors
    op_items = _op_items(enc, items)
    plan = _relaxed_plan(enc, task.init, task.goal_pos, frozenset(kept))
    if plan is None:
        return kept
    goal = set(task.goal_pos)
    chosen = {a for i in plan for a in op_items[i]}
    # every way of achieving a goal fact directly, not only the relaxed plan's: another tool (the vacuum
    # cleaner instead of the robot's own suction unit) may be cheaper
    chosen |= {a for i in kept if goal.intersection(enc.op_add[i]) for a in op_items[i]}
    chosen |= {a for f in (*task.goal_pos, *task.goal_neg) for a in task.facts[f][1:-1].split(" ")[1:] if a in items}
    linked = set()
    for f in task.init:
        named = task.facts[f][1:-1].split(" ")[1:]
        mine = [a for a in named if a in items]
        if not mine:
            continue
        held = any(a in actors for a in named)
        if all(a in items or a in actors for a in named) and (held or set(mine) & chosen):
            linked.update(mine)  # what the actors hold; the contents and holders of chosen items
    chosen |= linked
    return [i for i in kept if op_items[i] <= chosen]


def _applicable_ops(enc: OperatorEncoding, init: frozenset[int]) -> list[int]:
    """Operators whose static preconditions hold in ``init`` (no pruning)."""
    blocked: set[int] = set()
    for static_pos, static_neg, members in enc.conditions:
        if not all(f in init for f in static_pos) or any(f in init for f in static_neg):
            blocked.update(members)
    return [i for i in range(len(enc.op_text)) if i not in blocked]


_MUTEX_BLOCKS: dict[tuple[int, Groups], tuple[OperatorEncoding, tuple[tuple[tuple[int, ...], str], ...]]] = {}


def _mutex_blocks(enc: OperatorEncoding, mutexes: Groups) -> tuple[tuple[tuple[int, ...], str], ...]:
    """Each mutex group with at least two variable values: (its facts, its SAS block), once per encoding."""
    key = (id(enc), mutexes)
    found = _MUTEX_BLOCKS.get(key)
    if found is not None and found[0] is enc:
        return found[1]
    blocks = []
    for m in mutexes:
        pairs = sorted({(enc.fact_var[f], enc.fact_val[f]) for f in m if enc.fact_var[f] >= 0})
        if len(pairs) >= 2:
            blocks.append((m, f"begin_mutex_group\n{len(pairs)}\n" + "".join(f"{v} {x}\n" for v, x in pairs)
                           + "end_mutex_group\n"))
    if len(_MUTEX_BLOCKS) >= 16:
        _MUTEX_BLOCKS.clear()
    _MUTEX_BLOCKS[key] = (enc, tuple(blocks))
    return tuple(blocks)


def _mutex_section(enc: OperatorEncoding, mutexes: Groups, init: frozenset[int]) -> tuple[str, int]:
    """Mutex groups over the task's variables; one that the initial state violates is left out."""
    blocks = [text for m, text in _mutex_blocks(enc, mutexes) if sum(f in init for f in m) <= 1]
    return "".join(blocks), len(blocks)


def write_sas_mv(task: GroundTask, groups: Groups, mutexes: Groups = (), *, prune: bool = True,
                 order: tuple[int, ...] = (), focus: Focus | None = None) -> SasTask:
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
    enc = operator_encoding(task, use, order)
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
    kept = _relevant_ops(enc, {v for v in goal if v < n_vars}, init) if prune else _applicable_ops(enc, init)
    n_kept = len(kept)
    if focus is not None and not contradictory:
        kept = _focus(enc, task, kept, focus)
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
    op_text = enc.op_text
    out.extend(op_text[i] for i in kept)
    out.append("0\n")
    return SasTask("".join(out), total, len(kept), enc.groups, len(bad), len(kept) < n_kept)
