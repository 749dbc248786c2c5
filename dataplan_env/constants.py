"""Names and defaults spelled once: the actors, the speed settings and the defaults several modules share.

Argparse ``choices=`` and the dataclass defaults read these, so a new setting or a changed default is one
edit here.  This module imports nothing, so any module may import it.
"""

from __future__ import annotations

ROBOT = "robot"
HUMAN = "human"
ACTORS: tuple[str, str] = (ROBOT, HUMAN)
"""The two agents, robot first: the order of every per-actor table, of the PettingZoo agents and of the
event clock's turns."""

SETTINGS: tuple[str, str] = ("HFAS", "AFHS")
"""The paper's speed settings: HFAS, human fast / agent slow; AFHS, agent fast / human slow."""
DEFAULT_SETTING = "HFAS"

DEFAULT_HOUSEHOLD = "household-1"
"""The bundled household the env and the CLI use when none is named."""

DEFAULT_CLEARANCE = 0.8
"""[m] centre-to-centre separation the robot keeps from a moving human when avoidance is on."""

BENCH_HUMAN = "collaborative"
"""The human model the benchmarks run with (``dataplan_env.humans.collaborative``): it follows the robot's
published plan and does the tasks the plan leaves out; ``"plan-following"`` only ever does the plan."""

__all__ = ["ACTORS", "BENCH_HUMAN", "DEFAULT_CLEARANCE", "DEFAULT_HOUSEHOLD", "DEFAULT_SETTING", "HUMAN", "ROBOT",
           "SETTINGS"]
