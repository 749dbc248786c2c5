"""Tests of dataplan_agent.anticipation.replay: the recording store, recording live calls and replaying them."""

from __future__ import annotations

import hashlib
import json
from dataclasses import replace
from pathlib import Path

import pytest
from fake_anthropic import ErrorReply, Reply, fake_anthropic

from dataplan_agent.anticipation import replay
from dataplan_agent.anticipation.base import AnticipationStatus, Anticipator, Prompt, TaskRef
from dataplan_agent.anticipation.claude import ClaudeAnticipator, ClaudeConfig
from dataplan_agent.anticipation.replay import Recording, RecordingStore, ReplayAnticipator, prompt_key

SECRET = "sk-ant-test-SECRET-replay-0123456789"
NAMES = ["prepare food", "serve a drink", "clean the room", "wash the dishes", "take medicine"]
CATALOGUE = {name: TaskRef(name, (), name) for name in NAMES}
PROMPT = Prompt("You anticipate tasks.", "Next 2 tasks?", "morning")
OTHER = Prompt("You anticipate tasks.", "Next 2 tasks, evening?", "evening")


def resolve(text: str) -> TaskRef | None:
    return CATALOGUE.get(text.strip().lower())


def answer(*names: str) -> str:
    return json.dumps({"tasks": list(names)})


def recording(prompt: Prompt, *responses: str, model: str = "claude-test") -> Recording:
    return Recording.of(prompt, model, 2, responses, [0.5] * len(responses))


def test_prompt_key_is_sha256_of_model_system_user() -> None:
    expected = hashlib.sha256(json.dumps(["m", "sys", "usr"], separators=(",", ":")).encode()).hexdigest()
    assert prompt_key("m", "sys", "usr") == expected
    assert prompt_key("m", "sys", "usr") != prompt_key("m2", "sys", "usr") != prompt_key("m", "sysusr", "")
    assert prompt_key("m", "é", "中") == prompt_key("m", "é", "中")


def test_store_round_trip_and_layout(tmp_path: Path) -> None:
    store = RecordingStore(tmp_path / "rec")
    assert store.keys() == [] and store.load(prompt_key("m", "a", "b")) == ()
    first = recording(PROMPT, answer("prepare food", "clean the room"))
    assert store.record(first) == 0
    assert store.record(recording(PROMPT, "junk", answer("take medicine", "serve a drink"))) == 1
    assert store.keys() == [first.key]
    path = store.path_for(first.key)
    assert path == tmp_path / "rec" / f"{first.key}.jsonl"
    assert len(path.read_text(encoding="utf-8").splitlines()) == 2
    loaded = store.load(first.key)
    assert loaded[0] == first and loaded[1].responses == ("junk", answer("take medicine", "serve a drink"))
    assert loaded[0].scenario_id == "morning" and loaded[0].attempt_s == (0.5,)


def test_bad_store_contents_name_file_and_line(tmp_path: Path) -> None:
    store = RecordingStore(tmp_path)
    rec = recording(PROMPT, answer("prepare food"))
    store.record(rec)
    with store.path_for(rec.key).open("a", encoding="utf-8") as handle:
        handle.write('{"schema": 1, "key": "x"}\n')
    with pytest.raises(ValueError, match=r"\.jsonl:2: bad recording .*fix or delete that line"):
        store.load(rec.key)
    with pytest.raises(ValueError, match="sha256"):
        store.path_for("../../etc/passwd")


def test_replay_in_order_by_repetition(tmp_path: Path) -> None:
    store = RecordingStore(tmp_path)
    store.record(recording(PROMPT, answer("prepare food", "clean the room")))
    store.record(recording(PROMPT, answer("take medicine", "wash the dishes")))
    store.record(recording(OTHER, answer("serve a drink", "clean the room")))
    replayer = ReplayAnticipator(store, resolve, model="claude-test")
    assert isinstance(replayer, Anticipator)
    first, other, second = (replayer.anticipate(p, 2) for p in (PROMPT, OTHER, PROMPT))
    assert [t.instance for t in first.tasks] == ["prepare food", "clean the room"]
    assert [t.instance for t in second.tasks] == ["take medicine", "wash the dishes"]
    assert [t.instance for t in other.tasks] == ["serve a drink", "clean the room"]
    assert first.status is AnticipationStatus.OK and first.model == "claude-test"
    assert first.timings.per_attempt_s == (0.5,)
    exhausted = replayer.anticipate(PROMPT, 2)
    assert exhausted.status is AnticipationStatus.ERROR
    assert "has 2 recording(s) but repetition 2 was requested" in (exhausted.message or "")
    replayer.reset()
    assert replayer.anticipate(PROMPT, 2).tasks == first.tasks
    assert replayer.anticipate_repetition(PROMPT, 2, 1).tasks == second.tasks


def test_replay_cycles_when_asked(tmp_path: Path) -> None:
    store = RecordingStore(tmp_path)
    store.record(recording(PROMPT, answer("prepare food", "clean the room")))
    replayer = ReplayAnticipator(store, resolve, model="claude-test", cycle=True)
    assert all(replayer.anticipate(PROMPT, 2).status is AnticipationStatus.OK for _ in range(3))


def test_missing_recording_is_an_error_that_names_the_fix(tmp_path: Path) -> None:
    replayer = ReplayAnticipator(RecordingStore(tmp_path), resolve)
    result = replayer.anticipate(PROMPT, 2)
    key = prompt_key("claude-sonnet-4-5", PROMPT.system, PROMPT.user)
    assert result.status is AnticipationStatus.ERROR and result.tasks == ()
    assert f"no recording for prompt {key}; record one with --llm claude" in (result.message or "")


def test_replay_runs_the_recorded_reask(tmp_path: Path) -> None:
    store = RecordingStore(tmp_path)
    store.record(recording(PROMPT, "hmm, not sure", answer("prepare food", "fly a kite", "clean the room")))
    result = ReplayAnticipator(store, resolve, model="claude-test").anticipate(PROMPT, 2)
    assert result.status is AnticipationStatus.OK and result.attempts == 2
    assert result.hallucinations == ("fly a kite",)
    assert result.responses[0] == "hmm, not sure"


def test_live_calls_are_recorded_and_replay_identically(tmp_path: Path) -> None:
    store = RecordingStore(tmp_path / "recordings")
    behaviours = [
        Reply(answer("prepare food", "clean the room")),  # repetition 0: first try
        Reply("I am not sure."),  # repetition 1: needs the re-ask
        Reply(answer("take medicine", "fly a kite", "wash the dishes")),
        ErrorReply(500),  # repetition 2 fails: not recorded
    ]
    config = ClaudeConfig(model="claude-test", max_retries=0, timeout_s=5.0)
    with fake_anthropic(*behaviours) as server:
        live = ClaudeAnticipator(
            resolve, replace(config, base_url=server.base_url), api_key=SECRET, recorder=store
        )
        live_results = [live.anticipate(PROMPT, 2) for _ in range(3)]
    assert [r.status for r in live_results] == [
        AnticipationStatus.OK,
        AnticipationStatus.OK,
        AnticipationStatus.ERROR,
    ]
    key = prompt_key("claude-test", PROMPT.system, PROMPT.user)
    assert store.count(key) == 2
    replayer = ReplayAnticipator(store, resolve, model="claude-test")
    for live_result in live_results[:2]:
        replayed = replayer.anticipate(PROMPT, 2)
        assert (
            replayed.tasks,
            replayed.hallucinations,
            replayed.status,
            replayed.responses,
            replayed.attempts,
        ) == (
            live_result.tasks,
            live_result.hallucinations,
            live_result.status,
            live_result.responses,
            live_result.attempts,
        )
    for path in (tmp_path / "recordings").iterdir():
        assert SECRET not in path.read_text(encoding="utf-8")


def test_public_names_resolve() -> None:
    for name in replay.__all__:
        assert hasattr(replay, name), name
