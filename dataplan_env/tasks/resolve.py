"""Free text -> task instance: "prepare breakfast (boiled eggs)", "clean the room (living_room)".

Matching rules, in order:

1. Normalise: lower case; ``_`` and ``-`` become spaces; punctuation dropped; the articles and
   possessives (a, an, the, some, my, our, your) dropped; each word singularised (a few suffix rules).
2. The family: the best rapidfuzz ``token_set_ratio`` between the request (without any parenthesis)
   and each family's title and synonyms in ``assets/tasks.toml``.  At or above
   :data:`SIMILARITY_THRESHOLD` the family is accepted; below it the text is a hallucination.
   Meal words ("breakfast", "dinner"...) with no family word resolve to "prepare food".
3. Parameters: values of the family's parameters are looked for (as word sequences, then fuzzily)
   in the whole text.  A parenthesis must be explained by parameter values, otherwise the request
   names something this house does not have (a room it lacks, a dish without ingredients) and is a
   hallucination.  Unstated parameters take the family's default in the household.
"""

from __future__ import annotations

import re
from functools import lru_cache

from rapidfuzz import fuzz

from dataplan_env.household import Household
from dataplan_env.tasks.catalogue import TaskInstance, instances, make_instance, task_data

SIMILARITY_THRESHOLD = 80.0  # rapidfuzz token_set_ratio, 0..100
MAX_TEXT = 300  # characters; longer strings are not task names
_DROP = {"a", "an", "the", "some", "my", "our", "your", "his", "her", "their", "please", "to", "up", "for"}


def _singular(word: str) -> str:
    if len(word) > 4 and word.endswith("ies"):
        return word[:-3] + "y"
    if len(word) > 4 and word.endswith(("shes", "ches", "sses", "xes")):
        return word[:-2]
    if len(word) > 3 and word.endswith("s") and not word.endswith(("ss", "us")):
        return word[:-1]
    return word


def normalise(text: str) -> str:
    text = text.lower().replace("_", " ").replace("-", " ")
    text = re.sub(r"[^a-z0-9() ,]", " ", text)
    words = [_singular(w) for w in re.sub(r"[(),]", " ", text).split() if w not in _DROP]
    return " ".join(words)


@lru_cache(maxsize=1)
def _family_phrases() -> dict[str, tuple[str, ...]]:
    fams = task_data()["families"]
    return {f: tuple(dict.fromkeys(normalise(s) for s in (spec["title"], *spec["synonyms"])))
            for f, spec in fams.items()}


@lru_cache(maxsize=1)
def _value_words() -> dict[str, dict[str, tuple[str, ...]]]:
    """param kind -> value -> normalised words; dishes included as kind 'dish'."""
    data = task_data()
    out = {kind: {v: tuple(normalise(w) for w in words) for v, words in values.items()}
           for kind, values in data["values"].items()}
    out["dish"] = {d: tuple(normalise(w) for w in (d, *spec["words"])) for d, spec in data["dishes"].items()}
    return out


def _contains(haystack: str, needle: str) -> bool:
    return bool(needle) and f" {needle} " in f" {haystack} "


def _find_value(kind: str, text: str) -> tuple[str | None, str]:
    """The value of ``kind`` mentioned in ``text`` (longest word match first), and the words used."""
    best: tuple[int, str, str] | None = None
    for value, words in _value_words()[kind].items():
        for w in words:
            if _contains(text, w) and (best is None or len(w) > best[0]):
                best = (len(w), value, w)
    return (best[1], best[2]) if best else (None, "")


def _family_of(head: str, full: str) -> tuple[str | None, float]:
    best_family, best = None, 0.0
    for family, phrases in _family_phrases().items():
        for phrase in phrases:
            score = fuzz.token_set_ratio(head, phrase) if head else 0.0
            if _contains(head, phrase):
                score = max(score, 100.0 if len(phrase.split()) > 1 else 90.0)
            # prefer the more specific phrase on ties (longer synonym)
            score += min(len(phrase), 40) / 1000
            if score > best:
                best_family, best = family, score
    meal, _ = _find_value("meal", full)
    if meal and (best < SIMILARITY_THRESHOLD or best_family in ("prepare_food", "serve_food")):
        return ("serve_food" if "serve" in full.split() else "prepare_food"), 100.0
    return best_family, best


def resolve(text: str, household: Household) -> TaskInstance | None:
    """The household's task instance named by ``text``, or None (a hallucination)."""
    if not isinstance(text, str) or not text.strip() or len(text) > MAX_TEXT:
        return None
    offered = {i.instance: i for i in instances(household)}
    if text.strip() in offered:
        return offered[text.strip()]
    raw = text.lower()
    paren = " ".join(re.findall(r"\(([^)]*)\)", raw))
    head_raw = re.sub(r"\([^)]*\)", " ", raw)
    head, full, paren_n = normalise(head_raw), normalise(raw), normalise(paren)
    family, score = _family_of(head, full)
    if family is None or score < SIMILARITY_THRESHOLD:
        return None
    kinds = task_data()["families"][family]["params"]
    explained = paren_n
    given: dict[str, str] = {}
    if "dish" in kinds:
        dish, words = _find_value("dish", full)
        meal, mwords = _find_value("meal", full)
        for w in (words, mwords):
            explained = explained.replace(w, " ") if w else explained
        if dish:
            given = {"meal": task_data()["dishes"][dish]["meal"], "dish": dish}
        elif meal:
            given = {"meal": meal}
    else:
        for kind in kinds:
            value, words = _find_value(kind, full)
            if value is None and kind == "room" and _contains(full, "house"):
                continue
            if value is not None:
                given[kind] = value
                explained = explained.replace(words, " ")
    leftover = [w for w in explained.split() if w not in ("and", "or", "with", "in", "of", "room", "clothe")]
    if leftover:
        return None  # the parenthesis names something this house has no task for
    candidates = [i for i in offered.values() if i.family == family
                  and all(i.params[kinds.index(k)] == v for k, v in given.items())]
    if not candidates:
        return None
    chosen = candidates[0]
    stated = tuple(given.get(k, "") for k in kinds)
    return TaskInstance(chosen.instance, chosen.family, chosen.params, chosen.title, stated)


__all__ = ["SIMILARITY_THRESHOLD", "make_instance", "normalise", "resolve"]
