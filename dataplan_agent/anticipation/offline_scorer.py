"""The offline anticipator's scoring: the evidence (routines, facts, cues, utterances) for one context."""

from __future__ import annotations

import math
import re
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from dataplan_env.symbolic.facts import fact
from dataplan_env.tasks.catalogue import TaskInstance, instances, task_data
from dataplan_env.tasks.resolve import normalise

from .offline_knowledge import OfflineKnowledge
from .prompts import AnticipationContext, routine_tasks

__all__ = ["ScoredTask", "Scorer"]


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


class Scorer:
    """Accumulates evidence for one context (used by :class:`~.offline.OfflineAnticipator`)."""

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
