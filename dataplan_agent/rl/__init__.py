"""RL baselines on the Gymnasium robot env: planner demonstrations, behaviour cloning, MaskablePPO.

Needs the ``[rl]`` extra (``pip install torch==2.13.0`` first, then ``pip install -e ".[rl]"``): torch
and sb3-contrib are imported only inside these modules, so the default install never needs them.

* :mod:`.config`: :class:`~.config.TrainConfig` and the env every part trains and evaluates on.
* :mod:`.demos`: the open-loop planner's demonstrations (observation, mask, action, return-to-go).
* :mod:`.bc`: behaviour cloning of a MaskablePPO policy (actor and critic) on the demonstrations.
* :mod:`.train`: demonstrations -> BC -> MaskablePPO fine-tuning, with CSV logs, checkpoints, model selection.
* :mod:`.evaluate`: random, trained, open-loop planner and DaTAPlan robots on the same held-out seeds.
"""

from __future__ import annotations

from dataplan_env.errors import BadInputError, ToolError

RL_INSTALL_HINT = 'pip install torch==2.13.0 && pip install -e ".[rl]"'


class RLConfigError(BadInputError, ValueError):
    """A bad training or evaluation option (the message names it and the valid values)."""


class RLExtraMissing(ToolError, ImportError):
    """torch or sb3-contrib is not installed (the ``[rl]`` extra)."""


def require_rl() -> None:
    """Raise :class:`RLExtraMissing` naming the install command unless torch and sb3-contrib import."""
    try:
        import sb3_contrib  # noqa: F401
        import torch  # noqa: F401
    except ImportError as exc:
        raise RLExtraMissing(f"the RL baselines need the [rl] extra ({exc}); install it with: "
                             f"{RL_INSTALL_HINT} (torch first: that release installs as a CPU build)") from exc
