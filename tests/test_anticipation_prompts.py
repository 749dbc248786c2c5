"""Prompts as data: templates, the task list, the JSON scene, scenario contexts, situations, the resolver."""

from __future__ import annotations

import json
import re
import string
from dataclasses import replace

import pytest

from dataplan_agent import anticipation
from dataplan_agent.anticipation.base import Prompt
from dataplan_agent.anticipation.catalogue import resolver_for
from dataplan_agent.anticipation.parse import parse_tasks
from dataplan_agent.anticipation.prompts import (
    PROMPTING_MODES,
    SituatedPrompt,
    build_prompt,
    context_from_state,
    load_template,
    observations_text,
    scenario_context,
    scene_description,
    task_list_text,
)
from dataplan_agent.anticipation.scoring import overlap
from dataplan_env import paths
from dataplan_env.household import HouseholdError, load_household
from dataplan_env.situation import Situation, apply_situation, situated_household
from dataplan_env.symbolic.facts import hands_empty, initial_fluents
from dataplan_env.tasks.catalogue import instances

HOUSEHOLDS = paths.household_names()
PLACEHOLDERS = {"task_list", "scene_json", "observations", "scenario", "k"}


def all_scenarios() -> list[tuple[str, str]]:
    return [(h, s.id) for h in HOUSEHOLDS for s in load_household(h).scenarios]


def placeholders(template: string.Template) -> set[str]:
    return {
        m.group("named") or m.group("braced")
        for m in template.pattern.finditer(template.template)
        if m.group("named") or m.group("braced")
    }


# ----------------------------------------------------------------------------------------------- templates


@pytest.mark.parametrize("name", ["few_shot", "cot"])
def test_user_templates_use_exactly_the_documented_placeholders(name: str) -> None:
    assert placeholders(load_template(name)) == PLACEHOLDERS


def test_system_template_uses_only_known_placeholders() -> None:
    assert placeholders(load_template("system")) <= PLACEHOLDERS


def test_missing_template_names_the_valid_ones() -> None:
    with pytest.raises(FileNotFoundError, match="few_shot"):
        load_template("few-shots")


def test_unknown_prompting_mode_and_bad_k_raise() -> None:
    context = scenario_context(load_household("household-1"), "h1-evening")
    with pytest.raises(ValueError, match="few-shot"):
        build_prompt(context, prompting="zero-shot")
    with pytest.raises(ValueError, match="k"):
        build_prompt(context, k=0)


COT_ANSWERS = re.compile(r"^Answer: (.*)$", re.MULTILINE)


def cot_examples() -> list[tuple[str, ...]]:
    return [parse_tasks(line).items for line in COT_ANSWERS.findall(load_template("cot").template)]


def test_cot_has_two_worked_examples_valid_in_every_household() -> None:
    examples = cot_examples()
    assert len(examples) == 2
    for name in HOUSEHOLDS:
        resolve = resolver_for(load_household(name))
        for example in examples:
            assert len(example) == 4
            assert all(resolve(task) is not None for task in example), (name, example)


def test_cot_examples_do_not_leak_any_scenario_answer() -> None:
    for name in HOUSEHOLDS:
        household = load_household(name)
        resolve = resolver_for(household)
        for example in cot_examples():
            refs = [resolve(t) for t in example]
            for table in household.scenarios:
                expected = [resolve(e) for e in table.expected]
                assert overlap(refs, expected) <= 2, (table.id, example)


# ----------------------------------------------------------------------------------------------- prompts


@pytest.mark.parametrize(("household", "scenario"), all_scenarios())
@pytest.mark.parametrize("prompting", PROMPTING_MODES)
def test_every_scenario_renders_a_complete_prompt(household: str, scenario: str, prompting: str) -> None:
    h = load_household(household)
    context = scenario_context(h, scenario)
    prompt = build_prompt(context, prompting=prompting, k=3)
    assert isinstance(prompt, Prompt) and prompt.scenario_id == scenario
    assert "$" not in prompt.user and "$" not in prompt.system
    assert "exactly 3 tasks" in prompt.user
    assert task_list_text(context.household) in prompt.user
    assert observations_text(h) in prompt.user
    for title in ("prepare the office bag", "wash the dishes"):
        assert title in prompt.user
    table = h.scenario(scenario)
    if table.kind == "preference-change":
        assert table.utterance and table.utterance in prompt.user
    else:
        assert table.description in prompt.user
        for requirement in table.requirements:
            assert requirement in prompt.user
    assert build_prompt(scenario_context(h, scenario), prompting=prompting, k=3) == prompt  # replay keys


def test_prompt_does_not_depend_on_the_expected_answer() -> None:
    h = load_household("household-1")
    scenarios = tuple(replace(s, expected=("decorate",) * 4) for s in h.scenarios)
    other = replace(h, scenarios=scenarios)
    for s in h.scenarios:
        assert (
            build_prompt(scenario_context(other, s.id)).user
            == build_prompt(scenario_context(h, s.id)).user
        )


def test_few_shot_and_cot_differ_by_the_worked_examples() -> None:
    context = scenario_context(load_household("household-2"), "h2-spill")
    few, cot = build_prompt(context, prompting="few-shot"), build_prompt(context, prompting="cot")
    assert "Example 1" in cot.user and "step by step" in cot.user
    assert "Example 1" not in few.user and few.system == cot.system


def test_situated_prompt_compares_by_text_and_carries_the_context() -> None:
    h = load_household("household-1")
    prompt = build_prompt(scenario_context(h, "h1-evening"))
    assert isinstance(prompt, SituatedPrompt) and prompt.context is not None
    assert prompt.context.scenario_id == "h1-evening"
    assert prompt == replace(prompt, context=None)
    assert "Household(" not in repr(prompt)


def test_observations_list_every_routine_in_order() -> None:
    h = load_household("household-1")
    text = observations_text(h)
    assert text.count("Observation ") == len(h.routines) >= 2
    first = h.routines[0]
    assert first.description in text
    assert "prepare food (breakfast, boiled eggs); serve the food (breakfast, boiled eggs)" in text


def test_preference_change_prompt_is_the_after_scenario_plus_the_utterance() -> None:
    h = load_household("household-1")
    context = scenario_context(h, "h1-guests")
    assert context.after == "h1-evening" and context.utterance == "Guests are coming over tonight."
    base = scenario_context(h, "h1-evening")
    assert context.just_done == base.just_done and context.fluents == base.fluents
    adhoc = scenario_context(h, "h1-evening", utterance="  My parents are visiting. ")
    assert adhoc.scenario_id == "h1-evening+utterance:My parents are visiting."
    assert 'says: "My parents are visiting."' in build_prompt(adhoc).user
    with pytest.raises(ValueError, match="utterance"):
        scenario_context(h, "h1-evening", utterance=" ")


def test_unknown_scenario_lists_the_valid_ids() -> None:
    with pytest.raises(ValueError, match="Did you mean 'h1-evening'"):
        scenario_context(load_household("household-1"), "h1-evenin")


# ----------------------------------------------------------------------------------------------- task list


@pytest.mark.parametrize("household", HOUSEHOLDS)
def test_task_list_round_trips_through_the_resolver(household: str) -> None:
    h = load_household(household)
    resolve = resolver_for(h)
    written = []
    for line in task_list_text(h).splitlines():
        head, _, options = line[2:].partition(": ")
        title = re.sub(r" \([^)]*\)$", "", head)
        if not options:
            written.append(title)
        elif options.startswith("("):
            written += [f"{title} {o})" for o in options[:-1].split("), ")]
        else:
            written += [f"{title} ({o})" for o in options.split(", ")]
    resolved = [resolve(t) for t in written]
    assert all(resolved), [t for t, r in zip(written, resolved) if r is None]
    assert [r.instance for r in resolved if r] == [i.instance for i in instances(h)]


def test_unavailable_objects_leave_the_task_list_and_the_scene() -> None:
    h = load_household("household-1")
    context = scenario_context(h, "h1-lunch-no-rice")
    assert "rice" not in {i.name for i in context.household.items}
    assert not any("rice" in i.instance.split("/") for i in instances(context.household))
    assert "(lunch, rice)" not in task_list_text(context.household)
    assert "(lunch, rice)" in task_list_text(h)
    scene = scene_description(context.household, context.fluents)
    assert "rice" not in scene["rooms"]["kitchen"]["places"]["kitchen_cabinet"]["objects"]
    assert not any("rice" in f for f in context.fluents)


# ----------------------------------------------------------------------------------------------- scene


def test_scene_shows_rooms_places_objects_and_states() -> None:
    h = load_household("household-1")
    context = scenario_context(h, "h1-morning-office")
    scene = json.loads(
        build_prompt(context)
        .user.split('("in <container>" for an object inside a container):\n')[1]
        .split("\n")[0]
    )
    assert set(scene["rooms"]) == set(h.room_names)
    places = scene["rooms"]["livingroom"]["places"]
    assert places["closet"]["objects"]["office_clothes"] == ["dirty"]  # the situation
    assert "uncharged" in places["sofa"]["objects"]["phone"]
    assert places["dining_table"]["objects"]["pizza"] == ["in plate_2", "leftover"]
    assert scene["rooms"]["kitchen"]["places"]["sink"]["objects"]["bowl_2"] == ["dirty"]
    assert scene["rooms"]["kitchen"]["state"] == ["dirty"]
    assert scene["actors"]["robot"] == {"at": "charging_point", "holding": []}


def test_scene_follows_the_state() -> None:
    h = load_household("household-1")
    state = set(initial_fluents(h))
    state -= {"(on phone sofa)", hands_empty("human")}
    state |= {
        "(holding human phone)",
        "(hands-free human h1)",
        "(charged phone)",
        "(on-fire stove)",
        "(vacuumed kitchen)",
        "(boiled egg)",
    }
    scene = scene_description(h, frozenset(state))
    assert scene["actors"]["human"]["holding"] == ["phone"]
    assert "phone" not in scene["rooms"]["livingroom"]["places"]["sofa"]["objects"]
    assert scene["rooms"]["kitchen"]["places"]["stove"]["state"] == ["on fire"]
    assert scene["rooms"]["kitchen"]["state"] == ["vacuumed"]
    assert scene["rooms"]["kitchen"]["places"]["fridge"]["objects"]["egg"] == ["boiled"]



def test_scene_places_nested_and_carried_contents_by_the_outermost_container() -> None:
    # an egg on a plate on the tray: listed at the tray's place (in its own container), whatever the
    # order of the facts; once the robot holds the tray, plate and egg are the robot's "contents"
    h = load_household("household-1")
    state = set(initial_fluents(h))
    state = {f for f in state if not f.startswith(("(on egg ", "(on plate_1 "))}
    state |= {"(in plate_1 tray)", "(in egg plate_1)"}
    scene = scene_description(h, frozenset(state))
    counter = scene["rooms"]["kitchen"]["places"]["countertop"]["objects"]
    assert counter["plate_1"][0] == "in tray" and counter["egg"][0] == "in plate_1"
    state -= {"(on tray countertop)", hands_empty("robot")}
    state |= {"(holding robot tray)", "(hands-free robot h0)"}
    scene = scene_description(h, frozenset(state))
    robot = scene["actors"]["robot"]
    assert robot["holding"] == ["tray"] and robot["contents"] == {"egg": "plate_1", "plate_1": "tray"}
    assert "egg" not in json.dumps(scene["rooms"])


# ----------------------------------------------------------------------------------------------- situation


def test_apply_situation_is_pure_and_does_what_it_says() -> None:
    h = load_household("household-1")
    state = initial_fluents(h)
    assert "(clean office_clothes)" in state and "(charged tablet)" in state
    after = apply_situation(
        h,
        state,
        {
            "dirty": ["office_clothes"],
            "uncharged": ["tablet"],
            "unavailable": ["plate_2"],
            "dirty_rooms": ["bathroom"],
        },
    )
    assert "(dirty office_clothes)" in after and "(clean office_clothes)" not in after
    assert "(charged tablet)" not in after
    assert not any("plate_2" in f or "pizza" in f for f in after)  # pizza is inside plate_2
    assert "(clean office_clothes)" in state  # the input is untouched
    assert apply_situation(h, state, None) == state


def test_situated_household_matches_apply_situation() -> None:
    h = load_household("household-2")
    situation = {
        "dirty": ["plate_1"],
        "uncharged": ["phone"],
        "leftover": ["pasta"],
        "unavailable": ["potato"],
    }
    situated = situated_household(h, situation)
    assert initial_fluents(situated) == apply_situation(h, initial_fluents(h), situation)
    assert "pasta" in situated.initial.leftover and "plate_1" in situated.initial.dirty
    offered = {i.instance for i in instances(situated)}
    assert "prepare_food/dinner/pasta" not in offered and "prepare_food/dinner/fries" not in offered
    assert situated.routines == h.routines and situated.scenarios == h.scenarios
    assert situated_household(h, {}) is h


def test_bad_situations_name_the_valid_choices() -> None:
    h = load_household("household-1")
    with pytest.raises(HouseholdError, match="Valid choices: dirty, dirty_rooms"):
        Situation.from_mapping({"dirt": ["bowl_1"]}, h)
    with pytest.raises(HouseholdError, match="'uncharged' names 'fridge'"):
        Situation.from_mapping({"uncharged": ["fridge"]}, h)
    with pytest.raises(HouseholdError, match="list of names"):
        Situation.from_mapping({"dirty": "bowl_1"}, h)


def test_context_from_state_applies_the_situation_to_a_given_state() -> None:
    h = load_household("household-1")
    context = context_from_state(
        h, initial_fluents(h), situation={"uncharged": ["tablet"]}, time_of_day="08:00"
    )
    assert "(charged tablet)" not in context.fluents and context.scenario_id is None
    assert "Time of day: 08:00." in build_prompt(context).user


# ----------------------------------------------------------------------------------------------- resolver


def test_resolver_never_raises_and_reports_stated_params() -> None:
    resolve = resolver_for(load_household("household-1"))
    for junk in ["", " ", "x" * 10_000, "\x00\ud800", "((((", "serve a drink (unicorn milk)", None, 42]:
        assert resolve(junk) is None  # type: ignore[arg-type]
    drink = resolve("serve a drink")
    assert drink is not None and drink.family == "serve_drink" and drink.params == ("",)
    coke = resolve("Serve a drink (coke)")
    assert coke is not None and coke.params == ("coke",) and coke.instance == "serve_drink/coke"
    exact = resolve("clean_room/kitchen/mop")
    assert exact is not None and exact.params == ("kitchen", "mop")


def test_public_names_resolve() -> None:
    assert sorted(anticipation.__all__) == sorted(anticipation._WHERE)
    for name in anticipation.__all__:
        assert getattr(anticipation, name) is not None, name
    with pytest.raises(AttributeError):
        anticipation.not_a_name  # noqa: B018
