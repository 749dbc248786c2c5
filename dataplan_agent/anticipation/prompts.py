"""Anticipation prompts from data: templates in ``assets/prompts/``, facts from the household.

Two prompting modes, as in the DaTAPlan paper (Sec. "LLM-based Task Anticipation"):

* ``few-shot`` (``few_shot.txt``): the task list, a JSON scene description, the household's routines as
  2-3 prior observations of the user's task patterns, the scenario, and a request for exactly ``k``
  tasks as JSON;
* ``cot`` (``cot.txt``): the same plus two worked in-context examples with step-by-step reasoning
  (written in the template as data; made-up days that answer no scenario), asking for short reasoning
  and the answer as JSON on the last line.

Templates are :class:`string.Template` texts with the placeholders ``$task_list``, ``$scene_json``,
``$observations``, ``$scenario`` and ``$k``; ``system.txt`` is the system turn.

An :class:`AnticipationContext` holds what a prompt is about: the (situated) household, its state, the
time of day, the task just done, the scenario's description, requirements and situation, and for a
re-anticipation the utterance. :func:`scenario_context` builds one from a scenario of the household file
(an anticipation scenario, or a preference-change scenario: its ``after`` scenario plus its utterance);
:func:`build_prompt` renders it into a :class:`SituatedPrompt`, a :class:`~.base.Prompt` that also carries
the context (so the offline anticipator needs no text parsing; Claude and replay see only the text).
Prompt ``scenario_id`` values: the scenario id, or ``"<after>+utterance:<text>"`` for an ad-hoc
utterance after anticipation scenario ``<after>``.
"""

from __future__ import annotations

import json
import string
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace
from functools import lru_cache
from typing import Any

from dataplan_env import paths
from dataplan_env.household import Household, HouseholdError, Routine, Scenario
from dataplan_env.names import did_you_mean
from dataplan_env.situation import Situation, apply_situation, situated_household
from dataplan_env.symbolic.facts import fact, initial_fluents, split_fact
from dataplan_env.tasks.catalogue import (
    TaskInstance,
    family_ids,
    family_title,
    instances,
    make_instance,
    task_data,
)

from .base import Prompt, check_k

__all__ = [
    "PROMPTING_MODES",
    "UTTERANCE_MARK",
    "AnticipationContext",
    "SituatedPrompt",
    "build_prompt",
    "context_from_state",
    "find_scenario",
    "load_template",
    "observations_text",
    "routine_tasks",
    "scenario_context",
    "scenario_text",
    "scenarios_of",
    "scene_description",
    "scene_json",
    "task_list_text",
]

PROMPTING_MODES = ("few-shot", "cot")
"""Prompting modes; the value names the template (``few-shot`` → ``few_shot.txt``)."""
UTTERANCE_MARK = "+utterance:"
"""Separates the ``after`` scenario id and the utterance in an ad-hoc re-anticipation's ``scenario_id``."""
_PLACEHOLDERS = ("task_list", "scene_json", "observations", "scenario", "k")


@lru_cache(maxsize=8)
def load_template(name: str) -> string.Template:
    """``assets/prompts/<name>.txt`` as a template (``name``: ``system``, ``few_shot`` or ``cot``)."""
    path = paths.assets_dir() / "prompts" / f"{name}.txt"
    if not path.is_file():
        valid = sorted(p.stem for p in path.parent.glob("*.txt"))
        raise FileNotFoundError(f"prompt template {path} does not exist.{did_you_mean(name, valid)}")
    return string.Template(path.read_text(encoding="utf-8"))


def _template_for(prompting: str) -> string.Template:
    if prompting not in PROMPTING_MODES:
        raise ValueError(f"unknown prompting mode '{prompting}'.{did_you_mean(prompting, PROMPTING_MODES)}")
    return load_template(prompting.replace("-", "_"))


# ----------------------------------------------------------------------------------------------- context


@dataclass(frozen=True)
class AnticipationContext:
    """What one anticipation is about.

    Attributes:
        household: the household with the scenario's situation applied (see :func:`situated_household`).
        fluents: the symbolic state (fact strings) the scene description shows.
        time_of_day: "HH:MM" (24-hour clock), or "" when unknown.
        just_done: instance ids of the task(s) the user has just finished.
        description: the scenario's free text ("A weekday morning; ...").
        requirements: extra facts as free text ("the office clothes are dirty").
        situation: the same facts as state changes (see :mod:`.situation`).
        utterance: for a re-anticipation, what the user said ("Guests are coming over"), else ``None``.
        scenario_id: the scenario (or ``"<after>+utterance:<text>"``), or ``None`` for an ad-hoc state.
        after: for a re-anticipation, the anticipation scenario it interrupts.
    """

    household: Household
    fluents: frozenset[str]
    time_of_day: str = ""
    just_done: tuple[str, ...] = ()
    description: str = ""
    requirements: tuple[str, ...] = ()
    situation: Situation = field(default_factory=Situation)
    utterance: str | None = None
    scenario_id: str | None = None
    after: str | None = None

    def with_utterance(
        self, utterance: str, *, time_of_day: str | None = None, scenario_id: str | None = None
    ) -> AnticipationContext:
        """This context interrupted by ``utterance`` (a preference change)."""
        if not isinstance(utterance, str) or not utterance.strip():
            raise ValueError("an utterance must be a non-empty string such as 'Guests are coming over.'")
        after = self.scenario_id
        sid = scenario_id or (f"{after}{UTTERANCE_MARK}{utterance.strip()}" if after else None)
        return replace(
            self,
            utterance=utterance.strip(),
            time_of_day=time_of_day or self.time_of_day,
            scenario_id=sid,
            after=after,
        )


@dataclass(frozen=True)
class SituatedPrompt(Prompt):
    """A :class:`~.base.Prompt` that also carries its :class:`AnticipationContext` (not compared)."""

    context: AnticipationContext | None = field(default=None, compare=False, repr=False)
    prompting: str = "few-shot"
    k: int = 4


def scenarios_of(household: Household, kind: str | None = None) -> tuple[Scenario, ...]:
    """The household's scenarios, optionally of one ``kind`` (``anticipation``/``preference-change``)."""
    return household.scenarios_of(kind)


def find_scenario(household: Household, scenario_id: str) -> Scenario:
    """The scenario with this id; :class:`~dataplan_env.household.HouseholdError` lists the valid ids."""
    return household.scenario(scenario_id)


def _instance_of(household: Household, instance_id: str, where: str) -> TaskInstance:
    """The catalogue instance of an id, even one this (situated) household no longer offers."""
    family, *params = instance_id.split("/")
    if family not in family_ids():
        raise HouseholdError(
            f"{household.name}: {where}: unknown task '{instance_id}'.{did_you_mean(family, family_ids())}"
        )
    return make_instance(family, tuple(params))


def routine_tasks(household: Household, routine: Routine) -> tuple[TaskInstance, ...]:
    """The tasks of one routine, in order."""
    where = f"routine '{routine.id}'"
    return tuple(_instance_of(household, t, where) for t in routine.tasks)


def scenario_context(
    household: Household, scenario_id: str, *, utterance: str | None = None
) -> AnticipationContext:
    """The context of a scenario of ``household`` (optionally interrupted by an ad-hoc ``utterance``).

    A preference-change scenario gives its predecessor's context (:meth:`Household.predecessor`) with
    its own utterance, time of day and id. The scenario's ``expected`` answer is not part of the context.
    """
    scenario = household.scenario(scenario_id)
    base = household.predecessor(scenario_id)
    if base is not None:
        return scenario_context(household, base.id).with_utterance(
            scenario.utterance or "", time_of_day=scenario.time_of_day or None, scenario_id=scenario_id
        )
    situated = situated_household(household, scenario.situation)
    for task in scenario.just_done:
        _instance_of(household, task, f"scenario '{scenario_id}' just_done")
    context = AnticipationContext(
        household=situated,
        fluents=initial_fluents(situated),
        time_of_day=scenario.time_of_day,
        just_done=scenario.just_done,
        description=scenario.description,
        requirements=scenario.requirements,
        situation=scenario.situation,
        scenario_id=scenario_id,
    )
    return context.with_utterance(utterance) if utterance is not None else context


def context_from_state(
    household: Household,
    fluents: frozenset[str] | None = None,
    *,
    situation: Situation | Mapping[str, Any] | None = None,
    time_of_day: str = "",
    just_done: Sequence[str] = (),
    description: str = "",
    utterance: str | None = None,
) -> AnticipationContext:
    """A context for any state (e.g. observed in an episode); ``fluents`` defaults to the initial state."""
    s = Situation.from_mapping(situation, household)
    situated = situated_household(household, s)
    state = apply_situation(household, fluents, s) if fluents is not None else initial_fluents(situated)
    return AnticipationContext(
        household=situated,
        fluents=state,
        time_of_day=time_of_day,
        just_done=tuple(just_done),
        description=description,
        situation=s,
        utterance=utterance.strip() if utterance else None,
    )


# ----------------------------------------------------------------------------------------------- rendering


def task_list_text(household: Household) -> str:
    """The tasks the household offers: one line per family, its title and its parameter options."""
    by_family: dict[str, list[TaskInstance]] = {}
    for inst in instances(household):
        by_family.setdefault(inst.family, []).append(inst)
    lines = []
    for family, insts in by_family.items():
        title = family_title(family)
        kinds = task_data()["families"][family]["params"]
        if not kinds:
            lines.append(f"- {title}")
            continue
        options = [", ".join(p.replace("_", " ") for p in i.params) for i in insts]
        shown = ", ".join(options) if len(kinds) == 1 else ", ".join(f"({o})" for o in options)
        lines.append(f"- {title} ({', '.join(kinds)}): {shown}")
    return "\n".join(lines)


def _item_states(household: Household, name: str, state: frozenset[str]) -> list[str]:
    item = household.item(name)
    ini = household.initial
    out = [
        p
        for p in ("dirty", "wet", "ironed", "boiled", "fried", "toasted", "baked", "sliced", "rinsed")
        if fact(p, name) in state
    ]
    if item.type == "electronics" and fact("charged", name) not in state:
        out.append("uncharged")
    if name in ini.dusty and fact("dusted", name) not in state:
        out.append("dusty")
    if name in ini.leftover and fact("disposed", name) not in state:
        out.append("leftover")
    fridge = [p.name for p in household.places if p.kind == "fridge"]
    if name in ini.remaining and not any(fact("on", name, f) in state for f in fridge):
        out.append("left out (belongs in the fridge)")
    out += [
        f"contains {split_fact(f)[1]}"
        for f in sorted(state)
        if f.startswith("(poured ") and split_fact(f)[2] == name
    ]
    return out


def scene_description(household: Household, fluents: frozenset[str]) -> dict[str, Any]:
    """The scene as a JSON-ready dict: rooms → places → objects → their states, plus the actors.

    ``{"rooms": {room: {"state": [...], "places": {place: {"state": [...], "objects": {obj: [...]}}}}},
    "actors": {actor: {"at": place, "holding": [...], "contents": {item: container}}}}`` ("contents":
    what is inside the containers the actor holds, only when there is any). Object states: dirty, wet, uncharged, dusty,
    leftover, cooked states, "contains <drink>", "in <container>"; room state: dirty (an initially dirty
    room not yet vacuumed or mopped), vacuumed, mopped; place state: on fire, switched on.
    """
    state = frozenset(fluents)
    where, carried = _locations(state)
    names = set(household.item_names)
    rooms: dict[str, Any] = {}
    for room in household.rooms:
        room_state = [s for s in ("vacuumed", "mopped") if fact(s, room.name) in state]
        if room.name in household.initial.dirty_rooms and not room_state:
            room_state = ["dirty"]
        places: dict[str, Any] = {}
        for place in household.places_in(room.name):
            place_state = [
                label
                for pred, label in (("on-fire", "on fire"), ("switched-on", "switched on"))
                if fact(pred, place.name) in state
            ]
            objects = {}
            for item in household.items:
                if item.name in names and where.get(item.name, ("", None))[0] == place.name:
                    states = _item_states(household, item.name, state)
                    inside = where[item.name][1]
                    objects[item.name] = ([f"in {inside}"] if inside else []) + states
            places[place.name] = {"state": place_state, "objects": objects}
        rooms[room.name] = {"state": room_state, "places": places}
    actors: dict[str, Any] = {}
    for f in sorted(state):
        parts = split_fact(f)
        if parts[0] == "at" and len(parts) == 3:
            actors.setdefault(parts[1], {"at": parts[2], "holding": []})
    for f in sorted(state):
        parts = split_fact(f)
        if parts[0] == "holding" and parts[1] in actors:
            actors[parts[1]]["holding"].append(parts[2])
    for name, (actor, container) in sorted(carried.items()):
        if actor in actors:  # inside something the actor holds: "contents": {item: its container}
            actors[actor].setdefault("contents", {})[name] = container
    return {"rooms": rooms, "actors": actors}


def _locations(state: frozenset[str]) -> tuple[dict[str, tuple[str, str | None]], dict[str, tuple[str, str]]]:
    """Where each item is: ``({item: (place, its container or None)}, {item: (actor, its container)})``.

    Containers nest (a plate in the tray) and move with their contents, so an item's place or holder is
    that of the outermost container; an item held directly is in neither map (see ``holding``).
    """
    on: dict[str, str] = {}
    inside: dict[str, str] = {}
    held: dict[str, str] = {}
    for f in state:
        parts = split_fact(f)
        if len(parts) == 3 and parts[0] == "on":
            on[parts[1]] = parts[2]
        elif len(parts) == 3 and parts[0] == "in":
            inside[parts[1]] = parts[2]
        elif len(parts) == 3 and parts[0] == "holding":
            held[parts[2]] = parts[1]
    where: dict[str, tuple[str, str | None]] = {item: (place, None) for item, place in on.items()}
    carried: dict[str, tuple[str, str]] = {}
    for item, container in inside.items():
        outer, seen = container, {item}
        while outer in inside and outer not in seen:  # a cycle cannot arise from the domain; guard anyway
            seen.add(outer)
            outer = inside[outer]
        if outer in on:
            where[item] = (on[outer], container)
        elif outer in held:
            carried[item] = (held[outer], container)
    return where, carried


def scene_json(household: Household, fluents: frozenset[str]) -> str:
    """:func:`scene_description` as one line of JSON (stable key order)."""
    return json.dumps(scene_description(household, fluents), ensure_ascii=False, separators=(", ", ": "))


def observations_text(household: Household) -> str:
    """The household's routines, one numbered observation each (its time, description and tasks)."""
    if not household.routines:
        return "(no prior observations)"
    blocks = []
    for n, routine in enumerate(household.routines, start=1):
        tasks = "; ".join(t.title for t in routine_tasks(household, routine))
        head = f"Observation {n} ({routine.id}, at {routine.time_of_day}):"
        blocks.append(f"{head} {routine.description}\n  Tasks, in order: {tasks}.")
    return "\n".join(blocks)


def scenario_text(context: AnticipationContext) -> str:
    """The scenario part of a prompt (time, description, the task just done, facts, utterance)."""
    h = context.household
    lines = []
    if context.time_of_day:
        lines.append(f"Time of day: {context.time_of_day}.")
    if context.description:
        lines.append(context.description)
    if context.just_done:
        done = "; ".join(_instance_of(h, t, "just_done").title for t in context.just_done)
        lines.append(f"The user has just done: {done}.")
    if context.requirements:
        lines.append("Facts: " + "; ".join(context.requirements) + ".")
    if context.utterance:
        lines.append(f'Then the user says: "{context.utterance}"')
        lines.append(
            "This changes the user's plans: anticipate the tasks that now follow from what they said."
        )
    return "\n".join(lines)


def build_prompt(context: AnticipationContext, *, prompting: str = "few-shot", k: int = 4) -> SituatedPrompt:
    """Render ``context`` with the ``prompting`` template into a prompt asking for ``k`` tasks."""
    check_k(k)
    template = _template_for(prompting)
    h = context.household
    values = {
        "task_list": task_list_text(h),
        "scene_json": scene_json(h, context.fluents),
        "observations": observations_text(h),
        "scenario": scenario_text(context),
        "k": str(k),
    }
    assert set(values) == set(_PLACEHOLDERS)
    try:
        user = template.substitute(values)
        system = load_template("system").substitute(values)
    except (KeyError, ValueError) as exc:
        raise ValueError(
            f"prompt template for '{prompting}' has a bad placeholder ({exc}); "
            f"valid placeholders: {', '.join('$' + p for p in _PLACEHOLDERS)}"
        ) from exc
    return SituatedPrompt(
        system=system.strip(),
        user=user.strip(),
        scenario_id=context.scenario_id,
        context=context,
        prompting=prompting,
        k=k,
    )
