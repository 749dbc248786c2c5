"""Fall back from one anticipator to another when the first is unavailable.

Typical use: ``FallbackAnticipator(ClaudeAnticipator(resolve), offline)``, so a missing key, a network
outage, an API failure or an answer that is still unusable after the re-ask degrades to the offline
model instead of stopping the robot. This is the one documented ending of every failure mode: the result
says so (``fallback=True``, ``fallback_reason``, status ``fallback``) and exactly one
:class:`AnticipationFallbackWarning` is issued (free of secrets; the ``dataplan`` CLI prints it as one
``dataplan: warning: ...`` line; a logging record at INFO level carries the same text). Benchmarks do
not fall back: there a failure is a counted ``error``/``parse_failure`` trial.
"""

from __future__ import annotations

import logging
import time
import warnings
from collections.abc import Iterable
from dataclasses import replace

from .base import (
    AnticipationResult,
    AnticipationStatus,
    Anticipator,
    Prompt,
    Timings,
    check_k,
    redact_secrets,
)

__all__ = ["DEFAULT_FALLBACK_ON", "AnticipationFallbackWarning", "FallbackAnticipator"]

logger = logging.getLogger(__name__)

_SUCCESS = frozenset({AnticipationStatus.OK, AnticipationStatus.PARTIAL})
DEFAULT_FALLBACK_ON = (AnticipationStatus.ERROR, AnticipationStatus.PARSE_FAILURE)
"""Primary statuses that trigger the fallback by default (a result without any task always does)."""


class AnticipationFallbackWarning(UserWarning):
    """The primary anticipator failed and the secondary answered instead."""


class FallbackAnticipator:
    """Ask ``primary``; if it fails, ask ``secondary``. Implements :class:`~.base.Anticipator`.

    Args:
        primary: the preferred anticipator (e.g. Claude).
        secondary: the fallback (e.g. the offline anticipator); its exceptions propagate.
        fallback_on: primary statuses that trigger the fallback (default :data:`DEFAULT_FALLBACK_ON`:
            ``error`` and ``parse_failure``). A primary result without a single task also falls back
            whatever its status; a ``partial`` answer with some valid tasks is kept (its ``message`` says
            what was missing).

    An exception raised by the primary (other than a ``ValueError`` for a bad ``k``, checked first) is
    treated as an ``error``. The returned result is the secondary's, with ``fallback=True``, the primary's
    failure as ``fallback_reason``, status ``fallback`` when the secondary succeeded (``ok``/``partial``;
    otherwise its own status) and ``timings.total_s`` covering both calls.
    """

    def __init__(
        self,
        primary: Anticipator,
        secondary: Anticipator,
        *,
        fallback_on: Iterable[AnticipationStatus] = DEFAULT_FALLBACK_ON,
    ) -> None:
        self.primary = primary
        self.secondary = secondary
        self.fallback_on = frozenset(AnticipationStatus(s) for s in fallback_on)

    def __repr__(self) -> str:
        return f"FallbackAnticipator({self.primary!r}, {self.secondary!r})"

    def anticipate(self, prompt: Prompt, k: int) -> AnticipationResult:
        """The primary's result, or the secondary's flagged as a fallback."""
        check_k(k)
        start = time.perf_counter()
        try:
            result = self.primary.anticipate(prompt, k)
        except Exception as exc:  # noqa: BLE001 - an unavailable primary must not stop the caller
            reason = f"{type(self.primary).__name__} raised {type(exc).__name__}: {exc}"
        else:
            if result.status not in self.fallback_on and result.tasks:
                return result
            reason = result.message or f"{type(self.primary).__name__} returned status {result.status.value}"
            if not result.tasks and result.status not in self.fallback_on:
                reason = f"no valid task in the answer ({reason})"
        reason = redact_secrets(" ".join(reason.split()))
        notice = f"task anticipation fell back to {type(self.secondary).__name__}: {reason}"
        logger.info(notice)  # the warning below is the one user-facing line
        warnings.warn(notice, AnticipationFallbackWarning, stacklevel=2)
        backup = self.secondary.anticipate(prompt, k)
        return replace(
            backup,
            status=AnticipationStatus.FALLBACK if backup.status in _SUCCESS else backup.status,
            fallback=True,
            fallback_reason=reason,
            timings=Timings(total_s=time.perf_counter() - start, per_attempt_s=backup.timings.per_attempt_s),
        )
