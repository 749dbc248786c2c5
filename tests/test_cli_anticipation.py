"""`dataplan scenarios`, `dataplan anticipate` and `dataplan bench h1`, run through `cli.main`."""

from __future__ import annotations

import csv
import json
import re
from pathlib import Path

import pytest
from fake_anthropic import Reply, fake_anthropic

from dataplan_agent.cli import main

SECRET = "sk-ant-test-SECRET-cli-0123456789"
SUMMARY_COLUMNS = [
    "mode",
    "n",
    "mean_overlap",
    "overlap_ge_50",
    "overlap_ge_75",
    "parse_failures",
    "hallucinations",
]


@pytest.fixture(autouse=True)
def _isolated(monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> None:
    monkeypatch.delenv("ANTHROPIC_API_KEY", raising=False)
    monkeypatch.delenv("ANTHROPIC_BASE_URL", raising=False)
    monkeypatch.setenv("DATAPLAN_RECORDINGS", str(tmp_path / "default-recordings"))


def run(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def run_json(capsys: pytest.CaptureFixture[str], *argv: str) -> object:
    code, out, err = run(capsys, *argv, "--json")
    assert code == 0, err
    return json.loads(out)


def read_csv(path: Path) -> list[dict[str, str]]:
    with path.open(newline="", encoding="utf-8") as handle:
        return list(csv.DictReader(handle))


# ----------------------------------------------------------------------------------------------- scenarios


def test_scenarios_json_lists_both_households_and_kinds(capsys: pytest.CaptureFixture[str]) -> None:
    rows = run_json(capsys, "scenarios")
    assert isinstance(rows, list) and all({"id", "kind"} <= set(r) for r in rows)
    assert {r["household"] for r in rows} == {"household-1", "household-2"}
    assert {r["kind"] for r in rows} == {"anticipation", "preference-change"}
    only = run_json(capsys, "scenarios", "--household", "household-2", "--kind", "preference-change")
    assert only and all(r["household"] == "household-2" and r["kind"] == "preference-change" for r in only)
    code, out, _ = run(capsys, "scenarios")
    assert code == 0 and "h1-evening" in out and "h2-guests" in out


def test_scenarios_unknown_household_exits_2(capsys: pytest.CaptureFixture[str]) -> None:
    code, _, err = run(capsys, "scenarios", "--household", "household-9")
    assert code == 2 and "household-1" in err


# ----------------------------------------------------------------------------------------------- anticipate


def test_anticipate_offline_json(capsys: pytest.CaptureFixture[str]) -> None:
    first = run_json(capsys, "anticipate", "--scenario", "h1-evening")
    assert isinstance(first, dict)
    assert {"tasks", "hallucinations", "status", "model", "fallback"} <= set(first)
    assert first["status"] == "ok" and first["model"] == "offline" and first["fallback"] is False
    assert len(first["tasks"]) == 4 and first["household"] == "household-1"
    assert run_json(capsys, "anticipate", "--household", "household-1", "--scenario", "h1-evening") == first
    three = run_json(capsys, "anticipate", "--scenario", "h2-lunch", "--k", "3", "--prompting", "cot")
    assert isinstance(three, dict) and len(three["tasks"]) == 3


def test_anticipate_text_and_reanticipation(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(capsys, "anticipate", "--scenario", "h1-guests")
    assert code == 0 and "decorate" in out and "hallucinations: none" in out
    adhoc = run_json(
        capsys, "anticipate", "--scenario", "h1-evening", "--utterance", "Guests are coming over"
    )
    assert isinstance(adhoc, dict) and "decorate" in adhoc["tasks"]
    assert adhoc["scenario"] == "h1-evening+utterance:Guests are coming over"


@pytest.mark.parametrize(
    ("argv", "needle"),
    [
        (["--scenario", "h1-evenin"], "Did you mean 'h1-evening'"),
        (
            ["--scenario", "h1-evening", "--household", "household-2"],
            "household-2 has no scenario 'h1-evening'",
        ),
        (["--scenario", "h1-evening", "--household", "nowhere"], "unknown household 'nowhere'"),
    ],
)
def test_anticipate_bad_input_exits_2(
    capsys: pytest.CaptureFixture[str], argv: list[str], needle: str
) -> None:
    code, out, err = run(capsys, "anticipate", *argv)
    assert code == 2 and needle in err and out == ""


def test_claude_without_a_key_falls_back_to_offline(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    offline = run_json(capsys, "anticipate", "--scenario", "h2-evening")
    code, out, err = run(
        capsys,
        "anticipate",
        "--scenario",
        "h2-evening",
        "--llm",
        "claude",
        "--json",
        "--recordings",
        str(tmp_path / "rec"),
    )
    result = json.loads(out)
    assert code == 0 and result["fallback"] is True and result["status"] == "fallback"
    assert isinstance(offline, dict) and result["tasks"] == offline["tasks"] and result["model"] == "offline"
    assert "ANTHROPIC_API_KEY" in result["fallback_reason"] and "warning" in err
    assert not (tmp_path / "rec").exists()  # nothing to record


def test_claude_via_fake_server_records_and_replay_replays_offline(
    capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    monkeypatch.setenv("ANTHROPIC_API_KEY", SECRET)
    rec = tmp_path / "rec"
    reply = (
        'Thinking...\n{"tasks": ["serve the food (dinner, pasta)", "wash the dishes", '
        '"fly to the moon", "prepare medicines", "charge the electronic devices"]}'
    )
    options = ["--scenario", "h1-evening", "--model", "claude-test", "--recordings", str(rec), "--json"]
    with fake_anthropic(Reply(reply)) as server:
        code, out, err = run(capsys, "anticipate", "--llm", "claude", "--base-url", server.base_url, *options)
        assert code == 0, err
        request = server.requests[0].body
    live = json.loads(out)
    assert live["fallback"] is False and live["model"] == "claude-test" and live["status"] == "ok"
    assert live["tasks"] == ["serve_food/dinner/pasta", "wash_dishes", "prepare_medicines", "charge_devices"]
    assert live["hallucinations"] == ["fly to the moon"]
    assert "task-anticipation module" in request["system"]
    assert "Prior observations" in request["messages"][0]["content"]
    files = list(rec.glob("*.jsonl"))
    assert len(files) == 1 and SECRET not in files[0].read_text(encoding="utf-8")

    monkeypatch.delenv("ANTHROPIC_API_KEY")
    code, out, err = run(capsys, "anticipate", "--llm", "replay", *options)
    assert code == 0, err
    assert json.loads(out) == live
    code, out, err = run(capsys, "anticipate", "--llm", "replay", *options[:-1], "--prompting", "cot")
    assert code == 1 and "no recording" in out  # another prompt was never recorded


# ----------------------------------------------------------------------------------------------- bench h1


def test_bench_h1_offline_writes_csvs_and_prints_the_table(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    out_dir = tmp_path / "h1"
    code, out, err = run(capsys, "bench", "h1", "--llm", "offline", "--out", str(out_dir))
    assert code == 0, err
    summary = read_csv(out_dir / "summary.csv")
    assert [r["mode"] for r in summary] == ["top4", "per_respondent"]
    assert all(c in summary[0] for c in SUMMARY_COLUMNS)
    assert summary[0]["n"] == "10" and summary[0]["parse_failures"] == "0"
    trials = read_csv(out_dir / "trials.csv")
    assert len(trials) == 10 and {t["household"] for t in trials} == {"household-1", "household-2"}
    assert {t["ground_truth_source"] for t in trials} == {"authored"} and trials[0]["git_revision"]
    assert len(read_csv(out_dir / "responses.csv")) == 20
    by_household = read_csv(out_dir / "summary_by_household.csv")
    assert [r["household"] for r in by_household] == ["household-1", "household-2"]
    mean = float(summary[0]["mean_overlap"])
    assert re.search(rf"top4\s+10\s+{mean:.3f}", out) and "household-2" in out
    again = tmp_path / "again"
    assert main(["bench", "h1", "--out", str(again), "--prompting", "cot", "--repetitions", "2"]) == 0
    capsys.readouterr()
    twice = read_csv(again / "summary.csv")
    assert twice[0]["n"] == "20" and twice[0]["mean_overlap"] == summary[0]["mean_overlap"]  # deterministic


def test_bench_h1_preference_change(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    code, _, err = run(
        capsys,
        "bench",
        "h1",
        "--kind",
        "preference-change",
        "--household",
        "household-2",
        "--out",
        str(tmp_path),
    )
    assert code == 0, err
    trials = read_csv(tmp_path / "trials.csv")
    assert {t["kind"] for t in trials} == {"preference-change"} and {t["household"] for t in trials} == {
        "household-2"
    }
    assert "h2-guests" in {t["scenario"] for t in trials}


def test_bench_h1_claude_via_base_url_env_then_replay(
    capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    monkeypatch.setenv("ANTHROPIC_API_KEY", SECRET)
    rec = tmp_path / "rec"
    answer = json.dumps(
        {"tasks": ["wash the dishes", "do the laundry", "prepare medicines", "decorate the place"]}
    )
    common = [
        "--household",
        "household-1",
        "--repetitions",
        "2",
        "--model",
        "claude-test",
        "--recordings",
        str(rec),
    ]
    with fake_anthropic(default=Reply(answer)) as server:
        monkeypatch.setenv("ANTHROPIC_BASE_URL", server.base_url)
        code, _, err = run(capsys, "bench", "h1", "--llm", "claude", "--out", str(tmp_path / "live"), *common)
        assert code == 0, err
        assert len(server.requests) == 10
    monkeypatch.delenv("ANTHROPIC_BASE_URL")
    monkeypatch.delenv("ANTHROPIC_API_KEY")
    code, _, err = run(capsys, "bench", "h1", "--llm", "replay", "--out", str(tmp_path / "replay"), *common)
    assert code == 0, err
    live, replayed = read_csv(tmp_path / "live" / "trials.csv"), read_csv(tmp_path / "replay" / "trials.csv")
    assert [t["fallback"] for t in live] == ["False"] * 10 and {t["model"] for t in live} == {"claude-test"}
    strip = ("total_s",)
    assert [{k: v for k, v in t.items() if k not in strip and k != "llm"} for t in replayed] == [
        {k: v for k, v in t.items() if k not in strip and k != "llm"} for t in live
    ]
    assert (tmp_path / "live" / "summary.csv").read_text() == (
        tmp_path / "replay" / "summary.csv"
    ).read_text()


# ------------------------------------------------------------------------------------------ recorded responses


def write_responses(root: Path, marker: Path) -> tuple[Path, Path]:
    """Hand-made responses and ground truth; the figures are computed by hand in the test below."""
    responses = root / "responses"
    (responses / "s1").mkdir(parents=True)
    (responses / "h2-evening").mkdir()
    # s1/0: 3 valid tasks + 1 hallucination; s1/1: a numbered list; s1/2: no list at all (parse failure).
    (responses / "s1" / "0.txt").write_text(
        '{"tasks": ["wash the dishes", "decorate the place", "prepare medicines", "fly to the moon"]}'
    )
    (responses / "s1" / "1.txt").write_text(
        "Sure:\n1. Do the laundry\n2. Charge the electronic devices\n3. Wash the dishes\n4. Prepare medicines\n"
    )
    (responses / "s1" / "2.txt").write_text(f"__import__('pathlib').Path({str(marker)!r}).touch()")
    # h2-evening is a project scenario id: resolved in household-2, which has no juice (a hallucination).
    (responses / "h2-evening" / "0.txt").write_text(
        '["serve a drink (juice)", "wash the dishes", "throw away leftover food", "charge the electronic devices"]'
    )
    truth = {
        "s1": {
            "alice": ["wash the dishes", "do the laundry", "prepare medicines", "charge the devices"],
            "bob": ["wash dishes", "decorate the place", "throw away leftover food", "do the laundry"],
            "carol": [
                "wash the dishes",
                "serve a drink (coke)",
                "dust electronics",
                "set up the office table",
            ],
        },
        "h2-evening": {
            "dana": [
                "throw away leftover food",
                "wash the dishes",
                "put remaining food in the fridge",
                "charge the electronic devices",
            ],
        },
    }
    truth_file = root / "truth.json"
    truth_file.write_text(json.dumps(truth))
    return responses, truth_file


def test_bench_h1_scores_recorded_responses_as_computed_by_hand(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    marker = tmp_path / "evaluated"
    responses, truth = write_responses(tmp_path, marker)
    out_dir = tmp_path / "scores"
    code, out, err = run(
        capsys,
        "bench",
        "h1",
        "--responses",
        str(responses),
        "--ground-truth",
        str(truth),
        "--out",
        str(out_dir),
    )
    assert code == 0, err
    assert not marker.exists()  # model output is data, never code
    # s1 top 4: wash (3 respondents), laundry (2), then a tie of seven tasks named once, broken by first
    # appearance: medicines and charge (alice) beat decorate (bob).
    # top4 overlaps: s1/0 {wash, decorate, medicines} -> 2 (decorate lost the tie); s1/1 -> 4; s1/2 -> 0;
    # h2-evening {wash, throw, charge} (juice is a hallucination in household-2) -> 3.
    # n = 4, mean = 9/16, >=2: 3/4, >=3: 2/4.
    # per respondent: s1/0 vs alice 2, bob 2, carol 1; s1/1 vs alice 4, bob 2, carol 1; s1/2 0,0,0;
    # h2-evening vs dana 3. n = 10, mean = 15/40, >=2: 5/10, >=3: 2/10.
    summary = {r["mode"]: r for r in read_csv(out_dir / "summary.csv")}
    expected = {
        "top4": {"n": "4", "mean_overlap": "0.5625", "overlap_ge_50": "0.75", "overlap_ge_75": "0.5"},
        "per_respondent": {
            "n": "10",
            "mean_overlap": "0.375",
            "overlap_ge_50": "0.5",
            "overlap_ge_75": "0.2",
        },
    }
    for mode, figures in expected.items():
        assert {k: summary[mode][k] for k in figures} == figures, mode
        assert summary[mode]["parse_failures"] == "1" and summary[mode]["hallucinations"] == "2"
    rows = read_csv(out_dir / "responses.csv")
    top4 = [r for r in rows if r["mode"] == "top4"]
    s1_truth = {r["ground_truth"] for r in top4 if r["scenario"] == "s1"}
    assert s1_truth == {"wash_dishes; do_laundry; prepare_medicines; charge_devices"}
    hallucinated = {r["scenario"]: r["hallucinations"] for r in top4 if r["hallucinations"]}
    assert hallucinated == {"s1": "fly to the moon", "h2-evening": "serve a drink (juice)"}
    assert {r["status"] for r in top4 if r["scenario"] == "s1" and r["repetition"] == "2"} == {
        "parse_failure"
    }
    assert "0.562" in out and "per_respondent" in out


def test_bench_h1_responses_household_option_resolves_other_keys(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    (tmp_path / "r" / "x").mkdir(parents=True)
    (tmp_path / "r" / "x" / "0.txt").write_text('["serve a drink (juice)"]')
    (tmp_path / "t.json").write_text(json.dumps({"x": {"r1": ["serve a drink (juice)"]}}))
    args = ["bench", "h1", "--responses", str(tmp_path / "r"), "--ground-truth", str(tmp_path / "t.json")]
    assert run(capsys, *args, "--out", str(tmp_path / "o1"))[0] == 0
    one = {r["mode"]: r for r in read_csv(tmp_path / "o1" / "summary.csv")}
    assert one["top4"]["hallucinations"] == "0" and one["top4"]["mean_overlap"] == "0.25"
    code, _, err = run(capsys, *args, "--household", "household-2", "--out", str(tmp_path / "o2"))
    assert code == 0 and "not a task" in err  # juice is not a task of household-2: dropped from the truth
    two = {r["mode"]: r for r in read_csv(tmp_path / "o2" / "summary.csv")}
    assert two["top4"]["hallucinations"] == "1" and two["top4"]["mean_overlap"] == "0"


@pytest.mark.parametrize("problem", ["missing-truth", "no-dir", "bad-json", "half"])
def test_bench_h1_responses_bad_input_exits_2(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, problem: str
) -> None:
    responses, truth = write_responses(tmp_path, tmp_path / "marker")
    if problem == "missing-truth":
        truth.write_text(json.dumps({"s1": {"a": ["wash the dishes"]}}))
        args = ["--responses", str(responses), "--ground-truth", str(truth)]
    elif problem == "no-dir":
        args = ["--responses", str(tmp_path / "nothing"), "--ground-truth", str(truth)]
    elif problem == "bad-json":
        truth.write_text("{not json")
        args = ["--responses", str(responses), "--ground-truth", str(truth)]
    else:
        args = ["--responses", str(responses)]
    code, _, err = run(capsys, "bench", "h1", *args, "--out", str(tmp_path / "o"))
    assert code == 2 and err.startswith("dataplan: error:")


def test_no_module_evaluates_model_output() -> None:
    root = Path(__file__).resolve().parents[1]
    sources = [
        *sorted((root / "dataplan_agent" / "anticipation").glob("*.py")),
        root / "dataplan_agent" / "commands" / "anticipation.py",
        root / "benchmarks" / "h1.py",
    ]
    for path in sources:
        text = path.read_text(encoding="utf-8")
        assert not re.search(r"(?<![\w.])(eval|exec)\s*\(", text), path
        assert "pickle" not in text, path
