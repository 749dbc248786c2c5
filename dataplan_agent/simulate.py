"""``dataplan simulate``: the open-loop robot and a scripted human in the symbolic env, summarised.

:func:`simulate` returns exactly the keys the CLI prints with ``--json`` (see :data:`KEYS`) plus a
``timeline`` of executed actions for the readable output.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from dataplan_agent.fast_downward.aliases import POLICY_BUDGET_S
from dataplan_agent.fast_downward.driver import Alias
from dataplan_agent.policies.open_loop import OpenLoopRobot
from dataplan_env.constants import DEFAULT_SETTING
from dataplan_env.household import Household, resolve_household
from dataplan_env.sim.base import FrameRecorder, Records

KEYS = ("success", "makespan", "sum_cost", "both_busy_s", "human_pickups", "pickup_failures", "events")


def simulate(household: Household | str, tasks: Sequence[str], human: Any = "plan-following", pickup_failures: int = 0,
             interrupts: Sequence[Any] = (), setting: str = DEFAULT_SETTING, seed: int = 0,
             max_time: float = 3600.0, sim: str = "symbolic", video: str | None = None,
             alias: Alias = "lama", budget_s: float = POLICY_BUDGET_S, objective: str = "cost",
             **make_kw: Any) -> dict[str, Any]:
    """Run one episode: the robot plans jointly for ``tasks`` once and executes open loop.

    ``human`` is a registered human model name or an object; ``pickup_failures=K`` makes the human's
    first K pick-up attempts fail; ``interrupts`` are ``(time_s, utterance, [task ids])``.
    Times in seconds; ``makespan`` is None when the goal was not reached.  ``sim="mujoco"`` acts the
    episode out in MuJoCo (``make_kw``: mode, camera, avoidance, ...); ``video`` writes it as mp4/gif.
    ``alias``/``budget_s``/``objective``: the robot's joint plan (``"lama-first"``: reproducible bit for
    bit; ``objective="makespan"``: the shortest schedule, see :func:`~dataplan_agent.planning.plan_joint`).
    """
    import dataplan_env
    from dataplan_agent.planning import resolve_tasks
    from dataplan_env.env.runner import run_episode
    from dataplan_env.humans import make_human

    household = resolve_household(household)
    tasks = [t.instance for t in resolve_tasks(household, tasks)]  # free text allowed
    env = dataplan_env.make("household-v0", household=household, tasks=list(tasks), setting=setting,
                            pickup_failures=pickup_failures, interrupts=list(interrupts), max_time=max_time,
                            sim=sim, **make_kw)
    recorder = start_video(env, video)
    robot = OpenLoopRobot(tasks, alias=alias, budget_s=budget_s, objective=objective)
    record = run_episode(env, {"robot": robot, "human": make_human(human)}, seed=seed)
    finish_video(env, recorder, video)
    out: dict[str, Any] = {
        "success": record.success,
        "makespan": None if record.makespan is None else round(record.makespan, 3),
        "sum_cost": round(record.sum_cost, 1),
        "both_busy_s": round(record.both_busy_s, 1),
        "human_pickups": record.human_pickups,
        "pickup_failures": record.pickup_failures,
        "events": [e.to_dict() for e in record.events],
        "timeline": [e.as_dict() for e in record.timeline],
    }
    sim_stats = env.unwrapped.episode.info("robot").get("sim")
    if sim_stats:
        out["sim"] = sim_stats
    env.close()
    return out


VIDEO_FPS = 2.0  # frames per second of episode time (played back at 30 frames/s)


def start_video(env: Any, video: str | None) -> FrameRecorder | None:
    """A frame recorder on ``env``'s MuJoCo executor when ``video`` names a file (else None)."""
    if video is None:
        return None
    executor = env.unwrapped.episode.executor
    if not isinstance(executor, Records):
        raise ValueError("--video needs the MuJoCo embodiment: add --sim mujoco")  # noqa: TRY004 (bad input: exit 2)
    if not str(video).lower().endswith((".mp4", ".gif")):
        raise ValueError(f"video file '{video}' must end in .mp4 or .gif")
    return executor.record(fps=VIDEO_FPS)


def finish_video(env: Any, recorder: FrameRecorder | None, video: str | None) -> None:
    if recorder is not None and video is not None:
        path = recorder.write(video, playback_fps=30.0)
        print(f"video: {path} ({len(recorder.frames)} frames)")


def format_timeline(result: dict[str, Any]) -> str:
    """A readable summary of :func:`simulate`'s result."""
    lines = [f"{'start':>8} {'end':>8}  actor  action"]
    for e in result["timeline"]:
        note = "" if e["outcome"] == "done" else f"  ({e['outcome']})"
        lines.append(f"{e['start']:8.1f} {e['end']:8.1f}  {e['actor']:5s}  {e['action']}{note}")
    for ev in result["events"]:
        lines.append(f"event at {ev['time']:.1f} s: {ev['type']} {ev.get('actor', '')} "
                     f"{ev.get('action', ev.get('text', ''))}".rstrip())
    makespan = "not reached" if result["makespan"] is None else f"{result['makespan']:.1f} s"
    lines.append(f"success {result['success']}  makespan {makespan}  sum of costs {result['sum_cost']:.1f} s  "
                 f"both busy {result['both_busy_s']:.1f} s  human pick-ups {result['human_pickups']} "
                 f"({result['pickup_failures']} failed)")
    return "\n".join(lines)
