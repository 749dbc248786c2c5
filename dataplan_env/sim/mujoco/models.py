"""The robot and human bodies, read from model files that installed packages ship (nothing downloaded).

- Robot: the Fetch mobile manipulator of ``gymnasium-robotics`` (``envs/assets/fetch/reach.xml`` and
  its STL meshes; MIT, adapted by OpenAI from Fetch Robotics' ROS description, see the package's
  ``envs/assets/LICENSE.md``).  Its base gets a planar x/y/yaw joint triple, the FetchReach mocap weld is
  removed, and the huge shipped joint damping is cleared (the actors are kinematic).
- Human: the CMU humanoid of ``dm_control`` (``locomotion/walkers/assets/humanoid_CMU_V2020.xml``,
  Apache-2.0), upright on a wrapper body with the same planar x/y/yaw joints.

The model folders are found with :func:`importlib.util.find_spec` (``submodule_search_locations``),
which does not import the packages.  Both actors have no collision geometry here (``contype = 0``): they
are moved kinematically and never push items; items collide with furniture and each other.
"""

from __future__ import annotations

import importlib.util
from functools import lru_cache
from pathlib import Path
from typing import Any

import numpy as np

from dataplan_env.errors import ToolError

ROBOT_PREFIX = "robot/"
HUMAN_PREFIX = "human/"
ROBOT_GRIP_SITE = "robot0:grip"
CMU_PREFIX = "cmu_"  # the humanoid's own names, e.g. cmu_rhand
HUMAN_HAND_SITE = CMU_PREFIX + "rhand_grip"
HUMAN_ROOT_HEIGHT = 1.0  # [m] of the CMU root (pelvis) above the floor, feet on the floor
BASE_JOINTS = ("base_x", "base_y", "base_yaw")


class ModelFilesMissing(ToolError, RuntimeError):
    """A package that ships a body model is not installed (the message names the pip command)."""


def package_dir(package: str) -> Path:
    """The installed folder of ``package`` without importing it."""
    spec = importlib.util.find_spec(package)
    if spec is None or not spec.submodule_search_locations:
        dist = package.replace("_", "-")
        raise ModelFilesMissing(f"sim='mujoco' needs the model files of '{dist}'; install it: "
                                f"pip install {dist} (or pip install -e . in a checkout)")
    return Path(next(iter(spec.submodule_search_locations)))


def fetch_xml() -> Path:
    """``reach.xml`` of the Fetch model in gymnasium-robotics."""
    return package_dir("gymnasium_robotics") / "envs" / "assets" / "fetch" / "reach.xml"


def humanoid_xml() -> Path:
    """dm_control's CMU humanoid (2020 version)."""
    return package_dir("dm_control") / "locomotion" / "walkers" / "assets" / "humanoid_CMU_V2020.xml"


def _mujoco() -> Any:
    import mujoco

    return mujoco


def _no_collisions(body: Any) -> None:
    for g in body.geoms:
        g.contype = 0
        g.conaffinity = 0
    for child in body.bodies:
        _no_collisions(child)


def _absolute_assets(spec: Any, xml: Path) -> None:
    meshdir = (xml.parent / spec.meshdir).resolve()
    for m in spec.meshes:
        if m.file:
            m.file = str(meshdir / Path(m.file).name)
    texdir = (xml.parent / spec.texturedir).resolve()
    for t in spec.textures:
        if t.file:
            t.file = str(texdir / Path(t.file).name)
    spec.meshdir = ""
    spec.texturedir = ""


def fetch_spec() -> Any:
    """A spec holding only the Fetch, root body ``robot0:base_link`` with joints x, y, yaw (at the origin)."""
    mj = _mujoco()
    xml = fetch_xml()
    if not xml.is_file():
        raise ModelFilesMissing(f"the Fetch model {xml} is missing; reinstall gymnasium-robotics")
    src = mj.MjSpec.from_file(str(xml))
    _absolute_assets(src, xml)
    for eq in list(src.equalities):
        src.delete(eq)
    for name in ("robot0:mocap", "floor0", "table0"):
        body = src.body(name)
        if body is not None:
            src.delete(body)
    base = src.body("robot0:base_link")
    src.delete(src.joint("robot0:slide2"))
    base.pos = [0.0, 0.0, 0.0]
    for j in src.joints:
        j.damping = np.zeros_like(j.damping)
        j.armature = 0.0
        j.stiffness = np.zeros_like(j.stiffness) if hasattr(j.stiffness, "shape") else 0.0
    src.joint("robot0:slide0").name = BASE_JOINTS[0]
    src.joint("robot0:slide1").name = BASE_JOINTS[1]
    yaw = base.add_joint()
    yaw.name = BASE_JOINTS[2]
    yaw.type = mj.mjtJoint.mjJNT_HINGE
    yaw.axis = [0.0, 0.0, 1.0]
    # the yaw hinge must come right after the slides: move the remaining bodies' joints untouched
    _no_collisions(base)
    return src


def humanoid_spec() -> Any:
    """A spec with a wrapper body ``walker`` (joints x, y, yaw) carrying the CMU humanoid upright.

    The CMU model is y-up and faces +z; the frame below turns it z-up facing +x (yaw 0 = east).
    """
    mj = _mujoco()
    xml = humanoid_xml()
    if not xml.is_file():
        raise ModelFilesMissing(f"the CMU humanoid {xml} is missing; reinstall dm-control")
    src = mj.MjSpec.from_file(str(xml))
    for a in list(src.actuators):
        src.delete(a)
    for s in list(src.sensors):
        src.delete(s)
    for j in src.joints:
        j.damping = np.zeros_like(j.damping)
        j.stiffness = np.zeros_like(j.stiffness) if hasattr(j.stiffness, "shape") else 0.0
    src.njmax = -1
    src.nconmax = -1
    root = src.body("root")
    hand = src.body("rhand")
    site = hand.add_site()
    site.name = "rhand_grip"
    site.pos = [0.0, -0.06, 0.0]
    site.size = [0.015, 0.015, 0.015]
    site.rgba = [0, 0, 0, 0]
    _no_collisions(root)
    out = mj.MjSpec()
    walker = out.worldbody.add_body()
    walker.name = "walker"
    for name, kind, axis in ((BASE_JOINTS[0], mj.mjtJoint.mjJNT_SLIDE, [1, 0, 0]),
                             (BASE_JOINTS[1], mj.mjtJoint.mjJNT_SLIDE, [0, 1, 0]),
                             (BASE_JOINTS[2], mj.mjtJoint.mjJNT_HINGE, [0, 0, 1])):
        j = walker.add_joint()
        j.name, j.type, j.axis = name, kind, axis
    # z-up, facing +x: quaternion of Rz(90 deg) * Rx(90 deg)
    frame = walker.add_frame(pos=[0.0, 0.0, HUMAN_ROOT_HEIGHT], quat=[0.5, 0.5, 0.5, 0.5])
    frame.attach_body(root, CMU_PREFIX, "")
    return out


@lru_cache(maxsize=1)
def robot_only() -> tuple[Any, Any]:
    """Compiled (model, spec) of the Fetch alone, for IK."""
    mj = _mujoco()
    spec = mj.MjSpec()
    spec.worldbody.add_frame().attach_body(fetch_spec().body("robot0:base_link"), ROBOT_PREFIX, "")
    return spec.compile(), spec


@lru_cache(maxsize=1)
def human_only() -> tuple[Any, Any]:
    """Compiled (model, spec) of the humanoid alone, for IK."""
    mj = _mujoco()
    spec = mj.MjSpec()
    spec.worldbody.add_frame().attach_body(humanoid_spec().body("walker"), HUMAN_PREFIX, "")
    return spec.compile(), spec
