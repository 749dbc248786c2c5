"""The makespan objective's plan-space local search (planning.improve): realized queues replay, a task's
steps are shared between the actors, and the improved plan runs in the env at its makespan."""

from __future__ import annotations

from itertools import pairwise

import pytest

import dataplan_env
from dataplan_agent.planning import durations_table, grounding, plan_joint
from dataplan_agent.planning.improve import improve
from dataplan_agent.planning.moves import closed_runs, neighbours
from dataplan_agent.planning.realize import index_of, queues_of, realize
from dataplan_agent.planning.schedule import schedule
from dataplan_agent.policies.open_loop import OpenLoopRobot
from dataplan_env.constants import ACTORS
from dataplan_env.env.runner import run_episode
from dataplan_env.household import load_household
from dataplan_env.humans import make_human
from dataplan_env.symbolic.facts import initial_fluents
from dataplan_env.symbolic.replay import replay

PASTA = ("serve_food/dinner/pasta", "wash_dishes")  # H3 seed 0, goal 10 of household-1
STARTS = {"robot": "fridge", "human": "dining_table"}  # the first places of the kitchen and the living room


def _setup(setting: str = "AFHS"):  # type: ignore[no-untyped-def]
    h = load_household("household-1")
    g, table = grounding(h, ACTORS), durations_table(h, ACTORS, setting)
    return h, g, table


def test_realize_rebuilds_the_walks_and_hand_counts_of_a_plan() -> None:
    """A plan without its moves and hand counts, realized again, replays to the goal; its makespan is the
    schedule's (the same interference rule), and no longer than the original's (direct walks)."""
    h, g, table = _setup()
    plan = plan_joint(h, PASTA, setting="AFHS", starts=STARTS, objective="makespan", improve_s=0.0)
    assert plan.solved, plan.message
    steps = [s.action for s in plan.steps]
    init = g.state_of(initial_fluents(h, ACTORS, STARTS) | frozenset(plan.goal.incidents))
    goal = [g.index[f] for f in plan.goal.facts]
    q = queues_of(steps)
    assert all(k[0] != "move" and "h1" not in k and "h2" not in k for a in ACTORS for k in q[a])
    found = realize(index_of(g, table), q, init, goal)
    assert found is not None
    again, span, cost, _end = found
    assert replay(g, init, again, goal).valid
    assert span == pytest.approx(schedule(again, table.seconds_of(again), g.is_place).makespan)
    assert cost == pytest.approx(sum(table.seconds_of(again)))
    assert span <= plan.makespan + 1e-6
    # a queue no actor can carry out (the pasta boiled before it is in the pot) is refused
    human = q["human"]
    boil = next(i for i, k in enumerate(human) if k[0] == "boil")
    assert realize(index_of(g, table), {"robot": (), "human": (human[boil],)}, init, goal) is None


def test_local_search_shares_the_pasta_between_the_actors() -> None:
    """AFHS (the robot walks twice as fast): the best task assignment lets the slow human cook the pasta
    alone (311.0 s when measured); the local search hands the fetching over to the robot, so the
    human only fills, boils and serves, and the plan is at least 15 % shorter than every assignment."""
    h, g, _table = _setup()
    plan = plan_joint(h, PASTA, setting="AFHS", starts=STARTS, objective="makespan", improve_s=1.0,
                      budget_clock="cpu", sub_budget_s=0.1)
    assert plan.solved, plan.message
    assert "local search" in plan.chosen
    assignments = [m for what, _c, m in plan.candidates if what.startswith("assignment") and "local" not in what]
    assert plan.makespan <= 0.85 * min(assignments)
    pasta_steps = {s.actor for s in plan.steps if "pasta" in s.action.args or "pot" in s.action.args}
    assert pasta_steps == {"robot", "human"}  # both actors work on the one task
    assert any(s.actor == "human" and s.action.schema == "boil" for s in plan.steps)  # the faster cook
    init = g.state_of(initial_fluents(h, ACTORS, STARTS) | frozenset(plan.goal.incidents))
    assert replay(g, init, [s.action for s in plan.steps], [g.index[f] for f in plan.goal.facts]).valid


def test_improve_returns_nothing_when_no_move_shortens_the_plan() -> None:
    """Both rooms cleaned at once (wipe + mop, each actor one room): no hand-over or reorder of the best
    assignment's steps gives a shorter schedule, nor do its kicks: the search stops after its idle kicks
    (in about 1 s, well inside its 10 s budget) and returns nothing."""
    tasks = ("clean_room/bathroom/wipe", "clean_room/kitchen/mop")
    h, g, table = _setup()
    plan = plan_joint(h, tasks, setting="AFHS", starts=STARTS, objective="makespan", improve_s=0.0)
    init = g.state_of(initial_fluents(h, ACTORS, STARTS) | frozenset(plan.goal.incidents))
    goal = [g.index[f] for f in plan.goal.facts]
    found = improve(g, table, init, goal, [s.action for s in plan.steps], budget_s=10.0, bound=plan.makespan)
    assert plan.solved
    assert found is None


def test_the_improved_plan_runs_in_the_env_at_its_makespan() -> None:
    env = dataplan_env.make(dataplan_env.env_id_for("household-1"), tasks=list(PASTA), setting="AFHS",
                            starts=STARTS)
    robot = OpenLoopRobot(PASTA, objective="makespan")
    record = run_episode(env, {"robot": robot, "human": make_human("plan-following")}, seed=0)
    plan = robot.plan
    assert plan.solved and record.success, record.events
    assert "local search" in plan.chosen  # the default budget (IMPROVE_BUDGET_S) finds the shared plan
    assert record.makespan == pytest.approx(plan.schedule.makespan, abs=1e-6)


CLOTHES = ("charge_devices", "prepare_clothes/casual")


def _start(tasks: tuple[str, ...]):  # type: ignore[no-untyped-def]
    """A bit-for-bit reproducible start (``lama-first``, no local search) and its initial state and goal."""
    h, g, table = _setup()
    plan = plan_joint(h, tasks, setting="AFHS", starts=STARTS, objective="makespan", improve_s=0.0,
                      alias="lama-first")
    assert plan.solved, plan.message
    init = g.state_of(initial_fluents(h, ACTORS, STARTS) | frozenset(plan.goal.incidents))
    return g, table, plan, init, [g.index[f] for f in plan.goal.facts]


def test_kicks_leave_the_hill_climbs_local_optimum_and_repeat_under_a_seed(monkeypatch) -> None:  # type: ignore[no-untyped-def]
    """Charge the devices and prepare the casual clothes, with the runs as the only moves (no chains):
    hill climbing alone (no kick) stops at a local optimum (46.3 s when measured); the kicks from it
    find a shorter plan (44.2 s), the same one twice with the same seed (the budget never stops it),
    and it replays to the goal.  With the items' chains too, the climb alone gets at least as far
    (42.4 s) and repeats bit for bit."""
    from dataplan_agent.planning import moves

    g, table, plan, init, goal = _start(CLOTHES)
    steps = [s.action for s in plan.steps]
    with monkeypatch.context() as runs_only:
        runs_only.setattr(moves, "CHAINS", False)
        climbed = improve(g, table, init, goal, steps, budget_s=30.0, rounds=0)
        iterated = improve(g, table, init, goal, steps, budget_s=30.0, seed=0)
        again = improve(g, table, init, goal, steps, budget_s=30.0, seed=0)
    assert climbed is not None and iterated is not None and again is not None
    assert climbed.makespan < plan.makespan
    assert iterated.makespan < climbed.makespan - 1.0
    assert again.steps == iterated.steps
    assert replay(g, init, iterated.steps, goal).valid
    assert iterated.makespan == pytest.approx(schedule(iterated.steps, table.seconds_of(iterated.steps),
                                                       g.is_place).makespan)
    chained = improve(g, table, init, goal, steps, budget_s=30.0, rounds=0)
    assert chained is not None and chained.makespan <= iterated.makespan + 1e-6
    assert improve(g, table, init, goal, steps, budget_s=30.0, rounds=0) == chained
    assert replay(g, init, chained.steps, goal).valid


def test_a_closed_run_puts_the_cloth_down_so_that_it_can_go_first() -> None:
    """Laundry and a wipe, the robot doing the laundry and then the wipe (it ends holding the cloth).
    Moving the wipe's run first alone gets stuck (the robot then needs both hands for the clothes);
    the closed run (the same run and the cloth put down on the shelf where it wiped) is a neighbour,
    and it realizes to a valid plan in which the cloth is down before the clothes are picked."""
    h, g, table = _setup()
    plan = plan_joint(h, ("do_laundry", "clean_room/storeroom/wipe"), setting="AFHS", starts=STARTS,
                      objective="makespan", improve_s=0.0, alias="lama-first")
    init = g.state_of(initial_fluents(h, ACTORS, STARTS) | frozenset(plan.goal.incidents))
    goal = [g.index[f] for f in plan.goal.facts]
    ix = index_of(g, table)
    hands = ("*", "*")
    laundry = (("pick", "robot", "gym_clothes", "laundry_bag", *hands), ("pick", "robot", "towel", "laundry_bag", *hands),
               ("load-washer", "robot", "gym_clothes", "washing_machine", *hands),
               ("load-washer", "robot", "towel", "washing_machine", *hands), ("run-washer", "robot", "washing_machine"),
               ("unload-washer", "robot", "gym_clothes", "washing_machine", *hands),
               ("unload-washer", "robot", "towel", "washing_machine", *hands),
               ("place", "robot", "gym_clothes", "drying_rack", *hands), ("place", "robot", "towel", "drying_rack", *hands),
               ("hang-dry", "robot", "gym_clothes", "drying_rack"), ("hang-dry", "robot", "towel", "drying_rack"))
    wipe = (("pick", "robot", "cloth", "countertop", *hands), ("moisten", "robot", "cloth", "sink"),
            ("wipe", "robot", "storeroom", "cloth", "storage_shelf"))
    human = (("fold", "human", "gym_clothes", "drying_rack"), ("fold", "human", "towel", "drying_rack"),
             ("pick", "human", "gym_clothes", "drying_rack", *hands), ("pick", "human", "towel", "drying_rack", *hands),
             ("open", "human", "closet"), ("place", "human", "gym_clothes", "closet", *hands),
             ("place", "human", "towel", "closet", *hands))
    last = realize(ix, {"robot": laundry + wipe, "human": human}, init, goal)
    assert last is not None and replay(g, init, last[0], goal).valid
    assert realize(ix, {"robot": wipe + laundry, "human": human}, init, goal) is None
    put_down = ("place", "robot", "cloth", "storage_shelf", *hands)
    closed = wipe + (put_down,)
    assert (len(laundry), 3, closed) in set(closed_runs(ix, laundry + wipe, "robot", ["cloth"]))
    first = {"robot": closed + laundry, "human": human}
    assert first in [q for _put, q in neighbours(ix, {"robot": laundry + wipe, "human": human}, "robot",
                                                   {"robot": ["cloth"], "human": []})]
    found = realize(ix, first, init, goal)
    assert found is not None and replay(g, init, found[0], goal).valid
    where = {(a.schema, a.args[1]): i for i, a in reversed(list(enumerate(found[0])))}  # each one's first step
    assert where["place", "cloth"] < where["pick", "gym_clothes"]


def test_the_local_search_starts_from_distinct_queues_with_a_share_of_the_budget(monkeypatch) -> None:  # type: ignore[no-untyped-def]
    """A candidate re-interleaved by start time keeps each actor's steps in order: the same start for
    the local search, searched once; the starts (at most IMPROVE_STARTS) have pairwise distinct queues
    and each a later deadline than the one before, all within one budget of the first."""
    from dataplan_agent.planning import joint
    from dataplan_agent.planning.joint import IMPROVE_STARTS

    calls: list[tuple[tuple[object, ...], float]] = []

    def recording(g, durations, init, goal, steps, **kw):  # type: ignore[no-untyped-def]
        calls.append((tuple(queues_of(steps).values()), kw["deadline"]))
        return improve(g, durations, init, goal, steps, **kw)

    monkeypatch.setattr(joint, "improve", recording)
    h, _g, _table = _setup()
    plan = plan_joint(h, PASTA, setting="AFHS", starts=STARTS, objective="makespan", improve_s=0.3)
    assert plan.solved
    assert 2 <= len(calls) <= IMPROVE_STARTS
    assert len({q for q, _d in calls}) == len(calls)
    deadlines = [d for _q, d in calls]
    assert all(a < b for a, b in pairwise(deadlines)) and deadlines[-1] - deadlines[0] < 0.3


def test_an_items_chain_goes_to_the_other_actor_while_the_steps_between_stay(monkeypatch) -> None:  # type: ignore[no-untyped-def]
    """Household-2, boiled potatoes, the human's own plan: it picks the apple up from the dining table
    first (to make room) and puts it down at the sink only after peeling the potato, so the apple's chain
    (pick at the table .. place at the sink) has eight steps between; the potato's chain (pick it up
    peeled .. put it in the pot at the sink) has five.  Handed over to the robot, the apple's chain
    realizes to a valid plan 14.5 s shorter (380.7 -> 366.2 s when measured) while the human keeps every
    step between; with the chains switched off it is not a neighbour."""
    from dataplan_agent.planning import moves

    h = load_household("household-2")
    g, table = grounding(h, ACTORS), durations_table(h, ACTORS, "AFHS")
    alone = plan_joint(h, ("serve_food/dinner/boiled_potatoes",), actors=("human",), setting="AFHS",
                       starts=STARTS, alias="lama-first")
    assert alone.solved, alone.message
    init = g.state_of(initial_fluents(h, ACTORS, STARTS) | frozenset(alone.goal.incidents))
    goal = [g.index[f] for f in alone.goal.facts]
    ix = index_of(g, table)
    q = queues_of([g.action(s.action.name) for s in alone.steps])
    human = q["human"]
    assert q["robot"] == ()
    found = moves.chains(ix, human)
    by_item = {human[c[0]][2]: c for c in found}
    assert set(by_item) == {"apple", "potato"}
    apple = by_item["apple"]
    assert [human[i][0] for i in apple] == ["pick", "place"] and apple[1] - apple[0] > 1
    assert human[apple[0]][3] == "dining_table" and human[apple[1]][3] == "sink"
    start = realize(ix, q, init, goal)
    assert start is not None
    piece = tuple(k for i, k in enumerate(human) if i in apple)
    rest = tuple(k for i, k in enumerate(human) if i not in apple)
    given = {"robot": tuple(("place" if k[0] == "place" else "pick", "robot", *k[2:]) for k in piece), "human": rest}
    shared = realize(ix, given, init, goal)
    assert shared is not None and replay(g, init, shared[0], goal).valid
    assert shared[1] < start[1] - 10.0
    assert [s.actor for s in shared[0] if s.schema == "pick" and s.args[1:3] == ("apple", "dining_table")] == ["robot"]
    assert given in [c for _put, c in moves.neighbours(ix, q, "human", {a: [] for a in ACTORS})]
    monkeypatch.setattr(moves, "CHAINS", False)
    assert given not in [c for _put, c in moves.neighbours(ix, q, "human", {a: [] for a in ACTORS})]


def test_the_chains_let_the_robot_fill_the_pot_while_the_human_peels() -> None:
    """Household-2, AFHS, boiled potatoes and the office table (H3 seed 0): the human (the faster cook)
    peels and boils; with the items' chains the local search hands the pot's chain (fetch it, fill it
    at the sink, put it down) to the robot while the human peels, so the boil starts sooner: at least
    10 % shorter than every task assignment (292.3 s against 342.2 s when measured; the runs alone
    stopped at 321.9-325.7 s), and the plan replays to the goal."""
    h = load_household("household-2")
    g = grounding(h, ACTORS)
    tasks = ("serve_food/dinner/boiled_potatoes", "setup_office_table")
    plan = plan_joint(h, tasks, setting="AFHS", starts=STARTS, objective="makespan", improve_s=0.5,
                      budget_clock="cpu", sub_budget_s=0.1, time_limit_s=5)
    assert plan.solved, plan.message
    assignments = [m for what, _c, m in plan.candidates if what.startswith("assignment") and "local" not in what]
    assert plan.makespan <= 0.9 * min(assignments)
    actions = [s.action for s in plan.steps]
    assert any(a.actor == "robot" and a.schema == "fill" and "pot" in a.args for a in actions)
    assert any(a.actor == "human" and a.schema == "boil" for a in actions)
    init = g.state_of(initial_fluents(h, ACTORS, STARTS) | frozenset(plan.goal.incidents))
    assert replay(g, init, actions, [g.index[f] for f in plan.goal.facts]).valid
