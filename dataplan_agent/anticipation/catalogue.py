"""The anticipators' view of the task catalogue: free text → :class:`~.base.TaskRef`.

The fuzzy matching lives in :func:`dataplan_env.tasks.resolve.resolve`; this module only adapts it to the
:data:`~.base.Resolver` signature. A :class:`TaskRef` carries the family id, the parameters the text
*stated* ("" where it did not, so scoring can compare "serve a drink" with "serve a drink (coke)") and the
instance id the text resolved to (a stated-less request takes the family's default instance).
"""

from __future__ import annotations

import logging

from dataplan_env.household import Household
from dataplan_env.tasks.catalogue import TaskInstance
from dataplan_env.tasks.resolve import MAX_TEXT, resolve

from .base import Resolver, TaskRef

__all__ = ["resolver_for", "task_ref"]

logger = logging.getLogger(__name__)


def task_ref(instance: TaskInstance) -> TaskRef:
    """The :class:`TaskRef` of a catalogue instance (its stated parameters, else its full ones)."""
    params = instance.given if len(instance.given) == len(instance.params) else instance.params
    return TaskRef(instance.family, tuple(params), instance.instance)


def resolver_for(household: Household) -> Resolver:
    """A resolver over the tasks ``household`` offers; it never raises and caches its answers.

    Text that names no offered task (a hallucination) gives ``None``.
    """
    cache: dict[str, TaskRef | None] = {}

    def resolve_text(text: str) -> TaskRef | None:
        if not isinstance(text, str) or len(text) > MAX_TEXT:
            return None
        if text in cache:
            return cache[text]
        try:
            found = resolve(text, household)
        except Exception as exc:  # noqa: BLE001 - model text must never crash the caller
            logger.debug("task resolver failed on %r: %s", text, exc)
            found = None
        ref = task_ref(found) if found is not None else None
        if len(cache) < 4096:
            cache[text] = ref
        return ref

    resolve_text.__name__ = f"resolve_in_{household.name.replace('-', '_')}"
    return resolve_text
