"""``dataplan bench rl``: the learned robot beside random, the open-loop planner and DaTAPlan.

Without ``--model`` it first trains (``dataplan train``'s pipeline, into ``OUT/training/``); then every
robot plays the same held-out seeded episodes of each single task (:mod:`dataplan_agent.rl.evaluate`):
``OUT/trials.csv`` (one row per robot, task and seed; resumed), ``OUT/summary.csv`` (per robot and task:
success rate, makespan of the successes, sparse return) and ``OUT/learning_curve.png`` (validation
success and return over training).  Trials run in this process, one after the other (the model is
loaded once).  Needs the ``[rl]`` extra; ``bench all`` runs it only when asked (``extra``).
"""

from __future__ import annotations

import argparse
import shutil
import statistics
from collections.abc import Sequence
from dataclasses import dataclass, fields
from pathlib import Path
from typing import TYPE_CHECKING, Any

from dataplan_agent.bench.protocol import (
    Benchmark,
    Rows,
    SuiteContext,
    Table,
    add_sweep_arguments,
    num,
    read_summary,
)
from dataplan_agent.bench.records import TrialLog, provenance, read_rows, write_rows

if TYPE_CHECKING:
    from dataplan_agent.bench.runner import RunOptions


@dataclass(frozen=True)
class RLTrial:
    robot: str
    task: str
    seed: int
    success: int
    makespan_s: float | str
    episode_return: float
    decisions: int
    robot_actions: int
    cpu_s: float
    env_version: str
    git_revision: str


@dataclass(frozen=True)
class RLSummary:
    robot: str
    task: str
    episodes: int
    success_rate: float
    makespan_s: float | None  # mean over the successful episodes
    episode_return: float  # mean sparse return
    decisions: float
    cpu_s: float  # mean per episode


SUMMARY_HEADER = tuple(f.name for f in fields(RLSummary))
KEY = ("robot", "task", "seed")


@dataclass(frozen=True)
class RLBenchConfig:
    train: Any  # a dataplan_agent.rl.config.TrainConfig
    model: Path | None = None  # None: train into OUT/training first
    episodes: int = 50  # held-out episodes per task and robot
    robots: tuple[str, ...] = ("random", "trained", "open-loop", "dataplan")

    def __post_init__(self) -> None:
        from dataplan_agent.rl import RLConfigError

        if self.episodes < 1:
            raise RLConfigError(f"--episodes must be >= 1, got {self.episodes}")
        unknown = [r for r in self.robots if r not in ("random", "trained", "open-loop", "dataplan")]
        if unknown:
            raise RLConfigError(f"unknown robot(s) {', '.join(unknown)}; choose from random, trained, open-loop, "
                                "dataplan")


def run_rl(config: RLBenchConfig, out_dir: str | Path, options: RunOptions | None = None) -> list[RLSummary]:
    from dataplan_agent.rl import require_rl

    require_rl()
    from sb3_contrib import MaskablePPO
    from tqdm import tqdm

    from dataplan_agent.rl.evaluate import evaluate, held_out_seeds
    from dataplan_agent.rl.train import train

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    model_path = config.model
    if model_path is None:
        model_path = out / "training" / "model.zip"
        if not model_path.is_file():
            train(config.train, out / "training", progress=options is None or options.progress)
    if not Path(model_path).is_file():
        raise FileNotFoundError(f"no model at {model_path}; train one with `dataplan train --out DIR`")
    curve = Path(model_path).parent / "learning_curve.csv"
    if curve.is_file() and curve.resolve() != (out / "learning_curve.csv").resolve():
        shutil.copyfile(curve, out / "learning_curve.csv")
    model = MaskablePPO.load(model_path, device="cpu")
    log = TrialLog(out / "trials.csv", RLTrial, KEY)
    seeds = held_out_seeds(config.episodes)
    stamp = provenance()
    todo = [(robot, task) for task in config.train.tasks for robot in config.robots]
    with tqdm(total=len(todo) * len(seeds), desc="bench rl", disable=options is not None and not options.progress) as bar:
        for robot, task in todo:
            missing = [s for s in seeds if not log.has(robot=robot, task=task, seed=s)]
            for row in evaluate(robot, config.train, task, missing, model if robot == "trained" else None):
                log.append(RLTrial(**row, **stamp))
            bar.update(len(seeds))
    summary = summarise_rl(read_rows(out / "trials.csv"))
    write_rows(out / "summary.csv", SUMMARY_HEADER, summary)
    learning_curve(read_rows(out / "learning_curve.csv"), out / "learning_curve.png")
    return summary


def summarise_rl(rows: Sequence[dict[str, str]]) -> list[RLSummary]:
    groups: dict[tuple[str, str], list[dict[str, str]]] = {}
    for r in rows:
        groups.setdefault((r["robot"], r["task"]), []).append(r)
    out = []
    for (robot, task), rs in groups.items():
        spans = [float(r["makespan_s"]) for r in rs if r["makespan_s"] not in ("", None)]
        out.append(RLSummary(robot, task, len(rs), statistics.fmean(int(r["success"]) for r in rs),
                             statistics.fmean(spans) if spans else None,
                             statistics.fmean(float(r["episode_return"]) for r in rs),
                             statistics.fmean(int(r["decisions"]) for r in rs),
                             statistics.fmean(float(r["cpu_s"]) for r in rs)))
    return out


def learning_curve(rows: Rows, path: Path) -> Path | None:
    """Validation success and return over training: before training, after BC, then every PPO check."""
    points = [r for r in rows if r["phase"] in ("init", "bc_done", "ppo")]
    if not points:
        return None
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    labels = ["untrained", "after BC"] + [f"PPO {int(r['env_steps']):,}" for r in points[2:]]
    fig, ax = plt.subplots(figsize=(7, 3.6))
    ax.plot(range(len(points)), [float(r["val_success"]) for r in points], "o-", label="validation success")
    ax.set_xticks(range(len(points)), labels[: len(points)], rotation=30, ha="right")
    ax.set_ylim(-0.05, 1.05)
    ax.set_ylabel("success rate")
    twin = ax.twinx()
    twin.plot(range(len(points)), [float(r["val_return"]) for r in points], "s--", color="tab:orange",
              label="validation return (training reward)")
    twin.set_ylabel("return")
    lines = [*ax.get_lines(), *twin.get_lines()]
    ax.legend(handles=lines, labels=[str(line.get_label()) for line in lines], loc="lower right", fontsize=8)
    ax.set_title("RL robot: planner demonstrations -> BC -> MaskablePPO")
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110, bbox_inches="tight")
    plt.close(fig)
    return path


def add_arguments(p: argparse.ArgumentParser) -> None:
    from dataplan_agent.commands.rl import add_train_arguments

    add_sweep_arguments(p, None)
    add_train_arguments(p, bench=True)
    p.add_argument("--model", help="a trained model.zip to evaluate (default: train one into OUT/training)")
    p.add_argument("--episodes", type=int, default=50, help="held-out episodes per task and robot (default 50)")


def from_args(args: argparse.Namespace, households: Sequence[Any]) -> RLBenchConfig:
    from dataplan_agent.commands.rl import config_from_args

    return RLBenchConfig(config_from_args(args, households[0] if households else None),
                         Path(args.model) if args.model else None, args.episodes)


def format_rl(summary: Sequence[RLSummary], title: str = "") -> str:
    from dataplan_agent.bench.records import table

    return table(SUMMARY_HEADER, summary, title)


def suite(context: SuiteContext, out: Path) -> None:
    from dataplan_agent.rl.config import TrainConfig

    quick = TrainConfig(demo_episodes=20, bc_epochs=10, ppo_steps=1024, eval_every=512, eval_episodes=4)
    run_rl(RLBenchConfig(quick if context.quick else TrainConfig(household=context.households[0]),
                         episodes=5 if context.quick else 50), out, context.options)


def load(folder: Path) -> Rows:
    return read_summary(folder / "summary.csv", SUMMARY_HEADER)


def section(rows: Rows) -> Table:
    body = [[r["task"], r["robot"], r["episodes"], num(r["success_rate"], 2), num(r["makespan_s"], 1),
             num(r["episode_return"]), num(r["decisions"], 1)] for r in sorted(rows, key=lambda r: r["task"])]
    title = "RL baseline: random, trained (BC + MaskablePPO), open-loop planner and DaTAPlan on the same held-out seeds"
    return (title, ["task", "robot", "episodes", "success", "makespan [s]", "return", "decisions"], body)


BENCHMARK = Benchmark(name="rl", run=run_rl, summary_header=SUMMARY_HEADER, add_arguments=add_arguments,
                      from_args=from_args, format=format_rl, default_households=("household-1",),
                      title=lambda args: f"RL baseline, {args.episodes} held-out episodes per task and robot",
                      suite=suite, extra=True, load=load, section=section)
