"""The household composed in MuJoCo with :class:`mujoco.MjSpec`: one body per place and item, named
exactly as the PDDL objects, walls with their door gaps from the geometry module (the same walls the
OMPL paths avoid), the Fetch robot and the CMU human (prefixes ``robot/`` and ``human/``).

Every place is a body with a ``<place>/surface`` site on its top (and ``<place>/interior`` for hollow,
open-topped places such as the fridge or a cabinet, whose items rest inside).  Every item is a free
body.  One weld equality per (hand, pickable item) pair is created inactive; a grasp switches it on.
Units: metres [m], radians.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from dataplan_env import geometry
from dataplan_env.household import Household
from dataplan_env.layout import approach_points, floor_plan
from dataplan_env.sim.mujoco import models
from dataplan_env.sim.mujoco.bodies import ItemShape, PlaceShape, item_shape, place_shape

WALL_HEIGHT = 1.2  # [m] half-height walls, so the robot-following camera sees over them
SLOT_SPACING = 0.26  # [m] between item slots on a surface
SLOT_DEPTHS = (0.13, 0.29)  # [m] from the front (facing) edge: rows of slots (within the arms' reach)
SLOT_REACH = 0.4  # [m] slots lie at most this far sideways from where the actors stand
WALL_HALF_THICKNESS = 0.02  # [m] of the walls of open-topped places (fridge, cabinets, bins, bags)
HANDS = {"robot": models.ROBOT_PREFIX + "robot0:gripper_link", "human": models.HUMAN_PREFIX + "cmu_rhand"}
GRIP_SITES = {"robot": models.ROBOT_PREFIX + models.ROBOT_GRIP_SITE,
              "human": models.HUMAN_PREFIX + models.HUMAN_HAND_SITE}
ROOTS = {"robot": models.ROBOT_PREFIX + "robot0:base_link", "human": models.HUMAN_PREFIX + "walker"}
_FACING_YAW = {"north": -math.pi / 2, "south": math.pi / 2, "east": math.pi, "west": 0.0}


@dataclass(frozen=True)
class PlaceInfo:
    """A place's body: footprint, shape, where items rest (``rest_z``) and its slots (front row first)."""

    name: str
    center: tuple[float, float]
    size: tuple[float, float]
    shape: PlaceShape
    facing: str
    slots: tuple[tuple[float, float], ...]
    approach: dict[str, tuple[float, float, float]]  # actor -> (x, y, yaw) where it stands, facing the place
    centred: dict[str, tuple[float, float]]  # actor -> its default point, centred in front (a spaced slot may be aside)

    @property
    def rest_z(self) -> float:
        return self.shape.interior_z

    def contains_xy(self, x: float, y: float, tol: float = 0.02) -> bool:
        (cx, cy), (w, d) = self.center, self.size
        return abs(x - cx) <= w / 2 + tol and abs(y - cy) <= d / 2 + tol


@dataclass
class Scene:
    """A compiled household scene with name lookups (ids and qpos addresses)."""

    household: Household
    spec: Any
    model: Any
    places: dict[str, PlaceInfo]
    shapes: dict[str, ItemShape]
    item_qadr: dict[str, int] = field(default_factory=dict)  # item -> qpos address of its free joint
    item_dadr: dict[str, int] = field(default_factory=dict)  # item -> qvel address
    item_body: dict[str, int] = field(default_factory=dict)
    item_geom: dict[str, int] = field(default_factory=dict)
    welds: dict[tuple[str, str], int] = field(default_factory=dict)  # (actor, item) -> equality id
    actor_qadr: dict[str, np.ndarray] = field(default_factory=dict)  # actor -> qpos addresses of its joints
    actor_joints: dict[str, tuple[str, ...]] = field(default_factory=dict)
    grip_site: dict[str, int] = field(default_factory=dict)
    hand_body: dict[str, int] = field(default_factory=dict)


def _slots(center: tuple[float, float], size: tuple[float, float], facing: str, margin: float
           ) -> tuple[tuple[float, float], ...]:
    """Item positions on a footprint: rows parallel to the facing edge, front row first, centre first."""
    (cx, cy), (w, d) = center, size
    across, depth = (w, d) if facing in ("north", "south") else (d, w)
    n_across = max(1, int((min(across - 2 * margin, 2 * SLOT_REACH)) // SLOT_SPACING) + 1)
    offsets = sorted((k - (n_across - 1) / 2) * SLOT_SPACING for k in range(n_across))
    offsets.sort(key=abs)
    out = []
    rows = [r for r in SLOT_DEPTHS if r <= depth - margin - 0.05] or [depth / 2]
    for inset in rows:
        for off in offsets:
            if facing == "north":
                out.append((cx + off, cy + d / 2 - inset))
            elif facing == "south":
                out.append((cx + off, cy - d / 2 + inset))
            elif facing == "east":
                out.append((cx + w / 2 - inset, cy + off))
            else:
                out.append((cx - w / 2 + inset, cy + off))
    return tuple(out)


def _place_infos(household: Household) -> dict[str, PlaceInfo]:
    stands = {a: approach_points(household, spec.radius, a) for a, spec in household.actors.items()}
    centred = {a: approach_points(household, spec.radius) for a, spec in household.actors.items()}
    out = {}
    for p in household.places:
        approach = {a: (*stands[a][p.name], _FACING_YAW[p.facing]) for a in stands}
        out[p.name] = PlaceInfo(p.name, p.center, p.size, place_shape(p), p.facing,
                                _slots(p.center, p.size, p.facing, 0.06), approach,
                                {a: centred[a][p.name] for a in centred})
    return out


def _add_box(body: Any, mj: Any, name: str, pos: list[float], half: list[float], rgba: list[float]) -> Any:
    g = body.add_geom()
    g.name, g.type, g.pos, g.size, g.rgba = name, mj.mjtGeom.mjGEOM_BOX, pos, half, rgba
    return g


def _add_place(world: Any, mj: Any, info: PlaceInfo, rgba: list[float]) -> None:
    body = world.add_body()
    body.name = info.name
    body.pos = [info.center[0], info.center[1], 0.0]
    w, d, h = info.size[0] / 2, info.size[1] / 2, info.shape.height
    if info.shape.open:
        t = WALL_HALF_THICKNESS
        z0 = info.rest_z
        _add_box(body, mj, f"{info.name}/base", [0, 0, z0 / 2], [w, d, z0 / 2], rgba)
        wall_h = (h - z0) / 2
        for k, (pos, half) in enumerate((([w - t, 0, z0 + wall_h], [t, d, wall_h]),
                                         ([-w + t, 0, z0 + wall_h], [t, d, wall_h]),
                                         ([0, d - t, z0 + wall_h], [w, t, wall_h]),
                                         ([0, -d + t, z0 + wall_h], [w, t, wall_h]))):
            _add_box(body, mj, f"{info.name}/side{k}", pos, half, rgba)
        site = body.add_site()
        site.name, site.pos, site.size = f"{info.name}/interior", [0, 0, z0], [0.02, 0.02, 0.02]
        site.rgba = [0, 0, 0, 0]
    else:
        _add_box(body, mj, f"{info.name}/body", [0, 0, h / 2], [w, d, h / 2], rgba)
    site = body.add_site()
    site.name, site.pos, site.size, site.rgba = f"{info.name}/surface", [0, 0, h], [0.02, 0.02, 0.02], [0, 0, 0, 0]


def _add_item(world: Any, mj: Any, name: str, shape: ItemShape, rgba: list[float]) -> None:
    body = world.add_body()
    body.name = name
    body.add_freejoint().name = f"{name}/free"
    g = body.add_geom()
    g.name = f"{name}/geom"
    g.type = {"box": mj.mjtGeom.mjGEOM_BOX, "cylinder": mj.mjtGeom.mjGEOM_CYLINDER,
              "sphere": mj.mjtGeom.mjGEOM_SPHERE}[shape.shape]
    g.size = list(shape.size) + [0.0] * (3 - len(shape.size))
    g.mass = shape.mass
    g.rgba = rgba
    g.condim = 6 if shape.shape == "sphere" else 4  # spheres get rolling friction, or they roll away
    g.friction = [1.0, 0.02, 0.02]


def _add_walls(world: Any, mj: Any, plan: geometry.FloorPlan) -> None:
    t = max(plan.wall_thickness, 0.05) / 2
    for k, ((x0, y0), (x1, y1)) in enumerate(geometry.wall_segments(plan)):
        half = [abs(x1 - x0) / 2 + t, t, WALL_HEIGHT / 2] if y0 == y1 else [t, abs(y1 - y0) / 2 + t, WALL_HEIGHT / 2]
        _add_box(world, mj, f"wall_{k}", [(x0 + x1) / 2, (y0 + y1) / 2, WALL_HEIGHT / 2], half,
                 [0.85, 0.83, 0.78, 1.0])


def _add_env(spec: Any, mj: Any, household: Household, width: int, height: int) -> None:
    spec.visual.quality.offsamples = 0
    spec.visual.quality.shadowsize = 1024
    spec.visual.quality.numslices = 12  # coarser capsules/cylinders: about 1.5x the frame rate on a CPU renderer
    spec.visual.quality.numstacks = 6
    spec.visual.global_.offwidth = max(640, width)
    spec.visual.global_.offheight = max(480, height)
    spec.visual.headlight.active = 0  # one light only: a CPU rasteriser pays per light and pixel
    spec.option.timestep = 0.002
    spec.option.enableflags |= mj.mjtEnableBit.mjENBL_SLEEP  # resting items sleep (hybrid mode speed)
    w, h = household.size
    world = spec.worldbody
    floor = world.add_geom()
    floor.name, floor.type, floor.size = "floor", mj.mjtGeom.mjGEOM_PLANE, [w / 2, h / 2, 0.05]
    floor.pos, floor.rgba = [w / 2, h / 2, 0.0], [0.62, 0.57, 0.5, 1.0]
    light = world.add_light()
    light.pos, light.dir, light.castshadow = [w / 2, h / 2, 8.0], [0.3, 0.2, -1], False
    light.type = mj.mjtLightType.mjLIGHT_DIRECTIONAL
    light.ambient, light.diffuse, light.specular = [0.45, 0.45, 0.45], [0.6, 0.6, 0.6], [0.1, 0.1, 0.1]
    cam = world.add_camera()
    fovy = 45.0
    dist = max(h, w * height / max(width, 1)) / 2 / math.tan(math.radians(fovy / 2)) * 1.05
    cam.name, cam.pos, cam.fovy = "overview", [w / 2, h / 2, dist + WALL_HEIGHT], fovy
    cam.quat = [1.0, 0.0, 0.0, 0.0]


def build_scene(household: Household, width: int = 640, height: int = 480) -> Scene:
    """Compose and compile ``household`` with both actors.  ``width``/``height`` [px] size the offscreen
    framebuffer (at least 640 x 480)."""
    mj = models._mujoco()
    spec = mj.MjSpec()
    spec.modelname = household.name
    _add_env(spec, mj, household, width, height)
    world = spec.worldbody
    _add_walls(world, mj, floor_plan(household))
    places = _place_infos(household)
    for info in places.values():
        _add_place(world, mj, info, [0.55, 0.42, 0.3, 1.0] if not info.shape.open else [0.8, 0.8, 0.82, 1.0])
    for o in household.obstacles:
        body = world.add_body()
        body.name = o.name
        body.pos = [o.center[0], o.center[1], 0.0]
        _add_box(body, mj, f"{o.name}/body", [0, 0, 0.4], [o.size[0] / 2, o.size[1] / 2, 0.4], [0.4, 0.4, 0.5, 1])
    shapes = {i.name: item_shape(i) for i in household.items}
    for k, item in enumerate(household.items):
        hue = (k * 0.61803) % 1.0
        rgba = [0.35 + 0.6 * hue, 0.3 + 0.5 * (1 - hue), 0.25 + 0.6 * ((hue * 3) % 1.0), 1.0]
        _add_item(world, mj, item.name, shapes[item.name], rgba)
    robot = models.fetch_spec()
    cam = robot.body("robot0:base_link").add_camera()
    cam.name, cam.pos, cam.fovy = "follow", [-2.2, 0.0, 2.3], 60.0
    cam.alt.type = mj.mjtOrientation.mjORIENTATION_XYAXES
    cam.alt.xyaxes = [0.0, -1.0, 0.0, 0.62, 0.0, 0.78]
    robot.body("robot0:base_link").sleep = mj.mjtSleepPolicy.mjSLEEP_NEVER
    human = models.humanoid_spec()
    human.body("walker").sleep = mj.mjtSleepPolicy.mjSLEEP_NEVER
    world.add_frame().attach_body(robot.body("robot0:base_link"), models.ROBOT_PREFIX, "")
    world.add_frame().attach_body(human.body("walker"), models.HUMAN_PREFIX, "")
    for actor, hand in HANDS.items():
        for item in household.items:
            if not item.pickable:
                continue
            eq = spec.add_equality()
            eq.name = f"grasp/{actor}/{item.name}"
            eq.type = mj.mjtEq.mjEQ_WELD
            eq.objtype = mj.mjtObj.mjOBJ_BODY
            eq.name1, eq.name2 = hand, item.name
            eq.active = False
            eq.data = np.zeros_like(np.asarray(eq.data))
            eq.data[10] = 1.0  # torque scale
            eq.solref = [0.004, 1.0]  # stiff: a held item keeps up with a walking hand
            eq.solimp = [0.95, 0.99, 0.001, 0.5, 2.0]
    model = spec.compile()
    return _indexed(Scene(household, spec, model, places, shapes))


def _indexed(scene: Scene) -> Scene:
    mj = models._mujoco()
    m = scene.model
    for name in scene.shapes:
        j = m.joint(f"{name}/free")
        scene.item_qadr[name] = int(m.jnt_qposadr[j.id])
        scene.item_dadr[name] = int(m.jnt_dofadr[j.id])
        scene.item_body[name] = m.body(name).id
        scene.item_geom[name] = m.geom(f"{name}/geom").id
    for eq in range(m.neq):
        name = mj.mj_id2name(m, mj.mjtObj.mjOBJ_EQUALITY, eq)
        if name and name.startswith("grasp/"):
            _, actor, item = name.split("/", 2)
            scene.welds[(actor, item)] = eq
    for actor, prefix in (("robot", models.ROBOT_PREFIX), ("human", models.HUMAN_PREFIX)):
        joints = tuple(m.joint(j).name for j in range(m.njnt) if m.joint(j).name.startswith(prefix))
        scene.actor_joints[actor] = joints
        scene.actor_qadr[actor] = np.array([m.jnt_qposadr[m.joint(j).id] for j in joints], dtype=np.intp)
        scene.grip_site[actor] = m.site(GRIP_SITES[actor]).id
        scene.hand_body[actor] = m.body(HANDS[actor]).id
    return scene
