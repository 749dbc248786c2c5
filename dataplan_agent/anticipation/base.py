"""Shared types of task anticipation: prompts, task references, results and the anticipator protocol.

An *anticipator* predicts the human's next ``k`` high-level tasks for a prompt. Every implementation
(Claude, the offline model, record/replay, the fallback wrapper) returns an :class:`AnticipationResult`
whose :class:`AnticipationStatus` says what happened; none of them returns ``None`` or raises for an
unavailable model.

This module imports nothing heavy: the CLI imports it at start-up.
"""

from __future__ import annotations

import os
import re
from collections.abc import Callable
from dataclasses import dataclass, field
from enum import Enum
from typing import Protocol, runtime_checkable

__all__ = [
    "API_KEY_ENV",
    "DEFAULT_MODEL",
    "MAX_RESPONSE_CHARS",
    "AnticipationResult",
    "AnticipationStatus",
    "Anticipator",
    "Prompt",
    "Resolver",
    "TaskRef",
    "Timings",
    "bounded_response",
    "check_k",
    "redact_secrets",
    "redact_url",
]

DEFAULT_MODEL = "claude-sonnet-4-5"
"""Model id used by :class:`~dataplan_agent.anticipation.claude.ClaudeConfig` and replay by default."""

API_KEY_ENV = "ANTHROPIC_API_KEY"
"""The only place an API key is read from (besides an explicit argument in tests)."""


class AnticipationStatus(str, Enum):
    """Outcome of one ``anticipate`` call; the value is what goes into CSV files."""

    OK = "ok"
    """Exactly ``k`` valid (catalogue-resolved) tasks."""
    PARTIAL = "partial"
    """A task list was parsed, but it held fewer than ``k`` valid tasks even after the corrective re-ask."""
    PARSE_FAILURE = "parse_failure"
    """The model answered, but no task list could be parsed from any attempt."""
    ERROR = "error"
    """No usable answer: missing key, API/network failure, malformed response, missing recording."""
    FALLBACK = "fallback"
    """The primary anticipator failed; the tasks come from the secondary (see ``fallback_reason``)."""


@dataclass(frozen=True)
class TaskRef:
    """One resolved task-catalogue instance, e.g. ``TaskRef("serve a drink", ("coke",), "serve a drink(coke)")``.

    Produced by the task catalogue's resolver; anticipation code only compares and reports them.

    Attributes:
        family: the task family name, e.g. ``"prepare food"``.
        params: the instance's parameters in catalogue order (may be empty).
        instance: the instance's unique catalogue name; duplicates are detected by it.
    """

    family: str
    params: tuple[str, ...]
    instance: str

    def __post_init__(self) -> None:
        if not isinstance(self.family, str) or not self.family:
            raise TypeError(f"TaskRef.family must be a non-empty str, got {self.family!r}")
        if not isinstance(self.params, tuple) or not all(isinstance(p, str) for p in self.params):
            raise TypeError(f"TaskRef.params must be a tuple of str (use tuple(...)), got {self.params!r}")
        if not isinstance(self.instance, str) or not self.instance:
            raise TypeError(f"TaskRef.instance must be a non-empty str, got {self.instance!r}")


Resolver = Callable[[str], TaskRef | None]
"""Maps free text from a model ("Prepare food (breakfast)") to a catalogue instance, or ``None``."""


@dataclass(frozen=True)
class Prompt:
    """A fully rendered prompt: the system text, the user turn and the scenario it was built for."""

    system: str
    user: str
    scenario_id: str | None = None


@dataclass(frozen=True)
class Timings:
    """Wall-clock timings of one ``anticipate`` call.

    Attributes:
        total_s: the whole call, including parsing [s].
        per_attempt_s: one entry per model request (first ask, then each re-ask) [s].
    """

    total_s: float = 0.0
    per_attempt_s: tuple[float, ...] = ()


@dataclass(frozen=True)
class AnticipationResult:
    """What one ``anticipate`` call produced.

    Attributes:
        tasks: at most ``k`` distinct resolved tasks, in the model's order.
        hallucinations: strings from the chosen answer that did not resolve to a catalogue task.
        raw_text: the text of the chosen answer ("" when there was none).
        prompt: the prompt that was asked.
        model: the model id (or the anticipator's name for non-LLM anticipators).
        status: see :class:`AnticipationStatus`.
        timings: see :class:`Timings`.
        attempts: how many model requests were made (or replayed).
        fallback: True when the tasks come from a fallback anticipator.
        fallback_reason: why the fallback was used (secret-free), else ``None``.
        message: a human-readable explanation for any status other than ``ok`` (names the fix), else ``None``.
        responses: the raw text of every attempt, in order.
        parse_strategy: how the chosen answer was parsed (a :class:`~.parse.ParseStrategy` value), if it was.
    """

    tasks: tuple[TaskRef, ...]
    hallucinations: tuple[str, ...]
    raw_text: str
    prompt: Prompt
    model: str
    status: AnticipationStatus
    timings: Timings = field(default_factory=Timings)
    attempts: int = 0
    fallback: bool = False
    fallback_reason: str | None = None
    message: str | None = None
    responses: tuple[str, ...] = ()
    parse_strategy: str | None = None

    @property
    def usable(self) -> bool:
        """True when the result carries at least one task a planner can use."""
        return bool(self.tasks) and self.status in _USABLE

    @classmethod
    def failure(
        cls,
        prompt: Prompt,
        model: str,
        message: str,
        *,
        status: AnticipationStatus = AnticipationStatus.ERROR,
        timings: Timings | None = None,
        attempts: int = 0,
    ) -> AnticipationResult:
        """An empty result with ``status`` (default ``error``) and an explanatory ``message``."""
        return cls(
            tasks=(),
            hallucinations=(),
            raw_text="",
            prompt=prompt,
            model=model,
            status=status,
            timings=timings or Timings(),
            attempts=attempts,
            message=message,
        )


_USABLE = frozenset({AnticipationStatus.OK, AnticipationStatus.PARTIAL, AnticipationStatus.FALLBACK})


@runtime_checkable
class Anticipator(Protocol):
    """Anything that predicts the human's next ``k`` tasks for a prompt.

    Implementations must not raise for an unavailable model or bad model output: they return a result
    with status ``error`` / ``parse_failure`` and a ``message`` instead. They raise ``ValueError`` only
    for caller mistakes such as ``k < 1``.
    """

    def anticipate(self, prompt: Prompt, k: int) -> AnticipationResult:
        """Predict ``k`` tasks for ``prompt``."""
        ...


MAX_RESPONSE_CHARS = 20_001
"""The longest model answer kept, recorded or replayed [characters]; a longer one is cut to this.

One more than the parser's limit (:data:`~.parse.MAX_CHARS`), so a cut answer is still reported as over
the limit. A 4-task JSON answer is under 200 characters; the cut keeps a runaway (or hostile)
endpoint's 8 MB answer out of results, CSV files and recordings, identically live and on replay.
"""

_URL_USERINFO = re.compile(r"(?i)\b([a-z][a-z0-9+.-]*://)[^/\s@'\"]+@")
_URL_SECRET_QUERY = re.compile(r"(?i)([?&](?:api[_-]?key|key|token|access[_-]?token|secret|password|sig)=)[^&\s'\"]+")


def redact_url(url: str) -> str:
    """``url`` without credentials: the user/password part and secret-looking query values become ``***``."""
    return _URL_SECRET_QUERY.sub(r"\1***", _URL_USERINFO.sub(r"\1***@", url))


def redact_secrets(text: str, *secrets: str | None) -> str:
    """``text`` with the given secrets, ``$ANTHROPIC_API_KEY`` and URL credentials replaced by ``***``.

    Used on every message that may reach a log, a warning, a CSV file or a recording.
    """
    candidates = [*secrets, os.environ.get(API_KEY_ENV)]
    for secret in candidates:
        if secret and len(secret) >= 4:
            text = text.replace(secret, "***")
    return redact_url(text)


def bounded_response(text: str) -> str:
    """``text`` cut to :data:`MAX_RESPONSE_CHARS` (what is parsed, recorded and replayed)."""
    return text if len(text) <= MAX_RESPONSE_CHARS else text[:MAX_RESPONSE_CHARS]


def check_k(k: int) -> int:
    """Validate the number of tasks to anticipate; returns ``k``."""
    if isinstance(k, bool) or not isinstance(k, int) or k < 1:
        raise ValueError(f"k (number of tasks to anticipate) must be an int >= 1, got {k!r}")
    return k
