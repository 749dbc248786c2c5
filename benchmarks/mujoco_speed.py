"""MuJoCo embodiment speed: make, kinematic and hybrid replay of the demo episode, offscreen rendering.

    MUJOCO_GL=egl python benchmarks/mujoco_speed.py [--repeats 5] [--frames 120]

Figures (medians over ``--repeats``):

- ``make``: ``dataplan_env.make("household-v0", sim="mujoco")`` in a fresh Python process (all imports
  included), next to the same for ``sim="symbolic"``; and a second ``make`` in a warm process.
- ``kinematic`` / ``hybrid``: the demo episode (``dataplan demo``: household-1, its first anticipation
  scenario, the DaTAPlan robot, a plan-following human) is run once symbolically; its timeline is then
  replayed into a MuJoCo executor (every action acted out, every end checked physically) and the
  speed is episode time / wall time ("x real time"), unrendered.
  The whole episode through the env (policy and Fast Downward included) is timed for both sims too.
- ``render``: frames per second at 480 x 640 for both cameras (shadows and reflections off).
"""

from __future__ import annotations

import argparse
import os
import platform
import statistics
import subprocess
import sys
import time

os.environ.setdefault("MUJOCO_GL", "egl")


def _fresh_make(sim: str) -> float:
    code = ("import time; t = time.perf_counter(); import dataplan_env; "
            f"dataplan_env.make('household-v0', sim='{sim}'); print(time.perf_counter() - t)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    return float(out.stdout.strip().splitlines()[-1])


def demo_episode(sim: str = "symbolic") -> tuple[object, tuple[str, ...], object]:
    import dataplan_env
    from dataplan_agent.anticipation import make_anticipator
    from dataplan_agent.policies.dataplan import DaTAPlanRobot
    from dataplan_env.env.runner import run_episode
    from dataplan_env.humans.plan_following import PlanFollowingHuman

    env = dataplan_env.make("household-v0")
    household = env.unwrapped.episode.compiled.household
    scenario = household.scenarios_of("anticipation")[0].id  # as `dataplan demo` chooses
    env = dataplan_env.make("household-v0", scenario=scenario, sim=sim)
    env.reset(seed=0)
    facts0 = env.unwrapped.episode.fluents()
    robot = DaTAPlanRobot(make_anticipator(household, "offline"), k=4, scenario=scenario, objective="makespan")
    record = run_episode(env, {"robot": robot, "human": PlanFollowingHuman()}, seed=0)
    return env, facts0, record


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--frames", type=int, default=120, help="frames per camera for the render figure")
    args = ap.parse_args()
    from dataplan_env.sim.mujoco.executor import MujocoExecutor, MujocoOptions
    from dataplan_env.sim.replay import replay

    print(f"machine: {platform.machine()}, {os.cpu_count()} cores, Python {platform.python_version()}, "
          f"MUJOCO_GL={os.environ.get('MUJOCO_GL')}")
    cold = {sim: statistics.median(_fresh_make(sim) for _ in range(args.repeats)) for sim in ("symbolic", "mujoco")}
    print(f"make, fresh process (imports included): symbolic {cold['symbolic']:.2f} s, mujoco {cold['mujoco']:.2f} s")
    import dataplan_env

    dataplan_env.make("household-v0", sim="mujoco")
    warm = []
    for _ in range(args.repeats):
        t0 = time.perf_counter()
        dataplan_env.make("household-v0", sim="mujoco")
        warm.append(time.perf_counter() - t0)
    print(f"make, warm process: mujoco {statistics.median(warm):.2f} s")

    whole = {}
    demo_episode("symbolic")  # warm-up: imports, grounding, the first planner call
    for sim in ("symbolic", "mujoco"):
        t0 = time.perf_counter()
        env, facts0, record = demo_episode(sim)
        whole[sim] = time.perf_counter() - t0
    print(f"whole demo episode through the env (DaTAPlan robot, planning included): symbolic {whole['symbolic']:.2f} s, "
          f"mujoco kinematic {whole['mujoco']:.2f} s")
    compiled = env.unwrapped.episode.compiled
    horizon = max(e.end for e in record.timeline)
    print(f"demo episode: {len(record.timeline)} actions, {horizon:.1f} s of episode time, "
          f"{record.pickup_failures} pick-up failures")
    for mode in ("kinematic", "hybrid"):
        ex = MujocoExecutor(compiled, MujocoOptions(mode=mode))
        walls = []
        for _ in range(args.repeats):
            t0 = time.perf_counter()
            result = replay(ex, compiled, record.timeline, facts0, {})
            walls.append(time.perf_counter() - t0)
            assert result.mismatches == () and result.stats["pose_check_failures"] == 0, result
        wall = statistics.median(walls)
        print(f"{mode}: {wall:.2f} s wall for the episode = {horizon / wall:.0f}x real time "
              f"({int(result.stats['pose_checks'])} pose checks, 0 failed)")
        ex.close()

    ex = MujocoExecutor(compiled, MujocoOptions())
    ex.reset(0, facts0, {})
    for camera in ("overview", "follow"):
        ex.render(camera)  # the renderer is created on the first frame (150-270 ms)
        times = []
        for k in range(args.frames):
            ex._go_to(k * horizon / args.frames)
            t0 = time.perf_counter()
            ex.render(camera)
            times.append(time.perf_counter() - t0)
        print(f"render {camera} 480x640: {1.0 / statistics.median(times):.0f} frames/s (median of {args.frames})")
    ex.close()


if __name__ == "__main__":
    main()
