"""Record live model interactions and replay them offline, deterministically.

Store layout (one file per prompt, one line per repetition)::

    <root>/<sha256>.jsonl      # sha256 of (model, system, user); see prompt_key()

Each line is one JSON object, one complete ``anticipate`` interaction: the prompt, the model id, ``k``,
the raw text of every attempt (first ask, then re-asks) and their durations. Lines are only appended, so
repetition ``i`` of a prompt is line ``i`` of its file, and files diff cleanly under version control.
Interactions that ended in an API error are not recorded (they cannot be replayed faithfully). No API key
or request header is ever written.

:class:`ReplayAnticipator` answers from the store by running the recorded texts through the same
parse → resolve → re-ask decision as the live anticipator, so it reproduces the live result. Its
per-attempt timings are the recorded request durations; ``total_s`` is the replay's own time. ``k`` is not
part of the key (the rendered user prompt normally states it); the caller's ``k`` is used.
"""

from __future__ import annotations

import hashlib
import json
import time
import warnings
from collections import defaultdict
from collections.abc import Sequence
from dataclasses import asdict, dataclass
from datetime import UTC, datetime
from pathlib import Path
from typing import Protocol

from .base import DEFAULT_MODEL, AnticipationResult, Prompt, Resolver, Timings, bounded_response, check_k
from .normalize import Assessment, assess, conclude

__all__ = [
    "Recorder",
    "Recording",
    "RecordingStore",
    "ReplayAnticipator",
    "prompt_key",
]

SCHEMA_VERSION = 1


def prompt_key(model: str, system: str, user: str) -> str:
    """The recording key of a prompt: sha256 hex digest of the JSON array ``[model, system, user]``."""
    payload = json.dumps([model, system, user], ensure_ascii=False, separators=(",", ":"))
    return hashlib.sha256(payload.encode("utf-8")).hexdigest()


@dataclass(frozen=True)
class Recording:
    """One recorded interaction (one ``anticipate`` call).

    Attributes:
        key: :func:`prompt_key` of (model, system, user).
        model: the model id the interaction used.
        system, user: the prompt texts.
        k: the number of tasks asked for.
        responses: the raw text of each attempt, in order.
        attempt_s: each attempt's request duration [s].
        scenario_id: the prompt's scenario, if any.
        recorded_at: ISO-8601 UTC time of recording.
    """

    key: str
    model: str
    system: str
    user: str
    k: int
    responses: tuple[str, ...]
    attempt_s: tuple[float, ...] = ()
    scenario_id: str | None = None
    recorded_at: str = ""

    @classmethod
    def of(
        cls, prompt: Prompt, model: str, k: int, responses: Sequence[str], attempt_s: Sequence[float] = ()
    ) -> Recording:
        """A recording of ``responses`` to ``prompt``, stamped with the current time."""
        return cls(
            key=prompt_key(model, prompt.system, prompt.user),
            model=model,
            system=prompt.system,
            user=prompt.user,
            k=k,
            responses=tuple(bounded_response(r) for r in responses),
            attempt_s=tuple(round(s, 4) for s in attempt_s),
            scenario_id=prompt.scenario_id,
            recorded_at=datetime.now(UTC).isoformat(timespec="seconds"),
        )

    def to_json(self) -> str:
        """One JSON line (no trailing newline)."""
        return json.dumps({"schema": SCHEMA_VERSION, **asdict(self)}, ensure_ascii=False, sort_keys=True)

    @classmethod
    def from_json(cls, line: str) -> Recording:
        """Parse one line written by :meth:`to_json`; raises ``ValueError`` naming what is wrong."""
        try:
            data = json.loads(line)
        except RecursionError:
            raise ValueError("JSON nested too deeply") from None
        if not isinstance(data, dict) or data.get("schema") != SCHEMA_VERSION:
            raise ValueError(f"not a schema-{SCHEMA_VERSION} recording")
        try:
            if not isinstance(data.get("responses"), list) or not isinstance(data.get("attempt_s", []), list):
                raise TypeError("'responses' and 'attempt_s' must be lists")
            return cls(
                key=str(data["key"]),
                model=str(data["model"]),
                system=str(data["system"]),
                user=str(data["user"]),
                k=int(data["k"]),
                responses=tuple(bounded_response(str(r)) for r in data["responses"]),
                attempt_s=tuple(float(s) for s in data.get("attempt_s", ())),
                scenario_id=None if data.get("scenario_id") is None else str(data["scenario_id"]),
                recorded_at=str(data.get("recorded_at", "")),
            )
        except (KeyError, TypeError, OverflowError) as exc:
            raise ValueError(f"missing or malformed field {exc}") from exc


class Recorder(Protocol):
    """Where a live anticipator sends each completed interaction."""

    def record(self, recording: Recording) -> int:
        """Store ``recording``; returns its repetition index for its prompt."""
        ...


class RecordingStore:
    """A directory of ``<sha256>.jsonl`` files (see the module docstring). Implements :class:`Recorder`."""

    def __init__(self, root: str | Path) -> None:
        self.root = Path(root)

    def __repr__(self) -> str:
        return f"RecordingStore({str(self.root)!r})"

    def path_for(self, key: str) -> Path:
        """The file holding the recordings of ``key``."""
        if len(key) != 64 or any(c not in "0123456789abcdef" for c in key):
            raise ValueError(f"recording key must be a 64-digit lowercase sha256 hex digest, got {key!r}")
        return self.root / f"{key}.jsonl"

    def record(self, recording: Recording) -> int:
        """Append ``recording`` to its prompt's file (creating the directory); returns its repetition index.

        The line is written with one ``write`` call and flushed; a torn last line left by an earlier crash
        is cut off first (with a warning), so the new line never glues onto it.
        """
        path = self.path_for(recording.key)
        self.root.mkdir(parents=True, exist_ok=True)
        _drop_torn_tail(path)
        index = self.count(recording.key)
        with path.open("a", encoding="utf-8") as handle:
            handle.write(recording.to_json() + "\n")
            handle.flush()
        return index

    def load(self, key: str) -> tuple[Recording, ...]:
        """All recordings of ``key`` in recording order (empty if there are none).

        Raises:
            ValueError: the file cannot be read, is not UTF-8, or has a bad line (the message names the
                file and the line). A torn last line (no newline at its end) is skipped with a warning.
        """
        path = self.path_for(key)
        if not path.is_file():
            return ()
        text = _read_text(path)
        lines = text.split("\n")
        recordings = []
        for number, line in enumerate(lines, start=1):
            if not line.strip():
                continue
            try:
                recording = Recording.from_json(line)
            except ValueError as exc:
                if number == len(lines):  # the last line has no newline: a write that was cut off
                    warnings.warn(f"{path}:{number}: torn last recording skipped ({exc})", stacklevel=2)
                    continue
                raise ValueError(f"{path}:{number}: bad recording ({exc}); fix or delete that line") from None
            if recording.key != key:
                raise ValueError(
                    f"{path}:{number}: recording key {recording.key} does not match the file name"
                )
            recordings.append(recording)
        return tuple(recordings)

    def count(self, key: str) -> int:
        """How many recordings ``key`` has."""
        return len(self.load(key))

    def keys(self) -> list[str]:
        """All recorded prompt keys, sorted."""
        if not self.root.is_dir():
            return []
        return sorted(p.stem for p in self.root.glob("*.jsonl"))


MAX_RECORDING_FILE_BYTES = 64_000_000
"""The largest recordings file read [bytes] (a recording line is bounded by ``MAX_RESPONSE_CHARS`` per attempt)."""


def _read_text(path: Path) -> str:
    """The UTF-8 text of a recordings file; any failure is a ``ValueError`` naming the file."""
    try:
        if path.stat().st_size > MAX_RECORDING_FILE_BYTES:
            raise ValueError(f"{path}: {path.stat().st_size} bytes, more than the limit of "
                             f"{MAX_RECORDING_FILE_BYTES} for a recordings file; split or delete it")
        return path.read_bytes().decode("utf-8")
    except UnicodeDecodeError as exc:
        raise ValueError(f"{path}: not UTF-8 text (byte {exc.start}); the recordings file is corrupt, "
                         "delete it or restore it from version control") from None
    except OSError as exc:
        raise ValueError(f"{path}: cannot read the recordings file: {exc.strerror or exc}") from None


def _drop_torn_tail(path: Path) -> None:
    """Cut a last line without its newline (a write cut off by a crash) off ``path``."""
    if not path.is_file() or path.stat().st_size == 0:
        return
    data = path.read_bytes()
    if data.endswith(b"\n"):
        return
    keep = data.rfind(b"\n") + 1
    warnings.warn(f"{path}: dropped a torn last recording ({len(data) - keep} bytes without a newline)",
                  stacklevel=3)
    with path.open("r+b") as handle:
        handle.truncate(keep)


class ReplayAnticipator:
    """Answers prompts from a :class:`RecordingStore`.

    The n-th ``anticipate`` call for a prompt replays its n-th recording (repetition n); use
    :meth:`anticipate_repetition` to pick one explicitly and :meth:`reset` to start over. When recordings
    run out the result has status ``error`` unless ``cycle=True`` (then repetitions wrap around).

    Args:
        store: the recordings.
        resolve: the task-catalogue resolver.
        model: the model id whose recordings to use (part of the key).
        cycle: wrap around when a prompt has fewer recordings than calls.
    """

    def __init__(
        self, store: RecordingStore, resolve: Resolver, *, model: str = DEFAULT_MODEL, cycle: bool = False
    ) -> None:
        self.store = store
        self.resolve = resolve
        self.model = model
        self.cycle = cycle
        self._next: defaultdict[str, int] = defaultdict(int)

    def reset(self) -> None:
        """Start every prompt again at repetition 0."""
        self._next.clear()

    def anticipate(self, prompt: Prompt, k: int) -> AnticipationResult:
        """Replay the next repetition of ``prompt``."""
        key = prompt_key(self.model, prompt.system, prompt.user)
        repetition = self._next[key]
        self._next[key] += 1
        return self.anticipate_repetition(prompt, k, repetition)

    def anticipate_repetition(self, prompt: Prompt, k: int, repetition: int) -> AnticipationResult:
        """Replay recording number ``repetition`` (0-based) of ``prompt``."""
        check_k(k)
        if repetition < 0:
            raise ValueError(f"repetition must be >= 0, got {repetition}")
        start = time.perf_counter()
        key = prompt_key(self.model, prompt.system, prompt.user)
        recordings = self.store.load(key)
        if not recordings:
            return AnticipationResult.failure(
                prompt,
                self.model,
                f"no recording for prompt {key}; record one with --llm claude "
                f"(store: {self.store.root}, model: {self.model})",
            )
        if repetition >= len(recordings) and not self.cycle:
            return AnticipationResult.failure(
                prompt,
                self.model,
                f"prompt {key} has {len(recordings)} recording(s) but repetition {repetition} was requested; "
                "record more with --llm claude, or replay with cycle=True",
            )
        recording = recordings[repetition % len(recordings)]
        assessments: list[Assessment] = []
        for text in recording.responses:
            assessments.append(assess(text, self.resolve, k))
            if assessments[-1].complete:
                break
        elapsed = time.perf_counter() - start
        return conclude(
            prompt,
            self.model,
            k,
            assessments,
            error=None,
            timings=Timings(total_s=elapsed, per_attempt_s=recording.attempt_s[: len(assessments)]),
            attempts=len(assessments),
        )
