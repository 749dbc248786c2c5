"""`dataplan simulate/demo --sim mujoco [--video FILE]`: the same episode as symbolic, acted out."""

from __future__ import annotations

import json

import pytest

from dataplan_agent.cli import main

pytest.importorskip("mujoco")


def run(capsys, *argv: str) -> tuple[int, str, str]:
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_simulate_on_mujoco_matches_symbolic_and_reports_the_checks(capsys) -> None:
    args = ("simulate", "--tasks", "serve_drink/juice", "--pickup-failures", "1", "--json")
    code, out, _ = run(capsys, *args)
    symbolic = json.loads(out)
    code_mj, out_mj, _ = run(capsys, *args, "--sim", "mujoco")
    mujoco = json.loads(out_mj)
    assert code == code_mj == 0
    assert {k: v for k, v in mujoco.items() if k != "sim"} == symbolic
    assert mujoco["sim"]["pose_check_failures"] == 0 and mujoco["sim"]["pose_checks"] > 5


def test_video_needs_mujoco_and_a_video_suffix(capsys, tmp_path) -> None:
    code, _, err = run(capsys, "simulate", "--tasks", "serve_drink/juice", "--video", str(tmp_path / "a.mp4"))
    assert code != 0 and "--sim mujoco" in err
    code, _, err = run(capsys, "simulate", "--tasks", "serve_drink/juice", "--sim", "mujoco", "--video",
                       str(tmp_path / "a.avi"))
    assert code != 0 and ".mp4 or .gif" in err


def test_demo_writes_a_video_of_the_episode(capsys, tmp_path, monkeypatch) -> None:
    import imageio.v3 as iio

    from dataplan_agent import simulate

    monkeypatch.setattr(simulate, "VIDEO_FPS", 0.25)  # a short clip: one frame per 4 s of episode time
    path = tmp_path / "demo.mp4"
    try:
        code, out, _ = run(capsys, "demo", "--sim", "mujoco", "--video", str(path), "--policy", "open-loop")
    except Exception as e:  # no GL backend on this machine
        if "MUJOCO_GL" in str(e):
            pytest.skip(str(e))
        raise
    assert code == 0 and f"video: {path}" in out
    frames = iio.imread(path)
    assert frames.shape[0] > 20 and frames.shape[1:] == (480, 640, 3) and frames.std() > 20
