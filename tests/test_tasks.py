"""Tests of the task catalogue (dataplan_env.tasks.catalogue) and the goal mapping (.goals)."""

from __future__ import annotations

import itertools
import re
import tomllib

import pytest

from dataplan_env import paths
from dataplan_env.household import Household, HouseholdError, load_household, parse_household
from dataplan_env.symbolic.domain import load_domain
from dataplan_env.symbolic.facts import initial_fluents, objects, split_fact
from dataplan_env.tasks import (
    TaskError,
    TaskInstance,
    default_instance,
    family_ids,
    goal_for,
    instance_by_id,
    instances,
)
from dataplan_env.tasks.catalogue import task_data

HOUSEHOLDS = ("household-1", "household-2")


@pytest.fixture(params=HOUSEHOLDS)
def house(request: pytest.FixtureRequest) -> Household:
    return load_household(request.param)


def by_id(h: Household, *ids: str) -> list[TaskInstance]:
    return [instance_by_id(h, i) for i in ids]


def cups(literals: tuple[str, ...]) -> set[str]:
    """Containers something is poured into."""
    return {split_fact(f)[2] for f in literals if split_fact(f)[0] == "poured"}


def containers_in(h: Household, literals: tuple[str, ...]) -> set[str]:
    names = {c.name for c in h.containers()}
    return {a for f in literals for a in split_fact(f)[1:] if a in names}


# ---------------------------------------------------------------------------------------- catalogue
def test_sixteen_families() -> None:
    assert len(family_ids()) == 16


def test_every_family_has_an_instance(house: Household) -> None:
    assert {i.family for i in instances(house)} == set(family_ids())


def test_first_instance_per_family_is_the_default(house: Household) -> None:
    first: dict[str, TaskInstance] = {}
    for inst in instances(house):
        first.setdefault(inst.family, inst)
    for family, inst in first.items():
        assert default_instance(house, family) == inst
        assert instance_by_id(house, family) == inst  # a bare family id means its default
    # Families are listed in the catalogue's order, each family's instances together.
    order = [i.family for i in instances(house)]
    assert [f for f, _ in itertools.groupby(order)] == list(family_ids())


def test_defaults_follow_the_household() -> None:
    h1, h2 = load_household("household-1"), load_household("household-2")
    for h in (h1, h2):
        assert default_instance(h, "prepare_food").instance == "prepare_food/breakfast/boiled_eggs"
        assert default_instance(h, "prepare_clothes").instance == "prepare_clothes/office"
    # clean_room lists the dirty rooms first.
    assert default_instance(h1, "clean_room").instance == "clean_room/kitchen/vacuum"
    assert default_instance(h2, "clean_room").instance == "clean_room/livingroom/vacuum"
    assert default_instance(h1, "serve_drink").instance == "serve_drink/juice"
    assert default_instance(h2, "serve_drink").instance == "serve_drink/coffee"  # no juice in household-2


def test_instance_ids_are_unique_and_well_formed(house: Household) -> None:
    data = task_data()
    ids = [i.instance for i in instances(house)]
    assert len(ids) == len(set(ids))
    for inst in instances(house):
        names = data["families"][inst.family]["params"]
        assert inst.instance == "/".join((inst.family, *inst.params))
        assert re.fullmatch(r"[a-z_]+(/[a-z_]+)*", inst.instance)
        assert len(inst.params) == len(names), inst.instance
        for pname, value in zip(names, inst.params):
            valid = data["dishes"] if pname == "dish" else data["values"][pname]
            assert value in valid, (inst.instance, pname)
        if "dish" in names:
            assert data["dishes"][inst.params[1]]["meal"] == inst.params[0]
        assert inst.given == inst.params and str(inst) == inst.title


def test_instance_ids_are_stable(house: Household) -> None:
    ids = [i.instance for i in instances(house)]
    assert [i.instance for i in instances(house)] == ids
    with open(paths.household_path(house.name), "rb") as f:
        reparsed = parse_household(tomllib.load(f))
    assert [i.instance for i in instances(reparsed)] == ids
    for i in ids:
        assert instance_by_id(house, i).instance == i


def test_offered_instances_follow_the_contents() -> None:
    h1, h2 = (load_household(n) for n in HOUSEHOLDS)
    ids1, ids2 = ({i.instance for i in instances(h)} for h in (h1, h2))
    assert "prepare_food/lunch/rice" in ids1 and "prepare_food/lunch/rice" not in ids2
    assert "serve_drink/juice" in ids1 and "serve_drink/juice" not in ids2
    assert "prepare_clothes/party" in ids1 and "prepare_clothes/party" not in ids2


def test_unknown_instance_ids_list_the_valid_ones(house: Household) -> None:
    with pytest.raises(TaskError) as info:
        instance_by_id(house, "serve_drink/lemonade")
    msg = str(info.value)
    assert house.name in msg and "'serve_drink/lemonade'" in msg and "Valid choices:" in msg
    for inst in instances(house):
        assert inst.instance in msg
    assert isinstance(info.value, HouseholdError)
    with pytest.raises(TaskError, match="Valid choices:"):
        instance_by_id(house, "fly_to_the_moon")
    with pytest.raises(TaskError, match="offers no instance"):
        default_instance(house, "fly_to_the_moon")


def test_tasks_household_2_cannot_pose() -> None:
    h2 = load_household("household-2")
    for missing in ("prepare_food/lunch/rice", "serve_drink/juice", "prepare_clothes/party"):
        with pytest.raises(TaskError, match=re.escape(missing)):
            instance_by_id(h2, missing)


# -------------------------------------------------------------------------------------------- goals
def test_goal_literals_use_the_domain_and_the_house(house: Household) -> None:
    domain = load_domain()
    objs = objects(house)
    state = initial_fluents(house)
    for inst in instances(house):
        goal = goal_for(house, [inst], state)
        assert goal.facts, f"{inst.instance}: empty goal"
        assert goal.per_task == ((inst.instance, goal.facts),)
        for lit in goal.facts + goal.incidents:
            assert re.fullmatch(r"\([a-z-]+( [a-z0-9_]+)+\)", lit), (inst.instance, lit)
            pred, *args = split_fact(lit)
            assert pred in domain.predicates, (inst.instance, lit)
            types = domain.predicates[pred]
            assert len(args) == len(types), (inst.instance, lit)
            for arg, t in zip(args, types):
                assert arg in objs, (inst.instance, lit, arg)
                assert t in domain.supertypes(objs[arg]), (inst.instance, lit, arg, objs[arg], t)
        assert not set(goal.facts) <= state, f"{inst.instance}: already achieved in the initial state"


def test_extinguish_fire_starts_a_fire(house: Household) -> None:
    goal = goal_for(house, by_id(house, "extinguish_fire"), initial_fluents(house))
    assert goal.facts == (f"(extinguished {house.initial.fire_hazard})",)
    assert goal.incidents == (f"(on-fire {house.initial.fire_hazard})",)


def _drink_tasks(h: Household) -> list[TaskInstance]:
    return [i for i in instances(h) if i.family in ("serve_drink", "prepare_medicines", "setup_office_table")]


def _drink(inst: TaskInstance) -> str:
    return {"prepare_medicines": "water", "setup_office_table": "coffee"}.get(inst.family, inst.params[0]
                                                                          if inst.params else "")


def test_two_drink_tasks_never_share_a_glass(house: Household) -> None:
    """Tasks pouring different drinks get different cups (one drink poured twice shares its cup)."""
    state = initial_fluents(house)
    for a, b in itertools.combinations(_drink_tasks(house), 2):
        if _drink(a) == _drink(b):
            continue
        goal = goal_for(house, [a, b], state)
        (_, lits_a), (_, lits_b) = goal.per_task
        assert cups(lits_a) and cups(lits_b), (a.instance, b.instance)
        assert not cups(lits_a) & cups(lits_b), (a.instance, b.instance, goal.per_task)


def test_three_drinks_get_three_cups() -> None:
    h1 = load_household("household-1")
    goal = goal_for(h1, by_id(h1, "serve_drink/juice", "serve_drink/milk", "prepare_medicines"),
                    initial_fluents(h1))
    assert len(set().union(*(cups(lits) for _, lits in goal.per_task))) == 3


def test_a_task_is_met_with_any_container_of_the_kinds_it_allows(house: Household) -> None:
    """``Goal.accepted``: the task's literals first, then the same literals with each allocated container
    swapped for another of an allowed kind; nothing but container names changes."""
    state = initial_fluents(house)
    kinds = {c.name: c.kind for c in house.containers()}
    checked = 0
    for inst in instances(house):
        goal = goal_for(house, [inst], state)
        ((task, literals),) = goal.per_task
        options = goal.accepted_for(task)
        assert options[0] == literals and len(set(options)) == len(options), task
        used = containers_in(house, literals)
        for option in options[1:]:
            swapped = {(a, b) for lit, alt in zip(literals, option, strict=True)
                       for a, b in zip(split_fact(lit), split_fact(alt), strict=True) if a != b}
            assert swapped and all(a in used and b in kinds for a, b in swapped), (task, option)
            assert all(kinds[b] in {"mug", "glass"} or kinds[b] == kinds[a] for a, b in swapped), (task, option)
        checked += len(options) > 1
    assert checked >= 5  # the dish, drink and medicine tasks


def test_a_dish_in_any_bowl_meets_the_task() -> None:
    h2 = load_household("household-2")
    goal = goal_for(h2, by_id(h2, "prepare_food/snack/fruit_salad"), initial_fluents(h2))
    bowls = {next(iter(containers_in(h2, option))) for option in goal.accepted_for("prepare_food/snack/fruit_salad")}
    assert bowls == {b.name for b in h2.containers("bowl")}


def _consistent(goal_facts: tuple[str, ...]) -> list[str]:
    """Items the goal puts in two places at once."""
    where: dict[str, set[str]] = {}
    for f in goal_facts:
        pred, *args = split_fact(f)
        if pred in ("on", "in"):
            where.setdefault(args[0], set()).add(f"{pred} {args[1]}")
    return [f"{item}: {sorted(w)}" for item, w in where.items() if len(w) > 1]


def test_drink_task_goals_are_consistent_together(house: Household) -> None:
    state = initial_fluents(house)
    for a, b in itertools.combinations(_drink_tasks(house), 2):
        if {a.instance, b.instance} == {"serve_drink/coffee", "setup_office_table"}:
            continue  # see test_coffee_for_the_table_and_the_desk_needs_two_mugs
        assert not _consistent(goal_for(house, [a, b], state).facts), (a.instance, b.instance)


def test_coffee_for_the_table_and_the_desk_needs_two_mugs() -> None:
    h1 = load_household("household-1")
    goal = goal_for(h1, by_id(h1, "serve_drink/coffee", "setup_office_table"), initial_fluents(h1))
    assert not _consistent(goal.facts), goal.facts


def _bowl_dishes(h: Household) -> list[str]:
    dishes = task_data()["dishes"]
    return [i.params[1] for i in instances(h)
            if i.family == "prepare_food" and dishes[i.params[1]]["method"] in ("slice", "cereal")]


def test_prepare_and_serve_share_the_bowl(house: Household) -> None:
    state = initial_fluents(house)
    dishes = _bowl_dishes(house)
    assert dishes
    for inst in instances(house):
        if inst.family != "prepare_food" or inst.params[1] not in dishes:
            continue
        serve = instance_by_id(house, inst.instance.replace("prepare_food", "serve_food", 1))
        for pair in ([inst, serve], [serve, inst]):
            goal = goal_for(house, pair, state)
            bowls = [containers_in(house, lits) for _, lits in goal.per_task]
            assert len(bowls[0]) == 1 and bowls[0] == bowls[1], (inst.instance, goal.per_task)
            table = f"(on {next(iter(bowls[0]))} dining_table)"
            assert table in dict(goal.per_task)[serve.instance], goal.per_task
            assert table not in dict(goal.per_task)[inst.instance], goal.per_task


def test_different_bowl_dishes_get_different_bowls(house: Household) -> None:
    state = initial_fluents(house)
    meals = {d: task_data()["dishes"][d]["meal"] for d in _bowl_dishes(house)}
    for a, b in itertools.combinations(meals, 2):
        tasks = by_id(house, f"prepare_food/{meals[a]}/{a}", f"serve_food/{meals[b]}/{b}")
        goal = goal_for(house, tasks, state)
        (_, lits_a), (_, lits_b) = goal.per_task
        assert not containers_in(house, lits_a) & containers_in(house, lits_b), (a, b)


def test_served_dish_on_a_plate_prepared_without_one(house: Household) -> None:
    state = initial_fluents(house)
    goal = goal_for(house, by_id(house, "prepare_food/breakfast/boiled_eggs", "serve_food/breakfast/boiled_eggs"),
                    state)
    prep, serve = (lits for _, lits in goal.per_task)
    assert prep == ("(boiled egg)",)
    plate = containers_in(house, serve)
    assert len(plate) == 1 and house.item(next(iter(plate))).kind == "plate"
    assert f"(on {next(iter(plate))} dining_table)" in serve


def test_goals_follow_the_current_state(house: Household) -> None:
    state = initial_fluents(house)
    washed = {f for f in goal_for(house, by_id(house, "wash_dishes"), state).facts}
    assert washed == {f"(clean {d})" for d in house.initial.dirty if "tableware" in house.item(d).flags}
    charged = {f for f in goal_for(house, by_id(house, "charge_devices"), state).facts}
    assert charged == {f"(charged {d})" for d in house.initial.uncharged}
    # Once a device is charged it is no longer part of the goal.
    first = house.initial.uncharged[0]
    later = goal_for(house, by_id(house, "charge_devices"), state | {f"(charged {first})"}).facts
    assert f"(charged {first})" not in later


def test_laundry_puts_clothes_away_unless_a_task_lays_them_out() -> None:
    h1 = load_household("household-1")
    state = (initial_fluents(h1) - {"(clean office_clothes)"}) | {"(dirty office_clothes)"}
    alone = goal_for(h1, by_id(h1, "do_laundry"), state).facts
    for c in ("office_clothes", "gym_clothes", "towel"):
        assert {f"(clean {c})", f"(dry {c})", f"(folded {c})", f"(on {c} closet)"} <= set(alone), c
    both = goal_for(h1, by_id(h1, "do_laundry", "prepare_clothes/office"), state)
    assert not _consistent(both.facts), both.facts
    assert "(on office_clothes ironing_board)" in both.facts and "(on office_clothes closet)" not in both.facts
    assert "(on gym_clothes closet)" in both.facts


def test_goals_of_the_richer_tasks(house: Household) -> None:
    state = initial_fluents(house)

    def facts(task: str) -> set[str]:
        return set(goal_for(house, by_id(house, task), state).facts)

    assert {"(peeled potato)", "(fried potato)"} <= facts("prepare_food/dinner/fries")
    assert {"(peeled potato)", "(boiled potato)", "(drained potato)"} <= facts("prepare_food/dinner/boiled_potatoes")
    assert "(peeled potato)" not in facts("prepare_food/dinner/baked_potatoes")
    assert {"(boiled pasta)", "(drained pasta)"} <= facts("prepare_food/dinner/pasta")
    assert facts("prepare_food/dinner/leftovers") == {"(heated lasagna)"}
    tea = facts("serve_drink/tea")
    assert any(f.startswith("(poured tea mug_") for f in tea)
    medicines = facts("prepare_medicines")
    assert "(sorted medicines pill_box)" in medicines and "(on pill_box dining_table)" in medicines
    assert "(trash-out dustbin)" in facts("throw_leftovers")
    assert all(f"(on {i} fridge)" in facts("store_remaining_food") for i in house.initial.remaining)
    assert any(f.startswith("(wrapped ") for f in facts("store_remaining_food"))
    decorate = facts("decorate")
    assert {"(in flowers flower_vase)", "(lit candles)"} <= decorate
    assert "(curtains-open livingroom_window)" in facts("setup_office_table")
    methods = {i.params[1] for i in instances(house) if i.family == "clean_room" and i.params[0] == "kitchen"}
    assert methods == {"vacuum", "mop", "sweep", "wipe", "air"}
    bathroom = {i.params[1] for i in instances(house) if i.family == "clean_room" and i.params[0] == "bathroom"}
    assert "air" not in bathroom  # no window in the bathroom
    for method, done in (("sweep", "swept"), ("wipe", "wiped"), ("air", "aired")):
        assert facts(f"clean_room/kitchen/{method}") == {f"({done} kitchen)"}
