"""write_sas / read_plan / unreachable_goals: the SAS encoding of a GroundTask, checked field by field."""

from __future__ import annotations

import dataclasses
import statistics
import time

import pytest

from dataplan_agent.fast_downward.sas import (
    atom_name,
    clear_sas_cache,
    read_plan,
    unreachable_goals,
    write_sas,
)
from dataplan_env.symbolic.task import GroundOperator, GroundTask


# --- a minimal SAS reader (test-only) ------------------------------------------------------------------
@dataclasses.dataclass
class Sas:
    version: int
    metric: int
    variables: list[tuple[str, str]]  # (value-0 name, value-1 name)
    init: list[int]
    goal: dict[int, int]
    operators: dict[str, tuple[dict[int, int], list[tuple[int, int, int]], int]]  # prevail, pre_post, cost
    n_axioms: int


def parse_sas(text: str) -> Sas:
    lines = iter(text.splitlines())

    def expect(word: str) -> None:
        line = next(lines)
        assert line == word, f"expected {word!r}, got {line!r}"

    expect("begin_version")
    version = int(next(lines))
    expect("end_version")
    expect("begin_metric")
    metric = int(next(lines))
    expect("end_metric")
    variables = []
    for i in range(int(next(lines))):
        expect("begin_variable")
        assert next(lines) == f"var{i}"
        assert next(lines) == "-1"  # no axiom layer
        assert next(lines) == "2"  # binary
        variables.append((next(lines), next(lines)))
        expect("end_variable")
    assert next(lines) == "0", "no mutex groups expected"
    expect("begin_state")
    init = [int(next(lines)) for _ in variables]
    expect("end_state")
    expect("begin_goal")
    goal = dict(tuple(map(int, next(lines).split())) for _ in range(int(next(lines))))
    expect("end_goal")
    operators = {}
    for _ in range(int(next(lines))):
        expect("begin_operator")
        name = next(lines)
        prevail = dict(tuple(map(int, next(lines).split())) for _ in range(int(next(lines))))
        pre_post = []
        for _ in range(int(next(lines))):
            n_cond, var, pre, post = map(int, next(lines).split())
            assert n_cond == 0, "no conditional effects expected"
            pre_post.append((var, pre, post))
        cost = int(next(lines))
        expect("end_operator")
        assert name not in operators
        operators[name] = (prevail, pre_post, cost)
    n_axioms = int(next(lines))
    assert next(lines, None) is None
    return Sas(version, metric, variables, init, goal, operators, n_axioms)


def make_task(facts: list[str], init: set[str], goal_pos: list[str], goal_neg: list[str],
              ops: list[tuple[str, list[str], list[str], list[str], list[str], int]]) -> GroundTask:
    """Build a GroundTask from atom strings: ops are (name, pre_pos, pre_neg, add, delete, cost)."""
    idx = {f: i for i, f in enumerate(facts)}
    return GroundTask(
        facts=tuple(facts),
        init=frozenset(idx[f] for f in init),
        goal_pos=tuple(idx[f] for f in goal_pos),
        goal_neg=tuple(idx[f] for f in goal_neg),
        operators=tuple(
            GroundOperator(name, tuple(idx[f] for f in pp), tuple(idx[f] for f in pn),
                           tuple(idx[f] for f in ad), tuple(idx[f] for f in de), cost)
            for name, pp, pn, ad, de, cost in ops
        ),
    )


def var_index(sas: Sas, atom: str) -> int:
    return [v[0] for v in sas.variables].index(f"Atom {atom}")


# --- tests ------------------------------------------------------------------------------------------------
def test_atom_name() -> None:
    assert atom_name("(at robot fridge)") == "at(robot, fridge)"
    assert atom_name("(handempty)") == "handempty()"
    assert atom_name(" (open  fridge) ") == "open(fridge)"
    with pytest.raises(ValueError, match="not a PDDL atom"):
        atom_name("()")


def test_header_variables_init_goal() -> None:
    task = make_task(
        facts=["(at robot fridge)", "(at robot table)", "(holding egg)", "(open fridge)"],
        init={"(at robot fridge)", "(open fridge)"},
        goal_pos=["(holding egg)"],
        goal_neg=["(open fridge)"],
        ops=[("move robot fridge table", ["(at robot fridge)"], [], ["(at robot table)"],
              ["(at robot fridge)"], 12),
             ("close robot fridge", ["(open fridge)"], [], [], ["(open fridge)"], 3),
             ("pick robot egg fridge", ["(at robot fridge)"], ["(holding egg)"], ["(holding egg)"], [], 5)],
    )
    text = write_sas(task)
    sas = parse_sas(text)
    assert (sas.version, sas.metric, sas.n_axioms) == (3, 1, 0)
    assert sas.variables[0] == ("Atom at(robot, fridge)", "NegatedAtom at(robot, fridge)")
    assert len(sas.variables) == 4
    assert sas.init == [0, 1, 1, 0]  # value 0 = true
    assert sas.goal == {var_index(sas, "holding(egg)"): 0, var_index(sas, "open(fridge)"): 1}
    assert set(sas.operators) == {"move robot fridge table", "close robot fridge", "pick robot egg fridge"}
    assert [sas.operators[n][2] for n in ("move robot fridge table", "close robot fridge")] == [12, 3]
    assert text.endswith("end_operator\n0\n")


def test_prevail_and_pre_post_cases() -> None:
    """Each precondition/effect combination maps to the documented (pre, post) pair."""
    facts = ["(a)", "(b)", "(c)", "(d)", "(e)", "(f)", "(g)"]
    task = make_task(
        facts=facts, init={"(a)"}, goal_pos=[], goal_neg=[],
        ops=[("op", ["(a)", "(f)"], ["(b)", "(g)"],  # pre_pos a, f; pre_neg b, g
              ["(b)", "(c)", "(e)", "(f)"],  # b: neg-pre -> add; c: add only; e: add+delete; f: pre+add
              ["(a)", "(d)", "(e)"],  # a: pre -> delete; d: delete only
              7),
             ("touch-g", [], [], ["(g)"], [], 1)],  # makes g a variable (prevail via pre_neg)
    )
    sas = parse_sas(write_sas(task))
    v = {f: var_index(sas, atom_name(f)) for f in facts}
    prevail, pre_post, cost = sas.operators["op"]
    assert cost == 7
    assert sorted(pre_post) == sorted([
        (v["(a)"], 0, 1),  # precondition fact deleted
        (v["(b)"], 1, 0),  # negative precondition added
        (v["(c)"], -1, 0),  # add without precondition
        (v["(d)"], -1, 1),  # delete without precondition
        (v["(e)"], -1, 0),  # added and deleted: add wins
    ])
    assert prevail == {v["(f)"]: 0, v["(g)"]: 1}  # unchanged preconditions are prevail conditions
    assert [var for var, _, _ in pre_post] == sorted(var for var, _, _ in pre_post)


def test_static_facts_are_folded_into_operators() -> None:
    task = make_task(
        facts=["(at r k)", "(at r h)", "(conn k h)", "(conn h k)", "(broken h)", "(locked h)"],
        init={"(at r k)", "(conn k h)", "(locked h)"},
        goal_pos=["(at r h)"], goal_neg=[],
        ops=[
            ("move r k h", ["(at r k)", "(conn k h)"], ["(broken h)"], ["(at r h)"], ["(at r k)"], 5),
            ("move r h k", ["(at r h)", "(conn h k)"], [], ["(at r k)"], ["(at r h)"], 5),  # conn false
            ("sneak r k h", ["(at r k)"], ["(locked h)"], ["(at r h)"], ["(at r k)"], 1),  # locked true
        ],
    )
    sas = parse_sas(write_sas(task))
    assert [name for name, _ in sas.variables] == ["Atom at(r, k)", "Atom at(r, h)"]  # statics dropped
    assert set(sas.operators) == {"move r k h"}
    prevail, pre_post, _ = sas.operators["move r k h"]
    assert prevail == {}
    assert sorted(pre_post) == [(0, 0, 1), (1, -1, 0)]


def test_goal_on_static_fact_keeps_a_variable() -> None:
    task = make_task(facts=["(p)", "(q)"], init=set(), goal_pos=["(q)"], goal_neg=[],
                     ops=[("set-p", [], [], ["(p)"], [], 1)])
    sas = parse_sas(write_sas(task))
    assert sas.variables[-1][0] == "Atom q()"
    assert sas.init[-1] == 1 and sas.goal == {len(sas.variables) - 1: 0}
    assert unreachable_goals(task) == ["(q)"]


def test_contradictory_goal_gets_an_unreachable_variable() -> None:
    task = make_task(facts=["(p)"], init=set(), goal_pos=["(p)"], goal_neg=["(p)"],
                     ops=[("set-p", [], [], ["(p)"], [], 1)])
    sas = parse_sas(write_sas(task))
    assert sas.variables[-1][0] == "Atom contradictory-goal()"
    assert sas.init[-1] == 1 and sas.goal[len(sas.variables) - 1] == 0
    assert len(sas.goal) == 2


def test_useless_and_inapplicable_operators_are_dropped() -> None:
    task = make_task(facts=["(p)", "(q)"], init=set(), goal_pos=["(q)"], goal_neg=[],
                     ops=[("noop", ["(p)"], [], ["(p)"], [], 1),  # changes nothing
                          ("nothing", [], [], [], [], 1),
                          ("impossible", ["(p)"], ["(p)"], ["(q)"], [], 1),  # p true and false
                          ("set-q", [], [], ["(q)"], [], 0)])  # zero cost is fine
    sas = parse_sas(write_sas(task))
    assert set(sas.operators) == {"set-q"}
    assert sas.operators["set-q"][2] == 0


def test_unreachable_goals() -> None:
    task = make_task(facts=["(p)", "(q)", "(r)"], init={"(r)"}, goal_pos=["(p)", "(q)"], goal_neg=["(r)"],
                     ops=[("set-p", [], [], ["(p)"], [], 1)])
    assert unreachable_goals(task) == ["(q)", "(not (r))"]
    fine = dataclasses.replace(task, goal_pos=(0,), goal_neg=())
    assert unreachable_goals(fine) == []


@pytest.mark.parametrize("bad, match", [
    (GroundOperator("x", (), (), (0,), (), -1), "non-negative int"),
    (GroundOperator("x", (), (), (0,), (), 1.5), "non-negative int"),  # type: ignore[arg-type]
    (GroundOperator("x", (9,), (), (0,), (), 1), "out of range"),
    (GroundOperator("x", (), (), (9,), (), 1), "out of range"),
    (GroundOperator("two\nlines", (), (), (0,), (), 1), "single line"),
    (GroundOperator("", (), (), (0,), (), 1), "single line"),
])
def test_malformed_operators_raise(bad: GroundOperator, match: str) -> None:
    task = GroundTask(facts=("(p)",), init=frozenset(), goal_pos=(0,), goal_neg=(), operators=(bad,))
    with pytest.raises(ValueError, match=match):
        write_sas(task)


def test_goal_index_out_of_range_raises() -> None:
    task = GroundTask(facts=("(p)",), init=frozenset(), goal_pos=(3,), goal_neg=(),
                      operators=(GroundOperator("x", (), (), (0,), (), 1),))
    with pytest.raises(ValueError, match="goal fact index 3"):
        write_sas(task)


def test_read_plan() -> None:
    text = "(pick robot egg fridge)\n\n(move robot fridge table)\n; cost = 17 (general cost)\n"
    assert read_plan(text) == ["pick robot egg fridge", "move robot fridge table"]
    assert read_plan("; only a comment\n") == []


def big_task(n_rooms: int = 50, n_objects: int = 50) -> GroundTask:
    """~5,000 operators: a robot moving on a ring of rooms, picking and placing objects."""
    rooms = [f"r{i}" for i in range(n_rooms)]
    objs = [f"o{i}" for i in range(n_objects)]
    facts = [f"(at robot {r})" for r in rooms] + [f"(at {o} {r})" for o in objs for r in rooms]
    facts += [f"(holding {o})" for o in objs] + ["(handempty)"]
    idx = {f: i for i, f in enumerate(facts)}
    ops = []
    for i, r in enumerate(rooms):
        nxt = rooms[(i + 1) % n_rooms]
        ops.append(GroundOperator(f"move robot {r} {nxt}", (idx[f"(at robot {r})"],), (),
                                  (idx[f"(at robot {nxt})"],), (idx[f"(at robot {r})"],), 10))
        for o in objs:
            at, rob, hold = idx[f"(at {o} {r})"], idx[f"(at robot {r})"], idx[f"(holding {o})"]
            empty = idx["(handempty)"]
            ops.append(GroundOperator(f"pick robot {o} {r}", (at, rob, empty), (), (hold,), (at, empty), 3))
            ops.append(GroundOperator(f"place robot {o} {r}", (hold, rob), (), (at, empty), (hold,), 3))
    init = frozenset([idx["(at robot r0)"], idx["(handempty)"]]
                     + [idx[f"(at {o} r{j % n_rooms})"] for j, o in enumerate(objs)])
    return GroundTask(tuple(facts), init, (idx[f"(at o0 {rooms[-1]})"],), (), tuple(ops))


def test_write_sas_is_fast() -> None:
    """~5,000 operators: warm calls (new init, same operators) take a few ms; print for the record."""
    task = big_task()
    assert len(task.operators) == 5050
    clear_sas_cache()
    t0 = time.perf_counter()
    first = write_sas(task)
    cold_ms = (time.perf_counter() - t0) * 1000
    warm = []
    for k in range(15):
        moved = dataclasses.replace(task, init=task.init ^ {k + 1})
        t0 = time.perf_counter()
        write_sas(moved)
        warm.append((time.perf_counter() - t0) * 1000)
    warm_ms = statistics.median(warm)
    print(f"write_sas, 5050 operators: cold {cold_ms:.1f} ms, warm median {warm_ms:.2f} ms")
    assert warm_ms < 10.0  # ~0.3 ms on the dev box
    assert cold_ms < 250.0  # ~25 ms on the dev box
    assert first.count("begin_operator\n") == 5050


def test_cache_is_by_value_and_clearable() -> None:
    task = big_task(5, 5)
    text = write_sas(task)
    copy = GroundTask(task.facts, task.init, task.goal_pos, task.goal_neg,
                      tuple(dataclasses.replace(op) for op in task.operators))
    assert write_sas(copy) == text
    clear_sas_cache()
    assert write_sas(copy) == text
    # The cache must not leak one init's static-precondition decisions into another init.
    statics = make_task(facts=["(p)", "(s)"], init={"(s)"}, goal_pos=["(p)"], goal_neg=[],
                        ops=[("set-p", ["(s)"], [], ["(p)"], [], 1)])
    assert "set-p" in parse_sas(write_sas(statics)).operators
    assert parse_sas(write_sas(dataclasses.replace(statics, init=frozenset()))).operators == {}
