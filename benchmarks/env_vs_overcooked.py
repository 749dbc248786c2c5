"""household-v0 against Overcooked-AI in one run: agent-steps per second, medians of alternating processes.

    python benchmarks/env_vs_overcooked.py --overcooked-python /tmp/overcooked-venv/bin/python [--rounds 5]

household-v0 is measured as :mod:`env_speed` does (uniform random masked actions through the AEC API,
resets included).  Overcooked-AI runs ``OvercookedEnv.from_mdp(OvercookedGridworld.from_layout_name(
"cramped_room"), horizon=400)`` with uniform random joint actions, resets included, one agent-step per
agent per step.  Both sides draw their uniform choices with Python's ``random.Random.randrange``.
Overcooked-AI needs ``numpy<2``, so it lives in its own interpreter (never in this project's
environment)::

    python3 -m venv /tmp/overcooked-venv
    /tmp/overcooked-venv/bin/pip install overcooked-ai "numpy<2" scipy

Each round runs a fresh process of each, one after the other, so machine load hits both alike.  Rates
are printed per wall-clock second and per CPU second of the stepping loop (``time.process_time``): on a
machine shared with other jobs the CPU-time ratio is the steadier of the two.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent

OVERCOOKED = """
import json, random, sys, time
from overcooked_ai_py.mdp.actions import Action
from overcooked_ai_py.mdp.overcooked_env import OvercookedEnv
from overcooked_ai_py.mdp.overcooked_mdp import OvercookedGridworld

steps, seed = int(sys.argv[1]), int(sys.argv[2])
env = OvercookedEnv.from_mdp(OvercookedGridworld.from_layout_name("cramped_room"), horizon=400, info_level=0)
actions, draw = Action.ALL_ACTIONS, random.Random(seed).randrange  # as env_speed's agent draws
n = len(actions)
env.reset()
done_steps = episodes = 0
t, cpu = time.perf_counter(), time.process_time()
while done_steps < steps:
    _, _, done, _ = env.step((actions[draw(n)], actions[draw(n)]))
    done_steps += 2  # one agent-step per agent
    if done:
        episodes += 1
        env.reset()
elapsed, elapsed_cpu = time.perf_counter() - t, time.process_time() - cpu
print(json.dumps({"agent_steps_per_s": done_steps / elapsed, "agent_steps_per_cpu_s": done_steps / elapsed_cpu,
                  "agent_steps": done_steps, "episodes_finished": episodes}))
"""

HOUSEHOLD = ("import json, sys; sys.path.insert(0, sys.argv[1]); from env_speed import measure; "
             "print(json.dumps(measure(sys.argv[2], int(sys.argv[3]), int(sys.argv[4]), int(sys.argv[5]))))")


def _last_json(command: list[str], env: dict[str, str] | None = None, cwd: Path | None = None) -> dict[str, float]:
    out = subprocess.run(command, env=env, cwd=cwd, check=True, capture_output=True, text=True)
    return json.loads(out.stdout.strip().splitlines()[-1])  # type: ignore[no-any-return]


def household_round(args: argparse.Namespace) -> dict[str, float]:
    env = dict(os.environ, PYTHONPATH=str(HERE.parent))
    # from this checkout: ``python -c`` puts the working folder first on sys.path
    return _last_json([sys.executable, "-c", HOUSEHOLD, str(HERE), args.env, str(args.steps), str(args.resets),
                       str(args.seed)], env, HERE.parent)


def overcooked_round(args: argparse.Namespace) -> dict[str, float]:
    return _last_json([args.overcooked_python, "-c", OVERCOOKED, str(args.steps), str(args.seed)])


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--overcooked-python", help="an interpreter with overcooked-ai installed (see the docstring)")
    p.add_argument("--rounds", type=int, default=5)
    p.add_argument("--steps", type=int, default=40_000, help="agent-steps per process (each env)")
    p.add_argument("--resets", type=int, default=50, help="household resets timed per process")
    p.add_argument("--env", default="household-v0")
    p.add_argument("--seed", type=int, default=0)
    args = p.parse_args(argv)
    if args.overcooked_python is None:
        print("Overcooked-AI skipped: no --overcooked-python given (install it in its own venv: python3 -m venv "
              "/tmp/overcooked-venv && /tmp/overcooked-venv/bin/pip install overcooked-ai 'numpy<2' scipy)")
    mine: dict[str, list[float]] = {"wall": [], "cpu": []}
    theirs: dict[str, list[float]] = {"wall": [], "cpu": []}
    for n in range(1, args.rounds + 1):
        h = household_round(args)
        mine["wall"].append(h["agent_steps_per_s"])
        mine["cpu"].append(h["agent_steps_per_cpu_s"])
        line = (f"round {n}: {args.env} {h['agent_steps_per_s']:,.0f} agent-steps/s "
                f"({h['agent_steps_per_cpu_s']:,.0f} per CPU-s; reset {h['median_reset_ms']:.3f} ms, "
                f"make {h['make_s']:.2f} s, {h['make_cpu_s']:.2f} s CPU, {h['process_cpu_s']:.2f} s CPU from the "
                "process start)")
        if args.overcooked_python:
            o = overcooked_round(args)
            theirs["wall"].append(o["agent_steps_per_s"])
            theirs["cpu"].append(o["agent_steps_per_cpu_s"])
            line += (f"; overcooked cramped_room {o['agent_steps_per_s']:,.0f} agent-steps/s "
                     f"({o['agent_steps_per_cpu_s']:,.0f} per CPU-s)")
        print(line, flush=True)
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    med = {k: statistics.median(v) for k, v in mine.items()}
    summary = (f"medians of {args.rounds} rounds of {args.steps:,} agent-steps: {args.env} {med['wall']:,.0f} "
               f"agent-steps/s ({med['cpu']:,.0f} per CPU-s)")
    if theirs["wall"]:
        other = {k: statistics.median(v) for k, v in theirs.items()}
        summary += (f", overcooked {other['wall']:,.0f} ({other['cpu']:,.0f} per CPU-s); "
                    f"ratio {med['wall'] / other['wall']:.2f}x wall, {med['cpu'] / other['cpu']:.2f}x CPU")
    note = "; PYTHONDONTWRITEBYTECODE is set: every fresh process compiles the package" if sys.dont_write_bytecode else ""
    print(f"{summary} (load average {load:.2f}{note})")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
