"""The user's folders: caches and recordings follow platformdirs, with the documented overrides."""

from __future__ import annotations

from pathlib import Path

import platformdirs
import pytest

from dataplan_agent.anticipation.factory import RECORDINGS_ENV, default_recordings_dir
from dataplan_env import paths
from dataplan_env.geometry.distances import default_cache_dir
from dataplan_env.symbolic import ground_cache


@pytest.fixture
def bare(monkeypatch: pytest.MonkeyPatch) -> pytest.MonkeyPatch:
    for name in (paths.CACHE_DIR_ENV, "XDG_CACHE_HOME", "XDG_DATA_HOME", RECORDINGS_ENV):
        monkeypatch.delenv(name, raising=False)
    return monkeypatch


def test_cache_dir_precedence(bare: pytest.MonkeyPatch, tmp_path: Path) -> None:
    assert paths.cache_dir() == platformdirs.user_cache_path("dataplan", appauthor=False)
    bare.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
    assert paths.cache_dir() == tmp_path / "xdg" / "dataplan"
    bare.setenv(paths.CACHE_DIR_ENV, str(tmp_path / "mine"))
    assert paths.cache_dir() == tmp_path / "mine"
    # one rule for every cache: the grounding and the travel distances ask the same function
    assert ground_cache.cache_dir() == default_cache_dir() == tmp_path / "mine"


def test_recordings_default_to_the_user_data_folder(bare: pytest.MonkeyPatch, tmp_path: Path) -> None:
    default = default_recordings_dir()
    assert default == platformdirs.user_data_path("dataplan", appauthor=False) / "recordings" / "anticipation"
    assert not default.is_relative_to(Path.cwd())
    bare.setenv("XDG_DATA_HOME", str(tmp_path / "share"))
    assert default_recordings_dir() == tmp_path / "share" / "dataplan" / "recordings" / "anticipation"
    bare.setenv(RECORDINGS_ENV, str(tmp_path / "rec"))
    assert default_recordings_dir() == tmp_path / "rec"
