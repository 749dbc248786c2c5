"""Test-wide settings: keep the geometry cache inside the checkout, never in the user's home."""

from __future__ import annotations

import os
from pathlib import Path

# Travel distances are computed with OMPL once per household and cached; tests reuse this folder
# across runs (it is git-ignored) instead of writing to ~/.cache/dataplan.
os.environ.setdefault("DATAPLAN_CACHE_DIR", str(Path(__file__).resolve().parent.parent / ".pytest_cache"
                                                / "dataplan-geometry"))
