"""``DIR/report.md`` and ``DIR/figures/*.png`` from the CSV files of ``dataplan bench all`` (and nothing else).

Every registered benchmark (:data:`~dataplan_agent.bench.registry.BENCHMARKS`, in order) contributes what
it declares: its summary rows (read from its folder: ``DIR/h1/<prompting>/summary_by_household.csv``,
``DIR/h2/summary.csv``, ..., ``DIR/collision/summary.csv``), a section (a table built from those rows, so a
test can recompute it; numbers to 3 decimals), statements of where it differs from the paper, and its
figures; ``DIR/run.json`` (machine, versions, revision, timings; written by the suite) gives the header. A
missing part is reported as not run.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from dataplan_agent.bench.h3_reference import reference_table
from dataplan_agent.bench.protocol import Rows, Table, num, pm
from dataplan_agent.bench.registry import BENCHMARKS

__all__ = ["Table", "differences", "load", "markdown", "num", "pm", "tables", "write_report"]


def load(root: Path) -> dict[str, Rows]:
    """Every summary the report uses, by benchmark name (an empty list when a part was not run)."""
    return {b.name: b.summary_rows(root) for b in BENCHMARKS if b.section or b.differences or b.figures}


def tables(parts: dict[str, Rows]) -> dict[str, Table]:
    """The report's tables from the summaries (see :func:`load`), by benchmark name."""
    return {b.name: b.section(parts.get(b.name, [])) for b in BENCHMARKS if b.section is not None}


def differences(parts: dict[str, Rows]) -> list[str]:
    """Plain statements of where our figures agree with the paper's and where not, with the numbers."""
    return [line for b in BENCHMARKS if b.differences is not None for line in b.differences(parts.get(b.name, []))]


def markdown(table: Table) -> str:
    title, header, rows = table
    lines = [f"### {title}", "", "| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(cells) + " |" for cells in rows]
    return "\n".join(lines) if rows else f"### {title}\n\n(not run)"


def _figures(root: Path, parts: dict[str, Rows]) -> dict[str, list[Path]]:
    folder = root / "figures"
    drawn = {b.name: [figure(parts.get(b.name, []), folder) for figure in b.figures] for b in BENCHMARKS}
    return {name: [p for p in paths if p is not None] for name, paths in drawn.items()}


def _header(run: dict[str, Any]) -> list[str]:
    machine = run.get("machine", {})
    lines = ["# DaTAPlan benchmark report", "",
             f"- revision: `{run.get('git_revision', 'unknown')}`, dataplan {run.get('env_version', 'unknown')}",
             (f"- machine: {machine.get('cores', '?')} cores, {machine.get('processor', '?')}, "
              f"{machine.get('os', '?')}, Python {machine.get('python', '?')}"),
             f"- versions: {', '.join(f'{k} {v}' for k, v in run.get('versions', {}).items()) or '-'}",
             f"- command: `{run.get('command', '-')}`"]
    lines += [f"- {part}: {secs:.1f} s" for part, secs in run.get("durations_s", {}).items()]
    return lines


def write_report(out_dir: str | Path) -> Path:
    """Draw the figures and write ``report.md`` from the CSVs under ``out_dir``; returns the report's path."""
    root = Path(out_dir)
    if not root.is_dir():
        raise ValueError(f"{root} is not a directory; give the --out directory of `dataplan bench all`")
    parts = load(root)
    run = json.loads((root / "run.json").read_text(encoding="utf-8")) if (root / "run.json").is_file() else {}
    figures = _figures(root, parts)
    lines = _header(run) + ["", "## Where we differ from the paper", ""]
    lines += [f"- {d}" for d in differences(parts)] or ["- (nothing to compare yet)"]
    for name, table in tables(parts).items():
        lines += ["", markdown(table)]
        lines += [line for path in figures.get(name, []) for line in ("", f"![{name}](figures/{path.name})")]
        reference = reference_table(root) if name == "h3" else None  # benchmarks/h3_reference.py's rows
        if reference is not None:
            lines += ["", markdown(reference)]
    path = root / "report.md"
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


def parse_markdown_tables(text: str) -> dict[str, list[list[str]]]:
    """The tables of a report (title -> rows of cells, header first): for tests and tools."""
    out: dict[str, list[list[str]]] = {}
    title = ""
    for line in text.splitlines():
        if line.startswith("### "):
            title = line[4:]
            out[title] = []
        elif line.startswith("| ") and title:
            out[title].append([c.strip() for c in line.strip().strip("|").split("|")])
    return out
