"""Tasks share work: two hands per actor, two-handed items, carried containers, one wash cycle for a load.

Hand-written plans are replayed on the grounded operators and costed with the cost model, so every
saving below is computed from ``assets/costs.toml`` and the house geometry, not asserted from a run:
the saving of one fridge trip is exactly one round trip of travel, the saving of one wash cycle is
exactly one run of the washer.  The planner's plans and the env's masks are checked to agree.
"""

from __future__ import annotations

import pytest

import dataplan_env
from dataplan_agent.planning import grounding, plan_joint
from dataplan_env.costs import cost_model_for
from dataplan_env.household import load_household
from dataplan_env.symbolic.facts import initial_fluents
from dataplan_env.symbolic.replay import applicable, replay
from dataplan_env.tasks import Goal

H1 = load_household("household-1")
ROBOT = ("robot",)


def _run(plan: list[str], goal: list[str], state: set[str] | None = None, actors=ROBOT) -> float:
    """Replay ``plan`` (ground action names) from ``state``; the goal must hold.  Returns C(pi) [s]."""
    g = grounding(H1, actors)
    model = cost_model_for(H1, "HFAS")
    init = g.state_of(state if state is not None else initial_fluents(H1, actors))
    steps = [g.action(n) for n in plan]
    result = replay(g, init, steps, [g.fact_id(f) for f in goal])
    assert result.valid, result.failure
    return round(sum(model.tenths(a.schema, a.args) / 10 for a in steps), 1)


def _seconds(name: str) -> float:
    schema, *args = name.split()
    return cost_model_for(H1, "HFAS").tenths(schema, tuple(args)) / 10  # the env runs on tenths / 10


# ------------------------------------------------------------------------------------------ hands
def test_one_fridge_trip_for_two_items_with_two_hands() -> None:
    goal = ["(on juice countertop)", "(on milk countertop)"]
    both = ["move robot charging_point fridge", "open robot fridge",
            "pick robot juice fridge h2 h1", "pick robot milk fridge h1 h0",
            "move robot fridge countertop",
            "place robot juice countertop h1 h0", "place robot milk countertop h2 h1"]
    one_by_one = ["move robot charging_point fridge", "open robot fridge",
                  "pick robot juice fridge h2 h1", "move robot fridge countertop", "place robot juice countertop h2 h1",
                  "move robot countertop fridge",
                  "pick robot milk fridge h2 h1", "move robot fridge countertop", "place robot milk countertop h2 h1"]
    shared, chained = _run(both, goal), _run(one_by_one, goal)
    round_trip = _seconds("move robot countertop fridge") + _seconds("move robot fridge countertop")
    assert round_trip == pytest.approx(11.4)  # 2 x 2.85 m (the OMPL path) at the robot's 0.5 m/s (HFAS)
    assert chained - shared == pytest.approx(round_trip) and len(both) == len(one_by_one) - 2
    # the planner takes both in one trip too
    plan = plan_joint(H1, [], actors=ROBOT, goal=Goal(tuple(goal)), budget_s=0.5)
    assert plan.solved, plan.message
    names = [s.action.name for s in sorted(plan.steps, key=lambda s: s.index)]
    assert sum(n.startswith("move") and n.endswith(" fridge") for n in names) == 1, names
    assert plan.cost_s < chained


def test_a_third_item_needs_a_free_hand() -> None:
    g = grounding(H1, ROBOT)
    state = g.state_of(initial_fluents(H1, ROBOT) - {"(at robot charging_point)", "(on juice fridge)",
                                                     "(on milk fridge)", "(hands-free robot h2)"}
                       | {"(at robot fridge)", "(opened fridge)", "(accessible fridge)", "(holding robot juice)",
                          "(holding robot milk)", "(hands-free robot h0)"})
    picks = [a for a in g.actions if a.schema in ("pick", "take-out", "unload-washer") and a.args[0] == "robot"]
    assert picks and not any(applicable(a, state) for a in picks)


def _env_at_the_cleaning_cabinet_holding_the_mop():
    env = dataplan_env.make("household-v0", tasks=["clean_room/kitchen/vacuum"])
    env.reset(seed=0)
    raw = env.unwrapped
    for action in ("move robot charging_point cleaning_cabinet", "open robot cleaning_cabinet",
                   "pick robot mop cleaning_cabinet h2 h1"):
        env.step(raw.action_index("robot", action))
        env.step(raw.action_index("human", "wait"))
    assert "(holding robot mop)" in env.infos["robot"]["facts"]
    return env


def test_a_heavy_item_cannot_be_picked_with_one_hand_full() -> None:
    """The vacuum cleaner is heavy: with the mop in one hand the env's mask offers no pick of it (but does
    offer the one-handed broom), and the planner puts the mop down first."""
    g = grounding(H1, ("robot", "human"))
    names = {a.name for a in g.actions}
    assert "pick robot vacuum_cleaner cleaning_cabinet h2 h0" in names
    assert "pick robot vacuum_cleaner cleaning_cabinet h1 h0" not in names  # no such grip
    env = _env_at_the_cleaning_cabinet_holding_the_mop()
    mask = env.unwrapped.episode.mask("robot")
    index = env.unwrapped.action_index
    assert not mask[index("robot", "pick robot vacuum_cleaner cleaning_cabinet h2 h0")]
    assert mask[index("robot", "pick robot broom cleaning_cabinet h1 h0")]
    legal_picks = [n for n in env.unwrapped.episode.compiled.names["robot"]
                   if n.startswith("pick robot vacuum_cleaner ") and mask[index("robot", n)]]
    assert legal_picks == []
    facts = set(env.infos["robot"]["facts"])
    plan = plan_joint(H1, [], actors=ROBOT, state=facts, goal=Goal(("(holding robot vacuum_cleaner)",)),
                      budget_s=0.3)
    assert plan.solved, plan.message
    names_in_order = [s.action.name for s in sorted(plan.steps, key=lambda s: s.index)]
    assert names_in_order == ["place robot mop cleaning_cabinet h2 h1",
                              "pick robot vacuum_cleaner cleaning_cabinet h2 h0"]


# ------------------------------------------------------------------------------------------ wash cycle
WASH_GOAL = ["(clean gym_clothes)", "(clean towel)", "(wet gym_clothes)", "(wet towel)"]
TO_WASHER = ["move robot charging_point laundry_bag", "pick robot gym_clothes laundry_bag h2 h1",
             "pick robot towel laundry_bag h1 h0", "move robot laundry_bag washing_machine"]


def test_one_wash_cycle_for_two_clothes() -> None:
    one = TO_WASHER + ["load-washer robot gym_clothes washing_machine h1 h0",
                       "load-washer robot towel washing_machine h2 h1", "run-washer robot washing_machine",
                       "unload-washer robot gym_clothes washing_machine h2 h1",
                       "unload-washer robot towel washing_machine h1 h0"]
    two = TO_WASHER + ["load-washer robot gym_clothes washing_machine h1 h0", "run-washer robot washing_machine",
                       "unload-washer robot gym_clothes washing_machine h1 h0",
                       "load-washer robot towel washing_machine h1 h0", "run-washer robot washing_machine",
                       "unload-washer robot towel washing_machine h1 h0"]
    assert _seconds("run-washer robot washing_machine") == 40.0  # costs.toml: one cycle, robot
    assert _run(two, WASH_GOAL) - _run(one, WASH_GOAL) == pytest.approx(40.0)
    # the planner (the robot alone) washes both in one cycle: exactly the hand-written plan's cost
    plan = plan_joint(H1, [], actors=ROBOT, goal=Goal(("(clean gym_clothes)", "(clean towel)")), budget_s=1.0)
    assert plan.solved, plan.message
    assert [s.action.schema for s in plan.steps].count("run-washer") == 1
    assert [s.action.schema for s in plan.steps].count("load-washer") == 2
    assert plan.cost_s == pytest.approx(_run(one, WASH_GOAL))


def test_loading_a_new_item_cancels_a_finished_cycle() -> None:
    g = grounding(H1, ROBOT)
    plan = TO_WASHER + ["load-washer robot gym_clothes washing_machine h1 h0", "run-washer robot washing_machine",
                        "load-washer robot towel washing_machine h2 h1"]
    result = replay(g, g.state_of(initial_fluents(H1, ROBOT)),
                    [g.action(n) for n in [*plan, "unload-washer robot towel washing_machine h2 h1"]])
    assert not result.valid and "missing (cycle-done washing_machine)" in (result.failure or "")
    # nor can clothes be put on the washer by hand (that would skip the cycle)
    assert not any(a.schema == "place" and a.args[2] == "washing_machine" for a in g.actions)


# ------------------------------------------------------------------------------------------ containers
def test_contents_travel_with_their_container() -> None:
    """Plates on the tray, the tray carried with both hands to the table: the plates arrive with it."""
    goal = ["(in plate_1 tray)", "(in bowl_1 tray)", "(on tray dining_table)"]
    plan = ["move robot charging_point dish_rack", "pick robot plate_1 dish_rack h2 h1",
            "pick robot bowl_1 dish_rack h1 h0", "move robot dish_rack countertop",
            "put-in robot plate_1 tray countertop h1 h0", "put-in robot bowl_1 tray countertop h2 h1",
            "pick robot tray countertop h2 h0", "move robot countertop dining_table",
            "place robot tray dining_table h2 h0"]
    cost = _run(plan, goal)
    assert cost == pytest.approx(sum(_seconds(n) for n in plan))
    g = grounding(H1, ROBOT)
    # the tray is two-handed: not with a plate in the other hand
    assert "pick robot tray countertop h1 h0" not in {a.name for a in g.actions}
    # taking a plate off the tray needs the tray to stand somewhere: not while it is carried
    take = g.action("take-out robot plate_1 tray dining_table h2 h1")
    assert g.fact_id("(on tray dining_table)") in take.pre_pos


def test_two_serving_tasks_share_the_trips() -> None:
    """Two drinks served together (the robot alone): both glasses in one trip, both bottles in one trip
    to the fridge; fewer actions and a lower C(pi) than the two tasks planned one after the other."""
    tasks = ["serve_drink/juice", "serve_drink/milk"]
    joint = plan_joint(H1, tasks, actors=ROBOT, budget_s=0.5, chain=False)
    first = plan_joint(H1, tasks[:1], actors=ROBOT, budget_s=0.5, chain=False)
    assert first.solved and first.validation is not None
    g = grounding(H1, ROBOT)
    after = {g.facts[f] for f in first.validation.final_state}
    second = plan_joint(H1, tasks[1:], actors=ROBOT, state=after, budget_s=0.5, chain=False)
    assert joint.solved and second.solved
    names = [s.action.name for s in sorted(joint.steps, key=lambda s: s.index)]
    assert sum(n.startswith("move") and n.endswith(" fridge") for n in names) == 1, names
    assert joint.cost_s < first.cost_s + second.cost_s
    assert joint.length < first.length + second.length


@pytest.mark.parametrize("setting, actor, round_trip, per_item", [
    ("HFAS", "human", 6.6, 7.6), ("HFAS", "robot", 13.0, 11.2), ("AFHS", "human", 13.0, 7.6),
    ("AFHS", "robot", 6.6, 11.2)])
def test_the_tray_costs_more_per_item_than_half_a_round_trip(setting: str, actor: str, round_trip: float,
                                                              per_item: float) -> None:
    """Why the planner carries glasses by hand: a tray saves one countertop-table round trip per two
    items, but costs a put-in and a take-out per item (fragile glass; costs.toml), so it never pays here."""
    m = cost_model_for(H1, setting)
    trip = (m.tenths("move", (actor, "countertop", "dining_table"))
            + m.tenths("move", (actor, "dining_table", "countertop"))) / 10
    extra = (m.tenths("put-in", (actor, "glass_1", "tray", "countertop", "h1", "h0"))
             + m.tenths("take-out", (actor, "glass_1", "tray", "dining_table", "h2", "h1"))) / 10
    assert (trip, extra) == pytest.approx((round_trip, per_item))
    assert 2 * extra > trip  # two items on the tray cost more than the trip they save
