"""Fall back from one anticipator to another when the first is unavailable.

Typical use: ``FallbackAnticipator(ClaudeAnticipator(resolve), offline)``, so a missing key, a network
outage or an API failure degrades to the offline model instead of stopping the robot. Every fallback is
announced with a :class:`AnticipationFallbackWarning` and a logging warning (both free of secrets), and
the result says so (``fallback=True``, ``fallback_reason``).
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

__all__ = ["AnticipationFallbackWarning", "FallbackAnticipator"]

logger = logging.getLogger(__name__)

_SUCCESS = frozenset({AnticipationStatus.OK, AnticipationStatus.PARTIAL})


class AnticipationFallbackWarning(UserWarning):
    """The primary anticipator failed and the secondary answered instead."""


class FallbackAnticipator:
    """Ask ``primary``; if it fails, ask ``secondary``. Implements :class:`~.base.Anticipator`.

    Args:
        primary: the preferred anticipator (e.g. Claude).
        secondary: the fallback (e.g. the offline anticipator); its exceptions propagate.
        fallback_on: primary statuses that trigger the fallback. The default, ``error`` only, keeps model
            failures (``parse_failure``, ``partial``) visible; add them for a robot that must always act.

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
        fallback_on: Iterable[AnticipationStatus] = (AnticipationStatus.ERROR,),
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
            if result.status not in self.fallback_on:
                return result
            reason = result.message or f"{type(self.primary).__name__} returned status {result.status.value}"
        reason = redact_secrets(reason)
        notice = f"task anticipation fell back to {type(self.secondary).__name__}: {reason}"
        logger.warning(notice)
        warnings.warn(notice, AnticipationFallbackWarning, stacklevel=2)
        backup = self.secondary.anticipate(prompt, k)
        return replace(
            backup,
            status=AnticipationStatus.FALLBACK if backup.status in _SUCCESS else backup.status,
            fallback=True,
            fallback_reason=reason,
            timings=Timings(total_s=time.perf_counter() - start, per_attempt_s=backup.timings.per_attempt_s),
        )
