"""Work folders for planner runs, and the sweep of those a killed process left behind.

Each search writes its SAS input and plans into a fresh temporary folder that the caller removes when the
search returns; a process killed with SIGKILL cannot, so its folders stay.  Folders are named after the
process that made them (``dataplan-fd-<pid>-...``), and the first folder a process makes sweeps away the
ones whose process no longer runs.  A folder of a live process (or of a reused pid) is never touched.
"""

from __future__ import annotations

import os
import shutil
import tempfile
import threading
from pathlib import Path

PREFIX = "dataplan-fd-"
_swept = False
_lock = threading.Lock()


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # another user's process: alive
        return True
    return True


def sweep_stale(root: Path | None = None) -> list[Path]:
    """Remove the work folders under ``root`` (the temp folder) whose process has ended; the removed ones."""
    removed = []
    for path in Path(root or tempfile.gettempdir()).glob(f"{PREFIX}*-*"):
        pid = path.name[len(PREFIX):].split("-", 1)[0]
        if pid.isdigit() and int(pid) != os.getpid() and not _alive(int(pid)) and path.is_dir():
            shutil.rmtree(path, ignore_errors=True)
            removed.append(path)
    return removed


def work_dir() -> Path:
    """A new work folder for one planner run (the caller removes it); sweeps stale ones once per process."""
    global _swept
    with _lock:
        if not _swept:
            _swept = True
            sweep_stale()
    return Path(tempfile.mkdtemp(prefix=f"{PREFIX}{os.getpid()}-"))
