"""Trial records shared by the H2-H4 benchmarks: CSV writing, resuming, provenance and summary helpers.

Contract: one frozen dataclass per trial whose field names are the CSV header, with
``seed``, ``env_version`` and ``git_revision`` columns; ``DIR/trials.csv`` is appended to one row per
trial, so a run that stops can be resumed (trials whose key is already in the file are skipped); summaries
are computed from ``trials.csv`` only (:func:`read_rows`), never from in-memory results.

Crash safety: a row is appended with one ``write`` of the whole encoded line on an ``O_APPEND``
descriptor, then ``fsync``; a crash (or a full disk) can therefore leave at most the *last* line torn.
:class:`TrialLog` repairs that on open: an unterminated last line, or a last line with the wrong number
of cells, is cut off with a warning, so its trial counts as not done and is run again. Nothing here
depends on a particular benchmark (provenance comes from :mod:`dataplan_agent.bench.provenance`).
"""

from __future__ import annotations

import csv
import io
import math
import os
import statistics
import warnings
from collections.abc import Iterable, Sequence
from dataclasses import asdict, fields
from pathlib import Path
from typing import Any

from dataplan_agent.bench.provenance import git_revision, package_version

__all__ = [
    "PROVENANCE",
    "TornRowWarning",
    "TrialLog",
    "cell",
    "fnum",
    "header_of",
    "mean_std",
    "provenance",
    "read_rows",
    "table",
    "write_rows",
]

PROVENANCE = ("seed", "env_version", "git_revision")
"""Columns every trial record has."""

SEP = "; "
"""Separator of list-valued cells (task lists)."""


def provenance() -> dict[str, Any]:
    """``env_version`` (the installed ``dataplan`` version) and ``git_revision`` of this checkout."""
    return {"env_version": package_version(), "git_revision": git_revision()}


def header_of(record_type: type) -> tuple[str, ...]:
    """The CSV header of a record dataclass (its field names); checks the provenance columns are there."""
    names = tuple(f.name for f in fields(record_type))
    missing = [p for p in PROVENANCE if p not in names]
    if missing:
        raise TypeError(f"{record_type.__name__} lacks the provenance column(s) {', '.join(missing)}")
    return names


def cell(value: Any) -> str:
    """How a value is written to a CSV cell (and how resume keys are compared).

    Cells are single-line (line breaks become spaces), so that every row is one line of the file.
    """
    if value is None:
        return ""
    if isinstance(value, float):
        return "" if math.isnan(value) else f"{value:.6g}"
    if isinstance(value, tuple | list):
        text = SEP.join(str(v) for v in value)
    else:
        text = str(value)
    return text.replace("\r\n", " ").replace("\r", " ").replace("\n", " ")


def fnum(text: str) -> float | None:
    """A numeric cell back as a float (``None`` for an empty cell)."""
    return float(text) if text not in ("", None) else None


def read_rows(path: Path) -> list[dict[str, str]]:
    """The rows of a CSV file as dicts of strings (``[]`` if the file does not exist)."""
    if not path.is_file():
        return []
    with path.open(newline="", encoding="utf-8") as handle:
        return list(csv.DictReader(handle))


def write_rows(path: Path, header: Sequence[str], rows: Iterable[Any]) -> Path:
    """Write ``rows`` (dataclasses or dicts) to ``path`` under ``header``, replacing the file."""
    path.parent.mkdir(parents=True, exist_ok=True)
    with path.open("w", newline="", encoding="utf-8") as handle:
        writer = csv.writer(handle)
        writer.writerow(header)
        for row in rows:
            values = row if isinstance(row, dict) else asdict(row)
            writer.writerow([cell(values[h]) for h in header])
    return path


class TornRowWarning(UserWarning):
    """A torn last row of a trials file was dropped (its trial will be run again)."""


def encode_row(values: Sequence[str]) -> bytes:
    """One CSV line (with its ``\\r\\n`` terminator), UTF-8, exactly as :mod:`csv` writes it."""
    buffer = io.StringIO()
    csv.writer(buffer).writerow(values)
    return buffer.getvalue().encode("utf-8")


def append_line(path: Path, line: bytes) -> None:
    """Append ``line`` with one ``write`` on an ``O_APPEND`` descriptor and ``fsync`` it."""
    fd = os.open(path, os.O_WRONLY | os.O_APPEND | os.O_CREAT, 0o644)
    try:
        written = os.write(fd, line)
        while written < len(line):  # a short write (rare: signals, full disk) continues where it stopped
            written += os.write(fd, line[written:])
        os.fsync(fd)
    finally:
        os.close(fd)


def _complete_prefix(data: bytes, width: int) -> tuple[int, str]:
    """How many leading bytes of a trials file are whole rows, and why the rest (if any) is torn.

    A whole row ends with a line break and parses into ``width`` cells; only the last line can be torn.
    """
    end = len(data)
    if not data.endswith(b"\n"):
        cut = data.rfind(b"\n") + 1
        return cut, f"an unterminated last line of {end - cut} bytes"
    start = data.rfind(b"\n", 0, end - 1) + 1
    try:
        cells = next(csv.reader([data[start:end].decode("utf-8")]), [])
    except (UnicodeDecodeError, csv.Error):
        return start, "an undecodable last line"
    if start > 0 and len(cells) != width:
        return start, f"a last line of {len(cells)} cells instead of {width}"
    return end, ""


class TrialLog:
    """``DIR/trials.csv`` for one record type: which keys are done, and appending new trials.

    ``key`` names the fields that identify a trial (its configuration, not its results). A file written
    by a different record type (another header) is an error rather than silently mixed. A torn last row
    (see the module docstring) is dropped with a :class:`TornRowWarning`.
    """

    def __init__(self, path: Path, record_type: type, key: Sequence[str]) -> None:
        self.path, self.header, self.key = path, header_of(record_type), tuple(key)
        unknown = [k for k in self.key if k not in self.header]
        if unknown:
            raise ValueError(f"key field(s) {', '.join(unknown)} are not columns of {record_type.__name__}")
        self.done: set[tuple[str, ...]] = set()
        if path.is_file():
            self._check_header(record_type.__name__)
            self._repair()
        if path.is_file():
            self.done = {tuple(row[k] for k in self.key) for row in read_rows(path)}

    def _check_header(self, name: str) -> None:
        """Refuse (and leave untouched) a file whose complete first line is another header."""
        with self.path.open("rb") as handle:
            first = handle.readline()
        if not first.endswith(b"\n"):
            return  # empty, or a torn header: repaired next
        try:
            found = tuple(next(csv.reader([first.decode("utf-8")]), ()))
        except (UnicodeDecodeError, csv.Error):
            found = ()
        if found != self.header:
            raise ValueError(
                f"{self.path} has another header than {name}'s; use a new --out directory "
                "(or delete the file) instead of mixing benchmarks"
            )

    def _repair(self) -> None:
        """Cut a torn last row off the file (a torn header removes the file: no trial was recorded)."""
        data = self.path.read_bytes()
        if not data:  # created, nothing written: nothing to keep
            self.path.unlink()
            return
        keep, why = _complete_prefix(data, len(self.header))
        if keep == len(data):
            return
        if b"\n" not in data[:keep]:  # not even the header is whole
            self.path.unlink()
        else:
            with self.path.open("r+b") as handle:
                handle.truncate(keep)
                handle.flush()
                os.fsync(handle.fileno())
        warnings.warn(f"{self.path}: dropped {why} (a crash while writing it?); that trial is run again",
                      TornRowWarning, stacklevel=3)

    def key_of(self, **values: Any) -> tuple[str, ...]:
        return tuple(cell(values[k]) for k in self.key)

    def has(self, **values: Any) -> bool:
        """Whether the trial with these key values is already in the file."""
        return self.key_of(**values) in self.done

    def append(self, record: Any) -> None:
        """Add one trial row (creating the file with its header on first use) atomically, on disk."""
        self.path.parent.mkdir(parents=True, exist_ok=True)
        values = record if isinstance(record, dict) else asdict(record)
        line = encode_row([cell(values[h]) for h in self.header])
        if not self.path.is_file() or self.path.stat().st_size == 0:
            line = encode_row(self.header) + line
        append_line(self.path, line)
        self.done.add(self.key_of(**values))


def mean_std(values: Sequence[float]) -> tuple[float | None, float | None]:
    """Mean and population standard deviation (``None, None`` for no values)."""
    if not values:
        return None, None
    return statistics.fmean(values), statistics.pstdev(values)


def table(header: Sequence[str], rows: Sequence[Any], title: str = "") -> str:
    """A plain-text table of summary rows (dataclasses or dicts), numbers to 3 decimals."""

    def text(v: Any) -> str:
        if isinstance(v, float):
            return f"{v:.3f}"
        return "-" if v is None else str(v)

    body = [[text((r if isinstance(r, dict) else asdict(r))[h]) for h in header] for r in rows]
    widths = [max([len(h), *(len(b[i]) for b in body)]) for i, h in enumerate(header)]
    lines = [title] if title else []
    lines.append("  ".join(h.rjust(w) for h, w in zip(header, widths, strict=True)))
    lines += ["  ".join(v.rjust(w) for v, w in zip(b, widths, strict=True)) for b in body]
    return "\n".join(lines)


def ratio(a: float | None, b: float | None) -> float | None:
    """``a / b`` rounded to 4 digits, or None when either is missing (or ``b`` is 0)."""
    return round(a / b, 4) if a is not None and b else None
