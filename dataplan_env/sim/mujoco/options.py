"""Settings of the MuJoCo embodiment: the ``make(..., sim="mujoco")`` keywords, validated."""

from __future__ import annotations

from dataclasses import dataclass

from dataplan_env.constants import DEFAULT_CLEARANCE
from dataplan_env.sim.outcomes import FAILURE_SOURCES

MODES = ("kinematic", "hybrid")
CAMERAS = ("overview", "follow")


@dataclass(frozen=True)
class MujocoOptions:
    """Settings of the embodiment (the ``make(..., sim="mujoco")`` keywords)."""

    mode: str = "kinematic"
    failure_source: str = "episode"
    camera: str = "overview"
    width: int = 640  # [px]
    height: int = 480  # [px]
    avoidance: bool | str = False  # True, False or "watch"
    clearance: float = DEFAULT_CLEARANCE  # [m]

    def __post_init__(self) -> None:
        for name, value, valid in (("mode", self.mode, MODES), ("failure_source", self.failure_source,
                                   FAILURE_SOURCES), ("camera", self.camera, CAMERAS)):
            if value not in valid:
                raise ValueError(f"{name} must be one of {', '.join(valid)}, got {value!r}")
        for name, px in (("width", self.width), ("height", self.height)):
            if not isinstance(px, int) or not 16 <= px <= 4096:
                raise ValueError(f"render {name} must be an integer number of pixels in [16, 4096], got {px!r}")
