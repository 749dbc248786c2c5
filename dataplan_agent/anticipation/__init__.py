"""Task anticipation: predict the human's next high-level tasks (Claude, offline, record/replay).

Typical use::

    from dataplan_env.household import load_household
    from dataplan_agent.anticipation import build_prompt, make_anticipator, scenario_context

    household = load_household("household-1")
    context = scenario_context(household, "h1-evening")           # or context_from_state(...)
    prompt = build_prompt(context, prompting="cot", k=4)
    result = make_anticipator(context.household, "offline").anticipate(prompt, 4)
    [t.instance for t in result.tasks]

Names are imported lazily (on first attribute access), so importing this package is cheap.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

_EXPORTS = {
    "base": (
        "API_KEY_ENV",
        "DEFAULT_MODEL",
        "AnticipationResult",
        "AnticipationStatus",
        "Anticipator",
        "Prompt",
        "Resolver",
        "TaskRef",
        "Timings",
    ),
    "catalogue": ("resolver_for", "task_ref"),
    "claude": ("ClaudeAnticipator", "ClaudeConfig"),
    "factory": ("LLM_CHOICES", "default_recordings_dir", "make_anticipator"),
    "fallback": ("AnticipationFallbackWarning", "FallbackAnticipator"),
    "offline": ("OFFLINE_MODEL", "OfflineAnticipator", "OfflineKnowledge", "ScoredTask"),
    "prompts": (
        "PROMPTING_MODES",
        "AnticipationContext",
        "SituatedPrompt",
        "build_prompt",
        "context_from_state",
        "find_scenario",
        "scenario_context",
        "scenarios_of",
        "scene_description",
        "scene_json",
    ),
    "replay": ("RecordingStore", "ReplayAnticipator"),
    "scoring": ("Prediction", "ScoreMode", "score_per_respondent", "score_top4", "write_score_csvs"),
}
_WHERE = {name: module for module, names in _EXPORTS.items() for name in names}

__all__ = [
    "API_KEY_ENV",
    "DEFAULT_MODEL",
    "LLM_CHOICES",
    "OFFLINE_MODEL",
    "PROMPTING_MODES",
    "AnticipationContext",
    "AnticipationFallbackWarning",
    "AnticipationResult",
    "AnticipationStatus",
    "Anticipator",
    "ClaudeAnticipator",
    "ClaudeConfig",
    "FallbackAnticipator",
    "OfflineAnticipator",
    "OfflineKnowledge",
    "Prediction",
    "Prompt",
    "RecordingStore",
    "ReplayAnticipator",
    "Resolver",
    "ScoreMode",
    "ScoredTask",
    "SituatedPrompt",
    "TaskRef",
    "Timings",
    "build_prompt",
    "context_from_state",
    "default_recordings_dir",
    "find_scenario",
    "make_anticipator",
    "resolver_for",
    "scenario_context",
    "scenarios_of",
    "scene_description",
    "scene_json",
    "score_per_respondent",
    "score_top4",
    "task_ref",
    "write_score_csvs",
]


def __getattr__(name: str) -> Any:
    module = _WHERE.get(name)
    if module is None:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(importlib.import_module(f"{__name__}.{module}"), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__))


if TYPE_CHECKING:

    from .base import (
        API_KEY_ENV,
        DEFAULT_MODEL,
        AnticipationResult,
        AnticipationStatus,
        Anticipator,
        Prompt,
        Resolver,
        TaskRef,
        Timings,
    )
    from .catalogue import resolver_for, task_ref
    from .claude import ClaudeAnticipator, ClaudeConfig
    from .factory import LLM_CHOICES, default_recordings_dir, make_anticipator
    from .fallback import AnticipationFallbackWarning, FallbackAnticipator
    from .offline import OFFLINE_MODEL, OfflineAnticipator, OfflineKnowledge, ScoredTask
    from .prompts import (
        PROMPTING_MODES,
        AnticipationContext,
        SituatedPrompt,
        build_prompt,
        context_from_state,
        find_scenario,
        scenario_context,
        scenarios_of,
        scene_description,
        scene_json,
    )
    from .replay import RecordingStore, ReplayAnticipator
    from .scoring import Prediction, ScoreMode, score_per_respondent, score_top4, write_score_csvs
