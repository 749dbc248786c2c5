"""trials.csv survives crashes: a torn last row is dropped with a warning and its trial re-run; never a lost trial."""

from __future__ import annotations

import csv
import warnings
from dataclasses import dataclass
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from dataplan_agent.bench.records import TornRowWarning, TrialLog, encode_row, read_rows


@dataclass(frozen=True)
class Row:
    trial: int
    tasks: str
    value: float | None
    note: str
    seed: int
    env_version: str
    git_revision: str


KEY = ("trial", "seed")
text = st.text(st.characters(codec="utf-8", exclude_categories=("Cs",)), max_size=12)


def _row(i: int, tasks: str, note: str, value: float | None) -> Row:
    return Row(i, tasks, value, note, 0, "0.1.0", "abc123")


def _run(path: Path, rows: list[Row]) -> list[int]:
    """What a resumed benchmark does: open the log, run (append) the trials not yet in it; returns those run."""
    log = TrialLog(path, Row, KEY)
    ran = []
    for r in rows:
        if not log.has(trial=r.trial, seed=r.seed):
            log.append(r)
            ran.append(r.trial)
    return ran


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(n=st.integers(1, 6), tasks=st.lists(text, min_size=6, max_size=6), notes=st.lists(text, min_size=6, max_size=6),
       values=st.lists(st.none() | st.floats(allow_nan=False, allow_infinity=False), min_size=6, max_size=6),
       cut=st.integers(0, 10_000), garbage=st.binary(max_size=20))
def test_a_torn_last_row_is_dropped_and_rerun_never_lost(tmp_path_factory: pytest.TempPathFactory, n: int,
                                                          tasks: list[str], notes: list[str],
                                                          values: list[float | None], cut: int,
                                                          garbage: bytes) -> None:
    path = tmp_path_factory.mktemp("t") / "trials.csv"
    rows = [_row(i, tasks[i], notes[i], values[i]) for i in range(n)]
    _run(path, rows)
    whole = path.read_bytes()
    assert len(read_rows(path)) == n
    # a crash while appending the last row: the file ends somewhere inside that row's bytes
    last = encode_row([str(v) for v in (rows[-1].trial,)])  # (only its length matters below)
    start = whole.rfind(b"\n", 0, len(whole) - 1) + 1
    keep = start + cut % max(1, len(whole) - start)  # strictly inside the last line (or at its start)
    torn = whole[:keep] + (garbage.replace(b"\n", b"") if keep > start else b"")
    path.write_bytes(torn)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        ran = _run(path, rows)
    torn_line = torn != whole[:start]
    assert any(issubclass(w.category, TornRowWarning) for w in caught) == torn_line, (torn, ran, last)
    assert ran == [n - 1]  # exactly the torn trial is run again, nothing else
    got = read_rows(path)
    assert [int(r["trial"]) for r in got] == list(range(n))  # every trial once, in order
    assert path.read_bytes() == whole  # identical to the file that never crashed


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(cut=st.integers(0, 200))
def test_a_torn_header_starts_the_file_again(tmp_path_factory: pytest.TempPathFactory, cut: int) -> None:
    path = tmp_path_factory.mktemp("h") / "trials.csv"
    rows = [_row(i, "a; b", "x", 1.5) for i in range(3)]
    _run(path, rows)
    whole = path.read_bytes()
    header_end = whole.index(b"\n") + 1
    path.write_bytes(whole[:cut % header_end])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", TornRowWarning)
        assert _run(path, rows) == [0, 1, 2]
    assert path.read_bytes() == whole


def test_the_warning_names_the_file_and_what_was_dropped(tmp_path: Path) -> None:
    path = tmp_path / "trials.csv"
    _run(path, [_row(0, "a", "b", 1.0), _row(1, "c", "d", 2.0)])
    path.write_bytes(path.read_bytes()[:-9])
    with pytest.warns(TornRowWarning, match=r"trials\.csv: dropped an unterminated last line of \d+ bytes"):
        log = TrialLog(path, Row, KEY)
    assert log.has(trial=0, seed=0) and not log.has(trial=1, seed=0)


def test_a_last_line_with_too_few_cells_is_dropped(tmp_path: Path) -> None:
    path = tmp_path / "trials.csv"
    _run(path, [_row(0, "a", "b", 1.0)])
    with path.open("a", newline="") as handle:
        csv.writer(handle).writerow(["1", "c"])  # a complete line, but not a whole row
    with pytest.warns(TornRowWarning, match="2 cells instead of 7"):
        assert _run(path, [_row(0, "a", "b", 1.0), _row(1, "c", "d", 2.0)]) == [1]
    assert [r["trial"] for r in read_rows(path)] == ["0", "1"]


def test_rows_are_appended_as_single_whole_lines(tmp_path: Path) -> None:
    path = tmp_path / "trials.csv"
    log = TrialLog(path, Row, KEY)
    log.append(_row(0, 'quote " and, comma', "é", None))
    data = path.read_bytes()
    assert data.count(b"\r\n") == 2 and data.endswith(b"\r\n")
    assert read_rows(path)[0]["tasks"] == 'quote " and, comma' and read_rows(path)[0]["value"] == ""


def test_a_file_of_another_benchmark_is_refused_and_left_untouched(tmp_path: Path) -> None:
    path = tmp_path / "trials.csv"
    path.write_bytes(b"a,b\r\n1,2\r\n3")  # even its torn last line is not "repaired"
    with pytest.raises(ValueError, match="another header"):
        TrialLog(path, Row, KEY)
    assert path.read_bytes() == b"a,b\r\n1,2\r\n3"
