"""The offline anticipator: no network, deterministic, driven by the household's data (never `expected`)."""

from __future__ import annotations

import json
import os
import socket
import subprocess
import sys
from dataclasses import replace
from pathlib import Path

import pytest

from dataplan_agent.anticipation.base import AnticipationStatus, Anticipator, Prompt
from dataplan_agent.anticipation.catalogue import resolver_for
from dataplan_agent.anticipation.factory import make_anticipator
from dataplan_agent.anticipation.offline import OFFLINE_MODEL, OfflineAnticipator, OfflineKnowledge
from dataplan_agent.anticipation.prompts import build_prompt, context_from_state, scenario_context
from dataplan_agent.anticipation.scoring import Prediction, score_top4
from dataplan_env import paths
from dataplan_env.household import Household, Routine, load_household
from dataplan_env.symbolic.facts import initial_fluents
from dataplan_env.tasks.catalogue import instances

HOUSEHOLDS = paths.household_names()


def answer(household: Household, scenario: str, k: int = 4, **prompt_options: object) -> list[str]:
    prompt = build_prompt(scenario_context(household, scenario), k=k, **prompt_options)  # type: ignore[arg-type]
    result = OfflineAnticipator(household).anticipate(prompt, k)
    assert result.status == AnticipationStatus.OK, result.message
    return [t.instance for t in result.tasks]


def every_answer(households: list[Household] | None = None) -> dict[str, list[str]]:
    out = {}
    for h in households or [load_household(n) for n in HOUSEHOLDS]:
        for s in h.scenarios:
            out[s.id] = answer(h, s.id)
    return out


@pytest.fixture
def no_network(monkeypatch: pytest.MonkeyPatch) -> None:
    def refuse(*args: object, **kwargs: object) -> None:
        raise AssertionError("the offline anticipator tried to use the network")

    monkeypatch.setattr(socket.socket, "connect", refuse)
    monkeypatch.setattr(socket, "create_connection", refuse)
    monkeypatch.delenv("ANTHROPIC_API_KEY", raising=False)


def test_implements_the_protocol_and_answers_every_scenario_without_network(no_network: None) -> None:
    for name in HOUSEHOLDS:
        h = load_household(name)
        anticipator = OfflineAnticipator(h)
        assert isinstance(anticipator, Anticipator)
        for s in h.scenarios:
            context = scenario_context(h, s.id)
            result = anticipator.anticipate(build_prompt(context), 4)
            assert result.status == AnticipationStatus.OK and result.model == OFFLINE_MODEL
            assert len(result.tasks) == 4 and len({t.instance for t in result.tasks}) == 4
            assert result.hallucinations == () and not result.fallback and result.attempts == 1
            offered = {i.instance for i in instances(context.household)}
            assert {t.instance for t in result.tasks} <= offered
            assert not set(context.just_done) & {t.instance for t in result.tasks}
            assert json.loads(result.raw_text) == {"tasks": [t.instance for t in result.tasks]}


def test_deterministic_across_calls_instances_and_processes() -> None:
    first = every_answer()
    assert every_answer() == first
    code = (
        f"import json, sys; sys.path.insert(0, {str(Path(__file__).parent)!r}); "
        "from test_anticipation_offline import every_answer; print(json.dumps(every_answer()))"
    )
    for seed in ("0", "12345"):
        env = {**os.environ, "PYTHONHASHSEED": seed}
        out = subprocess.run(
            [sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True
        )
        assert json.loads(out.stdout) == first


@pytest.mark.parametrize("k", [1, 2, 6])
def test_k_tasks_in_ranking_order(k: int) -> None:
    h = load_household("household-2")
    four = answer(h, "h2-evening", 4)
    got = answer(h, "h2-evening", k)
    assert len(got) == k and got[: min(k, 4)] == four[: min(k, 4)]
    with pytest.raises(ValueError):
        OfflineAnticipator(h).anticipate(build_prompt(scenario_context(h, "h2-evening")), 0)


def test_same_answer_for_both_prompting_modes_and_for_a_plain_prompt() -> None:
    h = load_household("household-1")
    few = answer(h, "h1-kitchen-dirty", prompting="few-shot")
    assert answer(h, "h1-kitchen-dirty", prompting="cot") == few
    plain = OfflineAnticipator(h).anticipate(Prompt("", "", "h1-kitchen-dirty"), 4)
    assert [t.instance for t in plain.tasks] == few
    adhoc = OfflineAnticipator(h).anticipate(
        Prompt("", "", "h1-evening+utterance:Guests are coming over."), 4
    )
    assert "decorate" in [t.instance for t in adhoc.tasks]


def test_never_reads_the_expected_answer() -> None:
    households = [load_household(n) for n in HOUSEHOLDS]
    scrambled = [
        replace(h, scenarios=tuple(replace(s, expected=("extinguish_fire",) * 4) for s in h.scenarios))
        for h in households
    ]
    stripped = [
        replace(h, scenarios=tuple(replace(s, expected=()) for s in h.scenarios))
        for h in households
    ]
    assert every_answer(scrambled) == every_answer(households) == every_answer(stripped)


def test_reads_the_routines() -> None:
    h = load_household("household-1")
    assert "decorate" not in answer(h, "h1-evening")
    routine = Routine(
        id="weekday-dinner-party",
        time_of_day="19:00",
        description="Dinner, then decorating.",
        tasks=("prepare_food/dinner/pasta", "decorate", "serve_food/dinner/pasta"),
    )
    taught = replace(h, routines=(routine,))
    assert "decorate" in answer(taught, "h1-evening")
    bare = replace(h, routines=())
    anticipator = OfflineAnticipator(bare)
    assert anticipator.rank(scenario_context(bare, "h1-evening")) != OfflineAnticipator(h).rank(
        scenario_context(h, "h1-evening")
    )


def test_substitutes_the_dish_just_made_into_the_routine() -> None:
    h = load_household("household-1")
    got = answer(h, "h1-morning-office")  # just_done: prepare toast; the routine makes boiled eggs
    assert "serve_food/breakfast/toast" in got and "serve_food/breakfast/boiled_eggs" not in got


def test_reads_the_situation_and_the_state() -> None:
    h = load_household("household-1")
    clean = context_from_state(h, time_of_day="15:00")
    flat = context_from_state(
        h, situation={"uncharged": ["tablet"], "dirty_rooms": ["bathroom"]}, time_of_day="15:00"
    )
    anticipator = OfflineAnticipator(h)
    plain = [t.instance for t in anticipator.anticipate(build_prompt(clean), 4).tasks]
    pointed = [t.instance for t in anticipator.anticipate(build_prompt(flat), 4).tasks]
    assert "charge_devices" in pointed[:2] and any(t.startswith("clean_room/bathroom/") for t in pointed)
    assert plain != pointed


def test_unavailable_objects_are_never_anticipated() -> None:
    h = load_household("household-1")
    for k in (4, 12):
        assert not any("rice" in t for t in answer(h, "h1-lunch-no-rice", k))


def test_utterances_change_the_answer_and_negations_drop_tasks() -> None:
    h = load_household("household-1")
    before = answer(h, "h1-evening")
    guests = answer(h, "h1-guests")
    assert guests != before and "decorate" in guests
    anticipator = OfflineAnticipator(h)
    morning = scenario_context(h, "h1-morning-office")
    skip = morning.with_utterance("I am running late, I will skip breakfast.")
    got = [t.instance for t in anticipator.anticipate(build_prompt(skip), 6).tasks]
    assert not any("breakfast" in t for t in got)
    assert "serve_food/breakfast/toast" in [
        t.instance for t in anticipator.anticipate(build_prompt(morning), 4).tasks
    ]


def test_rank_explains_itself() -> None:
    h = load_household("household-1")
    ranked = OfflineAnticipator(h).rank(scenario_context(h, "h1-kitchen-dirty"))
    offered = {i.instance for i in instances(scenario_context(h, "h1-kitchen-dirty").household)}
    done = {"serve_food/breakfast/cereal", "prepare_food/breakfast/cereal"}  # just done, and what it implies
    assert {t.instance for t in ranked} == offered - done
    assert ranked[0].score >= ranked[1].score >= ranked[-1].score
    assert any("situation" in reason for reason in ranked[0].reasons)


def test_unknown_scenario_is_an_error_result_not_an_exception() -> None:
    h = load_household("household-1")
    result = OfflineAnticipator(h).anticipate(Prompt("sys", "user", "h1-nope"), 4)
    assert result.status == AnticipationStatus.ERROR and "h1-evening" in (result.message or "")
    none = OfflineAnticipator(h).anticipate(Prompt("sys", "user", None), 4)
    assert none.status == AnticipationStatus.ERROR and "scenario_id" in (none.message or "")


def test_knowledge_file_errors_name_the_key(tmp_path: Path) -> None:
    bad = tmp_path / "anticipation.toml"
    bad.write_text("[weights]\nroutine_next = 1.0\n", encoding="utf-8")
    with pytest.raises(ValueError, match="routine_decay"):
        OfflineKnowledge.load(bad)
    good = (Path(__file__).parents[1] / "assets" / "anticipation.toml").read_text(encoding="utf-8")
    bad.write_text(good.replace('"decorate"', '"decorations"', 1), encoding="utf-8")
    with pytest.raises(ValueError, match="'decorations' names no task family. Did you mean 'decorate'"):
        OfflineKnowledge.load(bad)


def test_factory_default_is_offline_and_names_valid_choices() -> None:
    h = load_household("household-1")
    assert isinstance(make_anticipator(h), OfflineAnticipator)
    with pytest.raises(ValueError, match="offline"):
        make_anticipator(h, "gpt")


def test_documented_h1_figures_of_the_offline_model() -> None:
    """The offline baseline's top4 figures on the authored scenarios (see the anticipation docs)."""
    for name, floor in (("household-1", 0.6), ("household-2", 0.6)):
        h = load_household(name)
        predictions, truth = [], {}
        for s in h.scenarios:
            if s.kind != "anticipation":
                continue
            result = OfflineAnticipator(h).anticipate(build_prompt(scenario_context(h, s.id)), 4)
            predictions.append(Prediction.from_result(s.id, 0, result))
            truth[s.id] = [[resolver_for(h)(e) for e in s.expected]]
        summary = score_top4(predictions, truth).summary
        assert summary.mean_overlap >= floor and summary.overlap_ge_50 >= 0.8, (name, summary)
        assert summary.parse_failures == summary.hallucinations == 0


def test_initial_fluents_unchanged_by_scenarios() -> None:
    h = load_household("household-1")
    before = initial_fluents(h)
    for s in h.scenarios:
        answer(h, s.id)
    assert initial_fluents(h) == before
