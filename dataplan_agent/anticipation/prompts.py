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

import string
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace
from functools import lru_cache
from typing import Any

from dataplan_env import paths
from dataplan_env.household import Household, HouseholdError, Routine, Scenario
from dataplan_env.names import did_you_mean
from dataplan_env.situation import Situation, apply_situation, situated_household
from dataplan_env.symbolic.facts import initial_fluents
from dataplan_env.tasks.catalogue import (
    TaskInstance,
    family_ids,
    family_title,
    instances,
    make_instance,
    task_data,
)

from .base import Prompt, check_k
from .scene import scene_description, scene_json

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
