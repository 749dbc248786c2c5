"""`dataplan train`: train the RL robot baseline (planner demonstrations -> BC -> MaskablePPO).

Needs the ``[rl]`` extra; without it the command exits 3 naming the install command.  Writes
``OUT/learning_curve.csv``, ``OUT/checkpoints/``, ``OUT/model.zip`` and ``OUT/run.json`` (see
:mod:`dataplan_agent.rl.train`); ``dataplan bench rl --model OUT/model.zip`` compares it with the planners.
Exit codes: 0 trained; 2 bad input; 3 the extra is missing.
"""

from __future__ import annotations

import argparse
from typing import Any

from dataplan_agent.commands.common import emit, seed_arg


def add_train_arguments(p: argparse.ArgumentParser, bench: bool = False) -> None:
    """The training options (shared with ``dataplan bench rl``, whose sweep options give ``--households``
    and ``--no-progress``)."""
    from dataplan_agent.rl.config import DEFAULT_TASKS

    p.add_argument("--tasks", nargs="+", default=list(DEFAULT_TASKS), metavar="TASK",
                   help=f"single tasks, one drawn per episode (default: {' '.join(DEFAULT_TASKS)})")
    p.add_argument("--human", default="idle", help="the scripted human model (default idle: the robot works alone)")
    if not bench:
        p.add_argument("--household", help="a household name or .toml file (default: household-1)")
    p.add_argument("--seed", type=seed_arg, default=0, help="training seed (default 0)")
    p.add_argument("--reward", choices=("sparse", "shaped"), default="shaped",
                   help="the reward PPO optimises (default shaped: goal progress)")
    p.add_argument("--demo-episodes", type=int, default=300, help="planner demonstration episodes (default 300)")
    p.add_argument("--bc-epochs", type=int, default=20, help="behaviour-cloning epochs (default 20)")
    p.add_argument("--ppo-steps", type=int, default=16_384, help="MaskablePPO environment steps (default 16384)")
    p.add_argument("--ppo-lr", type=float, default=1e-5,
                   help="MaskablePPO learning rate (default 1e-5: fine-tuning keeps what BC learned)")
    p.add_argument("--eval-every", type=int, default=4096, help="validation and checkpoint interval [steps]")
    if not bench:
        p.add_argument("--no-progress", action="store_true", help="no progress bars on stderr")


def config_from_args(args: argparse.Namespace, household: Any = None) -> Any:
    from dataplan_agent.rl.config import TrainConfig

    return TrainConfig(tasks=tuple(args.tasks), human=args.human, household=household, seed=args.seed,
                       reward=args.reward, demo_episodes=args.demo_episodes, bc_epochs=args.bc_epochs,
                       ppo_steps=args.ppo_steps, ppo_lr=args.ppo_lr, eval_every=args.eval_every)


def cmd_train(args: argparse.Namespace) -> int:
    from dataplan_agent.rl import require_rl

    require_rl()
    from dataplan_agent.rl.train import train
    from dataplan_env.household import resolve_household

    household = resolve_household(args.household) if args.household else None  # once: the value travels
    document = train(config_from_args(args, household), args.out, progress=not args.no_progress)
    if args.json:
        emit(document)
    else:
        print(f"trained in {document['wall_s']:.0f} s wall, {document['cpu_s']:.0f} s CPU; chose "
              f"{document['chosen_checkpoint']} (validation success {document['val_success']:.0%}); "
              f"model: {args.out}/model.zip")
    return 0


def register(sub: Any) -> None:
    p = sub.add_parser("train", help="train the RL robot baseline (needs the [rl] extra)",
                       description="Planner demonstrations, behaviour cloning, then MaskablePPO fine-tuning; "
                                   "CSV log, checkpoints and the chosen model in --out.")
    p.add_argument("--out", required=True, help="directory for learning_curve.csv, checkpoints/, model.zip")
    p.add_argument("--json", action="store_true", help="print run.json")
    add_train_arguments(p)
    p.set_defaults(func=cmd_train)
