"""Write a :class:`~dataplan_env.symbolic.task.GroundTask` as a Fast Downward SAS file (format version 3).

The project grounds its own domain, so it skips Fast Downward's Python translator and hands the
``downward`` search binary a SAS task directly.  The encoding is the plain STRIPS one: one binary
variable per fact, value ``0`` = ``Atom p(a, b)`` (true) and value ``1`` = ``NegatedAtom p(a, b)``
(false).  No mutex groups and no axioms are written; both are optional for the search.

Semantics are kept exact (the plans of the SAS task are exactly the plans of the ground task):

* A fact is a *variable* if some operator adds or deletes it, or the goal mentions it.
* Every other fact is *static*: its value is its initial value forever.  A precondition on a static
  fact is dropped when it holds initially; an operator with a static precondition that is false
  initially can never be applied and is left out.
* Per operator and variable: ``pre`` is ``0``/``1`` for a positive/negative precondition, ``-1`` for
  none; ``post`` is ``0`` if the fact is added (add wins over delete, as in PDDL where deletes are
  applied first), ``1`` if only deleted.  A precondition whose value the operator does not change is a
  *prevail* condition; otherwise the pair becomes a ``pre_post`` effect.
* Operators that change nothing (every effect already required by a precondition, or no effects at
  all) are left out: they never help a plan.  Operators whose preconditions contradict each other
  (a fact both required true and false) are left out as well.
* A goal that asks for a fact to be both true and false gets an extra never-true variable in the goal,
  so the search reports the task unsolvable instead of rejecting the file.

Fast Downward is GPL; this module only produces text for it and never imports it.
"""

from __future__ import annotations

import threading
from collections import OrderedDict
from dataclasses import dataclass

from dataplan_env.symbolic.task import GroundOperator, GroundTask

__all__ = ["SAS_VERSION", "atom_name", "clear_sas_cache", "read_plan", "unreachable_goals", "write_sas"]

SAS_VERSION = 3
"""The SAS file format version that Fast Downward 23+ (and 26.6, the wheel's) reads."""


def atom_name(fact: str) -> str:
    """Turn a PDDL atom string into Fast Downward's atom notation.

    >>> atom_name("(at robot fridge)")
    'at(robot, fridge)'
    >>> atom_name("(handempty)")
    'handempty()'
    """
    parts = fact.strip().lstrip("(").rstrip(")").split()
    if not parts:
        raise ValueError(f"not a PDDL atom: {fact!r} (expected e.g. '(at robot fridge)')")
    return f"{parts[0]}({', '.join(parts[1:])})"


@dataclass(frozen=True, slots=True)
class _Conditional:
    """An operator block that is applicable only if its static preconditions hold initially."""

    static_pos: tuple[int, ...]
    static_neg: tuple[int, ...]
    text: str


@dataclass(frozen=True, slots=True)
class _Encoding:
    """The init- and goal-independent part of a task's SAS text (cached per operator set).

    ``segments`` keeps the operators in task order: a ``(text, count)`` pair is a run of operators
    without static preconditions, joined once; a :class:`_Conditional` is one operator to check.
    """

    var_facts: tuple[int, ...]  # changed facts, in variable order
    var_of: dict[int, int]
    added: frozenset[int]  # facts some operator adds
    deleted: frozenset[int]  # facts some operator deletes
    variables_text: str
    segments: tuple[tuple[str, int] | _Conditional, ...]


_CACHE_SIZE = 16
_cache: OrderedDict[tuple[tuple[str, ...], tuple[GroundOperator, ...]], _Encoding] = OrderedDict()
_recent: list[tuple[tuple[str, ...], tuple[GroundOperator, ...], _Encoding]] = []
_cache_lock = threading.Lock()


def clear_sas_cache() -> None:
    """Forget the cached operator encodings (they are keyed by the ``(facts, operators)`` tuples)."""
    with _cache_lock:
        _cache.clear()
        _recent.clear()


def _variable_block(var: int, fact: str) -> str:
    atom = atom_name(fact)
    return f"begin_variable\nvar{var}\n-1\n2\nAtom {atom}\nNegatedAtom {atom}\nend_variable\n"


def _check_operators(n_facts: int, ops: tuple[GroundOperator, ...]) -> None:
    """Raise ``ValueError`` naming the first malformed operator (bad index, name or cost)."""
    for op in ops:
        name, cost = op.name, op.cost
        if type(cost) is not int or cost < 0:
            raise ValueError(f"operator {name!r}: cost must be a non-negative int (tenths), got {cost!r}")
        if not name or "\n" in name:
            raise ValueError(f"operator name must be a non-empty single line, got {name!r}")
        for f in (*op.pre_pos, *op.pre_neg, *op.add, *op.delete):
            if type(f) is not int or not 0 <= f < n_facts:
                raise ValueError(f"operator {name!r}: fact index {f!r} out of range 0..{n_facts - 1}")


def _encode_operators(facts: tuple[str, ...], ops: tuple[GroundOperator, ...]) -> _Encoding:
    n_facts = len(facts)
    added: set[int] = set()
    deleted: set[int] = set()
    mentioned: set[int] = set()
    bad_cost = False
    for op in ops:
        added.update(op.add)
        deleted.update(op.delete)
        mentioned.update(op.pre_pos, op.pre_neg)
        c = op.cost
        bad_cost = bad_cost or type(c) is not int or c < 0 or not op.name or "\n" in op.name
    changed = added | deleted
    mentioned |= changed
    if bad_cost or (mentioned and (min(mentioned) < 0 or max(mentioned) >= n_facts)):
        _check_operators(n_facts, ops)  # raises with a precise message
    var_facts = tuple(sorted(changed))
    var_list = [-1] * n_facts  # fact -> variable, -1 for static facts
    for var, fact in enumerate(var_facts):
        var_list[fact] = var
    var_of = {fact: var for var, fact in enumerate(var_facts)}

    segments: list[tuple[str, int] | _Conditional] = []
    run: list[str] = []
    for op in ops:
        pre: dict[int, int] = {}  # var -> required value
        static_pos: list[int] = []
        static_neg: list[int] = []
        for f in op.pre_pos:
            v = var_list[f]
            if v < 0:
                static_pos.append(f)
            else:
                pre[v] = 0
        for f in op.pre_neg:
            v = var_list[f]
            if v < 0:
                static_neg.append(f)
            elif pre.get(v) == 0:
                break  # required true and false: never applicable
            else:
                pre[v] = 1
        else:
            if static_neg and static_pos and not set(static_pos).isdisjoint(static_neg):
                continue  # never applicable
            post = dict.fromkeys([var_list[f] for f in op.delete], 1)
            for f in op.add:  # add wins over delete
                post[var_list[f]] = 0
            effects = []
            for v in sorted(post):
                val = post[v]
                p = pre.pop(v, -1)
                if p == val:
                    pre[v] = p  # the value does not change: stays a prevail condition
                else:
                    effects.append(f"0 {v} {p} {val}\n")
            if not effects:
                continue  # changes nothing
            prevail = "".join([f"{v} {pre[v]}\n" for v in sorted(pre)])
            text = (
                f"begin_operator\n{op.name}\n{len(pre)}\n{prevail}{len(effects)}\n"
                f"{''.join(effects)}{op.cost}\nend_operator\n"
            )
            if static_pos or static_neg:
                if run:
                    segments.append(("".join(run), len(run)))
                    run = []
                segments.append(_Conditional(tuple(static_pos), tuple(static_neg), text))
            else:
                run.append(text)
    if run:
        segments.append(("".join(run), len(run)))

    variables_text = "".join(_variable_block(var, facts[f]) for var, f in enumerate(var_facts))
    return _Encoding(var_facts, var_of, frozenset(added), frozenset(deleted), variables_text, tuple(segments))


def _encoding(task: GroundTask) -> _Encoding:
    facts, ops = task.facts, task.operators
    with _cache_lock:
        # Identity check first: hashing 5,000 operators costs ~1 ms, comparing pointers nothing.
        # (A plain list: iterating an OrderedDict's items looks every key up, i.e. hashes it.)
        for entry in reversed(_recent):
            if entry[0] is facts and entry[1] is ops:
                return entry[2]
        enc = _cache.get((facts, ops))
        if enc is not None:
            _cache.move_to_end((facts, ops))
    if enc is None:
        enc = _encode_operators(facts, ops)
    with _cache_lock:
        _cache[(facts, ops)] = enc
        while len(_cache) > _CACHE_SIZE:
            _cache.popitem(last=False)
        _recent.append((facts, ops, enc))
        del _recent[:-_CACHE_SIZE]
    return enc


def write_sas(task: GroundTask) -> str:
    """Return ``task`` as SAS text (version 3, ``begin_metric 1``, so operator costs count).

    Costs are written as given (integers, tenths of a second).  The init- and goal-independent part
    (variables, operator blocks) is cached per ``(facts, operators)`` pair, so replanning the same
    grounded domain from a new state or for a new goal costs ~0.3 ms for ~5,000 operators (~1.5 ms
    more if the operators tuple is an equal copy rather than the same object); the first call for an
    operator set costs ~7 us per operator.  :func:`clear_sas_cache` empties the cache.

    Raises:
        ValueError: a fact index is out of range, an operator name is empty or contains a newline, or
            a cost is negative or not an integer (programmer errors in the grounding).
    """
    enc = _encoding(task)
    init = task.init
    n_facts = len(task.facts)

    # Goal: facts that no operator changes but the goal mentions get extra (constant) variables.
    var_of = enc.var_of
    extra: dict[int, int] = {}
    for f in sorted({*task.goal_pos, *task.goal_neg}):
        if f not in var_of:
            if not 0 <= f < n_facts:
                raise ValueError(f"goal fact index {f} out of range 0..{n_facts - 1}")
            extra[f] = len(enc.var_facts) + len(extra)
    goal: dict[int, int] = {}
    for f in task.goal_neg:
        goal[var_of.get(f, extra.get(f, -1))] = 1
    contradictory = False
    for f in task.goal_pos:
        v = var_of.get(f, extra.get(f, -1))
        contradictory = contradictory or goal.get(v) == 1
        goal[v] = 0
    n_vars = len(enc.var_facts) + len(extra) + contradictory
    if contradictory:
        goal[n_vars - 1] = 0

    out: list[str] = [
        f"begin_version\n{SAS_VERSION}\nend_version\nbegin_metric\n1\nend_metric\n{n_vars}\n",
        enc.variables_text,
    ]
    out.extend(_variable_block(v, task.facts[f]) for f, v in extra.items())
    if contradictory:
        out.append(_variable_block(n_vars - 1, "(contradictory-goal)"))
    out.append("0\nbegin_state\n")  # 0 mutex groups
    out.append("".join(["1\n", "0\n"][f in init] for f in enc.var_facts))
    out.append("".join("0\n" if f in init else "1\n" for f in extra))
    if contradictory:
        out.append("1\n")
    out.append(f"end_state\nbegin_goal\n{len(goal)}\n")
    out.append("".join(f"{v} {goal[v]}\n" for v in sorted(goal)))

    blocks: list[str] = []
    n_ops = 0
    for seg in enc.segments:
        if isinstance(seg, _Conditional):
            if all(f in init for f in seg.static_pos) and not any(f in init for f in seg.static_neg):
                blocks.append(seg.text)
                n_ops += 1
        else:
            blocks.append(seg[0])
            n_ops += seg[1]
    out.append(f"end_goal\n{n_ops}\n")
    out.extend(blocks)
    out.append("0\n")  # 0 axioms
    return "".join(out)


def unreachable_goals(task: GroundTask) -> list[str]:
    """Goal atoms that no operator can make hold: a cheap, sound unsolvability check.

    Returns the atoms (``"(at egg table)"``, or ``"(not (open fridge))"`` for a negative goal) that are
    false initially and added by no operator (true initially and deleted by no operator); an empty list
    means "no obvious reason", not "solvable".  Uses the same cache as :func:`write_sas`.
    """
    enc = _encoding(task)
    bad = [task.facts[f] for f in task.goal_pos if f not in task.init and f not in enc.added]
    bad += [f"(not {task.facts[f]})" for f in task.goal_neg if f in task.init and f not in enc.deleted]
    return bad


def read_plan(text: str) -> list[str]:
    """Parse a Fast Downward plan file into operator names, in plan order.

    Lines look like ``(pick robot egg fridge)``; lines starting with ``;`` (e.g. ``; cost = 38 (general
    cost)``) and blank lines are ignored.

    >>> read_plan("(move kitchen hall)\\n(pick robot egg hall)\\n; cost = 7 (general cost)\\n")
    ['move kitchen hall', 'pick robot egg hall']
    """
    steps: list[str] = []
    for raw in text.splitlines():
        line = raw.strip()
        if not line or line.startswith(";"):
            continue
        if line.startswith("(") and line.endswith(")"):
            line = line[1:-1].strip()
        steps.append(line)
    return steps
