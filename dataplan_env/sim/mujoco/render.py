"""Offscreen frames and videos of the MuJoCo embodiment.

Cameras: ``"overview"`` (top-down, the whole house) and ``"follow"`` (behind and above the robot,
turning with it).  Rendering is headless through ``MUJOCO_GL`` (``egl``, the default set by this
package, or ``osmesa``); shadows and reflections are off and multisampling is 0, which is what makes
480 x 640 frames fast on a CPU renderer.  A :class:`Recorder` collects frames at a fixed rate while the
executor advances, so a video shows smooth motion between events (poses are evaluated at every frame
time).  Videos are written with imageio (mp4 through the ffmpeg that imageio-ffmpeg ships, or gif).
"""

from __future__ import annotations

import math
import os
from pathlib import Path
from typing import Any

import numpy as np

from dataplan_env.errors import ToolError

CAMERA_NAMES = {"overview": "overview", "follow": "robot/follow"}
VIDEO_SUFFIXES = (".mp4", ".gif")


class RenderUnavailable(ToolError, RuntimeError):
    """No OpenGL backend for offscreen rendering; the message names the fix."""


def make_renderer(model: Any, height: int, width: int) -> Any:
    """A :class:`mujoco.Renderer`, or :class:`RenderUnavailable` naming ``MUJOCO_GL`` when GL is missing."""
    import mujoco

    try:
        return mujoco.Renderer(model, height=height, width=width)
    except (mujoco.FatalError, RuntimeError, OSError, ImportError, AttributeError) as e:  # GL platform errors
        backend = os.environ.get("MUJOCO_GL", "(unset)")
        raise RenderUnavailable(
            f"MuJoCo offscreen rendering failed with MUJOCO_GL={backend}: {e}. Set MUJOCO_GL=egl (Mesa's EGL, "
            "works headless) or MUJOCO_GL=osmesa (needs libosmesa6) before starting Python, "
            "or use render_mode=None / 'ansi'") from None


class FrameRenderer:
    """Renders the executor's current state from a named camera (created lazily, closed explicitly)."""

    def __init__(self, model: Any, height: int, width: int) -> None:
        self.model, self.height, self.width = model, height, width
        self._renderer: Any = None

    def render(self, data: Any, camera: str) -> np.ndarray:
        import mujoco

        if camera not in CAMERA_NAMES:
            raise ValueError(f"unknown camera '{camera}'; valid: {', '.join(CAMERA_NAMES)}")
        if self._renderer is None:
            self._renderer = make_renderer(self.model, self.height, self.width)
        r = self._renderer
        mujoco.mj_camlight(self.model, data)  # cameras that move with a body (mj_kinematics does not)
        r.update_scene(data, camera=CAMERA_NAMES[camera])
        r.scene.flags[mujoco.mjtRndFlag.mjRND_SHADOW] = False
        r.scene.flags[mujoco.mjtRndFlag.mjRND_REFLECTION] = False
        return r.render()  # type: ignore[no-any-return]

    def close(self) -> None:
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None


class Recorder:
    """Frames at ``fps`` [1/s] of episode time, captured while the executor advances."""

    def __init__(self, renderer: FrameRenderer, fps: float = 10.0, camera: str = "overview",
                 max_frames: int = 20000) -> None:
        if not (isinstance(fps, int | float) and math.isfinite(fps) and 0 < fps <= 120):
            raise ValueError(f"video fps must be in (0, 120] frames per second of episode time, got {fps!r}")
        self.renderer, self.fps, self.camera, self.max_frames = renderer, float(fps), camera, max_frames
        self.frames: list[np.ndarray] = []
        self.pending: set[float] = set()
        self._last_k = -1

    def frame_times(self, t0: float, t1: float) -> list[float]:
        """Frame times in ``(t0, t1]`` [s] not captured yet (``t = k / fps``); remembered as pending."""
        k0 = max(self._last_k + 1, math.floor(t0 * self.fps) + 1 if t0 > 0 else 0)
        k1 = math.floor(t1 * self.fps + 1e-9)
        times = [k / self.fps for k in range(k0, k1 + 1)]
        self.pending.update(times)
        return times

    def restart(self) -> None:
        """The episode clock starts again at 0 (frames are kept)."""
        self.pending.clear()
        self._last_k = -1

    def capture(self, executor: Any, t: float) -> None:
        self.pending.discard(t)
        self._last_k = max(self._last_k, round(t * self.fps))
        if len(self.frames) < self.max_frames:
            self.frames.append(self.renderer.render(executor.data, self.camera))

    def write(self, path: str | os.PathLike[str], playback_fps: float | None = None) -> Path:
        """Write the frames as ``.mp4`` (h264) or ``.gif``; ``playback_fps`` defaults to the capture rate."""
        import imageio.v3 as iio

        out = Path(path)
        if out.suffix.lower() not in VIDEO_SUFFIXES:
            raise ValueError(f"video file '{out}' must end in {' or '.join(VIDEO_SUFFIXES)}")
        if not self.frames:
            raise ValueError("no frames were recorded; run the episode with the recorder attached first")
        fps = float(playback_fps or self.fps)
        stack = np.stack(self.frames)
        if out.suffix.lower() == ".mp4":
            iio.imwrite(out, stack, fps=fps, codec="libx264", macro_block_size=16)
        else:
            iio.imwrite(out, stack, duration=1000.0 / fps, loop=0)
        return out

    def close(self) -> None:
        self.renderer.close()
