"""ClaudeAnticipator and FallbackAnticipator with the real anthropic client over HTTP to a local fake server."""

from __future__ import annotations

import json
import logging
import subprocess
import sys
import time
import warnings

import pytest
from fake_anthropic import HELLO_WORLD, TRUNCATED_JSON, Delay, ErrorReply, Reply, fake_anthropic

from dataplan_agent.anticipation import claude, fallback
from dataplan_agent.anticipation.base import (
    AnticipationResult,
    AnticipationStatus,
    Anticipator,
    Prompt,
    TaskRef,
    Timings,
)
from dataplan_agent.anticipation.claude import ClaudeAnticipator, ClaudeConfig
from dataplan_agent.anticipation.fallback import AnticipationFallbackWarning, FallbackAnticipator

SECRET = "sk-ant-test-SECRET-do-not-leak-0123456789"
CATALOGUE = {
    name: TaskRef(name.split(" (")[0], tuple(name[:-1].split(" (")[1:]), name)
    for name in [
        "prepare food (breakfast)",
        "serve a drink (coke)",
        "clean the room",
        "wash the dishes",
        "take medicine",
    ]
}
FOUR = ["prepare food (breakfast)", "serve a drink (coke)", "clean the room", "wash the dishes"]
PROMPT = Prompt(
    system="You anticipate household tasks. Tasks: ...", user="Anticipate the next 4 tasks.", scenario_id="s1"
)


def resolve(text: str) -> TaskRef | None:
    return CATALOGUE.get(text.strip().lower())


def tasks_json(*names: str) -> str:
    return json.dumps({"tasks": list(names)})


@pytest.fixture(autouse=True)
def _api_key(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("ANTHROPIC_API_KEY", SECRET)
    monkeypatch.delenv("ANTHROPIC_BASE_URL", raising=False)


def make(base_url: str, **overrides: object) -> ClaudeAnticipator:
    settings = {"base_url": base_url, "timeout_s": 5.0, "max_retries": 0, "model": "claude-test", **overrides}
    return ClaudeAnticipator(resolve, ClaudeConfig(**settings))  # type: ignore[arg-type]


class StubOffline:
    """Stands in for the lead's offline anticipator."""

    def __init__(self) -> None:
        self.calls = 0

    def anticipate(self, prompt: Prompt, k: int) -> AnticipationResult:
        self.calls += 1
        tasks = tuple(CATALOGUE[n] for n in FOUR[:k])
        return AnticipationResult(tasks, (), "", prompt, "offline", AnticipationStatus.OK, Timings(0.001), 1)


# ----------------------------------------------------------------------------------------------- happy paths


def test_valid_reply_and_what_the_client_sent() -> None:
    with fake_anthropic(Reply(tasks_json(*FOUR))) as server:
        result = make(server.base_url).anticipate(PROMPT, 4)
    assert result.status is AnticipationStatus.OK
    assert [t.instance for t in result.tasks] == FOUR
    assert result.hallucinations == () and result.attempts == 1 and not result.fallback
    assert result.model == "claude-test" and result.parse_strategy == "json" and result.message is None
    assert result.raw_text == tasks_json(*FOUR) and result.responses == (result.raw_text,)
    assert (
        len(result.timings.per_attempt_s) == 1 and result.timings.total_s >= result.timings.per_attempt_s[0]
    )
    (request,) = server.requests
    assert request.path == "/v1/messages"
    assert request.headers["authorization"] == f"Bearer {SECRET}"
    assert request.body["model"] == "claude-test"
    assert request.body["max_tokens"] == 512 and "temperature" not in request.body  # rejected by 2026-10-21
    assert request.body["system"] == PROMPT.system
    assert request.messages == [{"role": "user", "content": PROMPT.user}]


def test_hallucinated_task_is_dropped_and_counted() -> None:
    reply = tasks_json(
        "prepare food (breakfast)", "fly a kite", "serve a drink (coke)", "clean the room", "wash the dishes"
    )
    with fake_anthropic(Reply(reply)) as server:
        result = make(server.base_url).anticipate(PROMPT, 4)
    assert result.status is AnticipationStatus.OK and result.attempts == 1
    assert [t.instance for t in result.tasks] == FOUR
    assert result.hallucinations == ("fly a kite",)


def test_too_few_valid_tasks_twice_is_partial() -> None:
    short = tasks_json("prepare food (breakfast)", "fly a kite", "clean the room", "clean the room")
    with fake_anthropic(Reply(short), Reply(short)) as server:
        result = make(server.base_url).anticipate(PROMPT, 4)
    assert result.status is AnticipationStatus.PARTIAL and result.attempts == 2
    assert len(result.tasks) == 2 and result.hallucinations == ("fly a kite",)
    assert "only 2 of the 4" in (result.message or "")
    corrective = server.requests[1].messages[-1]["content"]
    assert "only 2 of the 4" in corrective and "'fly a kite'" in corrective


def test_unparsable_reply_then_good_reask() -> None:
    with fake_anthropic(
        Reply("I would say breakfast, then maybe some cleaning."), Reply(tasks_json(*FOUR))
    ) as server:
        result = make(server.base_url).anticipate(PROMPT, 4)
    assert result.status is AnticipationStatus.OK and result.attempts == 2
    assert len(result.responses) == 2 and result.raw_text == tasks_json(*FOUR)
    first, second = server.requests
    assert len(first.messages) == 1
    assert second.messages[:2] == [
        {"role": "user", "content": PROMPT.user},
        {"role": "assistant", "content": "I would say breakfast, then maybe some cleaning."},
    ]
    corrective = second.messages[2]
    assert corrective["role"] == "user"
    assert "exactly 4 distinct tasks" in corrective["content"]
    assert "from the task list" in corrective["content"]
    assert '{"tasks": [' in corrective["content"]
    assert "no task list could be parsed" in corrective["content"]


def test_empty_reply_gets_the_corrective_text_in_the_user_turn() -> None:
    with fake_anthropic(Reply(""), Reply(tasks_json(*FOUR))) as server:
        result = make(server.base_url).anticipate(PROMPT, 4)
    assert result.status is AnticipationStatus.OK
    (turn,) = server.requests[1].messages
    assert turn["role"] == "user"
    assert turn["content"][0] == {"type": "text", "text": PROMPT.user}
    assert "exactly 4" in turn["content"][1]["text"]


def test_unparsable_twice_is_a_parse_failure() -> None:
    with fake_anthropic(Reply("no idea"), Reply("still no idea")) as server:
        result = make(server.base_url).anticipate(PROMPT, 4)
    assert result.status is AnticipationStatus.PARSE_FAILURE and result.tasks == ()
    assert result.responses == ("no idea", "still no idea")


def test_reasks_can_be_disabled() -> None:
    with fake_anthropic(Reply("no idea")) as server:
        result = make(server.base_url, reasks=0).anticipate(PROMPT, 4)
    assert result.status is AnticipationStatus.PARSE_FAILURE and len(server.requests) == 1


def test_base_url_from_environment(monkeypatch: pytest.MonkeyPatch) -> None:
    with fake_anthropic(Reply(tasks_json(*FOUR))) as server:
        monkeypatch.setenv("ANTHROPIC_BASE_URL", server.base_url)
        result = ClaudeAnticipator(resolve, ClaudeConfig(max_retries=0)).anticipate(PROMPT, 4)
    assert result.status is AnticipationStatus.OK
    assert server.requests[0].body["model"] == claude.DEFAULT_MODEL == "claude-sonnet-4-5"


# ----------------------------------------------------------------------------------------------- failures


def test_rate_limit_then_success() -> None:
    limited = ErrorReply(429, "rate_limit_error", "slow down", headers={"retry-after": "0.05"})
    with fake_anthropic(limited, Reply(tasks_json(*FOUR))) as server:
        result = make(server.base_url, max_retries=2).anticipate(PROMPT, 4)
    assert result.status is AnticipationStatus.OK and result.attempts == 1
    assert [r.headers.get("x-stainless-retry-count") for r in server.requests] == ["0", "1"]


def test_server_errors_until_failure_fall_back(caplog: pytest.LogCaptureFixture) -> None:
    failing = ErrorReply(500, "api_error", "internal trouble", headers={"retry-after-ms": "10"})
    offline = StubOffline()
    with fake_anthropic(default=failing) as server, caplog.at_level(logging.INFO):
        both = FallbackAnticipator(make(server.base_url, max_retries=2), offline)
        with pytest.warns(AnticipationFallbackWarning) as caught:
            result = both.anticipate(PROMPT, 4)
    assert len(server.requests) == 3  # first try + 2 SDK retries
    assert offline.calls == 1
    assert result.fallback and result.status is AnticipationStatus.FALLBACK
    assert [t.instance for t in result.tasks] == FOUR and result.model == "offline"
    reason = result.fallback_reason or ""
    assert "InternalServerError (HTTP 500" in reason and "internal trouble" in reason
    warning_text = " ".join(str(w.message) for w in caught)
    assert "fell back to StubOffline" in warning_text
    # the warning is the one user-facing line; the logging record is at INFO (no second line on stderr)
    assert any("fell back" in r.getMessage() and r.levelno == logging.INFO for r in caplog.records)
    for text in (warning_text, caplog.text, reason, repr(result)):
        assert SECRET not in text


def test_truncated_json_body_is_an_error() -> None:
    with fake_anthropic(TRUNCATED_JSON) as server:
        result = make(server.base_url, max_retries=2).anticipate(PROMPT, 4)
    assert result.status is AnticipationStatus.ERROR and result.tasks == ()
    assert "malformed or truncated JSON" in (result.message or "")
    assert len(server.requests) == 1  # not retried


def test_non_message_body_is_an_error() -> None:
    with fake_anthropic(HELLO_WORLD) as server:
        result = make(server.base_url).anticipate(PROMPT, 4)
    assert result.status is AnticipationStatus.ERROR
    assert "content=None" in (result.message or "")


def test_timeout_is_an_error_and_quick() -> None:
    start = time.perf_counter()
    with fake_anthropic(Delay(2.0, Reply(tasks_json(*FOUR)))) as server:
        result = make(server.base_url, timeout_s=0.2, max_retries=0).anticipate(PROMPT, 4)
    assert time.perf_counter() - start < 1.5
    assert result.status is AnticipationStatus.ERROR
    assert "timed out after 0.2 s" in (result.message or "") and "timeout_s" in (result.message or "")


def test_authentication_error_names_the_key_variable_but_not_the_key() -> None:
    denied = ErrorReply(401, "authentication_error", f"invalid x-api-key {SECRET}")
    with fake_anthropic(denied) as server:
        result = make(server.base_url).anticipate(PROMPT, 4)
    assert result.status is AnticipationStatus.ERROR
    message = result.message or ""
    assert "HTTP 401" in message and "check ANTHROPIC_API_KEY" in message
    assert SECRET not in message and "***" in message


def test_connection_refused_is_an_error() -> None:
    with fake_anthropic() as server:
        url = server.base_url
    result = make(url).anticipate(PROMPT, 4)
    assert result.status is AnticipationStatus.ERROR and "could not connect" in (result.message or "")


def test_failed_reask_keeps_the_partial_answer() -> None:
    short = tasks_json("prepare food (breakfast)", "clean the room")
    with fake_anthropic(Reply(short), ErrorReply(500)) as server:
        result = make(server.base_url).anticipate(PROMPT, 4)
    assert result.status is AnticipationStatus.PARTIAL and len(result.tasks) == 2 and result.attempts == 2
    assert "re-ask failed" in (result.message or "")


def test_missing_key_falls_back_without_any_request(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("ANTHROPIC_API_KEY")
    with fake_anthropic(Reply(tasks_json(*FOUR))) as server:
        primary = make(server.base_url)
        assert not primary.configured
        alone = primary.anticipate(PROMPT, 4)
        with pytest.warns(AnticipationFallbackWarning, match="ANTHROPIC_API_KEY is not set"):
            result = FallbackAnticipator(primary, StubOffline()).anticipate(PROMPT, 4)
    assert server.requests == []
    assert alone.status is AnticipationStatus.ERROR
    assert "export ANTHROPIC_API_KEY" in (alone.message or "") and "--llm offline" in (alone.message or "")
    assert result.status is AnticipationStatus.FALLBACK and result.fallback
    assert "ANTHROPIC_API_KEY is not set" in (result.fallback_reason or "")


# ----------------------------------------------------------------------------------------------- fallback unit


class Raising:
    def anticipate(self, prompt: Prompt, k: int) -> AnticipationResult:
        raise RuntimeError(f"exploded with {SECRET}")


class Fixed:
    def __init__(self, status: AnticipationStatus, tasks: tuple[TaskRef, ...] = ()) -> None:
        self.status = status
        self.tasks = tasks

    def anticipate(self, prompt: Prompt, k: int) -> AnticipationResult:
        return AnticipationResult(
            self.tasks, (), "", prompt, "fixed", self.status, message=f"fixed {self.status.value}"
        )


def test_fallback_passes_a_partial_answer_with_tasks_through() -> None:
    partial = Fixed(AnticipationStatus.PARTIAL, (CATALOGUE[FOUR[0]],))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        result = FallbackAnticipator(partial, StubOffline()).anticipate(PROMPT, 4)
    assert result.status is AnticipationStatus.PARTIAL and not result.fallback and len(result.tasks) == 1


@pytest.mark.parametrize("status", [AnticipationStatus.PARSE_FAILURE, AnticipationStatus.PARTIAL,
                                    AnticipationStatus.ERROR])
def test_every_answer_without_a_task_falls_back_with_one_warning(status: AnticipationStatus) -> None:
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        result = FallbackAnticipator(Fixed(status), StubOffline()).anticipate(PROMPT, 4)
    assert result.fallback and result.status is AnticipationStatus.FALLBACK and len(result.tasks) == 4
    assert [type(w.message) for w in caught] == [AnticipationFallbackWarning]
    assert f"fixed {status.value}" in str(caught[0].message)


def test_fallback_on_is_configurable_and_exceptions_are_errors() -> None:
    both = FallbackAnticipator(
        Fixed(AnticipationStatus.PARSE_FAILURE), StubOffline(), fallback_on=["error", "parse_failure"]
    )
    with pytest.warns(AnticipationFallbackWarning):
        assert both.anticipate(PROMPT, 4).fallback_reason == "fixed parse_failure"
    with pytest.warns(AnticipationFallbackWarning) as caught:
        result = FallbackAnticipator(Raising(), StubOffline()).anticipate(PROMPT, 2)
    assert result.status is AnticipationStatus.FALLBACK and len(result.tasks) == 2
    assert "Raising raised RuntimeError" in (result.fallback_reason or "")
    assert SECRET not in (result.fallback_reason or "") and SECRET not in str(caught[0].message)


def test_failed_secondary_keeps_its_status() -> None:
    with pytest.warns(AnticipationFallbackWarning):
        result = FallbackAnticipator(Raising(), Fixed(AnticipationStatus.ERROR)).anticipate(PROMPT, 4)
    assert result.status is AnticipationStatus.ERROR and result.fallback


def test_bad_k_is_the_callers_mistake() -> None:
    with pytest.raises(ValueError, match="k"):
        FallbackAnticipator(Raising(), StubOffline()).anticipate(PROMPT, 0)
    with pytest.raises(ValueError, match="k"):
        ClaudeAnticipator(resolve).anticipate(PROMPT, 0)


# ----------------------------------------------------------------------------------------------- contract


def test_config_validation_fires() -> None:
    for bad in (
        {"max_tokens": 0},
        {"temperature": 2.0},
        {"timeout_s": 0},
        {"max_retries": -1},
        {"model": ""},
        {"base_url": "api.anthropic.com"},
        {"base_url": "http://[::1"},
        {"base_url": "http://host:port"},
    ):
        with pytest.raises(ValueError, match="ClaudeConfig"):
            ClaudeConfig(**bad)  # type: ignore[arg-type]
    assert ClaudeConfig() == ClaudeConfig("claude-sonnet-4-5", 512, None, 30.0, 2, None, 1)


def test_temperature_is_sent_only_when_set() -> None:
    rejected = ErrorReply(400, "invalid_request_error", "temperature: Extra inputs are not permitted")
    with fake_anthropic(Reply(tasks_json(*FOUR)), rejected) as server:
        ok = make(server.base_url, temperature=0.0).anticipate(PROMPT, 4)
        bad = make(server.base_url, temperature=0.5).anticipate(PROMPT, 4)
    assert ok.status is AnticipationStatus.OK and server.requests[0].body["temperature"] == 0.0
    assert bad.status is AnticipationStatus.ERROR and "ClaudeConfig.temperature=None" in (bad.message or "")


def test_anticipators_satisfy_the_protocol_and_hide_the_key() -> None:
    primary = ClaudeAnticipator(resolve, api_key=SECRET)
    assert isinstance(primary, Anticipator)
    assert isinstance(FallbackAnticipator(primary, StubOffline()), Anticipator)
    assert SECRET not in repr(primary) and SECRET not in repr(vars(primary).get("config"))


def test_importing_the_package_does_not_import_anthropic() -> None:
    code = (
        "import sys, dataplan_agent.anticipation.claude, dataplan_agent.anticipation.fallback, "
        "dataplan_agent.anticipation.replay, dataplan_agent.anticipation.scoring; "
        "assert 'anthropic' not in sys.modules, 'anthropic imported eagerly'"
    )
    subprocess.run([sys.executable, "-c", code], check=True)


@pytest.mark.parametrize("module", [claude, fallback])
def test_public_names_resolve(module: object) -> None:
    for name in module.__all__:  # type: ignore[attr-defined]
        assert hasattr(module, name), name


def test_plain_http_to_another_host_warns_about_the_key() -> None:
    import warnings as _w

    from dataplan_agent.anticipation.claude import ClaudeConfig

    with _w.catch_warnings():
        _w.simplefilter("error")
        ClaudeConfig(base_url="http://127.0.0.1:8080")  # local test servers are fine
    with pytest.warns(UserWarning, match="unencrypted"):
        ClaudeConfig(base_url="http://models.example.org")
