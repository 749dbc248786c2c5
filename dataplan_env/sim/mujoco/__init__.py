"""The MuJoCo embodiment (``sim="mujoco"``): scene, IK, motions, physical checks, rendering.

Importing this package selects the headless EGL backend for MuJoCo's offscreen rendering unless
``MUJOCO_GL`` is already set (it must be chosen before ``mujoco`` is first imported).
"""

import os

os.environ.setdefault("MUJOCO_GL", "egl")
