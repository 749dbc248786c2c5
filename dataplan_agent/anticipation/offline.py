"""The offline anticipator: a deterministic, network-free stand-in for the LLM (the embedded default).

It scores every task the (situated) household offers by adding up evidence, each kind weighted in
``assets/anticipation.toml`` (authored common-sense knowledge, see that file's header):

1. **Prior observations** (the household's routines): where the task just done occurs in a routine, the
   tasks after it (weight decaying along the routine, the dish of the task just done substituted for the
   routine's); a routine without it contributes its tasks from the start, weaker. Routines further away in
   time of day, or of the other day type (weekday/weekend), count less.
2. **Facts**: the scenario's situation (dirty dishes → wash the dishes, a dirty room → clean it, ...),
   strongly; facts that merely hold in the current state, weakly (tie-breakers).
3. **Cue phrases** in the scenario's description and requirements ("leave for work", "party", "dusty"),
   meals named in them and the meal due at the time of day, and what follows the task just done.
4. For a re-anticipation, **utterance cues** ("guests", "working from home") dominate, negations
   ("skip breakfast") drop tasks, and the earlier evidence is scaled down.

The ``k`` best tasks (ties by catalogue order) are written as a JSON answer and go through the same
parse → resolve path as an LLM's answer. It never reads a scenario's ``expected`` field. Identical
inputs give identical outputs; there is no randomness and no I/O beyond reading the knowledge file once.

The anticipator learns what to anticipate from the prompt: a :class:`~.prompts.SituatedPrompt` carries
its context; for a plain :class:`~.base.Prompt` the ``scenario_id`` names a scenario of the household, or
``"<after>+utterance:<text>"`` for an ad-hoc utterance after scenario ``<after>``.

Its H1 figures on the project's authored scenarios (``dataplan bench h1 --llm offline``; identical for
``few-shot`` and ``cot``, which only change the text an LLM sees), as mean overlap / ≥50% / ≥75%:
household-1 0.85 / 1.00 / 0.80, household-2 0.75 / 1.00 / 0.80, both 0.80 / 1.00 / 0.80 (n = 10); on the
preference-change scenarios (``--kind preference-change``) 0.65 / 0.90 / 0.60. The rules and the
``expected`` answers were written by the same project, so these are a pipeline baseline, not evidence
for H1 (the paper's LLMs scored 0.57-0.86 against human respondents).
"""

from __future__ import annotations

import json
import math
import re
import time
import tomllib
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Any

from dataplan_env import paths
from dataplan_env.household import Household, HouseholdError
from dataplan_env.names import did_you_mean
from dataplan_env.symbolic.facts import fact
from dataplan_env.tasks.catalogue import TaskInstance, family_ids, instances, task_data
from dataplan_env.tasks.resolve import normalise

from .base import AnticipationResult, Prompt, Timings, check_k
from .catalogue import resolver_for
from .normalize import assess, conclude
from .prompts import UTTERANCE_MARK, AnticipationContext, SituatedPrompt, routine_tasks, scenario_context

__all__ = ["OFFLINE_MODEL", "OfflineAnticipator", "OfflineKnowledge", "ScoredTask"]

OFFLINE_MODEL = "offline"
"""The ``model`` value of the offline anticipator's results."""


@dataclass(frozen=True)
class OfflineKnowledge:
    """The parsed ``assets/anticipation.toml`` (see the file for the meaning of each table)."""

    weights: Mapping[str, float]
    facts: Mapping[str, tuple[str, ...]]
    cleaning: Mapping[str, tuple[str, ...]]
    meals: Mapping[str, tuple[float, float]]
    days: Mapping[str, tuple[str, ...]]
    follow_ups: Mapping[str, tuple[str, ...]]
    implies: Mapping[str, tuple[str, ...]]
    cues: tuple[tuple[tuple[str, ...], tuple[str, ...], tuple[str, ...]], ...]
    cue_meals: Mapping[str, tuple[str, ...]]
    utterance_cues: tuple[tuple[tuple[str, ...], tuple[str, ...], tuple[str, ...]], ...]
    negators: tuple[str, ...]
    negation_window: int

    _WEIGHTS = (
        "routine_next",
        "routine_decay",
        "routine_unmatched",
        "routine_time_scale_h",
        "routine_other_day",
        "situation",
        "background",
        "cue",
        "follow_up",
        "meal_due",
        "utterance",
        "utterance_context",
    )

    @classmethod
    def load(cls, path: str | Path | None = None) -> OfflineKnowledge:
        """Read the knowledge file (default ``assets/anticipation.toml``); errors name the missing key."""
        file = Path(path) if path is not None else paths.assets_dir() / "anticipation.toml"
        with open(file, "rb") as handle:
            data = tomllib.load(handle)
        return cls.from_mapping(data, source=file.name)

    @classmethod
    def from_mapping(cls, data: Mapping[str, Any], source: str = "<knowledge>") -> OfflineKnowledge:
        try:
            weights = {key: float(data["weights"][key]) for key in cls._WEIGHTS}

            def phrases(values: Iterable[str]) -> tuple[str, ...]:
                return tuple(normalise(v) for v in values)

            def cue_list(key: str) -> tuple[tuple[tuple[str, ...], tuple[str, ...], tuple[str, ...]], ...]:
                return tuple(
                    (phrases(c["phrases"]), tuple(c.get("tasks", ())), tuple(c.get("drops", ())))
                    for c in data.get(key, ())
                )

            knowledge = cls(
                weights=weights,
                facts={k: tuple(v) for k, v in data["facts"].items()},
                cleaning={k: phrases(v) for k, v in data["cleaning"].items()},
                meals={k: (float(v[0]), float(v[1])) for k, v in data["meals"].items()},
                days={k: phrases(v) for k, v in data["days"].items()},
                follow_ups={k: tuple(v) for k, v in data.get("follow_ups", {}).items()},
                implies={k: tuple(v) for k, v in data.get("implies", {}).items()},
                cues=cue_list("cues"),
                cue_meals={k: phrases(v) for k, v in data.get("cue_meals", {}).items()},
                utterance_cues=cue_list("utterance_cues"),
                negators=phrases(data["negation"]["words"]),
                negation_window=int(data["negation"]["window"]),
            )
        except KeyError as exc:
            raise ValueError(
                f"{source}: missing key {exc} (see assets/anticipation.toml for the layout)"
            ) from exc
        knowledge.check(source)
        return knowledge

    def patterns(self) -> list[str]:
        """Every task pattern the knowledge uses."""
        out = [
            p for table in (self.facts, self.follow_ups, self.implies) for ps in table.values() for p in ps
        ]
        out += [
            p
            for cues in (self.cues, self.utterance_cues)
            for _, tasks, drops in cues
            for p in (*tasks, *drops)
        ]
        return out

    def check(self, source: str = "<knowledge>") -> None:
        """Raise ``ValueError`` for a pattern whose family is not a task family (a typo would be silent)."""
        families = family_ids()
        for pattern in self.patterns():
            family = pattern.split("/")[0]
            if family not in families:
                raise ValueError(
                    f"{source}: task pattern '{pattern}' names no task family.{did_you_mean(family, families)}"
                )


@lru_cache(maxsize=1)
def _default_knowledge() -> OfflineKnowledge:
    return OfflineKnowledge.load()


@dataclass(frozen=True)
class ScoredTask:
    """One ranked task with its score and the evidence behind it (for explanations and tests)."""

    instance: str
    score: float
    reasons: tuple[str, ...]


def _hours(time_of_day: str) -> float | None:
    match = re.fullmatch(r"\s*(\d{1,2}):(\d{2})\s*", time_of_day or "")
    return int(match.group(1)) + int(match.group(2)) / 60 if match else None


def _has(text: str, phrase: str) -> bool:
    return bool(phrase) and f" {phrase} " in f" {text} "


class _Scorer:
    """Accumulates evidence for one context (internal to :class:`OfflineAnticipator`)."""

    def __init__(self, context: AnticipationContext, knowledge: OfflineKnowledge) -> None:
        self.c, self.kb, self.w = context, knowledge, knowledge.weights
        self.h = context.household
        self.offered: list[TaskInstance] = instances(self.h)
        self.ids = {i.instance for i in self.offered}
        self.scores: dict[str, float] = {}
        self.reasons: dict[str, list[str]] = {}
        self.dropped: set[str] = set()
        self.hours = _hours(context.time_of_day)
        self.text = normalise(" ".join((context.description, *context.requirements)))
        self.done = list(context.just_done)
        self.meal_named: str | None = None

    # ---------------------------------------------------------------- pattern → instances

    def meal_now(self) -> str | None:
        """The meal an utterance names, else the meal due at the time of day."""
        if self.meal_named is not None:
            return self.meal_named
        if self.hours is None:
            return None
        for meal, (start, end) in self.kb.meals.items():
            if start <= self.hours < end:
                return meal
        return None

    def dish_for(self, meal: str) -> str | None:
        """The preferred dish of a meal: the one just made, else the routines', else the first offered."""
        routine_ids = [t.instance for r in self.h.routines for t in routine_tasks(self.h, r)]
        for source in (self.done, routine_ids):
            for task in source:
                parts = task.split("/")
                if (
                    parts[0] in ("prepare_food", "serve_food")
                    and len(parts) == 3
                    and parts[1] == meal
                    and {f"prepare_food/{meal}/{parts[2]}", f"serve_food/{meal}/{parts[2]}"} & self.ids
                ):
                    return parts[2]
        for inst in self.offered:
            if inst.family == "prepare_food" and inst.params[0] == meal:
                return inst.params[1]
        return None

    def method_for(self, room: str) -> list[str]:
        methods = [i.params[1] for i in self.offered if i.family == "clean_room" and i.params[0] == room]
        if not methods:
            return []
        text = normalise(" ".join((self.c.description, *self.c.requirements, self.c.utterance or "")))
        if any(_has(text, p) for p in self.kb.cleaning.get("thorough", ())):
            thorough = self.kb.cleaning.get("thorough_methods")
            return [m for m in methods if m in thorough] if thorough else methods
        if any(_has(text, p) for p in self.kb.cleaning.get("mop", ())) and "mop" in methods:
            return ["mop"]
        used = [
            t.params for r in self.h.routines for t in routine_tasks(self.h, r) if t.family == "clean_room"
        ]
        for wanted in ([p[1] for p in used if p[0] == room], [p[1] for p in used]):
            for method in wanted:
                if method in methods:
                    return [method]
        return methods[:1]

    def expand(self, pattern: str, *, room: str | None = None, same: Sequence[str] = ()) -> list[str]:
        """Instance ids a task pattern stands for (see the knowledge file's header)."""
        meal = self.meal_now()
        if "{meal}" in pattern:
            if meal is None:
                return []
            pattern = pattern.replace("{meal}", meal)
        if "{same}" in pattern:
            pattern = pattern.replace("{same}", "/".join(same))
        if "{room}" in pattern:
            if room is None:
                return []
            pattern = pattern.replace("{room}", room)
        if "{method}" in pattern:
            target = pattern.split("/")[1]
            return [i for m in self.method_for(target) if (i := pattern.replace("{method}", m)) in self.ids]
        if pattern in self.ids:
            return [pattern]
        parts = pattern.split("/")
        if parts[0] in ("prepare_food", "serve_food") and len(parts) == 2:
            dish = self.dish_for(parts[1])
            return [f"{pattern}/{dish}"] if dish and f"{pattern}/{dish}" in self.ids else []
        for inst in self.offered:
            if inst.family == parts[0] and tuple(inst.params[: len(parts) - 1]) == tuple(parts[1:]):
                return [inst.instance]
        return []

    def add(self, pattern: str, weight: float, reason: str, **kw: Any) -> None:
        for inst in self.expand(pattern, **kw):
            self.scores[inst] = self.scores.get(inst, 0.0) + weight
            self.reasons.setdefault(inst, []).append(f"{reason} (+{weight:.2f})")

    # ---------------------------------------------------------------- evidence

    def day_type(self, text: str) -> str | None:
        found = [day for day, words in self.kb.days.items() if any(_has(text, w) for w in words)]
        return found[0] if len(found) == 1 else None

    def routines(self) -> None:
        scenario_day = self.day_type(self.text)
        for routine in self.h.routines:
            tasks = routine_tasks(self.h, routine)
            weight = 1.0
            routine_hours = _hours(routine.time_of_day)
            if self.hours is not None and routine_hours is not None:
                delta = abs(self.hours - routine_hours)
                weight *= math.exp(-min(delta, 24 - delta) / self.w["routine_time_scale_h"])
            routine_day = self.day_type(normalise(f"{routine.id} {routine.description}"))
            if scenario_day and routine_day and scenario_day != routine_day:
                weight *= self.w["routine_other_day"]
            name = f"routine {routine.id}"
            match = self._match(tasks)
            if match is None:
                for step, task in enumerate(tasks):
                    w = self.w["routine_unmatched"] * weight * self.w["routine_decay"] ** step
                    self.add(task.instance, w, name)
                continue
            position, similarity, done = match
            matched = tasks[position]
            for step, task in enumerate(tasks[position + 1 :]):
                instance = task.instance
                if task.params and task.params == matched.params and done.params:
                    instance = "/".join((task.family, *done.params))  # the routine's dish → today's dish
                w = self.w["routine_next"] * similarity * weight * self.w["routine_decay"] ** step
                self.add(instance, w, f"{name}, after {matched.instance}")

    def _match(self, tasks: Sequence[TaskInstance]) -> tuple[int, float, TaskInstance] | None:
        best: tuple[int, float, TaskInstance] | None = None
        for done_id in self.done:
            family, *params = done_id.split("/")
            done = TaskInstance(done_id, family, tuple(params), done_id)
            for position, task in enumerate(tasks):
                if task.family != family:
                    continue
                sim = (
                    1.0 if task.params == done.params else 0.8 if task.params[:1] == done.params[:1] else 0.5
                )
                if best is None or sim > best[1]:
                    best = (position, sim, done)
        return best

    def facts(self, names: Mapping[str, Iterable[str]], weight: float, label: str) -> None:
        """Fact → task evidence; each task counts once per source, however many objects call for it."""
        h, kb = self.h, self.kb
        why: dict[tuple[str, str | None], list[str]] = {}  # (pattern, room) -> objects
        for name in names.get("dirty", ()):
            if name in h.item_names:
                key = "dirty_clothes" if h.item(name).type == "clothes" else "dirty_tableware"
                for pattern in kb.facts.get(key, ()):
                    why.setdefault((pattern, None), []).append(f"{name} is dirty")
        for key in ("uncharged", "leftover", "remaining", "dusty"):
            for name in names.get(key, ()):
                for pattern in kb.facts.get(key, ()):
                    why.setdefault((pattern, None), []).append(f"{name} is {key}")
        for dirty_room in names.get("dirty_rooms", ()):
            for pattern in kb.facts.get("dirty_room", ()):
                why.setdefault((pattern, dirty_room), []).append(f"the {dirty_room} is dirty")
        if names.get("fire"):
            for pattern in kb.facts.get("fire", ()):
                why.setdefault((pattern, None), []).append("something is on fire")
        for (pattern, room), objects in why.items():
            self.add(pattern, weight, f"{label}: {', '.join(objects)}", room=room)

    def background(self) -> None:
        state, h = self.c.fluents, self.h
        fridge = [p.name for p in h.places if p.kind == "fridge"]
        names = {
            "dirty": [i.name for i in h.items if fact("dirty", i.name) in state],
            "uncharged": [
                i.name
                for i in h.items
                if i.type == "electronics" and i.pickable and fact("charged", i.name) not in state
            ],
            "leftover": [n for n in h.initial.leftover if fact("disposed", n) not in state],
            "remaining": [
                n for n in h.initial.remaining if not any(fact("on", n, f) in state for f in fridge)
            ],
            "dusty": [n for n in h.initial.dusty if fact("dusted", n) not in state],
            "dirty_rooms": [
                r
                for r in h.initial.dirty_rooms
                if fact("vacuumed", r) not in state and fact("mopped", r) not in state
            ],
            "fire": [f for f in state if f.startswith("(on-fire ")],
        }
        self.facts(names, self.w["background"], "state")

    def cues(self) -> None:
        for phrases, tasks, drops in self.kb.cues:
            hit = next((p for p in phrases if _has(self.text, p)), None)
            if hit:
                for pattern in tasks:
                    self.add(pattern, self.w["cue"], f"cue '{hit}'")
                for pattern in drops:
                    self.dropped.update(self.expand(pattern))
        served = {d.split("/")[1] for d in self.done if d.startswith("serve_food/") and d.count("/") == 2}
        prepared = {d.split("/")[1] for d in self.done if d.startswith("prepare_food/") and d.count("/") == 2}
        meals = [m for m, words in self.kb.cue_meals.items() if any(_has(self.text, w) for w in words)]
        for meal in meals:
            if meal not in served | prepared:
                for family in ("prepare_food", "serve_food"):
                    self.add(f"{family}/{meal}", self.w["cue"], f"cue '{meal}'")
        now = self.meal_now()
        if now and now not in served | prepared and now not in meals:
            for family in ("prepare_food", "serve_food"):
                self.add(f"{family}/{now}", self.w["meal_due"], f"{now} is due at {self.c.time_of_day}")

    def follow_ups(self) -> None:
        for done in self.done:
            family, *params = done.split("/")
            for pattern in self.kb.follow_ups.get(family, ()):
                self.add(pattern, self.w["follow_up"], f"follows {done}", same=params)

    def utterance(self, utterance: str) -> None:
        text = normalise(utterance)
        for inst in self.scores:
            self.scores[inst] *= self.w["utterance_context"]
        meals = [m for m, words in self.kb.cue_meals.items() if any(_has(text, w) for w in words)]
        self.meal_named = meals[0] if len(meals) == 1 else None
        for phrases, tasks, drops in self.kb.utterance_cues:
            hit = next((p for p in phrases if _has(text, p)), None)
            if hit:
                for pattern in tasks:
                    self.add(pattern, self.w["utterance"], f"utterance '{hit}'")
                for pattern in drops:
                    self.dropped.update(self.expand(pattern))
        for meal in meals:
            for family in ("prepare_food", "serve_food"):
                self.add(f"{family}/{meal}", self.w["utterance"] * 0.8, f"utterance names {meal}")
        self.dropped.update(self._negated(text))

    def _negated(self, text: str) -> set[str]:
        """Instances about a meal, outfit, room or drink that a negating word points at."""
        words = text.split()
        values = {
            kind: {v: [normalise(w) for w in ws] for v, ws in vals.items()}
            for kind, vals in task_data()["values"].items()
            if kind in ("meal", "outfit", "room", "drink")
        }
        out: set[str] = set()
        for negator in self.kb.negators:
            n = len(negator.split())
            for start in range(len(words) - n + 1):
                if " ".join(words[start : start + n]) != negator:
                    continue
                window = " ".join(words[start + n : start + n + self.kb.negation_window])
                for kind, vals in values.items():
                    for value, phrases in vals.items():
                        if any(_has(window, p) for p in phrases):
                            out |= self._about(kind, value)
        return out

    def _about(self, kind: str, value: str) -> set[str]:
        out = set()
        for inst in self.offered:
            kinds = task_data()["families"][inst.family]["params"]
            if kind in kinds and inst.params[kinds.index(kind)] == value:
                out.add(inst.instance)
        return out

    def excluded(self) -> set[str]:
        out = set(self.done) | self.dropped
        for done in self.done:
            family, *params = done.split("/")
            for pattern in self.kb.implies.get(family, ()):
                out.update(self.expand(pattern, same=params))
        return out

    def rank(self) -> list[ScoredTask]:
        self.routines()
        if not self.c.situation.empty:
            self.facts(self.c.situation.as_dict(), self.w["situation"], "situation")
        self.background()
        self.cues()
        self.follow_ups()
        if self.c.utterance:
            self.utterance(self.c.utterance)
        excluded = self.excluded()
        order = {inst.instance: n for n, inst in enumerate(self.offered)}
        ranked = sorted(
            (i for i in self.scores if i in order and i not in excluded),
            key=lambda i: (-round(self.scores[i], 9), order[i]),
        )
        rest = [
            i.instance for i in self.offered if i.instance not in self.scores and i.instance not in excluded
        ]
        return [
            ScoredTask(i, round(self.scores.get(i, 0.0), 6), tuple(self.reasons.get(i, ())))
            for i in [*ranked, *rest]
        ]


class OfflineAnticipator:
    """Deterministic anticipation from the household's data; implements :class:`~.base.Anticipator`.

    Args:
        household: the household whose routines and scenarios the anticipator reads.
        knowledge: the authored rules and weights (default: ``assets/anticipation.toml``).
    """

    def __init__(self, household: Household, *, knowledge: OfflineKnowledge | None = None) -> None:
        self.household = household
        self.knowledge = knowledge or _default_knowledge()
        self.model = OFFLINE_MODEL

    def __repr__(self) -> str:
        return f"OfflineAnticipator({self.household.name!r})"

    def context_of(self, prompt: Prompt) -> AnticipationContext:
        """The prompt's context: carried by a :class:`SituatedPrompt`, else looked up by ``scenario_id``.

        Raises:
            ValueError: the prompt names no scenario of the household (the message lists the valid ids).
        """
        if isinstance(prompt, SituatedPrompt) and prompt.context is not None:
            return prompt.context
        sid = prompt.scenario_id
        if not sid:
            raise ValueError(
                "the offline anticipator needs a prompt built by dataplan_agent.anticipation.prompts "
                "or one whose scenario_id names a scenario of the household"
            )
        after, mark, utterance = sid.partition(UTTERANCE_MARK)
        return scenario_context(self.household, after, utterance=utterance if mark else None)

    def rank(self, context: AnticipationContext) -> list[ScoredTask]:
        """Every offered task, best first, with its score and reasons."""
        return _Scorer(context, self.knowledge).rank()

    def anticipate(self, prompt: Prompt, k: int) -> AnticipationResult:
        """The ``k`` best tasks for the prompt's context (status ``error`` for an unknown scenario)."""
        check_k(k)
        start = time.perf_counter()
        try:
            context = self.context_of(prompt)
            ranked = self.rank(context)
        except (ValueError, HouseholdError) as exc:
            return AnticipationResult.failure(
                prompt,
                self.model,
                f"offline anticipator: {exc}",
                timings=Timings(time.perf_counter() - start),
            )
        text = _answer_json([t.instance for t in ranked[:k]])
        assessment = assess(text, resolver_for(context.household), k)
        elapsed = time.perf_counter() - start
        return conclude(
            prompt,
            self.model,
            k,
            [assessment],
            error=None,
            timings=Timings(total_s=elapsed, per_attempt_s=(elapsed,)),
            attempts=1,
        )


def _answer_json(instance_ids: Sequence[str]) -> str:
    return json.dumps({"tasks": list(instance_ids)})
