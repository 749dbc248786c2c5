"""The MuJoCo embodiment: scene census, every action acted out in its duration with physical checks
(replays of joint-plan episodes of both households and settings), injected pick-up failures, modes."""

from __future__ import annotations

import time

import mujoco
import numpy as np
import pytest

import dataplan_env
from dataplan_agent.policies.open_loop import OpenLoopRobot
from dataplan_env import geometry
from dataplan_env.env.runner import run_episode
from dataplan_env.household import load_household
from dataplan_env.humans.plan_following import PlanFollowingHuman
from dataplan_env.layout import floor_plan
from dataplan_env.sim.base import ActionStart, Outcome
from dataplan_env.sim.mujoco.executor import EmbodimentMismatch, MujocoExecutor, MujocoOptions
from dataplan_env.sim.mujoco.scene import build_scene
from dataplan_env.sim.replay import replay

pytest.importorskip("mujoco")

# (household, setting, tasks): both households, both settings, 1-4 tasks
CASES = [
    ("household-1", "HFAS", ["serve_drink/juice"]),
    ("household-1", "AFHS", ["prepare_food/breakfast/boiled_eggs", "serve_drink/juice"]),
    ("household-1", "HFAS", ["prepare_clothes/office", "prepare_office_bag", "serve_drink/coffee"]),
    ("household-1", "AFHS", ["serve_food/breakfast/toast", "serve_drink/milk", "prepare_medicines",
                             "charge_devices"]),
    ("household-1", "HFAS", ["wash_dishes", "throw_leftovers"]),
    ("household-2", "HFAS", ["serve_drink/coke"]),
    ("household-2", "AFHS", ["prepare_food/breakfast/cereal", "serve_drink/water"]),
    ("household-2", "HFAS", ["decorate", "dust_electronics", "serve_drink/tea"]),
    ("household-2", "AFHS", ["prepare_clothes/gym", "prepare_office_bag", "serve_food/snack/fruit_salad",
                             "store_remaining_food"]),
    ("household-2", "HFAS", ["do_laundry"]),
]

_EXECUTORS: dict[tuple[str, str], MujocoExecutor] = {}


def executor_for(env, **options) -> MujocoExecutor:
    compiled = env.unwrapped.episode.compiled
    key = (compiled.household.name, compiled.setting, tuple(sorted(options.items())))
    if key not in _EXECUTORS:
        _EXECUTORS[key] = MujocoExecutor(compiled, MujocoOptions(**options))
    return _EXECUTORS[key]


def joint_plan_episode(household: str, setting: str, tasks: list[str], **make_kw):
    env = dataplan_env.make("household-v0", household=household, tasks=tasks, setting=setting, max_time=3600.0,
                            **make_kw)
    env.reset(seed=0)
    facts0 = env.unwrapped.episode.fluents()
    robot = OpenLoopRobot(tasks, alias="lama-first")  # one greedy search: the same plan on every machine
    record = run_episode(env, {"robot": robot, "human": PlanFollowingHuman()}, seed=0)
    return env, facts0, record


def test_scene_census_names_every_place_and_item_as_the_pddl_objects() -> None:
    for name in ("household-1", "household-2"):
        h = load_household(name)
        scene = build_scene(h)
        m = scene.model
        bodies = {m.body(b).name for b in range(m.nbody)}
        assert set(h.place_names) <= bodies and set(h.item_names) <= bodies
        assert all(m.site(f"{p}/surface").id >= 0 for p in h.place_names)
        walls = [m.geom(g).name for g in range(m.ngeom) if m.geom(g).name.startswith("wall_")]
        assert len(walls) == len(geometry.wall_segments(floor_plan(h)))
        free = [j for j in range(m.njnt) if m.jnt_type[j] == 0]
        assert len(free) == len(h.items)  # one free body per item, none for places
        pickable = sum(1 for i in h.items if i.pickable)
        assert len(scene.welds) == 2 * pickable  # one weld per (hand, pickable item)
        assert m.body("robot/robot0:base_link").id > 0 and m.body("human/walker").id > 0


def test_scene_builds_quickly() -> None:
    h = load_household("household-1")
    build_scene(h)  # warm: first mesh read
    t0 = time.perf_counter()
    build_scene(h)
    assert time.perf_counter() - t0 < 2.0


@pytest.mark.parametrize("household,setting,tasks", CASES, ids=[f"{c[0]}-{c[1]}-{len(c[2])}" for c in CASES])
def test_joint_plan_episode_is_acted_out_with_every_pose_check_holding(household, setting, tasks) -> None:
    env, facts0, record = joint_plan_episode(household, setting, tasks)
    assert record.success and len(record.timeline) > 0
    ex = executor_for(env)
    result = replay(ex, env.unwrapped.episode.compiled, record.timeline, facts0, {})
    assert result.mismatches == ()  # same ends (exactly the durations) and outcomes
    assert result.stats["pose_checks"] == len(record.timeline)
    assert result.stats["pose_check_failures"] == 0
    final = frozenset(env.unwrapped.episode.fluents())
    located = {f for f in final if f.startswith(("(on ", "(in ", "(holding "))}
    disposed = {f.strip("()").split()[1] for f in final if f.startswith("(disposed ")}
    physical = {f for f in ex.placement_facts() if f.strip("()").split()[1] not in disposed}
    assert physical == located  # the bodies end where the symbolic facts say
    bins = {p.name for p in env.unwrapped.episode.compiled.household.places_with("dustbin")}
    for item in disposed:  # thrown away: it lies in a dustbin
        assert any(f == f"(on {item} {b})" for f in ex.placement_facts() for b in bins)


def test_injected_pickup_failure_is_acted_out_and_detected() -> None:
    env, facts0, record = joint_plan_episode("household-1", "HFAS", ["serve_drink/coffee"], pickup_failures=1)
    failed = [e for e in record.timeline if e.outcome == "pickup_failed"]
    assert len(failed) == 1 and failed[0].actor == "human"
    ex = executor_for(env)
    result = replay(ex, env.unwrapped.episode.compiled, record.timeline, facts0, {})
    assert result.mismatches == () and result.stats["pose_check_failures"] == 0


def _pick_start(env, ex, facts0):
    compiled = env.unwrapped.episode.compiled
    ex.reset(0, facts0, {})
    at = ex.at["robot"]
    item = next(i for i, p in ex.placements.where.items() if getattr(p, "place", None) == at
                and f"pick robot {i} {at} h2 h1" in compiled.names["robot"])
    action = next(a for a in compiled.actions if a.name == f"pick robot {item} {at} h2 h1")
    return action, item


def test_physics_decides_with_failure_source_physics_and_a_disagreement_raises_otherwise() -> None:
    env = dataplan_env.make("household-v0", tasks=["serve_drink/juice"], starts={"robot": "countertop"})
    env.reset(seed=0)
    facts0 = env.unwrapped.episode.fluents()
    for source in ("physics", "episode"):
        ex = executor_for(env, failure_source=source)
        action, item = _pick_start(env, ex, facts0)
        ex.start(ActionStart("robot", action, 0.0, 4.0, Outcome.DONE))
        q = ex.scene.item_qadr[item]
        ex.data.qpos[q:q + 2] += 0.25  # the item is pushed away after the reach was planned
        mujoco.mj_kinematics(ex.model, ex.data)
        if source == "physics":
            (end,) = ex.advance(4.0)
            assert end.outcome == Outcome.PICKUP_FAILED and end.end == 4.0
        else:
            with pytest.raises(EmbodimentMismatch, match="failure_source='physics'"):
                ex.advance(4.0)


def test_a_pick_lifts_the_item_into_the_hand() -> None:
    env = dataplan_env.make("household-v0", tasks=["serve_drink/juice"], starts={"robot": "countertop"})
    env.reset(seed=0)
    ex = executor_for(env)
    action, item = _pick_start(env, ex, env.unwrapped.episode.fluents())
    z0 = float(ex.data.xpos[ex.scene.item_body[item]][2])
    ex.start(ActionStart("robot", action, 0.0, 4.0, Outcome.DONE))
    assert ex.next_end() == 4.0
    ex.advance(1.0)  # still above the item: nothing held
    assert ex.placements.held_by("robot") == []
    (end,) = ex.advance(4.0)
    assert end.outcome == Outcome.DONE
    grip = ex.data.site_xpos[ex.scene.grip_site["robot"]]
    pos = ex.data.xpos[ex.scene.item_body[item]]
    assert np.linalg.norm(grip - pos) < 0.03 and pos[2] > z0 + 0.02
    assert item in ex.poses()["robot"]["holding"]


# ---------------------------------------------------------------------------------------------- rendering
def _renderer_or_skip(ex):
    from dataplan_env.sim.mujoco.render import RenderUnavailable

    try:
        return ex.render()
    except RenderUnavailable as e:
        pytest.skip(f"no OpenGL backend for offscreen rendering: {e}")


def test_rendered_frames_are_non_trivial_for_both_cameras() -> None:
    env = dataplan_env.make("household-v0", tasks=["serve_drink/juice"])
    env.reset(seed=0)
    ex = MujocoExecutor(env.unwrapped.episode.compiled, MujocoOptions(width=320, height=240))
    ex.reset(0, env.unwrapped.episode.fluents(), {})
    try:
        top = _renderer_or_skip(ex)
        follow = ex.render("follow")
        for img in (top, follow):
            assert img.shape == (240, 320, 3) and img.dtype == np.uint8
            assert img.std() > 20  # structure, not a blank frame
            assert len(np.unique(img.reshape(-1, 3), axis=0)) > 50  # many colours: walls, furniture, items
        assert np.abs(top.astype(int) - follow.astype(int)).mean() > 10  # two different views
        with pytest.raises(ValueError, match="valid: overview, follow"):
            ex.render("side")
    finally:
        ex.close()


def test_a_short_video_is_written_and_readable(tmp_path) -> None:
    import imageio.v3 as iio

    env, facts0, record = joint_plan_episode("household-1", "HFAS", ["serve_drink/juice"])
    ex = MujocoExecutor(env.unwrapped.episode.compiled, MujocoOptions(width=320, height=240))
    try:
        ex.reset(0, facts0, {})
        _renderer_or_skip(ex)
        recorder = ex.record(fps=2.0, camera="follow")
        move = next(e for e in record.timeline if e.actor == "robot" and e.action.startswith("move "))
        first = [e for e in record.timeline if e.end <= move.end]
        replay(ex, env.unwrapped.episode.compiled, first, facts0, {})
        n = len(recorder.frames)
        assert n >= 2 * max(e.end for e in first)  # frames between events: interpolated motion
        path = recorder.write(tmp_path / "clip.mp4")
        video = iio.imread(path)
        assert video.shape[0] == n and video.shape[1:] == (240, 320, 3)
        k0 = int(move.start * 2) + 1
        moving = [np.abs(video[k + 1].astype(int) - video[k].astype(int)).mean() for k in range(k0, n - 1)]
        assert min(moving) > 1.0  # every frame of the move differs: the camera follows the moving robot
        with pytest.raises(ValueError, match=r"\.mp4 or \.gif"):
            recorder.write(tmp_path / "clip.avi")
    finally:
        ex.close()


def test_hybrid_mode_lets_a_raised_item_fall_and_settle_on_its_surface() -> None:
    from dataplan_env.sim.mujoco.world import OnSlot

    env = dataplan_env.make("household-v0", tasks=["serve_drink/juice"])
    env.reset(seed=0)
    ex = executor_for(env, mode="hybrid")
    ex.reset(0, env.unwrapped.episode.fluents(), {})
    ex._go_to(2.0)  # the scene settles (then sleeps)
    item = next(i for i, p in ex.placements.where.items() if isinstance(p, OnSlot) and p.place == "dining_table")
    q = ex.scene.item_qadr[item]
    rest = float(ex.data.qpos[q + 2])
    ex.data.qpos[q + 2] += 0.1  # lift it 10 cm and let go
    ex._go_to(3.0)
    assert float(ex.data.qpos[q + 2]) == pytest.approx(rest, abs=0.005)  # it fell back onto the table
    env2, facts0, record = joint_plan_episode("household-1", "HFAS", ["serve_drink/juice"])
    result = replay(executor_for(env2, mode="hybrid"), env2.unwrapped.episode.compiled, record.timeline, facts0, {})
    assert result.mismatches == () and result.stats["pose_check_failures"] == 0


def test_hybrid_mode_acts_out_a_household_2_episode_with_a_tall_vase() -> None:
    env, facts0, record = joint_plan_episode("household-2", "HFAS", ["decorate", "dust_electronics",
                                                                     "serve_drink/tea"])
    result = replay(executor_for(env, mode="hybrid"), env.unwrapped.episode.compiled, record.timeline, facts0, {})
    assert result.mismatches == () and result.stats["pose_check_failures"] == 0
