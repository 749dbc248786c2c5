"""Turn a model's free-text reply into a list of task strings, without ever evaluating it as code.

Strategies, tried in this order (the first tier that yields at least one task string wins):

1. the whole reply as JSON, then as a Python literal (``ast.literal_eval`` only), then *repaired*;
2. each fenced code block (```json ... ```);
3. each outermost bracketed span (``{...}`` / ``[...]``) in the prose;
4. the spans nested one level inside those;
5. numbered or bulleted lines ("1. Prepare food (breakfast)") as a last resort.

*Repaired* fixes small slips and tries JSON / literal again: smart quotes, ``'tasks' = [...]``,
``tasks: [...]`` without braces, unquoted keys, trailing commas. A set literal (``{"a", "b"}``) is read as
a list so that the model's order is kept.

Within a tier, a dict with a key containing "task" beats a bare list, and a later candidate beats an
earlier one (a chain-of-thought reply states its final answer last). Accepted containers: a list/tuple of
items with at least one task string, or an empty one (``[1]``, a citation, is not a task list); a dict
whose "task..." key (or only list value) holds one. Items may be strings, ``[family,
param, ...]`` lists or ``{"task": ..., "params": [...]}`` dicts; they are rendered as ``"family (p1, p2)"``
for the catalogue resolver. Replies longer than :data:`MAX_CHARS` are rejected with a reason.
:func:`parse_tasks` never raises on any string.
"""

from __future__ import annotations

import ast
import json
import re
import warnings
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from enum import Enum
from typing import Any

__all__ = ["MAX_CHARS", "MAX_ITEMS", "ParseResult", "ParseStrategy", "parse_tasks"]

MAX_CHARS = 20_000
"""Longest reply parsed [characters]; with ``max_tokens=512`` a reply is ~2,000 characters."""
MAX_ITEMS = 64
"""At most this many task strings are returned from one reply."""
MAX_ITEM_CHARS = 200
"""Longer item strings are cut to this length (they will not resolve anyway)."""
_MAX_CANDIDATES = 48


class ParseStrategy(str, Enum):
    """Which parser produced the task strings."""

    JSON = "json"
    PYTHON_LITERAL = "python_literal"
    REPAIRED = "repaired"
    LIST_LINES = "list_lines"


@dataclass(frozen=True)
class ParseResult:
    """Outcome of :func:`parse_tasks`.

    Attributes:
        items: task strings in the reply's order (may be empty for an explicit empty list).
        strategy: the parser that succeeded, or ``None`` when parsing failed.
        source: where the list was found: ``whole``, ``fence``, ``bracket``, ``nested`` or ``lines``.
        reason: why parsing failed (``None`` on success).
    """

    items: tuple[str, ...]
    strategy: ParseStrategy | None
    source: str | None = None
    reason: str | None = None

    @property
    def ok(self) -> bool:
        """True when a task list was found (possibly empty)."""
        return self.strategy is not None


@dataclass(frozen=True)
class _Found:
    items: tuple[str, ...]
    strategy: ParseStrategy
    keyed: bool  # came from a dict key containing "task"
    position: int


def parse_tasks(text: str | None, *, max_chars: int = MAX_CHARS) -> ParseResult:
    """Extract task strings from a model reply; see the module docstring for the strategies."""
    if not isinstance(text, str) or not text.strip():
        return ParseResult((), None, reason="the reply is empty")
    if len(text) > max_chars:
        return ParseResult(
            (),
            None,
            reason=(
                f"the reply is {len(text):,} characters, over the {max_chars:,}-character limit; "
                "lower max_tokens or ask for JSON only"
            ),
        )
    empty: tuple[_Found, str] | None = None
    tried = 0
    for source, candidates in _tiers(text):
        found: list[_Found] = []
        for position, candidate in candidates:
            tried += 1
            hit = _try_candidate(candidate, position)
            if hit is None:
                continue
            if hit.items:
                found.append(hit)
            elif empty is None:
                empty = (hit, source)
        if found:
            best = max(found, key=lambda f: (f.keyed, f.position))
            return ParseResult(best.items, best.strategy, source=source)
    lines = _list_lines(text)
    if lines:
        return ParseResult(lines, ParseStrategy.LIST_LINES, source="lines")
    if empty is not None:
        return ParseResult((), empty[0].strategy, source=empty[1])
    snippet = text.strip()[:60]
    return ParseResult(
        (),
        None,
        reason=(
            f"no task list found in {tried} candidate(s) (JSON, Python literal, repaired) and no numbered "
            f"or bulleted lines; the reply starts with {snippet!r}"
        ),
    )


# ----------------------------------------------------------------------------------------------- candidates

_FENCE = re.compile(r"```[^\n`]*\n?(.*?)(?:```|\Z)", re.DOTALL)
_OPEN = {"[": "]", "{": "}"}
_CLOSE = {"]", "}"}


def _tiers(text: str) -> Iterator[tuple[str, list[tuple[int, str]]]]:
    """Yield (source, [(position, candidate), ...]) tiers, lazily so that cheap tiers go first."""
    yield "whole", [(0, text.strip())]
    fences = [(m.start(1), m.group(1).strip()) for m in _FENCE.finditer(text) if m.group(1).strip()]
    yield "fence", fences[:_MAX_CANDIDATES]
    outer = _unique_spans(text, 0)
    yield "bracket", [(start, text[start:end]) for start, end in outer]
    nested: list[tuple[int, int]] = []
    for start, end in outer:
        nested.extend(_unique_spans(text[start + 1 : end - 1], start + 1))
        if len(nested) >= _MAX_CANDIDATES:
            break
    yield "nested", [(start, text[start:end]) for start, end in nested[:_MAX_CANDIDATES]]


def _unique_spans(text: str, offset: int) -> list[tuple[int, int]]:
    spans = dict.fromkeys(_spans(text, quote_aware=True) + _spans(text, quote_aware=False))
    return sorted((offset + s, offset + e) for s, e in spans)[:_MAX_CANDIDATES]


def _spans(text: str, *, quote_aware: bool) -> list[tuple[int, int]]:
    """Outermost balanced ``[...]`` / ``{...}`` spans as (start, end) indices.

    Quotes are tracked only inside brackets (prose apostrophes would otherwise derail the scan); the
    quote-naive scan catches spans whose strings contain stray apostrophes.
    """
    spans: list[tuple[int, int]] = []
    stack: list[str] = []
    start = 0
    quote: str | None = None
    escaped = False
    for i, ch in enumerate(text):
        if quote is not None:
            if escaped:
                escaped = False
            elif ch == "\\":
                escaped = True
            elif ch == quote:
                quote = None
            continue
        if ch in _OPEN:
            if not stack:
                start = i
            stack.append(_OPEN[ch])
        elif ch in _CLOSE and stack:
            if ch != stack.pop():
                stack.clear()
            elif not stack:
                spans.append((start, i + 1))
                if len(spans) >= _MAX_CANDIDATES:
                    break
        elif quote_aware and stack and ch in "\"'":
            quote = ch
    return spans


# ----------------------------------------------------------------------------------------------- loading


def _literal_eval(candidate: str) -> Any:
    """``ast.literal_eval`` without the compiler's warnings about odd escapes in model text."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return ast.literal_eval(candidate)


def _load(candidate: str, loader: Callable[[str], Any]) -> tuple[bool, Any]:
    try:
        return True, loader(candidate)
    except Exception:  # noqa: BLE001 - arbitrary model text: any parser failure means "not this candidate"
        return False, None


def _try_candidate(candidate: str, position: int) -> _Found | None:
    attempts: list[tuple[str, Callable[[str], Any], ParseStrategy]] = [
        (candidate, json.loads, ParseStrategy.JSON),
        (candidate, _literal_eval, ParseStrategy.PYTHON_LITERAL),
    ]
    repaired = _repair(candidate)
    if repaired != candidate:
        attempts += [
            (repaired, json.loads, ParseStrategy.REPAIRED),
            (repaired, _literal_eval, ParseStrategy.REPAIRED),
        ]
    for source, loader, strategy in attempts:
        loaded, value = _load(source, loader)
        if not loaded:
            continue
        if isinstance(value, (set, frozenset)):  # keep the model's order: read {"a", "b"} as a list
            loaded, value = _load("[" + source.strip()[1:-1] + "]", _literal_eval)
            if not loaded:
                continue
        extracted = _extract(value)
        if extracted is not None:
            items, keyed = extracted
            return _Found(items, strategy, keyed, position)
    return None


_SMART = str.maketrans({"\u201c": '"', "\u201d": '"', "\u2018": "'", "\u2019": "'"})
_PREFIX = re.compile(r"""^\s*["']?[A-Za-z_][\w ]{0,40}?["']?\s*[:=]\s*(?=[\[{])""")
_EQUALS_KEY = re.compile(r"""(["'])\s*=\s*(?=[\[{"'])""")
_BARE_KEY = re.compile(r"""([{,]\s*)([A-Za-z_][\w ]{0,40}?)\s*[:=]\s*(?=[\[{"'])""")
_TRAILING_COMMA = re.compile(r",\s*([\]}])")


def _repair(candidate: str) -> str:
    text = candidate.translate(_SMART).strip()
    text = _PREFIX.sub("", text, count=1)
    text = _EQUALS_KEY.sub(r"\1: ", text)
    text = _BARE_KEY.sub(r'\1"\2": ', text)
    return _TRAILING_COMMA.sub(r"\1", text)


# ----------------------------------------------------------------------------------------------- extraction

_NAME_KEYS = ("task", "name", "family", "title", "description")
_PARAM_KEYS = ("params", "parameters", "args", "arguments", "param", "parameter")


def _extract(value: Any, depth: int = 0) -> tuple[tuple[str, ...], bool] | None:
    """Task strings from a parsed value and whether they came from a "task..." key; None if not a list."""
    if depth > 4:
        return None
    if isinstance(value, (list, tuple)):
        items = _items(value)
        # [1] (a citation) is not a task list; [] is an explicit empty one.
        return (items, False) if items or not value else None
    if not isinstance(value, dict):
        return None
    for key, inner in value.items():
        if isinstance(key, str) and "task" in key.lower():
            if isinstance(inner, str):
                return _items([inner]), True
            found = _extract(inner, depth + 1)
            if found is not None:
                return found[0], True
    lists = [inner for inner in value.values() if isinstance(inner, (list, tuple))]
    if len(lists) == 1:
        return _extract(lists[0], depth + 1)
    for inner in value.values():
        if isinstance(inner, dict):
            found = _extract(inner, depth + 1)
            if found is not None:
                return found
    return None


def _items(values: Any) -> tuple[str, ...]:
    out: list[str] = []
    for value in values:
        text = _item_text(value)
        if text:
            out.append(text[:MAX_ITEM_CHARS])
            if len(out) >= MAX_ITEMS:
                break
    return tuple(out)


_LEADING_NUMBER = re.compile(r"^\s*(?:\(?\d{1,2}[.):]|[-*\u2022+])\s+")


def _item_text(value: Any) -> str | None:
    if isinstance(value, str):
        return _clean(_LEADING_NUMBER.sub("", value))
    if isinstance(value, (list, tuple)) and value and all(isinstance(v, str) for v in value):
        return _render(value[0], list(value[1:]))
    if isinstance(value, dict):
        name = next((value[k] for k in _NAME_KEYS if isinstance(value.get(k), str)), None)
        if name is None:
            strings = [v for v in value.values() if isinstance(v, str)]
            return _clean(strings[0]) if len(strings) == 1 else None
        params = next((value[k] for k in _PARAM_KEYS if k in value), None)
        if isinstance(params, str):
            params = [params]
        if not isinstance(params, (list, tuple)):
            params = []
        return _render(name, [p for p in params if isinstance(p, str)])
    return None


def _render(name: str, params: list[str]) -> str | None:
    name = _clean(name)
    params = [p for p in (_clean(p) for p in params) if p]
    if not name:
        return None
    return f"{name} ({', '.join(params)})" if params else name


def _clean(text: str) -> str:
    return " ".join(text.split()).strip(" \"'`*.,;")


# ----------------------------------------------------------------------------------------------- list lines

_LIST_LINE = re.compile(r"^\s*(?:\(?\d{1,2}[.):]|[-*\u2022+])\s+(.*\S)\s*$")
_BOLD = re.compile(r"\*\*(.+?)\*\*")
_DASH_TAIL = re.compile(r"\s+[-\u2013\u2014]\s+")


def _list_lines(text: str) -> tuple[str, ...]:
    """Numbered or bulleted lines, each cut before an explanation ("- because ...", ": the user ...")."""
    out: list[str] = []
    for line in text.splitlines():
        match = _LIST_LINE.match(line)
        if not match:
            continue
        body = match.group(1)
        bold = _BOLD.search(body)
        if bold:
            body = bold.group(1)
        body = _DASH_TAIL.split(body, maxsplit=1)[0]
        head, sep, tail = body.partition(": ")
        if sep and len(tail.split()) >= 4:
            body = head
        cleaned = _clean(body)
        if cleaned:
            out.append(cleaned[:MAX_ITEM_CHARS])
            if len(out) >= MAX_ITEMS:
                break
    return tuple(out)
