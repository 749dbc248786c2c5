"""One line on stderr when first-run work (filling a cache) takes longer than a second.

On an empty cache folder the first command grounds the domain, plans the travel distances with OMPL,
runs the translator for the mutex groups and builds the MuJoCo scene: seconds each, where a warm cache
takes milliseconds.  Such work runs inside :func:`first_run_notice`; if it is still running after
:data:`NOTICE_AFTER_S`, one line (``dataplan: building ... (first run, a few seconds)...``) says what it
is doing, so the command does not look hung.  Quick work prints nothing, and each line at most once
per process.  (The MuJoCo scene is built in every process; it is announced only when it is slow.)  ``$DATAPLAN_NOTICE_AFTER_S`` changes the threshold (0: announce all first-run work).
"""

from __future__ import annotations

import os
import sys
import threading
from collections.abc import Iterator
from contextlib import contextmanager

NOTICE_AFTER_S = 1.0
"""How long [s] first-run work runs before it is announced (unless ``$DATAPLAN_NOTICE_AFTER_S`` says)."""
NOTICE_AFTER_ENV = "DATAPLAN_NOTICE_AFTER_S"

_said: set[str] = set()
_lock = threading.Lock()


def _say(line: str) -> None:
    with _lock:
        if line in _said:
            return
        _said.add(line)
    print(line, file=sys.stderr, flush=True)


def notice_after_s() -> float:
    """``$DATAPLAN_NOTICE_AFTER_S`` [s] if it is a number >= 0, else :data:`NOTICE_AFTER_S`."""
    try:
        value = float(os.environ.get(NOTICE_AFTER_ENV, ""))
    except ValueError:
        return NOTICE_AFTER_S
    return value if 0 <= value < 1e6 else NOTICE_AFTER_S  # also rejects nan and inf


@contextmanager
def first_run_notice(what: str, after_s: float | None = None, *, first_run: bool = True) -> Iterator[None]:
    """Announce ``what`` (e.g. ``"building the grounding cache for household-1"``) on stderr if the
    block is still running after ``after_s`` [s] (default :func:`notice_after_s`); ``first_run=False``
    for work that no cache saves (the line then says only "a few seconds")."""
    delay = notice_after_s() if after_s is None else after_s
    line = f"dataplan: {what} ({'first run, ' if first_run else ''}a few seconds)..."
    if delay <= 0:
        _say(line)
        yield
        return
    timer = threading.Timer(delay, _say, (line,))
    timer.daemon = True  # never keeps a process alive
    timer.start()
    try:
        yield
    finally:
        timer.cancel()
