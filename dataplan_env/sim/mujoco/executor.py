"""The MuJoCo embodiment behind the simulator seam: every action acted out in exactly its duration.

:class:`MujocoExecutor` implements :class:`dataplan_env.sim.base.Executor`.  The episode keeps the
facts; this executor moves the bodies and checks each action's effect physically at its end (held item
within :data:`GRASP_TOLERANCE` of the hand and lifted; placed item on or in its place; a moved base at
its destination).  An injected pick-up failure is acted out (the hand closes beside the item, no weld)
and detected by the same check.  With ``failure_source="episode"`` (default) a physical outcome other
than the intended one raises :class:`EmbodimentMismatch`; with ``"physics"`` the physical check decides.

Modes: ``"kinematic"`` (default) sets poses along the motions and evaluates them only at events (grasp
and release moments, action ends, video frames, close encounters); ``"hybrid"`` steps ``mj_step`` for the
items (grasps are welds, released items fall and settle), the actors kinematic.  Body separations: geom
distances (``separation.py``).  Units: metres [m], seconds [s].
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

import numpy as np

from dataplan_env.constants import ACTORS
from dataplan_env.progress import first_run_notice
from dataplan_env.sim.avoidance_setup import avoidance_for, household_paths
from dataplan_env.sim.base import ActionEnd, ActionStart, Outcome
from dataplan_env.sim.motion import BasePath, hold
from dataplan_env.sim.mujoco import acting
from dataplan_env.sim.mujoco.acting import Act
from dataplan_env.sim.mujoco.arm_plan import plan_arm
from dataplan_env.sim.mujoco.checks import GRASP_TOLERANCE, EmbodimentMismatch, physical_check
from dataplan_env.sim.mujoco.ik import ArmIK, qpos_map
from dataplan_env.sim.mujoco.options import CAMERAS, FAILURE_SOURCES, MODES, MujocoOptions
from dataplan_env.sim.mujoco.render import FrameRenderer, Recorder
from dataplan_env.sim.mujoco.scene import ROOTS, Scene, build_scene
from dataplan_env.sim.mujoco.separation import WATCH_WITHIN, GeomSeparation
from dataplan_env.sim.mujoco.world import InHand, Inside, OnSlot, Placements, compose, relative
from dataplan_env.sim.outcomes import outcome_disagrees
from dataplan_env.symbolic.facts import actor_places
from dataplan_env.symbolic.pickups import is_pickup

if TYPE_CHECKING:
    from dataplan_env.env.compiled import Compiled
    from dataplan_env.plan_channel import SharedPlan


class MujocoExecutor:
    """Acts a household episode out in MuJoCo (see the module docstring)."""

    def __init__(self, compiled: Compiled, options: MujocoOptions | None = None) -> None:
        import mujoco

        self._mj = mujoco
        self.options = options or MujocoOptions()
        self.compiled = compiled
        self.household = compiled.household
        with first_run_notice(f"building the MuJoCo scene for {self.household.name}", first_run=False):
            self.scene: Scene = build_scene(self.household, self.options.width, self.options.height)
        self.model = self.scene.model
        self.data = mujoco.MjData(self.model)
        self.atoms = compiled.grounding.atoms
        self.paths = household_paths(self.household)
        self.ik = {a: ArmIK(a) for a in ACTORS}
        self.qmap = {a: qpos_map(self.ik[a], self.scene.actor_joints[a]) for a in ACTORS}
        self.placements = Placements(self.scene)
        self.avoidance = avoidance_for(self.household, self.options.avoidance, self.options.clearance)
        self.separation = GeomSeparation(self.model, *(self.model.body(ROOTS[a]).rootid[0] for a in ACTORS))
        self.reach_shifts, self._min_centres = 0, math.inf  # arm reaches off the slot; closest bases sampled [m]
        self.hybrid = self.options.mode == "hybrid"
        self._dt = float(self.model.opt.timestep)
        m = self.model
        self._item_tree = {i: int(m.body_treeid[b]) for i, b in self.scene.item_body.items()}
        self._actor_dofs = np.array([m.jnt_dofadr[m.joint(j).id] for a in ACTORS for j in self.scene.actor_joints[a]],
                                    dtype=np.intp)
        self.recorder: Recorder | None = None  # collects frames while advancing (see record())
        self._frames: FrameRenderer | None = None
        self.reset(None, (), {})

    # ------------------------------------------------------------------ protocol
    def reset(self, seed: int | None, facts: tuple[str, ...], starts: dict[str, str]) -> None:
        mj = self._mj
        mj.mj_resetData(self.model, self.data)
        self.data.eq_active[:] = 0
        self.model.geom_contype[list(self.scene.item_geom.values())] = 1
        self.model.geom_conaffinity[list(self.scene.item_geom.values())] = 1
        self.t = 0.0
        self._tick = 0
        self.acts: dict[str, Act | None] = {a: None for a in ACTORS}
        self.checks = 0
        self.check_failures: list[str] = []
        self.at = at = actor_places(facts, {a: starts.get(a) or self.household.actors[a].start for a in ACTORS})
        self.base = {a: self.scene.places[at[a]].approach[a] for a in ACTORS}
        self.q = {a: self.ik[a].rest.copy() for a in ACTORS}
        self.placements.reset(tuple(facts))
        self.avoidance.reset({a: self.base[a][:2] for a in ACTORS}, robot_yaw=self.base["robot"][2])
        self.separation.reset()
        self.reach_shifts, self._min_centres = 0, math.inf
        self._write_actors(0.0)
        mj.mj_kinematics(self.model, self.data)
        for item in self.scene.shapes:
            self._write_item(item)
        mj.mj_forward(self.model, self.data)
        if self.recorder is not None:  # a new episode: its frames follow the previous ones from t = 0
            self.recorder.restart()
            self.recorder.capture(self, 0.0)

    def start(self, start: ActionStart) -> None:
        a = start.action
        actor = start.actor
        duration = start.nominal_end - start.start
        kind, item, dest = acting.classify(a.schema, *acting.effects_of(self.atoms, a.add, a.delete))
        base = self.base[actor]
        act = Act(actor, a.name, kind, start.start, duration, self.at[actor], base, hold(self.q[actor]), item=item,
                  dest=dest, pickup=is_pickup(a.schema), fail=start.intended == Outcome.PICKUP_FAILED,
                  nominal_end=start.nominal_end)
        if kind == "move":
            target = a.args[2]
            pts = self.paths[actor][(a.args[1], target)]
            act.path = BasePath(pts, base[2], self.scene.places[target].approach[actor][2])
            act.place = target
            self.avoidance.start(actor, start.start, act.path, duration, target, a.name)
        else:
            self.avoidance.start(actor, start.start, None, duration, action=a.name)
            self._plan_arm(act)
        self.acts[actor] = act
        if (robot := self.acts["robot"]) is not None and robot.kind == "move":  # its slot (re-picked at any start)
            robot.stand = self.avoidance.destination("robot")

    def plan_published(self, plan: SharedPlan, t: float) -> None:
        self.avoidance.expect(plan, t)

    def next_end(self) -> float:
        return min(self.end_of(a) for a in ACTORS)

    def end_of(self, actor: str) -> float:
        act = self.acts[actor]
        if act is None:
            return math.inf
        return self.avoidance.end_of(actor, act.nominal_end)

    def advance(self, t: float) -> list[ActionEnd]:
        times = sorted({e for act in self.acts.values() if act is not None and not act.fired
                        and (e := acting.event_at(act, self.avoidance.wall_time)) is not None and self.t < e <= t + 1e-9})
        near = set(self.avoidance.near_ticks(self.t, t, WATCH_WITHIN))  # where the bodies are measured
        frames = set(self.recorder.frame_times(self.t, t)) if self.recorder is not None else set()
        times = sorted(set(times) | near | frames)
        for tt in [*times, t]:
            self._go_to(tt)
            if tt in near:
                self.separation.sample(self.data)
                self._min_centres = min(self._min_centres, math.dist(self._base_at("robot", tt)[:2],
                                                                     self._base_at("human", tt)[:2]))
            for act in self.acts.values():
                if act is not None and not act.fired and (e := acting.event_at(act, self.avoidance.wall_time)) is not None and e <= tt + 1e-9:
                    self._event(act)
            if self.recorder is not None and tt in self.recorder.pending:
                self.recorder.capture(self, tt)
        self.avoidance.advance(t)
        ended = []
        for actor in ACTORS:
            act = self.acts[actor]
            if act is not None and self.end_of(actor) <= t:  # exactly as the symbolic executor
                nominal = act.nominal_end
                outcome = self._check_end(act, Outcome.PICKUP_FAILED if act.fail else Outcome.DONE)
                yielded = self.avoidance.finish(actor)
                ended.append(ActionEnd(actor, nominal + yielded, outcome, yielded))
                self._finish(act)
        return ended

    def cut(self, t: float) -> None:
        self._go_to(t)
        for actor in ACTORS:
            self.avoidance.finish(actor)
        self.acts = {a: None for a in ACTORS}

    def poses(self) -> dict[str, Any]:
        d = self.data
        out: dict[str, Any] = {}
        for actor in ACTORS:
            x, y, yaw = self._base_at(actor, self.t)
            out[actor] = {"base": (round(x, 4), round(y, 4), round(yaw, 4)),
                          "hand": tuple(round(float(v), 4) for v in d.site_xpos[self.scene.grip_site[actor]]),
                          "holding": {i: tuple(round(float(v), 4) for v in d.xpos[self.scene.item_body[i]])
                                      for i in self.placements.held_by(actor)}}
        return out

    def stats(self) -> dict[str, float]:
        out = {**self.avoidance.stats(), **self.separation.stats(), "pose_checks": float(self.checks),
               "pose_check_failures": float(len(self.check_failures)), "reach_shifts": float(self.reach_shifts)}
        if self._min_centres < out["min_separation"]:  # a reach shift came closer than the avoidance's bases
            if math.isfinite(out["min_separation"]):  # the discs too
                out["min_body_separation"] = round(out["min_body_separation"] - out["min_separation"]
                                                   + self._min_centres, 4)
            out["min_separation"] = round(self._min_centres, 4)
        return out

    def placement_facts(self) -> frozenset[str]:
        """Where the items are, as PDDL atoms: ``(on i p)``, ``(in i c)``, ``(holding a i)``."""
        return self.placements.facts()

    def render(self, camera: str | None = None) -> np.ndarray:
        """An RGB frame (H, W, 3) uint8 of the current state from ``camera`` (default: the option's)."""
        if self._frames is None:
            self._frames = FrameRenderer(self.model, self.options.height, self.options.width)
        return self._frames.render(self.data, camera or self.options.camera)

    def record(self, fps: float = 10.0, camera: str | None = None) -> Recorder:
        """Start collecting frames at ``fps`` [1/s of episode time] while advancing; returns the recorder."""
        self.recorder = Recorder(FrameRenderer(self.model, self.options.height, self.options.width), fps,
                                 camera or self.options.camera)
        return self.recorder  # the first frame is captured at the next reset (t = 0)

    def close(self) -> None:
        if self.recorder is not None:
            self.recorder.close()
            self.recorder = None
        if self._frames is not None:
            self._frames.close()
            self._frames = None

    # ------------------------------------------------------------------ acting
    def _plan_arm(self, act: Act) -> None:
        plan_arm(act, self.ik[act.actor], self.q[act.actor], self.data, self.scene, self.placements,
                 self.base[act.actor][:2])
        self.reach_shifts += act.shift != (0.0, 0.0)

    def _event(self, act: Act) -> None:
        """The hand closes (grasp), opens (release) or an item drops (scrape) at the act's event time."""
        act.fired = True
        item = act.item
        if item is None:
            return
        d, sc = self.data, self.scene
        if act.kind == "grasp":
            grip = d.site_xpos[sc.grip_site[act.actor]]
            if np.linalg.norm(grip - d.xpos[sc.item_body[item]]) <= GRASP_TOLERANCE and (act.actor, item) in sc.welds:
                hb = sc.hand_body[act.actor]
                rel_pos, rel_quat = relative(d.xpos[hb], d.xquat[hb], d.xpos[sc.item_body[item]],
                                             d.xquat[sc.item_body[item]])
                self.placements.hold(item, act.actor, rel_pos, rel_quat)
                self._weld(act.actor, item, rel_pos, rel_quat, True)
        elif act.kind == "release":
            if not isinstance(self.placements.where.get(item), InHand):
                return
            self._weld(act.actor, item, None, None, False)
            kind, where = act.dest if act.dest is not None else ("place", act.place)
            if kind == "in":
                self.placements.put_in(item, where)
            else:
                self.placements.put_on(item, where, int(act.extra.get("slot", self.placements.free_slot(where))))
            if not self.hybrid:  # kinematic: onto its slot; hybrid: let go where the hand is, physics settles it
                self._write_item(item)
            else:  # set down upright (the human's hand orientation is free), at rest
                a, v = self.scene.item_qadr[item], self.scene.item_dadr[item]
                self.data.qpos[a + 3:a + 7] = (1.0, 0.0, 0.0, 0.0)
                self.data.qvel[v:v + 6] = 0.0
        elif act.kind == "drop":
            self.placements.put_on(item, act.place)
            self._write_item(item)

    def _weld(self, actor: str, item: str, rel_pos: Any, rel_quat: Any, on: bool) -> None:
        eq = self.scene.welds.get((actor, item))
        if eq is None:
            return
        if on:  # anchor 0, then the item's pose in the hand frame
            self.model.eq_data[eq, 0:10] = np.concatenate(([0.0, 0.0, 0.0], rel_pos, rel_quat))
        self.data.eq_active[eq] = 1 if on else 0
        g = self.scene.item_geom[item]
        self.model.geom_contype[g] = 0 if on else 1
        self.model.geom_conaffinity[g] = 0 if on else 1

    def _finish(self, act: Act) -> None:
        actor = act.actor
        self.q[actor] = act.keys.at(1.0).copy()
        if act.kind == "move":
            self.at[actor] = act.place
            approach = self.scene.places[act.place].approach[actor]
            self.base[actor] = approach if act.stand is None else (*act.stand, approach[2])
        self.acts[actor] = None

    # ------------------------------------------------------------------ checks
    def _check_end(self, act: Act, intended: Outcome) -> Outcome:
        """Physical outcome of ``act`` at its end; raises on a disagreement the episode cannot accept."""
        self.checks += 1
        ok, outcome, why = physical_check(self, act)
        if not ok:
            self.check_failures.append(f"{act.name} at {self.t:.1f} s: {why}")
            raise EmbodimentMismatch(f"MuJoCo: '{act.name}' ended at {self.t:.1f} s but {why}")
        if outcome_disagrees(outcome, intended, self.options.failure_source):
            raise EmbodimentMismatch(
                f"MuJoCo: '{act.name}' ended at {self.t:.1f} s with the physical outcome '{outcome}' but the "
                f"episode intended '{intended}' ({why}); use failure_source='physics' to let physics decide")
        return outcome

    # ------------------------------------------------------------------ poses
    def _base_at(self, actor: str, t: float) -> tuple[float, float, float]:
        act = self.acts[actor]
        planned = self.avoidance.pose(actor, t)  # the moves (and the robot's steps aside) as the avoidance plans them
        x, y, yaw = self.base[actor]
        if act is not None and act.shift != (0.0, 0.0) and (planned is None or math.dist(planned[:2], (x, y)) < 1e-6):
            # reaching an item off its slot, while at the slot (a step aside is planned from the slot itself)
            w = acting.shift_weight(act.fraction(acting.own_clock(act, t, self.avoidance.away_s)))
            return x + w * act.shift[0], y + w * act.shift[1], yaw
        return planned or (self.base[actor] if act is None or act.path is None else act.path.at(1.0))

    def _write_actors(self, t: float) -> None:
        qpos = self.data.qpos
        for actor in ACTORS:
            act = self.acts[actor]
            q = self.q[actor] if act is None else act.keys.at(act.fraction(acting.own_clock(act, t, self.avoidance.away_s)))
            full = q.copy()
            full[0:3] = self._base_at(actor, t)
            qpos[self.scene.actor_qadr[actor]] = full[self.qmap[actor]]

    def _item_pose(self, item: str) -> tuple[np.ndarray, np.ndarray]:
        p = self.placements.where.get(item)
        d, sc = self.data, self.scene
        if isinstance(p, InHand):
            hb = sc.hand_body[p.actor]
            return compose(d.xpos[hb], d.xquat[hb], np.array(p.rel_pos), np.array(p.rel_quat))
        if isinstance(p, Inside):
            cpos, cquat = self._item_pose(p.container)
            return compose(cpos, cquat, self.placements.inside_offset(item, p.container, p.index),
                           np.array([1.0, 0.0, 0.0, 0.0]))
        if isinstance(p, OnSlot):
            return self.placements.slot_pose(item, p.place, p.slot), np.array([1.0, 0.0, 0.0, 0.0])
        return d.xpos[sc.item_body[item]].copy(), d.xquat[sc.item_body[item]].copy()

    def _write_item(self, item: str) -> None:
        a = self.scene.item_qadr[item]
        pos, quat = self._item_pose(item)
        self.data.qpos[a:a + 3] = pos
        self.data.qpos[a + 3:a + 7] = quat
        v = self.scene.item_dadr[item]
        self.data.qvel[v:v + 6] = 0.0

    def _collide(self, riding: list[str]) -> None:
        """Items riding in a container or a hand do not collide (hybrid mode)."""
        geoms = self.scene.item_geom
        flags = np.ones(len(geoms), dtype=np.int32)
        index = {item: k for k, item in enumerate(geoms)}
        for item in riding:
            flags[index[item]] = 0
        for item in self.placements.where:
            if isinstance(self.placements.where[item], InHand):
                flags[index[item]] = 0
        ids = list(geoms.values())
        self.model.geom_contype[ids] = flags
        self.model.geom_conaffinity[ids] = flags

    def _kinematic_items(self) -> list[str]:
        """Items whose pose follows a hand or a container (in both modes: they ride, rigidly)."""
        return [i for i, p in self.placements.where.items() if not isinstance(p, OnSlot)]

    def _go_to(self, t: float) -> None:
        """Bodies to time ``t`` [s]: poses set (kinematic) or physics stepped on the integer grid (hybrid)."""
        mj = self._mj
        if self.hybrid:
            target = round(t / self._dt)
            riding = self._kinematic_items()
            self._collide(riding)
            mj.mj_forward(self.model, self.data)  # wakes the trees whose pose was set (a released item)
            lying = np.array([self._item_tree[i] for i, p in self.placements.where.items() if isinstance(p, OnSlot)],
                             dtype=np.intp)
            while self._tick < target:
                if not self.data.tree_awake[lying].any():  # everything lying free sleeps: nothing to integrate
                    self._tick = target
                    break
                self._tick += 1
                self._write_actors(self._tick * self._dt)
                self.data.qvel[self._actor_dofs] = 0.0
                for item in riding:
                    self._write_item(item)
                mj.mj_step(self.model, self.data)
        self._write_actors(t)
        mj.mj_kinematics(self.model, self.data)
        for item in self._kinematic_items():
            self._write_item(item)
        mj.mj_kinematics(self.model, self.data)
        self.t = t


__all__ = ["CAMERAS", "FAILURE_SOURCES", "MODES", "EmbodimentMismatch", "MujocoExecutor", "MujocoOptions"]
