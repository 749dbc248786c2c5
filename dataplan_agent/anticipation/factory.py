"""Build an anticipator by name: ``offline`` (the default), ``claude`` or ``replay``.

* ``offline``: :class:`~.offline.OfflineAnticipator`, no network, deterministic.
* ``claude``: :class:`~.claude.ClaudeAnticipator` recording every completed interaction to the recordings
  directory, wrapped in a :class:`~.fallback.FallbackAnticipator` that answers with the offline model (and
  warns, and sets ``fallback=True``) when Claude is unavailable: no ``$ANTHROPIC_API_KEY``, network or API
  failure.
* ``replay``: :class:`~.replay.ReplayAnticipator` answering from the recordings directory, offline.

The recordings directory is ``recordings_dir`` if given, else ``$DATAPLAN_RECORDINGS``, else
``recordings/anticipation`` in the user's data folder (:func:`dataplan_env.paths.data_dir`, e.g.
``~/.local/share/dataplan``), never the working directory unless asked (pass ``--recordings DIR`` to keep
a project's recordings next to its results). Replay finds a recording by (model, system prompt, user prompt), so
replay with the ``model`` the recordings were made with.
"""

from __future__ import annotations

import os
from pathlib import Path

from dataplan_env.household import Household
from dataplan_env.names import did_you_mean
from dataplan_env.paths import data_dir

from .base import DEFAULT_MODEL, Anticipator
from .catalogue import resolver_for
from .claude import ClaudeAnticipator, ClaudeConfig
from .fallback import FallbackAnticipator
from .offline import OfflineAnticipator
from .replay import RecordingStore, ReplayAnticipator

__all__ = ["LLM_CHOICES", "RECORDINGS_ENV", "default_recordings_dir", "make_anticipator"]

LLM_CHOICES = ("offline", "claude", "replay")
"""The anticipator names :func:`make_anticipator` accepts."""
RECORDINGS_ENV = "DATAPLAN_RECORDINGS"
"""Environment variable naming the default recordings directory."""


def default_recordings_dir() -> Path:
    """``$DATAPLAN_RECORDINGS`` if set, else ``recordings/anticipation`` in the user's data folder."""
    configured = os.environ.get(RECORDINGS_ENV)
    return Path(configured) if configured else data_dir() / "recordings" / "anticipation"


def make_anticipator(
    household: Household,
    llm: str = "offline",
    *,
    recordings_dir: str | Path | None = None,
    model: str = DEFAULT_MODEL,
    config: ClaudeConfig | None = None,
    api_key: str | None = None,
    cycle: bool = False,
    fallback: bool = True,
) -> Anticipator:
    """The anticipator called ``llm`` for ``household`` (tasks resolve against its catalogue).

    Args:
        household: the household (situation applied, if any); its catalogue is the task list.
        llm: ``offline``, ``claude`` or ``replay``.
        recordings_dir: where ``claude`` records and ``replay`` reads (default :func:`default_recordings_dir`).
        model: the Claude model id (``config.model`` wins when ``config`` is given).
        config: Claude request settings (base URL, timeouts, retries).
        api_key: an explicit key (tests); otherwise ``$ANTHROPIC_API_KEY`` is read.
        cycle: replay wraps around when a prompt has fewer recordings than calls.
        fallback: wrap ``claude`` in a fallback to the offline anticipator (interactive use); the
            benchmarks pass ``False`` so that an unavailable model counts as errors, not as offline
            answers.
    """
    if llm not in LLM_CHOICES:
        raise ValueError(f"unknown anticipator '{llm}'.{did_you_mean(llm, LLM_CHOICES)}")
    offline = OfflineAnticipator(household)
    if llm == "offline":
        return offline
    store = RecordingStore(recordings_dir if recordings_dir is not None else default_recordings_dir())
    resolve = resolver_for(household)
    if llm == "replay":
        return ReplayAnticipator(store, resolve, model=config.model if config else model, cycle=cycle)
    claude = ClaudeAnticipator(resolve, config or ClaudeConfig(model=model), api_key=api_key, recorder=store)
    return FallbackAnticipator(claude, offline) if fallback else claude
