"""Property-based fuzzing of untrusted inputs: household files, recordings, env options and the CLI.

Every generated input ends in one of two ways: it is accepted (a valid value, or a recovery such as a
skipped torn line), or it is rejected with ONE clear line of the documented error type. Never another
exception, never a traceback on the CLI, never a hang (Hypothesis' deadline bounds each example).
The table of bad-input classes and how each is handled is ``docs/bad-inputs.md``.
"""

from __future__ import annotations

import copy
import json
import math
import tomllib
import warnings
from pathlib import Path
from typing import Any

import pytest
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st

from dataplan_agent.anticipation.replay import Recording, RecordingStore
from dataplan_env import paths
from dataplan_env.env.config import EnvConfig
from dataplan_env.household import Household, HouseholdError, load_household, parse_household

with open(paths.household_path("household-1"), "rb") as _f:
    BASE: dict[str, Any] = tomllib.load(_f)


def _paths(value: Any, prefix: tuple[Any, ...] = ()) -> list[tuple[Any, ...]]:
    out: list[tuple[Any, ...]] = []
    items = value.items() if isinstance(value, dict) else enumerate(value) if isinstance(value, list) else ()
    for key, child in items:
        out.append((*prefix, key))
        out.extend(_paths(child, (*prefix, key)))
    return out


PATHS = _paths(BASE)
# TOML values: what a household file can contain, including the nasty ones
SCALARS = st.one_of(
    st.integers(min_value=-(10**20), max_value=10**20), st.booleans(), st.text(max_size=30),
    st.floats(allow_nan=True, allow_infinity=True), st.sampled_from(["kitchen", "fridge", "egg", "07:30", "h1-evening"]),
)
VALUES = st.recursive(SCALARS, lambda inner: st.one_of(st.lists(inner, max_size=4),
                                                        st.dictionaries(st.text(max_size=8), inner, max_size=3)),
                      max_leaves=8)


def _one_line_error(exc: BaseException, source: str) -> None:
    message = str(exc)
    assert "\n" not in message and message.startswith(f"{source}: "), message
    assert len(message) < 4000


@settings(max_examples=120, deadline=5000, suppress_health_check=[HealthCheck.too_slow])
@given(st.data())
def test_mutated_household_files_load_or_fail_with_one_line(data: st.DataObject) -> None:
    doc = copy.deepcopy(BASE)
    for _ in range(data.draw(st.integers(1, 3), label="mutations")):
        path = data.draw(st.sampled_from(PATHS), label="path")
        parent: Any = doc
        try:
            for key in path[:-1]:
                parent = parent[key]
            if data.draw(st.booleans(), label="delete"):
                del parent[path[-1]]
            else:
                parent[path[-1]] = data.draw(VALUES, label="value")
        except (KeyError, IndexError, TypeError):
            continue  # an earlier mutation removed or replaced the parent
    try:
        household = parse_household(doc, source="fuzz.toml")
    except HouseholdError as exc:
        _one_line_error(exc, "fuzz.toml")
    else:
        assert isinstance(household, Household)
        for p in household.places:  # accepted values are typed and finite
            assert all(math.isfinite(v) for v in (*p.center, *p.size))


@settings(max_examples=40, deadline=5000)
@given(st.sampled_from(["objects", "places", "containers", "doors", "obstacles", "scenarios", "routines"]),
       st.integers(min_value=1, max_value=400))
def test_tables_past_their_limit_are_rejected_by_name(table: str, extra: int) -> None:
    doc = copy.deepcopy(BASE)
    entries = doc.setdefault(table, [])
    template = entries[0] if entries else {"name": "box", "room": "kitchen", "center": [1.0, 5.0], "size": [0.1, 0.1]}
    limit = {"objects": 200, "containers": 200, "places": 80, "doors": 16, "obstacles": 50, "scenarios": 100,
             "routines": 20}[table]
    entries.extend(copy.deepcopy(template) for _ in range(limit + extra))
    with pytest.raises(HouseholdError) as info:
        parse_household(doc, source="big.toml")
    _one_line_error(info.value, "big.toml")
    assert "limit" in str(info.value)


@settings(max_examples=40, deadline=5000)
@given(st.binary(max_size=2000) | st.builds(lambda n: Path(paths.household_path("household-1")).read_bytes()[:n],
                                             st.integers(0, 30_000)))
def test_household_bytes_on_disk_load_or_fail_with_one_line(tmp_path_factory: pytest.TempPathFactory,
                                                            raw: bytes) -> None:
    path = tmp_path_factory.mktemp("house") / "house.toml"
    path.write_bytes(raw)
    try:
        load_household(path)
    except HouseholdError as exc:
        assert "\n" not in str(exc) and "house.toml" in str(exc)


def _recording_line() -> str:
    return Recording(key="0" * 64, model="claude-test", system="s", user="u", k=4,
                     responses=('{"tasks": ["wash the dishes"]}',), attempt_s=(0.1,)).to_json()


@settings(max_examples=150, deadline=5000, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(st.data())
def test_corrupted_recordings_load_skip_or_name_the_file(tmp_path: Path, data: st.DataObject) -> None:
    good = _recording_line().encode()
    kind = data.draw(st.sampled_from(["truncate", "flip", "bytes", "json", "append"]), label="kind")
    if kind == "truncate":
        blob = good + b"\n" + good[: data.draw(st.integers(0, len(good)))]
    elif kind == "flip":
        at = data.draw(st.integers(0, len(good) - 1))
        blob = good[:at] + bytes([good[at] ^ data.draw(st.integers(1, 255))]) + good[at + 1:] + b"\n"
    elif kind == "bytes":
        blob = data.draw(st.binary(max_size=500))
    elif kind == "json":
        record = json.loads(good)
        record[data.draw(st.sampled_from(sorted(record)))] = data.draw(VALUES)
        blob = json.dumps(record).encode() + b"\n"
    else:
        blob = good + b"\n" + data.draw(st.text(max_size=200)).encode() + b"\n" + good + b"\n"
    store = RecordingStore(tmp_path / "rec")
    path = store.path_for("0" * 64)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_bytes(blob)
    with warnings.catch_warnings(record=True):
        warnings.simplefilter("always")
        try:
            recordings = store.load("0" * 64)
        except ValueError as exc:
            assert str(path) in str(exc) and "\n" not in str(exc)
        else:
            assert all(isinstance(r, Recording) for r in recordings)


OPTION_VALUES = st.one_of(VALUES, st.none(), st.sampled_from([
    ["serve_drink/juice"], ("serve_drink/juice",), [(10.0, "hi", ["decorate"])], {"robot": "sofa"}, 0, 1, 3600.0,
]))


@settings(max_examples=200, deadline=2000)
@given(st.dictionaries(st.sampled_from(["tasks", "setting", "max_time", "max_cycles", "pickup_failures",
                                        "pickup_failure_prob", "interrupts", "illegal_action", "time_cost",
                                        "starts", "wait_s", "scenario", "household", "sim"]),
                       OPTION_VALUES, max_size=3))
@example({"sim": "\n"})  # found by this test in CI: the value was quoted raw, the message broke in two
@example({"starts": {"dog\n": "sofa"}})
def test_env_options_are_accepted_or_rejected_with_one_clear_line(options: dict[str, Any]) -> None:
    try:
        EnvConfig(**options)
    except ValueError as exc:  # OptionError is a ValueError (and a TypeError)
        assert "\n" not in str(exc) and str(exc)


CLI_VALUES = st.one_of(st.text(max_size=20), st.sampled_from(
    ["household-1", "household-2", "h1-evening", "h2-guests", "/nonexistent.toml", "-1", "0", "nan", "1e309",
     "serve_drink/juice", "decorate", "x" * 300]))


@settings(max_examples=30, deadline=20_000, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(st.sampled_from(["tasks", "scenarios", "anticipate"]), st.lists(CLI_VALUES, min_size=1, max_size=2))
def test_the_cli_never_shows_a_traceback(capsys: pytest.CaptureFixture[str], command: str,
                                         values: list[str]) -> None:
    from dataplan_agent.cli import main

    options = {"tasks": ["--household"], "scenarios": ["--household", "--kind"],
               "anticipate": ["--scenario", "--k", "--household", "--utterance"]}[command]
    argv = [command]
    for option, value in zip(options, values, strict=False):
        argv += [option, value]
    if command == "anticipate" and "--scenario" not in argv:
        argv += ["--scenario", "h1-evening"]
    try:
        code = main(argv)
    except SystemExit as exc:  # argparse usage errors: exit 2 with its usage text
        code = exc.code
    err = capsys.readouterr().err
    assert "Traceback" not in err and "internal error" not in err, (argv, err)
    assert code in (0, 1, 2), (argv, code, err)


SAME_KEY = {path: [q for q in PATHS if q[-1] == path[-1] and q != path] for path in PATHS}
SWAPPABLE = [p for p in PATHS if SAME_KEY[p]]


def _get(doc: Any, path: tuple[Any, ...]) -> Any:
    for key in path:
        doc = doc[key]
    return doc


@settings(max_examples=25, deadline=30_000, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(st.data())
def test_plausible_edits_of_a_household_file_never_crash_the_cli(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], data: st.DataObject
) -> None:
    """A value swapped for another entry's value of the same field (an object moved to another place,
    a scenario's task list from another scenario): loaded or rejected, and `dataplan tasks` works."""
    from toml_text import dumps

    from dataplan_agent.cli import main

    doc = copy.deepcopy(BASE)
    for _ in range(data.draw(st.integers(1, 2), label="edits")):
        path = data.draw(st.sampled_from(SWAPPABLE), label="path")
        source = data.draw(st.sampled_from(SAME_KEY[path]), label="from")
        try:
            _get(doc, path[:-1])[path[-1]] = copy.deepcopy(_get(BASE, source))
        except (KeyError, IndexError, TypeError):
            continue
    house = tmp_path / "edited.toml"
    house.write_text(dumps(doc), encoding="utf-8")
    code = main(["tasks", "--household", str(house), "--json"])
    err = capsys.readouterr().err
    assert "Traceback" not in err and "internal error" not in err, err
    assert code == 0 or (code == 2 and err.count("\n") == 1 and err.startswith("dataplan: error: ")), (code, err)
