"""Two ``dataplan bench all`` folders compared, timing and revision aside: the check that a refactoring
left every benchmark's results unchanged (``python benchmarks/compare_runs.py BEFORE AFTER``).

Compared: the set of CSV files, each file's header and rows cell by cell except :data:`IGNORED_COLUMNS`,
and ``report.md`` line by line except its revision, command and duration lines and the table columns in
:data:`IGNORED_REPORT_COLUMNS`. ``run.json`` (machine, durations) and the figures are not compared.
"""

from __future__ import annotations

import csv
import difflib
import re
from pathlib import Path

__all__ = ["IGNORED_COLUMNS", "IGNORED_REPORT_COLUMNS", "compare_runs"]

IGNORED_COLUMNS = frozenset({
    "git_revision", "env_version",  # provenance
    "planning_s", "baseline_planning_s", "adaptive_planning_s", "wall_s", "total_s",  # wall-clock timings
    "planning_ratio", "planning_ratio_std",  # H2: ratios of timings
})
IGNORED_REPORT_COLUMNS = frozenset({"planning time"})
_HEADER_LINES = re.compile(r"- (revision|command|machine|versions): |- [a-z0-9_]+: \d+(\.\d+)? s$")


def _rows(path: Path) -> list[list[str]]:
    with path.open(newline="", encoding="utf-8") as handle:
        return list(csv.reader(handle))


def _compare_csv(name: str, a: Path, b: Path) -> list[str]:
    ra, rb = _rows(a), _rows(b)
    if not ra or not rb or ra[0] != rb[0]:
        return [f"{name}: the headers differ"]
    if len(ra) != len(rb):
        return [f"{name}: {len(ra) - 1} rows against {len(rb) - 1}"]
    header = ra[0]
    out = []
    for number, (x, y) in enumerate(zip(ra[1:], rb[1:], strict=True), start=1):
        cells = [h for h, u, v in zip(header, x, y, strict=True) if u != v and h not in IGNORED_COLUMNS]
        if cells:
            out.append(f"{name}: row {number} differs in {', '.join(cells)}")
    return out


def _report_lines(path: Path) -> list[str]:
    out, masked = [], set()
    for line in path.read_text(encoding="utf-8").splitlines():
        if _HEADER_LINES.match(line):
            continue
        if line.startswith("| "):
            cells = [c.strip() for c in line.strip().strip("|").split("|")]
            if any(c in IGNORED_REPORT_COLUMNS for c in cells):
                masked = {i for i, c in enumerate(cells) if c in IGNORED_REPORT_COLUMNS}
            line = " | ".join("*" if i in masked else c for i, c in enumerate(cells))
        elif not line.startswith("|"):
            masked = set()
        out.append(line)
    return out


def compare_runs(before: str | Path, after: str | Path) -> list[str]:
    """Every difference between two ``bench all --out`` folders that is not timing or provenance ([]: none)."""
    a, b = Path(before), Path(after)
    files_a = {p.relative_to(a) for p in a.rglob("*.csv")}
    files_b = {p.relative_to(b) for p in b.rglob("*.csv")}
    out = [f"{f}: only in {a}" for f in sorted(files_a - files_b)]
    out += [f"{f}: only in {b}" for f in sorted(files_b - files_a)]
    for f in sorted(files_a & files_b):
        out += _compare_csv(str(f), a / f, b / f)
    if (a / "report.md").is_file() != (b / "report.md").is_file():
        out.append("report.md: in one folder only")
    elif (a / "report.md").is_file():
        diff = difflib.unified_diff(_report_lines(a / "report.md"), _report_lines(b / "report.md"), lineterm="", n=0)
        out += [f"report.md: {line}" for line in diff if line[:1] in "+-" and line[:3] not in ("---", "+++")]
    return out
