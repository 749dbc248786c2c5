"""Train a robot: planner demonstrations -> behaviour cloning -> MaskablePPO fine-tuning.

``train(config, out)`` writes into ``out``:

* ``learning_curve.csv``: one row per BC epoch and per validation (phase, environment steps, loss,
  accuracy, validation success and return, wall and CPU seconds since the start);
* ``checkpoints/bc.zip`` and ``checkpoints/ppo_<steps>.zip`` (MaskablePPO files);
* ``ppo/progress.csv``: stable-baselines3's own statistics per PPO update (losses, entropy, KL, clip
  fraction, explained variance);
* ``model.zip``: the checkpoint with the best validation success (ties: the later one), and
  ``run.json``: the config, the timings and which checkpoint was chosen.

Validation episodes (:data:`~dataplan_agent.rl.config.VALIDATION_SEED0`) pick the checkpoint; the held-out
test seeds of the comparison are never used here.  torch runs on one thread (the machine is shared).
"""

from __future__ import annotations

import csv
import json
import shutil
import time
from pathlib import Path
from typing import Any

from dataplan_agent.rl import require_rl
from dataplan_agent.rl.config import VALIDATION_SEED0, TrainConfig, make_env

CURVE_HEADER = ("phase", "env_steps", "bc_epoch", "loss", "bc_accuracy", "val_success", "val_return", "wall_s",
                "cpu_s")


class _Clock:
    def __init__(self) -> None:
        self.wall0, self.cpu0 = time.perf_counter(), time.process_time()

    def now(self) -> tuple[float, float]:
        return round(time.perf_counter() - self.wall0, 2), round(time.process_time() - self.cpu0, 2)


def train(config: TrainConfig, out: str | Path, *, progress: bool = True) -> dict[str, Any]:
    """Run the three phases; returns the ``run.json`` document."""
    require_rl()
    import torch
    from sb3_contrib import MaskablePPO
    from stable_baselines3.common.logger import configure
    from stable_baselines3.common.vec_env import DummyVecEnv
    from tqdm import tqdm

    from dataplan_agent.rl.bc import clone
    from dataplan_agent.rl.demos import collect
    from dataplan_agent.rl.evaluate import success_rate

    torch.set_num_threads(1)
    torch.manual_seed(config.seed)
    out = Path(out)
    (out / "checkpoints").mkdir(parents=True, exist_ok=True)
    clock = _Clock()
    curve = open(out / "learning_curve.csv", "w", newline="")  # noqa: SIM115 - closed below
    log = csv.DictWriter(curve, CURVE_HEADER)
    log.writeheader()
    val_seeds = [VALIDATION_SEED0 + i for i in range(config.eval_episodes)]

    def row(**cells: Any) -> None:
        wall, cpu = clock.now()
        log.writerow({**dict.fromkeys(CURVE_HEADER, ""), **cells, "wall_s": wall, "cpu_s": cpu})
        curve.flush()

    seed0 = config.seed * 1_000_000
    with tqdm(total=config.demo_episodes, desc="planner demonstrations", disable=not progress) as bar:
        demos = collect(config, config.demo_episodes, seed0, bar.update)
    vec = DummyVecEnv([lambda: make_env(config) for _ in range(config.n_envs)])
    vec.seed(seed0 + config.demo_episodes)
    model = MaskablePPO("MlpPolicy", vec, learning_rate=config.ppo_lr, n_steps=config.n_steps,
                        batch_size=config.batch_size, n_epochs=4, gamma=config.gamma, clip_range=0.1,
                        ent_coef=0.0, seed=config.seed, device="cpu", verbose=0,
                        policy_kwargs={"net_arch": {"pi": list(config.net), "vf": list(config.net)},
                                       "activation_fn": torch.nn.ReLU})  # tanh plateaus at ~85 % BC accuracy
    model.set_logger(configure(str(out / "ppo"), ["csv"]))  # else SB3 makes a folder in the temp dir per run
    success, ret = success_rate(model, config, val_seeds)
    row(phase="init", env_steps=0, val_success=success, val_return=round(ret, 4))
    with tqdm(total=config.bc_epochs, desc="behaviour cloning", disable=not progress) as bar:
        def on_epoch(epoch: int, loss: float, accuracy: float) -> None:
            row(phase="bc", env_steps=0, bc_epoch=epoch, loss=round(loss, 5), bc_accuracy=round(accuracy, 4))
            bar.update(1)

        accuracy = clone(model.policy, demos, epochs=config.bc_epochs, batch=config.bc_batch, lr=config.bc_lr,
                         seed=config.seed, on_epoch=on_epoch)
    success, ret = success_rate(model, config, val_seeds)
    row(phase="bc_done", env_steps=0, bc_accuracy=round(accuracy, 4), val_success=success, val_return=round(ret, 4))
    model.save(out / "checkpoints" / "bc.zip")
    candidates = [(success, "bc.zip")]
    callback = _Validate(config, val_seeds, out / "checkpoints", row, progress)
    if config.ppo_steps:
        model.learn(total_timesteps=config.ppo_steps, callback=callback.sb3())
        candidates += callback.results
    best = max(reversed(candidates), key=lambda r: r[0])  # the best validation success; ties: the later
    shutil.copyfile(out / "checkpoints" / best[1], out / "model.zip")
    wall, cpu = clock.now()
    curve.close()
    document = {"config": config.as_dict(), "demonstrations": {"episodes": demos.episodes, "successes": demos.successes,
                                                               "decisions": len(demos)},
                "bc_accuracy": accuracy, "chosen_checkpoint": best[1], "val_success": best[0],
                "wall_s": wall, "cpu_s": cpu, "torch_threads": torch.get_num_threads()}
    (out / "run.json").write_text(json.dumps(document, indent=2) + "\n")
    return document


class _Validate:
    """Every ``eval_every`` environment steps: validate, log, save a checkpoint."""

    def __init__(self, config: TrainConfig, seeds: list[int], folder: Path, row: Any, progress: bool):
        self.config, self.seeds, self.folder, self.row, self.progress = config, seeds, folder, row, progress
        self.results: list[tuple[float, str]] = []

    def sb3(self) -> Any:
        from stable_baselines3.common.callbacks import BaseCallback
        from tqdm import tqdm

        outer = self

        class Callback(BaseCallback):
            def _on_training_start(self) -> None:
                self.bar = tqdm(total=outer.config.ppo_steps, desc="MaskablePPO", disable=not outer.progress)
                self.next_eval = outer.config.eval_every

            def _on_step(self) -> bool:
                self.bar.update(self.training_env.num_envs)
                if self.num_timesteps >= self.next_eval:
                    self.next_eval += outer.config.eval_every
                    outer.validate(self.model, self.num_timesteps)
                return True

            def _on_training_end(self) -> None:
                if not outer.results or not outer.results[-1][1].endswith(f"_{self.num_timesteps}.zip"):
                    outer.validate(self.model, self.num_timesteps)
                self.bar.close()

        return Callback()

    def validate(self, model: Any, steps: int) -> None:
        from dataplan_agent.rl.evaluate import success_rate

        success, ret = success_rate(model, self.config, self.seeds)
        name = f"ppo_{steps}.zip"
        model.save(self.folder / name)
        self.results.append((success, name))
        self.row(phase="ppo", env_steps=steps, val_success=success, val_return=round(ret, 4))
