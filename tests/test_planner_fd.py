"""FastDownward: SAS route (search binary) and PDDL route (driver), statuses, time limits and the cache.

Plans are replayed step by step against the GroundTask semantics (pre_pos hold, pre_neg false,
delete then add) by the small ``replay`` helper below.
"""

from __future__ import annotations

import dataclasses
import heapq
import importlib.util
import itertools
import random
import sys
import time
from pathlib import Path

import pytest

from dataplan_agent.fast_downward import driver as fdmod
from dataplan_agent.fast_downward import outcomes
from dataplan_agent.fast_downward.driver import (
    LAMA_FIRST_OPTIONS,
    LAMA_OPTIONS,
    FastDownward,
    FastDownwardNotFoundError,
    locate_fast_downward,
)
from dataplan_agent.fast_downward.result import PlanResult, PlanStatus
from dataplan_agent.fast_downward.sas import write_sas
from dataplan_env.symbolic.task import GroundOperator, GroundTask

FIXTURES = Path(__file__).parent / "fixtures" / "pddl"
DOMAIN = (FIXTURES / "gripper_domain.pddl").read_text()
PROBLEM = (FIXTURES / "gripper_problem.pddl").read_text()


# --- helpers ----------------------------------------------------------------------------------------------
def replay(task: GroundTask, steps: tuple[str, ...]) -> int:
    """Execute ``steps`` on ``task`` (asserting every precondition and the goal); return the total cost."""
    ops = {op.name: op for op in task.operators}
    state = set(task.init)
    cost = 0
    for i, name in enumerate(steps):
        op = ops[name]
        assert all(f in state for f in op.pre_pos), f"step {i} {name}: positive precondition false"
        assert not any(f in state for f in op.pre_neg), f"step {i} {name}: negative precondition true"
        state.difference_update(op.delete)
        state.update(op.add)
        cost += op.cost
    assert all(f in state for f in task.goal_pos), "goal not reached"
    assert not any(f in state for f in task.goal_neg), "negative goal violated"
    return cost


def optimal_cost(task: GroundTask) -> int | None:
    """Dijkstra over explicit states (tiny tasks only); None if the goal is unreachable."""
    start = frozenset(task.init)
    dist = {start: 0}
    queue = [(0, 0, start)]
    tie = itertools.count(1)
    while queue:
        d, _, s = heapq.heappop(queue)
        if d > dist[s]:
            continue
        if all(f in s for f in task.goal_pos) and not any(f in s for f in task.goal_neg):
            return d
        for op in task.operators:
            if all(f in s for f in op.pre_pos) and not any(f in s for f in op.pre_neg):
                t = (s - set(op.delete)) | set(op.add)
                if d + op.cost < dist.get(t, 1 << 60):
                    dist[t] = d + op.cost
                    heapq.heappush(queue, (d + op.cost, next(tie), t))
    return None


def gripper_task(rooms: list[str], dist: dict[tuple[str, str], int], balls: dict[str, str], goal_room: str,
                 grippers: tuple[str, ...] = ("left", "right")) -> GroundTask:
    """Ground the fixture domain (gripper_domain.pddl) by hand: move costs dist, pick/drop cost 2."""
    facts: list[str] = []
    idx: dict[str, int] = {}

    def fact(atom: str) -> int:
        if atom not in idx:
            idx[atom] = len(facts)
            facts.append(atom)
        return idx[atom]

    ops = [GroundOperator(f"move {a} {b}", (fact(f"(at-robby {a})"),), (), (fact(f"(at-robby {b})"),),
                          (fact(f"(at-robby {a})"),), cost) for (a, b), cost in dist.items()]
    for ball, room, g in itertools.product(balls, rooms, grippers):
        at, rob, free = fact(f"(at {ball} {room})"), fact(f"(at-robby {room})"), fact(f"(free {g})")
        carry = fact(f"(carry {ball} {g})")
        ops.append(GroundOperator(f"pick {ball} {room} {g}", (at, rob, free), (), (carry,), (at, free), 2))
        ops.append(GroundOperator(f"drop {ball} {room} {g}", (carry, rob), (), (at, free), (carry,), 2))
    init = {fact(f"(at-robby {rooms[0]})")} | {fact(f"(free {g})") for g in grippers}
    init |= {fact(f"(at {b} {r})") for b, r in balls.items()}
    goal = tuple(fact(f"(at {b} {goal_room})") for b in balls)
    return GroundTask(tuple(facts), frozenset(init), goal, (), tuple(ops))


def gripper_problem(rooms: list[str], dist: dict[tuple[str, str], int], balls: dict[str, str],
                    goal_room: str) -> str:
    """The same task as PDDL for gripper_domain.pddl."""
    init = [f"(at-robby {rooms[0]})", "(free left)", "(free right)", "(= (total-cost) 0)"]
    init += [f"(at {b} {r})" for b, r in balls.items()]
    init += [f"(connected {a} {b}) (= (dist {a} {b}) {c})" for (a, b), c in dist.items()]
    return (f"(define (problem generated) (:domain gripper-costs)\n"
            f"  (:objects {' '.join(rooms)} - room {' '.join(balls)} - ball left right - gripper)\n"
            f"  (:init {' '.join(init)})\n"
            f"  (:goal (and {' '.join(f'(at {b} {goal_room})' for b in balls)}))\n"
            f"  (:metric minimize (total-cost)))\n")


FIXTURE_TASK_ARGS = {
    "rooms": ["kitchen", "hall", "pantry"],
    "dist": {("kitchen", "hall"): 5, ("hall", "kitchen"): 5, ("hall", "pantry"): 7, ("pantry", "hall"): 7},
    "balls": {"ball1": "kitchen", "ball2": "kitchen", "ball3": "hall"},
    "goal_room": "pantry",
}


def corridor_args(n_rooms: int, n_balls: int) -> dict:
    """A line of rooms (move cost 5 + position) with balls spread out; goal: all in the last room."""
    rooms = [f"room{i}" for i in range(n_rooms)]
    dist = {}
    for i in range(n_rooms - 1):
        dist[(rooms[i], rooms[i + 1])] = dist[(rooms[i + 1], rooms[i])] = 5 + i
    balls = {f"ball{i}": rooms[(i * 7) % (n_rooms - 1)] for i in range(1, n_balls + 1)}
    return {"rooms": rooms, "dist": dist, "balls": balls, "goal_room": rooms[-1]}


def pigeonhole(n_pigeons: int, n_holes: int) -> GroundTask:
    """Put every pigeon into its own hole: unsolvable if pigeons > holes; the delete relaxation cannot tell."""
    facts = [f"(free h{h})" for h in range(n_holes)] + [f"(placed p{p})" for p in range(n_pigeons)]
    facts += [f"(in p{p} h{h})" for p in range(n_pigeons) for h in range(n_holes)]
    idx = {f: i for i, f in enumerate(facts)}
    ops = tuple(
        GroundOperator(f"put p{p} h{h}", (idx[f"(free h{h})"],), (idx[f"(placed p{p})"],),
                       (idx[f"(in p{p} h{h})"], idx[f"(placed p{p})"]), (idx[f"(free h{h})"],), 1)
        for p in range(n_pigeons) for h in range(n_holes))
    return GroundTask(tuple(facts), frozenset(range(n_holes)),
                      tuple(idx[f"(placed p{p})"] for p in range(n_pigeons)), (), ops)


@pytest.fixture(scope="module")
def fd() -> FastDownward:
    return FastDownward()


# --- locating ---------------------------------------------------------------------------------------------
def test_locate_finds_driver_and_binary_without_importing_it() -> None:
    install = locate_fast_downward()
    assert install.driver.name == "fast-downward.py" and install.driver.is_file()
    assert install.search_binary == install.root / "builds" / "release" / "bin" / "downward"
    assert "up_fast_downward" not in sys.modules  # GPL: located, never imported


def test_missing_install_names_the_pip_command(monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> None:
    monkeypatch.delenv(fdmod.ROOT_ENV_VAR, raising=False)
    monkeypatch.setattr(importlib.util, "find_spec", lambda name: None)
    with pytest.raises(FastDownwardNotFoundError, match="pip install up-fast-downward==1.0.0"):
        locate_fast_downward()
    with pytest.raises(FastDownwardNotFoundError, match="pip install up-fast-downward==1.0.0"):
        FastDownward()
    with pytest.raises(FastDownwardNotFoundError, match=str(tmp_path)):
        locate_fast_downward(tmp_path)


def test_root_env_var_override(monkeypatch: pytest.MonkeyPatch) -> None:
    root = locate_fast_downward().root
    monkeypatch.setenv(fdmod.ROOT_ENV_VAR, str(root))
    assert locate_fast_downward().root == root


def test_alias_option_strings_are_the_driver_aliases_whitespace_stripped() -> None:
    for options in (LAMA_FIRST_OPTIONS, LAMA_OPTIONS):
        assert options[0] == "--search"
        assert all(" " not in o and "\n" not in o for o in options)
    assert LAMA_OPTIONS[1::2][:3] == ("--if-unit-cost", "--if-non-unit-cost", "--always")
    assert LAMA_FIRST_OPTIONS[1].endswith("lazy_greedy([hff,hlm],preferred=[hff,hlm],cost_type=one,"
                                          "reopen_closed=false)))")


# --- SAS route ----------------------------------------------------------------------------------------------
@pytest.mark.parametrize("alias", ["lama-first", "lama"])
def test_plan_task_solves_and_replays(fd: FastDownward, alias: str) -> None:
    task = gripper_task(**FIXTURE_TASK_ARGS)
    result = fd.plan_task(task, alias=alias, time_limit_s=5.0)
    assert result.solved, result.message
    assert result.status is PlanStatus.SOLVED and result.exit_code == 0 and result.message == ""
    assert result.cost == replay(task, result.steps)
    assert result.alias == alias
    assert result.operators == len(task.operators) == 40
    assert 0 < result.search_s <= result.total_s < 2.0
    assert result.translate_s < result.total_s


def test_negative_preconditions_and_add_wins(fd: FastDownward) -> None:
    """A task that needs a negative precondition and an operator that both deletes and adds a fact."""
    facts = ("(door-open)", "(inside)", "(alarm)", "(lit)")
    ops = (
        GroundOperator("open door", (), (0, 2), (0,), (), 1),  # only while the alarm is off
        GroundOperator("enter room", (0,), (1,), (1,), (), 1),
        GroundOperator("toggle light", (1,), (), (3,), (3,), 1),  # delete+add: light ends up on
        GroundOperator("trip alarm", (), (), (2,), (), 0),
    )
    task = GroundTask(facts, frozenset(), goal_pos=(3,), goal_neg=(0,), operators=ops + (
        GroundOperator("close door", (0,), (), (), (0,), 1),))
    result = fd.plan_task(task, "lama-first", 5.0)
    assert result.solved, result.message
    assert replay(task, result.steps) == result.cost == optimal_cost(task) == 4


def test_goal_already_true_gives_empty_plan(fd: FastDownward) -> None:
    task = GroundTask(("(p)",), frozenset({0}), (0,), (), (GroundOperator("unset p", (), (), (), (0,), 1),))
    result = fd.plan_task(task, "lama-first", 5.0)
    assert result.solved and result.steps == () and result.cost == 0


def random_task(rng: random.Random, n_facts: int = 6, n_ops: int = 9) -> GroundTask:
    def some(k_max: int) -> tuple[int, ...]:
        return tuple(rng.sample(range(n_facts), rng.randint(0, k_max)))

    ops = tuple(GroundOperator(f"op{k} a{k % 3}", some(2), some(1), some(2), some(2), rng.randint(0, 5))
                for k in range(n_ops))
    return GroundTask(tuple(f"(f{i})" for i in range(n_facts)), frozenset(some(3)),
                      tuple(rng.sample(range(n_facts), rng.randint(1, 2))), some(1), ops)


def test_random_tasks_agree_with_explicit_search(fd: FastDownward) -> None:
    """The SAS encoding is exact: FD solves a random task iff Dijkstra over GroundTask states does."""
    rng = random.Random(7)
    outcomes = {PlanStatus.SOLVED: 0, PlanStatus.UNSOLVABLE: 0}
    for _ in range(40):
        task = random_task(rng)
        best = optimal_cost(task)
        result = fd.plan_sas(write_sas(task), "lama-first", 5.0)  # FD decides, no pre-check
        assert result.status in outcomes, result.message
        outcomes[result.status] += 1
        if best is None:
            assert result.status is PlanStatus.UNSOLVABLE
        else:
            assert result.solved
            assert replay(task, result.steps) == result.cost >= best
    assert min(outcomes.values()) >= 5  # both kinds were exercised


def test_unsolvable_goal_no_operator_adds(fd: FastDownward) -> None:
    base = gripper_task(**FIXTURE_TASK_ARGS)
    task = dataclasses.replace(base, facts=base.facts + ("(at ball9 pantry)",),
                               goal_pos=base.goal_pos + (len(base.facts),))
    pre = fd.plan_task(task, "lama-first", 5.0)  # caught before searching
    assert pre.status is PlanStatus.UNSOLVABLE and pre.search_s == 0.0 and pre.exit_code is None
    assert "(at ball9 pantry)" in pre.message and not pre.solved and pre.steps == () and pre.cost is None
    searched = fd.plan_sas(write_sas(task), "lama-first", 5.0)  # Fast Downward sees it too
    assert searched.status is PlanStatus.UNSOLVABLE and searched.exit_code == 11


@pytest.mark.parametrize("alias", ["lama-first", "lama"])
def test_unsolvable_detected_by_search(fd: FastDownward, alias: str) -> None:
    result = fd.plan_task(pigeonhole(4, 3), alias, 5.0)  # 4 pigeons, 3 holes
    assert result.status is PlanStatus.UNSOLVABLE and result.exit_code == 11
    assert "unsolvable" in result.message


def test_timeout_without_plan(fd: FastDownward) -> None:
    task = pigeonhole(12, 11)  # ~10^8 states, every one with a finite relaxed heuristic
    t0 = time.perf_counter()
    result = fd.plan_task(task, "lama-first", time_limit_s=0.3)
    elapsed = time.perf_counter() - t0
    assert result.status is PlanStatus.TIMEOUT, result.message
    assert result.exit_code == 23 and result.steps == () and result.cost is None
    assert "--time-limit" in result.message and "0.3 s" in result.message
    assert 0.25 < result.search_s < 1.5 and elapsed < 2.0
    misses = fd.cache_info().misses
    again = fd.plan_task(task, "lama-first", time_limit_s=0.3)  # timeouts are not cached
    assert again is not result and fd.cache_info().misses == misses + 1


def test_anytime_lama_exit_23_with_plans_is_solved(fd: FastDownward) -> None:
    """lama keeps improving until the limit, then exits 23 (SEARCH_OUT_OF_TIME) with plans on disk."""
    task = gripper_task(**corridor_args(12, 10))
    result = fd.plan_task(task, "lama", time_limit_s=0.5)
    assert result.exit_code == 23
    assert result.solved, result.message
    assert "time limit" in result.message and "best of" in result.message
    assert replay(task, result.steps) == result.cost
    assert result.search_s < 2.0


# --- PDDL route ---------------------------------------------------------------------------------------------
@pytest.mark.parametrize("alias", ["lama-first", "lama"])
def test_sas_and_pddl_routes_agree(fd: FastDownward, alias: str) -> None:
    task = gripper_task(**FIXTURE_TASK_ARGS)
    via_sas = fd.plan_task(task, alias, 5.0)
    via_pddl = fd.plan_pddl(DOMAIN, PROBLEM, alias, 5.0)
    assert via_sas.solved and via_pddl.solved, (via_sas.message, via_pddl.message)
    assert via_pddl.cost == via_sas.cost == 38
    assert replay(task, via_pddl.steps) == via_pddl.cost  # PDDL-route names match our grounding
    assert via_pddl.translate_s > 0 and via_pddl.search_s > 0
    assert via_pddl.total_s >= via_pddl.translate_s + via_pddl.search_s
    assert via_pddl.operators == 40


def test_generated_problem_matches_fixture(fd: FastDownward) -> None:
    generated = gripper_problem(**FIXTURE_TASK_ARGS)
    assert fd.plan_pddl(DOMAIN, generated, "lama-first", 5.0).cost == 38


def test_pddl_save_dir_keeps_files(fd: FastDownward, tmp_path: Path) -> None:
    result = fd.plan_pddl(DOMAIN, PROBLEM, "lama-first", 5.0, save_dir=tmp_path / "run")
    assert result.solved
    names = {p.name for p in (tmp_path / "run").iterdir()}
    assert {"domain.pddl", "problem.pddl", "output.sas", "sas_plan", "translate.log", "search.log"} <= names
    again = fd.plan_pddl(DOMAIN, PROBLEM, "lama-first", 5.0, save_dir=tmp_path / "run")
    assert again is not result  # save_dir calls always run
    assert {p.name for p in (tmp_path / "run").iterdir()} == names


def test_pddl_unsolvable_and_bad_input(fd: FastDownward) -> None:
    impossible = PROBLEM.replace("(at ball3 pantry)))", "(at ball3 pantry) (at ball3 kitchen)))")
    assert fd.plan_pddl(DOMAIN, impossible, "lama-first", 5.0).status is PlanStatus.UNSOLVABLE
    broken = fd.plan_pddl(DOMAIN, PROBLEM.replace("(at ball3 hall)", "(at ball3 hall"), "lama-first", 5.0)
    assert broken.status is PlanStatus.ERROR and broken.exit_code == 31
    assert "translator" in broken.message and "Missing ')'" in broken.message


def test_pddl_anytime_lama_exit_23(fd: FastDownward) -> None:
    """Through the driver the limit is CPU time in whole seconds; lama exits 23 with plans written."""
    result = fd.plan_pddl(DOMAIN, gripper_problem(**corridor_args(12, 10)), "lama", time_limit_s=1.0)
    assert result.exit_code == 23 and result.solved, result.message
    assert replay(gripper_task(**corridor_args(12, 10)), result.steps) == result.cost


# --- cache, arguments, classification ----------------------------------------------------------------------
def test_cache_hit_returns_same_object_quickly() -> None:
    fd = FastDownward(cache_size=8)
    task = gripper_task(**FIXTURE_TASK_ARGS)
    first = fd.plan_task(task, "lama-first", 5.0)
    t0 = time.perf_counter()
    second = fd.plan_task(task, "lama-first", 5.0)
    assert second is first and time.perf_counter() - t0 < 0.005
    assert fd.cache_info().hits == 1
    assert fd.plan_task(task, "lama-first", 4.0) is not first  # the time limit is part of the key
    pddl = fd.plan_pddl(DOMAIN, PROBLEM, "lama-first", 5.0)
    assert fd.plan_pddl(DOMAIN, PROBLEM, "lama-first", 5.0) is pddl
    sas = write_sas(task)
    assert fd.plan_sas(sas) is fd.plan_sas(sas)
    fd.clear_cache()
    assert fd.cache_info() == (0, 0, 0, 8)
    fresh = fd.plan_task(task, "lama-first", 5.0)
    assert fresh is not first and fresh.steps == first.steps


def test_cache_size_zero_disables_cache() -> None:
    fd = FastDownward(cache_size=0)
    task = gripper_task(**FIXTURE_TASK_ARGS)
    assert fd.plan_task(task) is not fd.plan_task(task)


def test_bad_arguments_raise(fd: FastDownward) -> None:
    with pytest.raises(ValueError, match="unknown alias"):
        fd.plan_sas("", alias="seq-opt-lmcut")  # type: ignore[arg-type]
    for bad in (0, -1.0, float("nan"), float("inf")):
        with pytest.raises(ValueError, match="positive number of seconds"):
            fd.plan_sas("", time_limit_s=bad)


def test_malformed_sas_is_an_error_result(fd: FastDownward) -> None:
    result = fd.plan_sas("begin_version\n3\nend_version\ngarbage\n")
    assert result.status is PlanStatus.ERROR and result.exit_code == 33
    assert "begin_metric" in result.message and "SAS" in result.message


def test_collect_plans_order_and_incomplete_files(tmp_path: Path) -> None:
    for n, cost in [(1, 30), (2, 25), (10, 20)]:
        (tmp_path / f"sas_plan.{n}").write_text(f"(a x)\n(b {n})\n; cost = {cost} (general cost)\n")
    (tmp_path / "sas_plan.11").write_text("(a x)\n")  # killed while writing
    for stray in ("sas_plan.bak", "sas_plan_3", "sas_planner"):
        (tmp_path / stray).write_text("(a x)\n; cost = 1 (general cost)\n")
    plans = outcomes.collect_plans(tmp_path)
    assert [cost for _, cost in plans] == [30, 25, 20]
    assert plans[-1][0] == ("a x", "b 10")


@pytest.mark.parametrize("rc, hit_deadline, has_plan, status", [
    (0, False, True, PlanStatus.SOLVED),
    (23, False, True, PlanStatus.SOLVED),
    (None, True, True, PlanStatus.SOLVED),
    (23, False, False, PlanStatus.TIMEOUT),
    (None, True, False, PlanStatus.TIMEOUT),
    (-24, False, False, PlanStatus.TIMEOUT),
    (21, False, False, PlanStatus.TIMEOUT),
    (10, False, False, PlanStatus.UNSOLVABLE),
    (11, False, False, PlanStatus.UNSOLVABLE),
    (12, False, False, PlanStatus.UNSOLVABLE),
    (22, False, False, PlanStatus.ERROR),
    (33, False, False, PlanStatus.ERROR),
    (0, False, False, PlanStatus.ERROR),
])
def test_classify_exit_codes(rc: int | None, hit_deadline: bool, has_plan: bool, status: PlanStatus) -> None:
    plans = [(("a",), 5)] if has_plan else []
    got, message = outcomes.classify(rc, hit_deadline, plans, "out line", "err line", 2.0, "lama", "wall-clock")
    assert got is status
    if status is PlanStatus.TIMEOUT:
        assert "--time-limit" in message
    if rc in (22,):
        assert "memory_limit_mb" in message
    if rc == 33:
        assert "err line" in message


def test_result_type() -> None:
    r = PlanResult(PlanStatus.TIMEOUT, (), None, 0.0, 0.3, 0.31, 5, "lama-first", "raise --time-limit")
    assert not r.solved and str(r.status) == "timeout" and r.status == "timeout"
    with pytest.raises(dataclasses.FrozenInstanceError):
        r.cost = 3  # type: ignore[misc]
