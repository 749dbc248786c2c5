"""Tests of dataplan_agent.anticipation.parse, .normalize and the core types in .base."""

from __future__ import annotations

import time

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from dataplan_agent.anticipation import base, normalize, parse
from dataplan_agent.anticipation.base import AnticipationResult, AnticipationStatus, Prompt, TaskRef
from dataplan_agent.anticipation.normalize import assess, conclude, interpret
from dataplan_agent.anticipation.parse import MAX_CHARS, ParseStrategy, parse_tasks

# ----------------------------------------------------------------------------------------------- parse

CASES = [
    # (reply, expected items, strategy, source)
    (
        '{"tasks": ["prepare food (breakfast)", "serve a drink"]}',
        ("prepare food (breakfast)", "serve a drink"),
        ParseStrategy.JSON,
        "whole",
    ),
    ('["a", "b"]', ("a", "b"), ParseStrategy.JSON, "whole"),
    ("{'tasks': ['a', 'b']}", ("a", "b"), ParseStrategy.PYTHON_LITERAL, "whole"),
    ("('a', 'b')", ("a", "b"), ParseStrategy.PYTHON_LITERAL, "whole"),
    (
        'Sure! Here you go:\n```json\n{"tasks": ["a", "b"]}\n```\nHope that helps.',
        ("a", "b"),
        ParseStrategy.JSON,
        "fence",
    ),
    ('```\n{"tasks": ["a", "b",], "final": true,}\n```', ("a", "b"), ParseStrategy.REPAIRED, "fence"),
    ("I think 'tasks' = ['a', 'b'] fits best.", ("a", "b"), ParseStrategy.PYTHON_LITERAL, "bracket"),
    ("{'tasks' = ['a', 'b']}", ("a", "b"), ParseStrategy.REPAIRED, "whole"),
    ('tasks: ["a", "b"]', ("a", "b"), ParseStrategy.REPAIRED, "whole"),
    ('{tasks: ["a"]}', ("a",), ParseStrategy.REPAIRED, "whole"),
    ("\u201ctasks\u201d: [\u201ca\u201d, \u201cb\u201d]", ("a", "b"), ParseStrategy.REPAIRED, "whole"),
    ('{"a", "b", "c"}', ("a", "b", "c"), ParseStrategy.PYTHON_LITERAL, "whole"),  # set: order kept
    (
        '[["serve a drink", "coke"], {"task": "prepare food", "params": ["lunch"]}]',
        ("serve a drink (coke)", "prepare food (lunch)"),
        ParseStrategy.JSON,
        "whole",
    ),
    ('{"answer": {"next_tasks": ["1. a", "- b"]}}', ("a", "b"), ParseStrategy.JSON, "whole"),
    ('{"reasoning": "first [x], then {y}", "tasks": ["a"]}', ("a",), ParseStrategy.JSON, "whole"),
    (
        (
            "1. Prepare food (breakfast)\n2. **Serve a drink (coke)** - because it is morning\n"
            "- clean the room: the user usually cleans after eating\n"
        ),
        ("Prepare food (breakfast)", "Serve a drink (coke)", "clean the room"),
        ParseStrategy.LIST_LINES,
        "lines",
    ),
]


@pytest.mark.parametrize(("reply", "items", "strategy", "source"), CASES)
def test_parse_cases(reply: str, items: tuple[str, ...], strategy: ParseStrategy, source: str) -> None:
    result = parse_tasks(reply)
    assert result.ok and result.reason is None
    assert result.items == items
    assert result.strategy is strategy
    assert result.source == source


def test_chain_of_thought_prefers_the_keyed_final_answer() -> None:
    reply = (
        "Let's think. The user's routine [1] lists ['watch tv', 'read'] as options.\n"
        'Final answer: {"tasks": ["prepare food", "serve a drink"]}'
    )
    assert parse_tasks(reply).items == ("prepare food", "serve a drink")


def test_later_list_beats_earlier_list_in_the_same_tier() -> None:
    assert parse_tasks('Draft: ["x"]. Final: ["a", "b"]').items == ("a", "b")


def test_nested_span_inside_broken_outer_bracket() -> None:
    result = parse_tasks('{"tasks" -> ["a", "b"] }')
    assert result.items == ("a", "b")
    assert result.source == "nested"


def test_explicit_empty_list_is_a_successful_parse() -> None:
    result = parse_tasks('{"tasks": []}')
    assert result.ok and result.items == ()


def test_a_list_without_task_strings_is_not_a_task_list() -> None:
    assert not parse_tasks("As noted in [1], [2, 3] apply.").ok
    assert not parse_tasks('{"tasks": [1, 2]}').ok


@pytest.mark.parametrize(
    "reply", ["", "   ", "nothing here", '{"hello": "world"}', '{"tasks": ["a", "b", "c']
)
def test_unparsable_replies_give_a_reason(reply: str) -> None:
    result = parse_tasks(reply)
    assert not result.ok
    assert result.items == ()
    assert result.reason


def test_none_is_an_empty_reply() -> None:
    assert parse_tasks(None).reason == "the reply is empty"


def test_oversized_reply_is_rejected_with_the_fix() -> None:
    result = parse_tasks('["a"]' + " " * MAX_CHARS)
    assert not result.ok
    assert "limit" in (result.reason or "") and "max_tokens" in (result.reason or "")
    assert parse_tasks('["a"]' + " " * 100, max_chars=50).reason


def test_pathological_nesting_is_fast_and_safe() -> None:
    start = time.perf_counter()
    for reply in ["[" * 9000 + "]" * 9000, "{" * 9000, "[1," * 5000, "'" * 10000 + "[" * 5000]:
        assert parse_tasks(reply).items == ()
    assert time.perf_counter() - start < 2.0


def test_no_code_is_ever_evaluated() -> None:
    result = parse_tasks("__import__('os').system('echo pwned')")
    assert not result.ok
    assert parse_tasks("[__import__('os').getcwd()]").items == ()


def test_items_are_capped() -> None:
    reply = "[" + ", ".join(f'"t{i}"' for i in range(200)) + "]"
    assert len(parse_tasks(reply).items) == parse.MAX_ITEMS
    assert len(parse_tasks('["' + "x" * 1000 + '"]').items[0]) == parse.MAX_ITEM_CHARS


@settings(max_examples=300, deadline=None)
@given(st.text(max_size=400))
def test_parse_never_raises_on_arbitrary_text(text: str) -> None:
    result = parse_tasks(text)
    assert isinstance(result.items, tuple)
    assert all(isinstance(item, str) and item for item in result.items)
    assert result.ok == (result.reason is None)


@settings(max_examples=200, deadline=None)
@given(st.text(alphabet="[]{}()'\",:=-*.1 \n`abtask\\", max_size=300))
def test_parse_never_raises_on_bracket_soup(text: str) -> None:
    result = parse_tasks(text)
    assert len(result.items) <= parse.MAX_ITEMS


@settings(max_examples=100, deadline=None)
@given(st.lists(st.text(alphabet="abcdefgh (),\u00e9\u4e2d", min_size=1, max_size=30), max_size=6))
def test_json_task_lists_round_trip(items: list[str]) -> None:
    import json

    expected = tuple(c for c in (" ".join(i.split()).strip(" ,") for i in items) if c)
    result = parse_tasks(json.dumps({"tasks": items}))
    assert result.items == expected
    # a list holding no task strings (e.g. [","]) is not a task list, unless it is literally empty
    assert result.ok == bool(expected or not items)
    assert not result.ok or result.strategy is ParseStrategy.JSON


# ----------------------------------------------------------------------------------------------- normalize

_TASKS = {
    "prepare food (breakfast)": TaskRef("prepare food", ("breakfast",), "prepare food(breakfast)"),
    "breakfast": TaskRef("prepare food", ("breakfast",), "prepare food(breakfast)"),
    "serve a drink (coke)": TaskRef("serve a drink", ("coke",), "serve a drink(coke)"),
    "clean the room": TaskRef("clean the room", (), "clean the room"),
    "wash the dishes": TaskRef("wash the dishes", (), "wash the dishes"),
    "take medicine": TaskRef("take medicine", (), "take medicine"),
}


def resolve(text: str) -> TaskRef | None:
    return _TASKS.get(text.lower())


def test_interpret_dedupes_by_instance_keeps_order_and_truncates() -> None:
    strings = [
        "Prepare food (breakfast)",
        "fly a kite",
        "breakfast",
        "clean the room",
        " ",
        "serve a drink (coke)",
        "wash the dishes",
        "take medicine",
        "fly a kite",
        "juggle",
    ]
    tasks, hallucinations = interpret(strings, resolve, 3)
    assert [t.instance for t in tasks] == ["prepare food(breakfast)", "clean the room", "serve a drink(coke)"]
    assert hallucinations == ("fly a kite", "juggle")  # counted after the k-th task too, deduplicated


def test_interpret_rejects_a_resolver_with_the_wrong_return_type() -> None:
    with pytest.raises(TypeError, match="must return a TaskRef or None"):
        interpret(["a"], lambda s: s, 4)  # type: ignore[arg-type, return-value]


@pytest.mark.parametrize("k", [0, -1, 1.5, True])
def test_interpret_rejects_bad_k(k: object) -> None:
    with pytest.raises(ValueError, match="k .* must be an int >= 1"):
        interpret([], resolve, k)  # type: ignore[arg-type]


def test_assess_and_problem_text() -> None:
    a = assess('{"tasks": ["clean the room", "fly a kite"]}', resolve, 2)
    assert not a.complete
    assert "only 1 of the 2" in a.problem() and "'fly a kite'" in a.problem()
    b = assess("no idea", resolve, 2)
    assert "no task list could be parsed" in b.problem()


def _conclude(assessments: list[normalize.Assessment], error: str | None = None) -> AnticipationResult:
    return conclude(Prompt("s", "u"), "m", 2, assessments, error=error, timings=base.Timings(), attempts=2)


def test_conclude_statuses() -> None:
    good = assess('["clean the room", "take medicine"]', resolve, 2)
    half = assess('["clean the room", "fly a kite"]', resolve, 2)
    bad = assess("no idea", resolve, 2)
    assert _conclude([bad, good]).status is AnticipationStatus.OK
    partial = _conclude([half, bad])
    assert partial.status is AnticipationStatus.PARTIAL and partial.raw_text == half.text
    assert partial.hallucinations == ("fly a kite",)
    assert _conclude([bad, bad]).status is AnticipationStatus.PARSE_FAILURE
    assert _conclude([], error="boom").status is AnticipationStatus.ERROR
    failed_reask = _conclude([half], error="HTTP 500")
    assert failed_reask.status is AnticipationStatus.PARTIAL and "re-ask failed: HTTP 500" in (
        failed_reask.message or ""
    )
    assert _conclude([bad], error="HTTP 500").status is AnticipationStatus.ERROR
    assert _conclude([good]).parse_strategy == "json"


# ----------------------------------------------------------------------------------------------- base


def test_taskref_validation_fires() -> None:
    with pytest.raises(TypeError, match="params must be a tuple"):
        TaskRef("serve a drink", ["coke"], "serve a drink(coke)")  # type: ignore[arg-type]
    with pytest.raises(TypeError, match="family"):
        TaskRef("", (), "x")
    with pytest.raises(TypeError, match="instance"):
        TaskRef("x", (), "")


def test_status_values_are_csv_strings() -> None:
    assert [s.value for s in AnticipationStatus] == ["ok", "partial", "parse_failure", "error", "fallback"]
    assert AnticipationStatus("partial") is AnticipationStatus.PARTIAL


def test_redact_secrets(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv(base.API_KEY_ENV, "sk-env-secret-42")
    assert base.redact_secrets("a sk-env-secret-42 b sk-other-9", "sk-other-9") == "a *** b ***"


def test_failure_result_is_not_usable() -> None:
    result = AnticipationResult.failure(Prompt("s", "u"), "m", "why")
    assert result.status is AnticipationStatus.ERROR and not result.usable and result.message == "why"


@pytest.mark.parametrize("module", [base, parse, normalize])
def test_public_names_resolve(module: object) -> None:
    for name in module.__all__:  # type: ignore[attr-defined]
        assert hasattr(module, name), name
