"""The benchmark registry and protocol: what is registered and in which order, what the CLI and `bench all`
take from it, that a benchmark never looks a household up by name, and the worked example of
docs/benchmarks.md run end to end (its code block is the benchmark registered here)."""

from __future__ import annotations

import ast
import csv
import re
import subprocess
import sys
from pathlib import Path

import pytest

from dataplan_agent.bench import registry as registry_module
from dataplan_agent.bench import report as report_module
from dataplan_agent.bench import suite as suite_module
from dataplan_agent.bench.compare import compare_runs
from dataplan_agent.bench.protocol import Benchmark
from dataplan_agent.bench.registry import BENCHMARKS, Registry
from dataplan_agent.cli import build_parser, main
from dataplan_env.household import load_household

ROOT = Path(__file__).resolve().parents[1]
BENCH = ROOT / "dataplan_agent" / "bench"
LOOKUPS = frozenset({"load_household", "resolve_household", "household_names", "household_path"})
"""Functions that turn a household name (or the list of files) into a household."""


def household_lookups(source: str) -> list[str]:
    """``name (line N)`` of every call of a household look-up in ``source``."""
    out = []
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.Call):
            func = node.func
            name = func.id if isinstance(func, ast.Name) else func.attr if isinstance(func, ast.Attribute) else ""
            if name in LOOKUPS:
                out.append(f"{name} (line {node.lineno})")
    return out


# ------------------------------------------------------------------------------------ households are values


def test_no_benchmark_module_looks_a_household_up_by_name() -> None:
    found = {path.name: household_lookups(path.read_text()) for path in sorted(BENCH.glob("*.py"))}
    assert {name: calls for name, calls in found.items() if calls} == {}


def test_the_lookup_check_catches_calls_and_the_cli_entry_is_where_they_are() -> None:
    bad = "from dataplan_env.household import load_household\ndef f(n):\n    return load_household(n).name\n"
    assert household_lookups(bad) == ["load_household (line 3)"]
    assert household_lookups("import dataplan_env\nx = dataplan_env.paths.household_names()\n") == [
        "household_names (line 2)"]
    entry = (ROOT / "dataplan_agent" / "commands" / "bench.py").read_text()
    assert sorted(c.split()[0] for c in household_lookups(entry)) == ["household_names", "resolve_household",
                                                                      "resolve_household"]


# ------------------------------------------------------------------------------------ the registry


def test_the_registered_benchmarks_in_order() -> None:
    assert BENCHMARKS.names() == ("h1", "h2", "h3", "h4", "preference", "preference_anticipation", "collision",
                                  "collaboration", "rl")
    assert BENCHMARKS.commands() == ("h1", "h2", "h3", "h4", "preference", "collision", "collaboration", "rl")
    for name in BENCHMARKS.names():
        benchmark = BENCHMARKS[name]
        assert isinstance(benchmark, Benchmark) and benchmark.name == name
        assert (benchmark.add_arguments is not None) == (name in BENCHMARKS.commands())
    in_suite = [b.name for b in BENCHMARKS if b.suite is not None and not b.extra]
    assert in_suite == ["h1", "h2", "h3", "h4", "preference", "preference_anticipation", "collision"]
    assert [b.name for b in BENCHMARKS if b.section] == ["h1", "h2", "h3", "h4", "preference", "collision", "rl"]
    assert BENCHMARKS["preference_anticipation"].directory == "preference/anticipation"


def test_the_bench_sub_commands_are_the_registry_s() -> None:
    bench = build_parser()._subparsers._group_actions[0].choices["bench"]  # type: ignore[union-attr]
    choices = list(bench._subparsers._group_actions[0].choices)
    assert choices == [*BENCHMARKS.commands(), "all", "report"]


def test_building_the_parser_imports_no_benchmark() -> None:
    code = ("import sys\nfrom dataplan_agent.cli import build_parser\nbuild_parser()\n"
            "print(sorted(m for m in sys.modules if m.startswith('dataplan_agent.bench.')))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True, cwd=ROOT)
    assert out.stdout.strip() == "['dataplan_agent.bench.protocol', 'dataplan_agent.bench.registry']"


def test_registry_errors_name_the_fix() -> None:
    reg = Registry()
    reg.register("h2", "H2", "dataplan_agent.bench.h2")
    with pytest.raises(ValueError, match="already registered"):
        reg.register("h2", "again", "dataplan_agent.bench.h2")
    with pytest.raises(KeyError, match="Did you mean 'h2'"):
        reg["h22"]
    reg.register("h9", "not h3", "dataplan_agent.bench.h3")
    with pytest.raises(TypeError, match="is not the Benchmark 'h9'"):
        reg["h9"]
    reg.register("preference_anticipation", "claims a CLI it has not", "dataplan_agent.bench.preference:ANTICIPATION",
                 cli=True)
    with pytest.raises(TypeError, match="lacks add_arguments"):
        reg["preference_anticipation"]
    with pytest.raises(ValueError, match="use its own name"):
        reg.register("other", "x", BENCHMARKS["h2"])
    reg.unregister("h9")
    assert reg.names() == ("h2", "preference_anticipation") and len(reg) == 2 and "h9" not in reg


def test_a_declaration_is_checked() -> None:
    with pytest.raises(ValueError, match="a word"):
        Benchmark(name="two words")
    with pytest.raises(ValueError, match="no command, nor from_args and run"):
        Benchmark(name="half", add_arguments=lambda parser: None)


def test_an_unknown_household_is_a_one_line_error_at_the_entry(capsys: pytest.CaptureFixture[str],
                                                               tmp_path: Path) -> None:
    assert main(["bench", "h3", "--out", str(tmp_path), "--households", "household-9"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("dataplan: error: unknown household 'household-9'") and "\n" not in err
    assert not (tmp_path / "trials.csv").exists()


# ------------------------------------------------------------------------------------ the documented example


def doc_example() -> str:
    text = (ROOT / "docs" / "benchmarks.md").read_text()
    (block,) = re.findall(r"```python\n(.*?)```", text, flags=re.DOTALL)
    return block


@pytest.fixture
def places(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Registry:
    """docs/benchmarks.md's example as module ``places_example``, registered in a registry of its own."""
    (tmp_path / "places_example.py").write_text(doc_example())
    monkeypatch.syspath_prepend(str(tmp_path))
    monkeypatch.delitem(sys.modules, "places_example", raising=False)
    own = Registry()
    own.register("places", "places per room of each household", "places_example")
    for module in (registry_module, suite_module, report_module):  # imported above, so each is restored
        monkeypatch.setattr(module, "BENCHMARKS", own)
    return own


def read(path: Path) -> list[dict[str, str]]:
    with path.open(newline="") as handle:
        return list(csv.DictReader(handle))


def test_the_documented_example_runs_through_the_cli(places: Registry, tmp_path: Path,
                                                     capsys: pytest.CaptureFixture[str]) -> None:
    house = load_household("household-1")
    out = tmp_path / "places"
    assert main(["bench", "places", "--out", str(out), "--households", "household-1", "--no-progress"]) == 0
    printed = capsys.readouterr().out
    assert printed.startswith("places per room") and f"wrote {out / 'trials.csv'}" in printed
    trials = read(out / "trials.csv")
    assert [(r["room"], int(r["places"])) for r in trials] == [(room, len(house.places_in(room)))
                                                              for room in house.room_names]
    assert {r["git_revision"] for r in trials} != {""}
    (summary,) = read(out / "summary.csv")
    assert summary == {"household": "household-1", "rooms": str(len(house.room_names)),
                       "places": str(sum(len(house.places_in(r)) for r in house.room_names))}
    assert main(["bench", "places", "--out", str(out), "--households", "household-1", "--no-progress"]) == 0
    assert read(out / "trials.csv") == trials  # resumed: nothing run twice


def test_the_documented_example_is_a_part_of_bench_all_and_the_report(places: Registry, tmp_path: Path,
                                                                      capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "all"
    argv = ["bench", "all", "--quick", "--out", str(out), "--households", "household-1", "household-2",
            "--no-progress"]
    assert main(argv) == 0
    summary = read(out / "places" / "summary.csv")
    assert [r["household"] for r in summary] == ["household-1", "household-2"]
    report = (out / "report.md").read_text()
    rows = [f"| {r['household']} | {r['rooms']} | {r['places']} |" for r in summary]
    assert "### Places per room\n\n| household | rooms | places |\n|---|---|---|\n" + "\n".join(rows) in report
    assert '"places"' in (out / "run.json").read_text()


# ------------------------------------------------------------------------------------ comparing two runs


def write(path: Path, text: str) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)


def test_compare_runs_ignores_timing_and_revision_only(tmp_path: Path) -> None:
    a, b = tmp_path / "a", tmp_path / "b"
    write(a / "h3" / "trials.csv", "household,zeta_best,planning_s,git_revision\nhousehold-1,0.9,1.5,abc\n")
    write(b / "h3" / "trials.csv", "household,zeta_best,planning_s,git_revision\nhousehold-1,0.9,7.25,def\n")
    report = "# r\n\n- revision: `{}`\n- h3: {} s\n\n### H2\n\n| level | planning time | cost |\n|---|---|---|\n| 4 | {} | 1.0 |\n"
    write(a / "report.md", report.format("abc", 1.0, "0.9 ± 0.1"))
    write(b / "report.md", report.format("def", 12.5, "1.3 ± 0.0"))
    assert compare_runs(a, b) == []
    write(b / "h3" / "trials.csv", "household,zeta_best,planning_s,git_revision\nhousehold-1,1.1,7.25,def\n")
    write(b / "report.md", report.format("def", 12.5, "1.3 ± 0.0").replace("| 1.0 |", "| 2.0 |"))
    write(b / "h4" / "summary.csv", "household\n")
    assert compare_runs(a, b) == ["h4/summary.csv: only in " + str(b), "h3/trials.csv: row 1 differs in zeta_best",
                                  "report.md: -4 | * | 1.0", "report.md: +4 | * | 2.0"]
