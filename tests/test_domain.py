"""The joint domain's census and capabilities, and that every action schema is one plans use.

The paper's domain has 72 predicates, 88 actions (39 human-specific, 39 robot-specific, 10 common) and
17 types.  Here every schema is parameterised by the acting actor, so the paper's action count is the
number of (schema, actor able to do it) pairs; the census below pins ours and checks it is at least the
paper's.  Every schema must be used by a plan for one of the families' instances, or be an alternative
that a test below exercises by planning a goal that needs it.
"""

from __future__ import annotations

import tomllib

import pytest

from dataplan_agent.planning import plan_joint
from dataplan_env import paths
from dataplan_env.household import load_household
from dataplan_env.symbolic.domain import load_domain
from dataplan_env.symbolic.facts import CAPABILITIES, initial_fluents
from dataplan_env.symbolic.ground import grounding_for
from dataplan_env.tasks import instance_by_id

HOUSEHOLDS = ("household-1", "household-2")
TYPES = {"actor", "room", "place", "appliance", "item", "container", "food", "fruit", "vegetable", "drink",
         "clothes", "electronics", "medicine", "tool", "decoration", "stationery", "plant", "count"}  # and object
N_PREDICATES = 104
N_SCHEMAS = 50  # 49 until issue 18 added empty-out (a glass filled once can take another drink)
N_ACTIONS = 95  # the paper's way: one action per (schema, actor able to do it)
# capability predicate -> (who has it, the schemas it gates)
CAPABILITY_SCHEMAS = {
    "can-slice": (("human",), ("slice",)),
    "can-peel": (("human",), ("peel",)),
    "can-iron": (("human",), ("iron",)),
    "can-light": (("human",), ("light-candles",)),
    "can-auto-vacuum": (("robot",), ("auto-vacuum",)),
}
ONLY = {schema: able for able, schemas in CAPABILITY_SCHEMAS.values() for schema in schemas}

# One instance per family and per way of achieving it (each cooking method, each drink source, each
# cleaning method); their joint plans use every schema except the alternatives tested further below.
COVER = [
    "prepare_food/breakfast/toast", "prepare_food/breakfast/omelette", "prepare_food/lunch/salad",
    "prepare_food/dinner/baked_potatoes", "serve_food/dinner/boiled_potatoes", "serve_food/dinner/leftovers",
    "serve_drink/coffee", "serve_drink/tea", "prepare_medicines", "wash_dishes", "do_laundry",
    "prepare_clothes/office", "charge_devices", "clean_room/kitchen/vacuum", "clean_room/kitchen/mop",
    "clean_room/kitchen/sweep", "clean_room/kitchen/wipe", "clean_room/kitchen/air", "throw_leftovers",
    "store_remaining_food", "decorate", "dust_electronics", "extinguish_fire",
]
ALTERNATIVES = {"vacuum", "auto-vacuum", "unplug", "throw-away", "empty-out"}  # exercised by test_alternatives_are_planned
# and test_a_filled_glass_is_emptied_for_another_drink


def _schemas(plan) -> set[str]:
    return {s.action.schema for s in plan.steps}


# ------------------------------------------------------------------------------------------ census
def test_census_is_at_least_the_papers() -> None:
    d = load_domain()
    assert set(d.types) == TYPES and len(d.types) + 1 >= 17  # + object
    assert len(d.predicates) == N_PREDICATES
    assert len(d.predicates) >= 72
    assert len(d.schemas) == N_SCHEMAS
    per_actor = sum(len(ONLY.get(s.name, ("robot", "human"))) for s in d.schemas)
    assert per_actor == 2 * N_SCHEMAS - len(ONLY) == N_ACTIONS
    assert per_actor >= 88
    # one cost function per schema, named after it, taking the schema's actor first
    assert {s.cost[0] for s in d.schemas} == set(d.functions) and len(d.functions) == N_SCHEMAS
    for s in d.schemas:
        assert s.cost[0] == ("travel-time" if s.name == "move" else f"{s.name}-time"), s.name
        assert s.params[0][1] == "actor" and s.cost[1][0] == s.params[0][0], s.name
        assert all(t != "object" for _, t in s.params), s.name
    # capabilities are static and each gates exactly its schemas
    statics = set(d.predicates) - d.fluents
    for cap, (_, schemas) in CAPABILITY_SCHEMAS.items():
        assert cap in statics
        assert {s.name for s in d.schemas if any(a[0] == cap for a in s.pre_pos)} == set(schemas), cap


def test_capabilities_and_who_has_them() -> None:
    assert {cap: able for cap, able in CAPABILITIES.items()} == {
        cap: able for cap, (able, _) in CAPABILITY_SCHEMAS.items()}


@pytest.mark.parametrize("household_name", HOUSEHOLDS)
def test_each_schema_grounds_for_exactly_the_actors_able_to_do_it(household_name: str) -> None:
    g = grounding_for(household_name)
    who: dict[str, set[str]] = {}
    for a in g.actions:
        who.setdefault(a.schema, set()).add(a.actor)
    assert set(who) == {s.name for s in load_domain().schemas}, "a schema has no ground action"
    with open(paths.assets_dir() / "costs.toml", "rb") as f:
        base = tomllib.load(f)["base"]
    for schema, actors in who.items():
        assert actors == set(ONLY.get(schema, ("robot", "human"))), schema
        if schema != "move":  # travel time comes from the geometry
            assert set(base[schema]) == actors, f"costs.toml [base] {schema}: one base time per able actor"


@pytest.mark.parametrize("household_name", HOUSEHOLDS)
def test_grounding_stays_small(household_name: str) -> None:
    assert len(grounding_for(household_name).actions) < 15000  # 7,000 before two hands and carriers


# -------------------------------------------------------------------------------------------- usage
def test_every_schema_is_used_by_a_family_plan() -> None:
    used: set[str] = set()
    for task in COVER:
        plan = plan_joint("household-1", [task])
        assert plan.solved, (task, plan.message)
        used |= _schemas(plan)
    missing = {s.name for s in load_domain().schemas} - used - ALTERNATIVES
    assert not missing, f"schemas no plan uses: {sorted(missing)}"


def test_alternatives_are_planned() -> None:
    # The robot can vacuum with its own suction unit (fewest actions: what unit-cost lama-first finds),
    # but fetching the vacuum cleaner is faster, so the cost-aware default search takes the cleaner.
    fewest = plan_joint("household-1", ["clean_room/kitchen/vacuum"], alias="lama-first")
    assert "auto-vacuum" in _schemas(fewest) and {s.actor for s in fewest.steps} == {"robot"}
    # (A budget of its own, in search CPU seconds: what the search finds in the default wall-clock budget
    # depends on the machine's load.)
    cheapest = plan_joint("household-1", ["clean_room/kitchen/vacuum"], budget_s=1.0, budget_clock="cpu")
    assert "vacuum" in _schemas(cheapest) and cheapest.cost_s < fewest.cost_s
    alone = plan_joint("household-1", ["clean_room/kitchen/vacuum"], actors=("human",))
    assert alone.solved and "vacuum" in _schemas(alone)
    # A device on charge is tethered: the laptop charged for the desk must be unplugged to move it.
    desk = plan_joint("household-1", ["charge_devices", "setup_office_table"])
    assert desk.solved and "unplug" in _schemas(desk)
    names = [s.action.name for s in sorted(desk.steps, key=lambda s: s.index)]
    unplug = next(i for i, n in enumerate(names) if n.startswith("unplug") and "laptop" in n)
    assert any(n.startswith("pick") and " laptop charging_point" in n for n in names[unplug:])
    # Scraping the curry off the dirty bowl saves an action (taking it out by hand before washing the
    # bowl): the fewest-actions search scrapes; the cost-aware default is never costlier than it.
    dishes = plan_joint("household-2", ["throw_leftovers", "wash_dishes"], actors=("human",), alias="lama-first")
    assert dishes.solved and "scrape" in _schemas(dishes)
    cheapest = plan_joint("household-2", ["throw_leftovers", "wash_dishes"], actors=("human",))
    assert cheapest.cost_s <= dishes.cost_s
    # With two hands the leftovers are scraped off the plate in hand (the bin bag goes out in the other
    # hand); for the robot, whose fragile-plate handling is slow, taking the pizza out and throwing it
    # away is cheaper, and the cost-aware search finds it.
    robot = plan_joint("household-1", ["throw_leftovers"], actors=("robot",))
    assert robot.solved and "throw-away" in _schemas(robot)


@pytest.mark.parametrize("household_name", HOUSEHOLDS)
def test_human_only_steps_need_the_human(household_name: str) -> None:
    h = load_household(household_name)
    for task, fact in (("serve_food/dinner/fries", "(peeled potato)"), ("decorate", "(lit candles)")):
        robot = plan_joint(h, [task], actors=("robot",))
        assert not robot.solved and fact in robot.message, (task, robot.message)
        joint = plan_joint(h, [task])
        assert joint.solved
        gated = [s for s in joint.steps if s.action.schema in ("peel", "light-candles")]
        assert gated and all(s.actor == "human" for s in gated), task


def test_new_states_chain_in_order() -> None:
    """Peel before frying, microwave door closed to heat and opened (switched off) to take the dish out."""
    h = load_household("household-1")
    plan = plan_joint(h, ["serve_food/dinner/fries", "serve_food/dinner/leftovers"])
    assert plan.solved, plan.message
    names = [s.action.name for s in sorted(plan.steps, key=lambda s: s.index)]
    first = {schema: next(i for i, n in enumerate(names) if n.split()[0] == schema)
             for schema in ("peel", "fry", "heat")}
    assert first["peel"] < first["fry"]
    after_heat = names[first["heat"]:]
    off = next(i for i, n in enumerate(after_heat) if n.startswith("switch-off") and n.endswith("microwave"))
    opened = next(i for i, n in enumerate(after_heat) if n.startswith("open") and n.endswith(" microwave"))
    assert off < opened
    goal = plan.goal.facts
    assert "(peeled potato)" in goal and "(heated lasagna)" in goal
    assert "(unpeeled potato)" in initial_fluents(h)
    assert instance_by_id(h, "serve_food/dinner/leftovers").params == ("dinner", "leftovers")


def test_a_filled_glass_is_emptied_for_another_drink() -> None:
    # every glass and mug already holds water: only tipping one out (then washing it) frees it for coke
    from dataplan_env.household import load_household

    h = load_household("household-1")
    drinkware = [c.name for c in h.containers() if c.kind in ("glass", "mug")]
    state = set(initial_fluents(h)) - {f"(empty {c})" for c in drinkware} - {f"(dirty {c})" for c in drinkware}
    state |= {f"(poured water {c})" for c in drinkware} | {f"(clean {c})" for c in drinkware}
    plan = plan_joint(h, ["serve_drink/coke"], state=state, alias="lama-first")
    assert plan.solved, plan.message
    names = [s.action.name for s in sorted(plan.steps, key=lambda s: s.start)]
    emptied = next(i for i, n in enumerate(names) if n.startswith("empty-out"))
    glass = names[emptied].split()[3]
    assert any(n.startswith(f"wash-dish {names[emptied].split()[1]} {glass}") for n in names[emptied:])
    assert any(n.startswith("pour") and f" coke {glass} " in f" {n} " for n in names[emptied:])
