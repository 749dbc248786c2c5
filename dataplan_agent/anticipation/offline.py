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
import time
from collections.abc import Sequence

from dataplan_env.household import Household, HouseholdError

from .base import AnticipationResult, Prompt, Timings, check_k
from .catalogue import resolver_for
from .normalize import assess, conclude
from .offline_knowledge import OfflineKnowledge, default_knowledge
from .offline_scorer import ScoredTask, Scorer
from .prompts import UTTERANCE_MARK, AnticipationContext, SituatedPrompt, scenario_context

__all__ = ["OFFLINE_MODEL", "OfflineAnticipator", "OfflineKnowledge", "ScoredTask"]

OFFLINE_MODEL = "offline"
"""The ``model`` value of the offline anticipator's results."""


class OfflineAnticipator:
    """Deterministic anticipation from the household's data; implements :class:`~.base.Anticipator`.

    Args:
        household: the household whose routines and scenarios the anticipator reads.
        knowledge: the authored rules and weights (default: ``assets/anticipation.toml``).
    """

    def __init__(self, household: Household, *, knowledge: OfflineKnowledge | None = None) -> None:
        self.household = household
        self.knowledge = knowledge or default_knowledge()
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
        return Scorer(context, self.knowledge).rank()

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
