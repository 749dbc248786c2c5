"""One line on stderr when first-run work (filling a cache) takes longer than a second.

On an empty cache folder the first command grounds the domain, plans the travel distances with OMPL,
runs the translator for the mutex groups and builds the MuJoCo scene: seconds each, where a warm cache
takes milliseconds.  Such work runs inside :func:`first_run_notice`; if it is still running after
:data:`NOTICE_AFTER_S`, one line (``dataplan: building ... (first run, a few seconds)...``) says what it
is doing, so the command does not look hung.  Quick work prints nothing, and each line at most once
per process.
"""

from __future__ import annotations

import sys
import threading
from collections.abc import Iterator
from contextlib import contextmanager

NOTICE_AFTER_S = 1.0
"""How long [s] first-run work runs before it is announced."""

_said: set[str] = set()
_lock = threading.Lock()


def _say(what: str) -> None:
    with _lock:
        if what in _said:
            return
        _said.add(what)
    print(f"dataplan: {what} (first run, a few seconds)...", file=sys.stderr, flush=True)


@contextmanager
def first_run_notice(what: str, after_s: float = NOTICE_AFTER_S) -> Iterator[None]:
    """Announce ``what`` (e.g. ``"building the grounding cache for household-1"``) on stderr if the
    block is still running after ``after_s`` [s]."""
    timer = threading.Timer(after_s, _say, (what,))
    timer.daemon = True  # never keeps a process alive
    timer.start()
    try:
        yield
    finally:
        timer.cancel()
