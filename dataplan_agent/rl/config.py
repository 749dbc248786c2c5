"""What one training run is (:class:`TrainConfig`) and the env it trains and evaluates on.

Seeds: training and demonstration episodes use ``config.seed * 1_000_000 + i``; the validation episodes
that pick the checkpoint use :data:`VALIDATION_SEED0` + i; the held-out test episodes of the comparison
use :data:`HELD_OUT_SEED0` + i.  The three ranges never meet, so no test episode was seen in training.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from dataplan_agent.rl import RLConfigError
from dataplan_env.constants import HUMAN, ROBOT

if TYPE_CHECKING:
    from dataplan_env.household import Household

VALIDATION_SEED0 = 900_000_000
HELD_OUT_SEED0 = 2_000_000_000
DEFAULT_TASKS = ("serve_drink/coffee", "serve_drink/juice", "charge_devices", "wash_dishes")


@dataclass(frozen=True)
class TrainConfig:
    """One run: a multi-task robot policy for ``tasks`` (one drawn per episode) with the ``human`` model.

    Every episode draws its goal from ``tasks``, both start places from every place of the household and
    the human's pick-up failure probability from ``pickup_failure_probs``.
    """

    tasks: tuple[str, ...] = DEFAULT_TASKS
    human: str = "idle"  # a scripted human: "idle" leaves the work to the robot
    household: Household | None = None  # None: the env id's household
    seed: int = 0
    reward: str = "shaped"  # what PPO optimises ("sparse" or "shaped"); evaluation reports the sparse return
    pickup_failure_probs: tuple[float, ...] = (0.0, 0.2)
    max_episode_steps: int = 100  # decisions per episode (the step limit of the training env)
    demo_episodes: int = 300
    bc_epochs: int = 20
    bc_batch: int = 64
    bc_lr: float = 1e-3
    ppo_steps: int = 16_384
    ppo_lr: float = 1e-5
    n_envs: int = 4
    n_steps: int = 256  # per env and PPO update
    batch_size: int = 256
    gamma: float = 0.99
    net: tuple[int, ...] = (256, 256)
    eval_every: int = 4096  # [environment steps] between validations (and checkpoints)
    eval_episodes: int = 24

    def __post_init__(self) -> None:
        if isinstance(self.tasks, str) or not self.tasks:
            raise RLConfigError(f"tasks must be a non-empty list of task ids, got {self.tasks!r}")
        for name in ("demo_episodes", "max_episode_steps", "n_envs", "n_steps", "batch_size", "eval_episodes"):
            if not isinstance(getattr(self, name), int) or getattr(self, name) < 1:
                raise RLConfigError(f"{name} (--{name.replace('_', '-')}) must be an integer >= 1, got {getattr(self, name)!r}")
        for name in ("bc_epochs", "ppo_steps", "seed"):
            if not isinstance(getattr(self, name), int) or getattr(self, name) < 0:
                raise RLConfigError(f"{name} (--{name.replace('_', '-')}) must be an integer >= 0, got {getattr(self, name)!r}")

    def as_dict(self) -> dict[str, Any]:
        from dataclasses import asdict

        out = asdict(self)
        out["household"] = None if self.household is None else self.household.name
        return out


def make_env(config: TrainConfig, *, tasks: tuple[str, ...] | None = None, reward: str | None = None,
             skip_busy: bool = True) -> Any:
    """The flat-observation robot env of ``config`` (``tasks``: draw from these instead), through
    ``gymnasium.make`` with the step limit; ``skip_busy=False`` for policies that read every cycle."""
    import gymnasium

    import dataplan_env  # noqa: F401 - registers the ids

    kwargs: dict[str, Any] = {
        "goals": [[t] for t in (tasks or config.tasks)], "start_places": {ROBOT: "all", HUMAN: "all"},
        "pickup_failure_probs": list(config.pickup_failure_probs), "reward": reward or config.reward,
        "human": config.human, "skip_busy": skip_busy}
    if config.household is not None:
        kwargs["household"] = config.household
    steps = config.max_episode_steps if skip_busy else None  # a cycle-by-cycle policy: the clock limits it
    return gymnasium.make("dataplan_env/HouseholdRobotFlat-v0", max_episode_steps=steps, **kwargs)


def planner_actors(human: str) -> tuple[str, ...]:
    """Who the planners plan for: the robot alone when the human does nothing, else both."""
    return (ROBOT,) if human == "idle" else (ROBOT, HUMAN)
