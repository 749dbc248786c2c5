"""A short training run of the RL baseline (planner demonstrations -> BC -> MaskablePPO): the log, the
masks, the step limit and the saved model.  Needs the [rl] extra (`make rl`); skipped, with that reason,
without it."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

torch = pytest.importorskip("torch", reason="the [rl] extra is not installed (make rl, or pip install "
                                            "torch==2.13.0 && pip install -e '.[rl]')")
sb3_contrib = pytest.importorskip("sb3_contrib", reason="the [rl] extra is not installed (make rl)")

from dataplan_agent.rl.config import TrainConfig, make_env
from dataplan_agent.rl.train import CURVE_HEADER, train

CONFIG = TrainConfig(tasks=("serve_drink/juice",), demo_episodes=4, bc_epochs=30, ppo_steps=2048, n_envs=2,
                     n_steps=256, batch_size=128, eval_every=1024, eval_episodes=2, max_episode_steps=25, net=(64,))


@pytest.fixture(scope="module")
def trained(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, dict]:
    out = tmp_path_factory.mktemp("rl")
    return out, train(CONFIG, out, progress=False)


def test_the_run_logs_every_phase_and_keeps_the_chosen_checkpoint(trained: tuple[Path, dict]) -> None:
    import csv

    out, document = trained
    with (out / "learning_curve.csv").open() as handle:
        rows = list(csv.DictReader(handle))
    assert tuple(rows[0]) == CURVE_HEADER
    phases = [r["phase"] for r in rows]
    assert phases == ["init"] + ["bc"] * 30 + ["bc_done", "ppo", "ppo"]
    assert [int(r["env_steps"]) for r in rows if r["phase"] == "ppo"] == [1024, 2048]
    assert float(rows[-1]["cpu_s"]) > 0 and float(rows[-1]["wall_s"]) >= float(rows[1]["wall_s"])
    # behaviour cloning fits the planner's decisions (the untrained policy agrees on almost none)
    assert document["bc_accuracy"] >= 0.9 and document["demonstrations"]["successes"] == 4
    chosen = out / "checkpoints" / document["chosen_checkpoint"]
    assert chosen.read_bytes() == (out / "model.zip").read_bytes()
    assert json.loads((out / "run.json").read_text())["config"]["tasks"] == ["serve_drink/juice"]
    # stable-baselines3's own statistics: one row per PPO update (2048 steps of 2 envs x 256)
    with (out / "ppo" / "progress.csv").open() as handle:
        updates = list(csv.DictReader(handle))
    assert [int(u["time/total_timesteps"]) for u in updates] == [512, 1024, 1536, 2048]
    assert all(np.isfinite(float(u["train/value_loss"])) for u in updates[1:])


def test_the_saved_model_round_trips_and_respects_the_masks(trained: tuple[Path, dict], tmp_path: Path) -> None:
    from sb3_contrib import MaskablePPO

    out, _ = trained
    model = MaskablePPO.load(out / "model.zip", device="cpu")
    model.save(tmp_path / "again.zip")
    again = MaskablePPO.load(tmp_path / "again.zip", device="cpu")
    for name, tensor in model.policy.state_dict().items():
        assert torch.equal(tensor, again.policy.state_dict()[name]), name
    env = make_env(CONFIG)
    raw = env.unwrapped
    obs, _ = env.reset(seed=123)
    steps, done = 0, False
    while not done:
        mask = raw.action_masks()
        action = int(model.predict(obs, action_masks=mask, deterministic=True)[0])
        assert mask[action], raw.action_name(action)  # MaskablePPO never picks a masked-out action
        assert action == int(again.predict(obs, action_masks=mask, deterministic=True)[0])
        obs, _, terminated, truncated, info = env.step(action)
        assert not any(e["type"] == "illegal" for e in info["events"])
        steps, done = steps + 1, terminated or truncated
    assert steps <= CONFIG.max_episode_steps


def test_the_training_env_stops_a_waiting_robot_at_the_step_limit() -> None:
    env = make_env(CONFIG)
    env.reset(seed=0)
    steps, truncated = 0, False
    while not truncated:
        _, _, terminated, truncated, _ = env.step(0)
        assert not terminated
        steps += 1
    assert steps == CONFIG.max_episode_steps
    assert np.asarray(env.unwrapped.action_masks()).sum() > 1  # a decision was pending: it was the limit


def test_bench_rl_plays_every_robot_on_the_same_held_out_seeds(trained: tuple[Path, dict], tmp_path: Path) -> None:
    from dataplan_agent.bench.records import read_rows
    from dataplan_agent.bench.rl import RLBenchConfig, run_rl
    from dataplan_agent.rl.evaluate import held_out_seeds

    out, _ = trained
    config = RLBenchConfig(CONFIG, model=out / "model.zip", episodes=2, robots=("random", "trained", "open-loop"))
    summary = run_rl(config, tmp_path / "bench")
    trials = read_rows(tmp_path / "bench" / "trials.csv")
    assert [(r["robot"], int(r["seed"])) for r in trials] == [
        (robot, seed) for robot in config.robots for seed in held_out_seeds(2)]
    assert {s.robot for s in summary} == set(config.robots)
    planner = next(s for s in summary if s.robot == "open-loop")
    assert planner.success_rate == 1.0 and planner.makespan_s is not None  # the planner solves juice alone
    assert (tmp_path / "bench" / "learning_curve.png").stat().st_size > 1000
    again = run_rl(config, tmp_path / "bench")  # resumed: nothing is played twice
    assert len(read_rows(tmp_path / "bench" / "trials.csv")) == len(trials) and again == summary
