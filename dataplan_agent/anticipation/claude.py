"""Task anticipation with Claude through the ``anthropic`` SDK's Messages API.

One ``anticipate`` call sends the prompt; if the reply holds no parsable task list or fewer than ``k``
distinct catalogue tasks, it re-asks once with a corrective user turn quoting the rules (exactly ``k``
tasks from the list, as JSON ``{"tasks": [...]}``). SDK retries (429, 5xx, connection errors) happen
inside each request; API, network and malformed-response failures become a result with status ``error``
and a message that names the fix. A missing API key is such a failure, not an exception, so a
:class:`~.fallback.FallbackAnticipator` can step in.

``anthropic`` is imported on first use (it costs ~1 s), never at module import.
The key comes from ``$ANTHROPIC_API_KEY`` (or an explicit ``api_key=``) and is never logged or recorded.
"""

from __future__ import annotations

import json
import logging
import math
import os
import time
import warnings
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any
from urllib.parse import urlsplit

from dataplan_env.errors import ToolError

from .base import (
    API_KEY_ENV,
    DEFAULT_MODEL,
    AnticipationResult,
    Prompt,
    Resolver,
    Timings,
    bounded_response,
    check_k,
    redact_secrets,
    redact_url,
)
from .normalize import Assessment, assess, conclude
from .replay import Recorder, Recording

if TYPE_CHECKING:
    import anthropic

__all__ = ["CORRECTIVE_TEMPLATE", "ClaudeAnticipator", "ClaudeConfig", "MalformedResponseError"]

logger = logging.getLogger(__name__)

CORRECTIVE_TEMPLATE = (
    "Your previous answer could not be used: {problem}.\n"
    "Rules: reply with exactly {k} distinct tasks, each chosen from the task list given above, "
    'as JSON only, with no other text: {{"tasks": ["<task 1>", ..., "<task {k}>"]}}'
)
"""The corrective re-ask turn; ``{problem}`` says what was wrong, ``{k}`` is the number of tasks."""


@dataclass(frozen=True)
class ClaudeConfig:
    """Settings of :class:`ClaudeAnticipator`.

    Attributes:
        model: Anthropic model id.
        max_tokens: reply length cap [tokens]; a 4-task JSON answer needs < 100.
        temperature: sampling temperature, or ``None`` (the default) to not send one. The SDK 2.x removed
            sampling parameters and its API version (2026-10-21) rejects them with HTTP 400 on current
            models; set a value only for a model or endpoint that still accepts it (sent via ``extra_body``).
        timeout_s: per-request timeout [s] (applies to connect, read, write and pool).
        max_retries: SDK retries per request (429, 408, 409, 5xx, connection errors), with backoff.
        base_url: API root; ``None`` uses ``$ANTHROPIC_BASE_URL`` or the SDK default.
        reasks: corrective re-asks after an unusable reply (0 disables them).
    """

    model: str = DEFAULT_MODEL
    max_tokens: int = 512
    temperature: float | None = None
    timeout_s: float = 30.0
    max_retries: int = 2
    base_url: str | None = field(default=None, repr=False)  # may hold credentials: never in a repr
    reasks: int = 1

    def __post_init__(self) -> None:
        if not self.model:
            raise ValueError("ClaudeConfig.model must be a model id such as 'claude-sonnet-4-5'")
        if self.max_tokens < 1:
            raise ValueError(f"ClaudeConfig.max_tokens must be >= 1, got {self.max_tokens}")
        if self.temperature is not None and not 0.0 <= self.temperature <= 1.0:  # nan fails too
            raise ValueError(f"ClaudeConfig.temperature must be in [0, 1], got {self.temperature}")
        if not (isinstance(self.timeout_s, int | float) and math.isfinite(self.timeout_s) and self.timeout_s > 0):
            raise ValueError(f"ClaudeConfig.timeout_s must be a finite number of seconds > 0, got {self.timeout_s}")
        if self.base_url is not None:
            _check_url(self.base_url)
        if self.max_retries < 0 or self.reasks < 0:
            raise ValueError(
                f"ClaudeConfig.max_retries and reasks must be >= 0, got {self.max_retries}, {self.reasks}"
            )


def _check_url(url: str) -> None:
    if not isinstance(url, str):
        raise TypeError(f"ClaudeConfig.base_url must be a string URL, got {type(url).__name__}")
    shown = redact_url(url)  # a URL may carry credentials: messages show it without them
    try:
        parts = urlsplit(url)
        parts.port  # noqa: B018 - raises ValueError for a malformed port
    except ValueError as exc:
        raise ValueError(f"ClaudeConfig.base_url {shown!r} is not a valid URL: {redact_url(str(exc))}") from None
    if parts.scheme not in ("http", "https") or not parts.hostname:
        raise ValueError(
            f"ClaudeConfig.base_url must be an http(s) URL such as 'https://api.anthropic.com', got {shown!r}"
        )
    if parts.scheme == "http" and parts.hostname not in ("127.0.0.1", "localhost", "::1"):
        warnings.warn(f"ClaudeConfig.base_url {shown!r} is plain http to another host: the API key would "
                      "travel unencrypted; use https", stacklevel=3)


class MalformedResponseError(ToolError, ValueError):
    """The API answered 200 but the body is not a usable message (e.g. ``content`` is missing)."""


class ClaudeAnticipator:
    """Anticipates tasks with Claude; implements :class:`~.base.Anticipator`.

    Args:
        resolve: the task-catalogue resolver (free text → ``TaskRef`` or ``None``).
        config: model and request settings.
        api_key: the key; ``None`` reads ``$ANTHROPIC_API_KEY`` now. Without one, every call returns
            status ``error`` with a message saying how to set it.
        recorder: receives every completed interaction (e.g. a :class:`~.replay.RecordingStore`).
    """

    def __init__(
        self,
        resolve: Resolver,
        config: ClaudeConfig | None = None,
        *,
        api_key: str | None = None,
        recorder: Recorder | None = None,
    ) -> None:
        self.resolve = resolve
        self.config = config or ClaudeConfig()
        self.recorder = recorder
        self._api_key = api_key if api_key is not None else os.environ.get(API_KEY_ENV)
        self._client: anthropic.Anthropic | None = None

    def __repr__(self) -> str:
        return f"ClaudeAnticipator(model={self.config.model!r}, configured={self.configured})"

    @property
    def configured(self) -> bool:
        """True when an API key is available."""
        return bool(self._api_key)

    def anticipate(self, prompt: Prompt, k: int) -> AnticipationResult:
        """Ask Claude for ``k`` tasks (re-asking once if needed); never raises for API or model failures."""
        check_k(k)
        start = time.perf_counter()
        model = self.config.model
        if not self._api_key:
            return AnticipationResult.failure(
                prompt,
                model,
                f"{API_KEY_ENV} is not set: export {API_KEY_ENV}=<your key> to use Claude, "
                "or use the offline anticipator (--llm offline) or recordings (--llm replay)",
            )
        import anthropic

        client = self._get_client()
        messages: list[dict[str, Any]] = [{"role": "user", "content": prompt.user}]
        assessments: list[Assessment] = []
        per_attempt: list[float] = []
        error: str | None = None
        for attempt in range(1 + self.config.reasks):
            t0 = time.perf_counter()
            try:
                text = self._ask(client, prompt.system, messages)
            except (anthropic.AnthropicError, ValueError, TypeError) as exc:
                per_attempt.append(time.perf_counter() - t0)
                error = redact_secrets(self._describe(exc), self._api_key)
                logger.info("anticipation request %d failed: %s", attempt + 1, error)
                break
            per_attempt.append(time.perf_counter() - t0)
            assessment = assess(text, self.resolve, k)
            assessments.append(assessment)
            if assessment.complete or attempt == self.config.reasks:
                break
            corrective = CORRECTIVE_TEMPLATE.format(problem=assessment.problem(), k=k)
            messages = _with_corrective_turn(messages, text, corrective)
        if self.recorder is not None and error is None and assessments:
            try:
                self.recorder.record(Recording.of(prompt, model, k, [a.text for a in assessments], per_attempt))
            except ValueError as exc:  # the answer is still good; only the replay copy is lost
                warnings.warn(f"the Claude answer was not recorded: {redact_secrets(str(exc))}", stacklevel=2)
        timings = Timings(total_s=time.perf_counter() - start, per_attempt_s=tuple(per_attempt))
        return conclude(
            prompt, model, k, assessments, error=error, timings=timings, attempts=len(per_attempt)
        )

    # ------------------------------------------------------------------------------------------- internals

    def _get_client(self) -> anthropic.Anthropic:
        if self._client is None:
            import anthropic

            self._client = anthropic.Anthropic(
                api_key=self._api_key,
                base_url=self.config.base_url,
                timeout=self.config.timeout_s,
                max_retries=self.config.max_retries,
            )
        return self._client

    def _ask(self, client: anthropic.Anthropic, system: str, messages: list[dict[str, Any]]) -> str:
        kwargs: dict[str, Any] = {}
        if system:
            kwargs["system"] = system
        if self.config.temperature is not None:
            kwargs["extra_body"] = {"temperature": self.config.temperature}
        message = client.messages.create(
            model=self.config.model,
            max_tokens=self.config.max_tokens,
            messages=messages,  # type: ignore[arg-type]
            **kwargs,
        )
        return bounded_response(_text_of(message))  # an 8 MB answer is cut before parsing and recording

    def _describe(self, exc: BaseException) -> str:
        """A one-line, fix-naming description of a request failure."""
        import anthropic

        cfg = self.config
        base = redact_url(str(self._client.base_url) if self._client is not None else str(cfg.base_url))
        if isinstance(exc, anthropic.APITimeoutError):
            return (
                f"the Anthropic API request timed out after {cfg.timeout_s} s (max_retries={cfg.max_retries}); "
                "raise ClaudeConfig.timeout_s or check the network"
            )
        if isinstance(exc, anthropic.APIConnectionError):
            return f"could not connect to the Anthropic API at {base}: {exc}; check the network or ANTHROPIC_BASE_URL"
        if isinstance(exc, anthropic.APIStatusError):
            hint = {
                401: f"check {API_KEY_ENV}",
                403: f"check {API_KEY_ENV} and its permissions",
                404: f"check ClaudeConfig.model ({cfg.model!r}) and base_url",
                429: "rate-limited: lower the request rate or raise ClaudeConfig.max_retries",
            }.get(exc.status_code, "the service failed; retry later or raise ClaudeConfig.max_retries")
            if exc.status_code == 400:
                hint = "the request was rejected"
                if cfg.temperature is not None:
                    hint += "; current models reject sampling parameters: set ClaudeConfig.temperature=None"
            request_id = f", request-id {exc.request_id}" if exc.request_id else ""
            return f"{type(exc).__name__} (HTTP {exc.status_code}{request_id}): {exc.message}; {hint}"
        if isinstance(exc, json.JSONDecodeError):
            return f"the Anthropic API returned a malformed or truncated JSON body ({exc}); retry later or check base_url"
        if isinstance(exc, MalformedResponseError):
            return str(exc)
        return f"{type(exc).__name__}: {exc}"


def _text_of(message: object) -> str:
    """The concatenated text blocks of a Messages API response."""
    content = getattr(message, "content", None)
    if not isinstance(content, list):
        raise MalformedResponseError(
            "the Anthropic API response has no content blocks (content=None); check that base_url points at "
            "the Messages API"
        )
    parts = []
    for block in content:
        if isinstance(block, dict):
            kind, text = block.get("type"), block.get("text")
        else:
            kind, text = getattr(block, "type", None), getattr(block, "text", None)
        if kind == "text" and isinstance(text, str):
            parts.append(text)
    return "".join(parts)


def _with_corrective_turn(
    messages: list[dict[str, Any]], reply: str, corrective: str
) -> list[dict[str, Any]]:
    """The conversation extended by the model's reply and the corrective user turn.

    An empty reply cannot be sent back as an assistant turn, so the corrective text is then appended to
    the last user turn instead.
    """
    if reply.strip():
        return [*messages, {"role": "assistant", "content": reply}, {"role": "user", "content": corrective}]
    last = messages[-1]
    blocks = (
        last["content"] if isinstance(last["content"], list) else [{"type": "text", "text": last["content"]}]
    )
    return [*messages[:-1], {"role": "user", "content": [*blocks, {"type": "text", "text": corrective}]}]
