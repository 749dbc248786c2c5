"""From parsed task strings to catalogue tasks, and from a sequence of attempts to one result.

:func:`interpret` resolves strings through the catalogue resolver (the fuzzy matching lives there).
:func:`assess` parses and interprets one reply; :func:`conclude` turns the attempts of one ``anticipate``
call into an :class:`~.base.AnticipationResult`. The live Claude anticipator and replay share the last
two, so a replayed interaction yields exactly the live result.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass

from .base import AnticipationResult, AnticipationStatus, Prompt, Resolver, TaskRef, Timings, check_k
from .parse import ParseResult, parse_tasks

__all__ = ["Assessment", "assess", "conclude", "interpret"]


def interpret(
    strings: Iterable[str], resolve: Resolver, k: int
) -> tuple[tuple[TaskRef, ...], tuple[str, ...]]:
    """Resolve task strings to at most ``k`` distinct catalogue tasks.

    Every string is resolved (so hallucinations after the k-th valid task are still counted); tasks are
    deduplicated by ``instance`` keeping the first occurrence; the first ``k`` are kept. Strings that do
    not resolve are returned as hallucinations, stripped and deduplicated, in order; blank strings are
    ignored.

    Returns:
        (tasks, hallucinations).

    Raises:
        TypeError: if the resolver returns something other than a ``TaskRef`` or ``None``.
    """
    check_k(k)
    tasks: list[TaskRef] = []
    seen: set[str] = set()
    hallucinations: list[str] = []
    for raw in strings:
        text = raw.strip()
        if not text:
            continue
        ref = resolve(text)
        if ref is None:
            if text not in hallucinations:
                hallucinations.append(text)
            continue
        if not isinstance(ref, TaskRef):
            raise TypeError(
                f"the task resolver returned {type(ref).__name__} for {text!r}; it must return a TaskRef or None"
            )
        if ref.instance not in seen:
            seen.add(ref.instance)
            tasks.append(ref)
    return tuple(tasks[:k]), tuple(hallucinations)


@dataclass(frozen=True)
class Assessment:
    """One reply, parsed and interpreted."""

    text: str
    parse: ParseResult
    tasks: tuple[TaskRef, ...]
    hallucinations: tuple[str, ...]
    k: int

    @property
    def complete(self) -> bool:
        """True when the reply gave ``k`` valid tasks (no re-ask needed)."""
        return len(self.tasks) >= self.k

    def problem(self) -> str:
        """What is wrong with the reply, phrased for a corrective re-ask or a result message."""
        if not self.parse.ok:
            return f"no task list could be parsed ({self.parse.reason})"
        unresolved = ", ".join(repr(h) for h in self.hallucinations[:6]) or "none"
        return (
            f"only {len(self.tasks)} of the {self.k} tasks requested are distinct tasks from the task list "
            f"(not in the list: {unresolved})"
        )


def assess(text: str, resolve: Resolver, k: int) -> Assessment:
    """Parse ``text`` and resolve its task strings (see :func:`interpret`)."""
    parsed = parse_tasks(text)
    tasks, hallucinations = interpret(parsed.items, resolve, k)
    return Assessment(text=text, parse=parsed, tasks=tasks, hallucinations=hallucinations, k=k)


def conclude(
    prompt: Prompt,
    model: str,
    k: int,
    assessments: Sequence[Assessment],
    *,
    error: str | None,
    timings: Timings,
    attempts: int,
) -> AnticipationResult:
    """Choose the best attempt and build the result.

    The chosen attempt is the parsed one with the most valid tasks (the later one on a tie). Status:
    ``ok`` with ``k`` tasks; ``partial`` with fewer (unless nothing valid was found and a request failed:
    then ``error``); ``parse_failure`` when no attempt parsed; ``error`` when a request failed before any
    attempt parsed. ``error`` is the (secret-free) failure text of the request that failed, if any.
    """
    parsed = [a for a in assessments if a.parse.ok]
    responses = tuple(a.text for a in assessments)
    message: str | None
    chosen = max(reversed(parsed), key=lambda a: len(a.tasks)) if parsed else None
    if chosen is None or (error is not None and not chosen.tasks):
        if error is not None:
            status, message = AnticipationStatus.ERROR, error
            if assessments:
                message = f"{error} (after: {assessments[-1].problem()})"
        else:
            status = AnticipationStatus.PARSE_FAILURE
            message = (
                f"{assessments[-1].problem()} after {len(assessments)} attempt(s)"
                if assessments
                else "there was no response to interpret"
            )
        last = assessments[-1] if assessments else None
        return AnticipationResult(
            tasks=(),
            hallucinations=last.hallucinations if last else (),
            raw_text=last.text if last else "",
            prompt=prompt,
            model=model,
            status=status,
            timings=timings,
            attempts=attempts,
            message=message,
            responses=responses,
        )
    if chosen.complete:
        status, message = AnticipationStatus.OK, None
    else:
        status = AnticipationStatus.PARTIAL
        message = f"{chosen.problem()} after {len(assessments)} attempt(s)"
        if error is not None:
            message += f"; the re-ask failed: {error}"
    return AnticipationResult(
        tasks=chosen.tasks,
        hallucinations=chosen.hallucinations,
        raw_text=chosen.text,
        prompt=prompt,
        model=model,
        status=status,
        timings=timings,
        attempts=attempts,
        message=message,
        responses=responses,
        parse_strategy=chosen.parse.strategy.value if chosen.parse.strategy else None,
    )
