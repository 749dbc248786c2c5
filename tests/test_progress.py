"""The first-run notice: one stderr line for slow cache-filling work, nothing for quick work."""

from __future__ import annotations

import time

import pytest

from dataplan_env import progress


@pytest.fixture(autouse=True)
def _forget(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(progress, "_said", set())
    monkeypatch.delenv(progress.NOTICE_AFTER_ENV, raising=False)


def test_slow_work_is_announced_once_on_stderr(capsys: pytest.CaptureFixture[str]) -> None:
    for _ in range(2):
        with progress.first_run_notice("building the test cache", after_s=0.05):
            time.sleep(0.3)
    captured = capsys.readouterr()
    assert captured.err == "dataplan: building the test cache (first run, a few seconds)...\n"
    assert captured.out == ""


def test_quick_work_prints_nothing(capsys: pytest.CaptureFixture[str]) -> None:
    with progress.first_run_notice("building the test cache", after_s=0.5):
        pass
    time.sleep(0.7)  # past the threshold: the cancelled timer stays silent
    assert capsys.readouterr().err == ""


def test_threshold_from_the_environment(monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]) -> None:
    assert progress.notice_after_s() == progress.NOTICE_AFTER_S == 1.0
    for bad in ("soon", "-1", "nan", "inf"):
        monkeypatch.setenv(progress.NOTICE_AFTER_ENV, bad)
        assert progress.notice_after_s() == 1.0
    monkeypatch.setenv(progress.NOTICE_AFTER_ENV, "0")
    assert progress.notice_after_s() == 0.0
    with progress.first_run_notice("grounding"):
        pass
    assert capsys.readouterr().err == "dataplan: grounding (first run, a few seconds)...\n"


def test_work_that_no_cache_saves_does_not_claim_a_first_run(capsys: pytest.CaptureFixture[str]) -> None:
    with progress.first_run_notice("building the scene", after_s=0, first_run=False):
        pass
    assert capsys.readouterr().err == "dataplan: building the scene (a few seconds)...\n"
