"""Every LLM failure mode ends the documented way: a fallback with one warning line, or a clear error.

Uses the real ``anthropic`` client against the local fake server (``tests/fake_anthropic.py``).
"""

from __future__ import annotations

import json
import warnings
from pathlib import Path

import pytest
from fake_anthropic import HELLO_WORLD, TRUNCATED_JSON, ErrorReply, RawReply, Reply, fake_anthropic

from dataplan_agent.anticipation import parse
from dataplan_agent.anticipation.base import (
    MAX_RESPONSE_CHARS,
    AnticipationStatus,
    redact_secrets,
    redact_url,
)
from dataplan_agent.anticipation.claude import ClaudeConfig
from dataplan_agent.anticipation.factory import make_anticipator
from dataplan_agent.anticipation.fallback import AnticipationFallbackWarning
from dataplan_agent.anticipation.prompts import build_prompt, scenario_context
from dataplan_agent.anticipation.replay import RecordingStore
from dataplan_agent.cli import main
from dataplan_env.household import load_household

SECRET = "sk-ant-test-SECRET-failures-0123456789"
URL_PASSWORD = "hunter2-url-password"


@pytest.fixture(autouse=True)
def _isolated(monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> None:
    monkeypatch.setenv("ANTHROPIC_API_KEY", SECRET)
    monkeypatch.delenv("ANTHROPIC_BASE_URL", raising=False)
    monkeypatch.setenv("DATAPLAN_RECORDINGS", str(tmp_path / "recordings"))


def prompt_for(scenario: str = "h1-evening"):  # type: ignore[no-untyped-def]
    h = load_household("household-1")
    context = scenario_context(h, scenario)
    return context.household, build_prompt(context)


def anticipate_via(base_url: str, tmp_path: Path, *, fallback: bool = True):  # type: ignore[no-untyped-def]
    household, prompt = prompt_for()
    config = ClaudeConfig(model="claude-test", base_url=base_url, timeout_s=5.0, max_retries=0)
    anticipator = make_anticipator(household, "claude", recordings_dir=tmp_path / "rec", config=config,
                                   fallback=fallback)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        result = anticipator.anticipate(prompt, 4)
    return result, [w for w in caught if issubclass(w.category, AnticipationFallbackWarning)]


@pytest.mark.parametrize(
    "replies",
    [
        [Reply("I cannot help with that."), Reply("Still no list, sorry.")],  # unparsable after the re-ask
        [Reply('{"tasks": ["fly to the moon"]}'), Reply('{"tasks": ["juggle"]}')],  # no valid task
        [ErrorReply(500)],
        [ErrorReply(401, error_type="authentication_error")],
        [TRUNCATED_JSON],
        [HELLO_WORLD],
        [RawReply(b"<html>proxy error</html>", content_type="text/html")],
    ],
    ids=["unparsable", "hallucinated", "http-500", "http-401", "truncated-json", "not-a-message", "html"],
)
def test_every_failure_falls_back_with_exactly_one_warning(replies: list[object], tmp_path: Path) -> None:
    with fake_anthropic(*replies, default=replies[-1]) as server:  # type: ignore[arg-type]
        result, fallbacks = anticipate_via(server.base_url, tmp_path)
    assert result.fallback and result.status is AnticipationStatus.FALLBACK and len(result.tasks) == 4
    assert len(fallbacks) == 1 and "fell back to OfflineAnticipator" in str(fallbacks[0].message)
    assert "\n" not in str(fallbacks[0].message) and SECRET not in str(fallbacks[0].message)


def test_an_8_mb_answer_is_cut_before_recording_and_replays_alike(tmp_path: Path) -> None:
    assert MAX_RESPONSE_CHARS == parse.MAX_CHARS + 1  # a cut answer is still "over the limit"
    huge = '{"tasks": ["wash the dishes", "prepare medicines"]}' + " " * 8_000_000
    with fake_anthropic(default=Reply(huge)) as server:
        result, _ = anticipate_via(server.base_url, tmp_path, fallback=False)
    assert result.status is AnticipationStatus.PARSE_FAILURE and "over the 20,000-character limit" in (
        result.message or "")
    assert len(result.raw_text) == MAX_RESPONSE_CHARS and all(len(r) == MAX_RESPONSE_CHARS for r in result.responses)
    files = list((tmp_path / "rec").glob("*.jsonl"))
    assert len(files) == 1 and files[0].stat().st_size < 3 * MAX_RESPONSE_CHARS + 60_000  # 2 attempts + prompt
    household, prompt = prompt_for()
    replay = make_anticipator(household, "replay", recordings_dir=tmp_path / "rec", model="claude-test")
    again = replay.anticipate(prompt, 4)
    assert (again.status, again.message, again.responses) == (result.status, result.message, result.responses)


def test_urls_with_credentials_are_redacted_everywhere() -> None:
    url = f"https://user:{URL_PASSWORD}@proxy.example/v1?api_key={SECRET}x&mode=1"
    assert URL_PASSWORD not in redact_url(url) and f"{SECRET}x" not in redact_url(url)
    assert redact_url(url) == "https://***@proxy.example/v1?api_key=***&mode=1"
    assert URL_PASSWORD not in redact_secrets(f"could not connect to {url}: refused")
    config = ClaudeConfig(base_url=f"https://user:{URL_PASSWORD}@proxy.example")
    assert URL_PASSWORD not in repr(config)
    with pytest.raises(ValueError) as info:
        ClaudeConfig(base_url=f"ftp://user:{URL_PASSWORD}@proxy.example")
    assert URL_PASSWORD not in str(info.value) and "***@proxy.example" in str(info.value)
    with pytest.raises(ValueError) as info:
        ClaudeConfig(base_url=f"https://user:{URL_PASSWORD}@proxy.example:notaport")
    assert URL_PASSWORD not in str(info.value)


def test_connection_failure_message_hides_url_credentials(tmp_path: Path) -> None:
    result, fallbacks = anticipate_via(f"http://user:{URL_PASSWORD}@127.0.0.1:9", tmp_path)
    assert result.fallback and len(fallbacks) == 1
    for text in (str(fallbacks[0].message), result.fallback_reason or ""):
        assert URL_PASSWORD not in text and SECRET not in text


def test_cli_prints_one_warning_line_in_its_format(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    with fake_anthropic(default=Reply("no idea")) as server:
        base = server.base_url.replace("http://", f"http://user:{URL_PASSWORD}@")
        code = main(["anticipate", "--scenario", "h1-evening", "--llm", "claude", "--base-url", base,
                     "--model", "claude-test", "--timeout", "5", "--recordings", str(tmp_path / "rec"), "--json"])
    out, err = capsys.readouterr()
    result = json.loads(out)
    assert code == 0 and result["fallback"] is True and result["status"] == "fallback"
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("dataplan: warning: task anticipation fell back")
    assert "UserWarning" not in err and URL_PASSWORD not in err + out


def test_bench_h1_claude_without_a_key_is_one_clear_error(
    capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    monkeypatch.delenv("ANTHROPIC_API_KEY")
    code = main(["bench", "h1", "--llm", "claude", "--out", str(tmp_path / "h1")])
    _, err = capsys.readouterr()
    assert code == 2 and err.count("\n") == 1 and "ANTHROPIC_API_KEY" in err
    assert not (tmp_path / "h1").exists()


# ------------------------------------------------------------------------------------------- recordings
def _recorded_store(tmp_path: Path) -> tuple[RecordingStore, Path]:
    with fake_anthropic(Reply('{"tasks": ["wash the dishes", "prepare medicines", "charge devices", '
                              '"serve the food"]}')) as server:
        anticipate_via(server.base_url, tmp_path, fallback=False)
    store = RecordingStore(tmp_path / "rec")
    (path,) = (tmp_path / "rec").glob("*.jsonl")
    return store, path


def test_invalid_utf8_recording_is_reported_with_its_path(tmp_path: Path) -> None:
    store, path = _recorded_store(tmp_path)
    path.write_bytes(b"\xff\xfe garbage\n")
    with pytest.raises(ValueError, match="not UTF-8") as info:
        store.load(path.stem)
    assert str(path) in str(info.value)


def test_torn_last_recording_is_skipped_and_repaired_on_the_next_write(tmp_path: Path) -> None:
    store, path = _recorded_store(tmp_path)
    good = path.read_text(encoding="utf-8")
    path.write_text(good + good[: len(good) // 2], encoding="utf-8")  # a second write cut off mid-line
    with pytest.warns(UserWarning, match="torn last recording"):
        (recording,) = store.load(path.stem)
    with pytest.warns(UserWarning, match="dropped a torn last recording"):
        assert store.record(recording) == 1
    lines = path.read_text(encoding="utf-8").splitlines()
    assert len(lines) == 2 and all(json.loads(line)["schema"] == 1 for line in lines)
    assert len(store.load(path.stem)) == 2


def test_bad_recording_line_in_the_middle_names_file_and_line(tmp_path: Path) -> None:
    store, path = _recorded_store(tmp_path)
    good = path.read_text(encoding="utf-8")
    path.write_text("[" * 100_000 + "\n" + good, encoding="utf-8")
    with pytest.raises(ValueError, match=r":1: bad recording") as info:
        store.load(path.stem)
    assert str(path) in str(info.value)
