"""Test-wide settings: keep the caches inside the checkout, never in the user's home; headless rendering."""

from __future__ import annotations

import os
from pathlib import Path

# Groundings and travel distances are computed once per household and cached; local runs reuse this
# folder (git-ignored) instead of ~/.cache/dataplan.  A folder set from outside wins: .ci/run sets an
# empty one, so CI tests the first-run paths.
os.environ.setdefault("DATAPLAN_CACHE_DIR", str(Path(__file__).resolve().parent.parent / ".pytest_cache"
                                                / "dataplan-geometry"))
# The one-line first-run notices (dataplan_env.progress) depend on how fast cold work runs on a loaded
# machine; tests that check a command's stderr line by line must not see them.  test_progress and
# test_fresh_machine test the notices themselves with their own thresholds.
os.environ.setdefault("DATAPLAN_NOTICE_AFTER_S", "100000")
# MuJoCo's default GL backend (GLFW) needs a display and aborts the whole process without one; the
# Makefile exports MUJOCO_GL=egl, and a plain `pytest` run gets the same (a value set outside wins).
if not os.environ.get("DISPLAY"):
    os.environ.setdefault("MUJOCO_GL", "egl")
