"""Speed of the symbolic household env: agent-steps per second with random masked actions, reset time.

    python benchmarks/env_speed.py [--env household-v0] [--steps 200000] [--resets 200] [--seed 0]
    python benchmarks/env_speed.py --against OTHER_CHECKOUT [--rounds 5] [--steps 40000]

Both agents pick uniformly among their legal actions (``wait`` included) through the public AEC
API (``make`` -> ``agent_iter``/``last``/``step``, i.e. with PettingZoo's order-enforcing wrapper
and fresh observation copies every step).  One agent-step is one ``env.step`` call.  The random agent
reads PettingZoo's int8 mask as a bool view, because numpy's ``nonzero`` takes ~25 us on a 6,509-slot
int8 array and ~4 us on bool, and draws with Python's ``random.Random`` (``randrange``: ~0.3 us, where
numpy's ``Generator.integers`` takes ~2 us a call; :mod:`env_vs_overcooked` draws Overcooked-AI's
actions the same way): the figure is meant to time the env, not those details of numpy.  Episodes are
reset when they end; reset time is measured separately (median over ``--resets`` resets), and so is
the process's first ``make`` (wall and CPU time; caches warm; and the process's CPU time from its start
to the made env, interpreter and imports included).

``--against DIR`` compares with another checkout of the project (e.g. ``git worktree add /tmp/before
REV``) in one run: rounds alternate between a fresh process on this checkout and one on ``DIR``
(through ``PYTHONPATH``), and the medians and their ratio are printed, so machine noise hits both alike.
"""

from __future__ import annotations

import argparse
import json
import os
import random
import statistics
import subprocess
import sys
import time
from pathlib import Path

BYTECODE_NOTE = "; PYTHONDONTWRITEBYTECODE is set: every fresh process compiles the package, make included"


def measure(env_id: str = "household-v0", steps: int = 200_000, resets: int = 200, seed: int = 0
            ) -> dict[str, float]:
    import dataplan_env

    t0, c0 = time.perf_counter(), time.process_time()
    env = dataplan_env.make(env_id)  # the first make of the process: imports, cached tables read from disk
    make_s, make_cpu_s = time.perf_counter() - t0, time.process_time() - c0
    process_cpu_s = time.process_time()  # the process's CPU from its start: interpreter, imports and make
    draw = random.Random(seed).randrange  # uniform over range(n), exact

    reset_times = []
    for n in range(resets):
        t = time.perf_counter()
        env.reset(seed=seed + n)
        reset_times.append(time.perf_counter() - t)

    env.reset(seed=seed)
    done_steps = episodes = 0
    t, cpu = time.perf_counter(), time.process_time()
    while done_steps < steps:
        for agent in env.agent_iter():
            observation, _, terminated, truncated, _ = env.last()
            if terminated or truncated:
                action = None
            else:
                # the int8 mask read as bool (exact: it holds 0/1): numpy's nonzero is ~5x slower on int8
                legal = observation["action_mask"].view(bool).nonzero()[0]
                action = legal.item(draw(legal.size))
            env.step(action)
            done_steps += 1
            if done_steps >= steps:
                break
        else:
            episodes += 1
            env.reset(seed=seed + 1000 + episodes)
    elapsed, elapsed_cpu = time.perf_counter() - t, time.process_time() - cpu
    return {"agent_steps_per_s": done_steps / elapsed, "agent_steps_per_cpu_s": done_steps / elapsed_cpu,
            "agent_steps": done_steps, "episodes_finished": episodes,
            "median_reset_ms": 1000 * statistics.median(reset_times), "make_s": make_s,
            "make_cpu_s": make_cpu_s, "process_cpu_s": process_cpu_s}


def _one_process(checkout: Path, args: argparse.Namespace) -> dict[str, float]:
    env = dict(os.environ, PYTHONPATH=str(checkout))
    code = ("import json, sys; sys.path.insert(0, sys.argv[1]); from env_speed import measure; "
            "print(json.dumps(measure(sys.argv[2], int(sys.argv[3]), int(sys.argv[4]), int(sys.argv[5]))))")
    # run from the checkout measured: ``python -c`` puts the working folder first on sys.path, so run from
    # another checkout it would import that one's package whatever PYTHONPATH says
    out = subprocess.run([sys.executable, "-c", code, str(Path(__file__).parent), args.env, str(args.steps),
                          str(args.resets), str(args.seed)], env=env, cwd=checkout, check=True, capture_output=True,
                         text=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


def compare(args: argparse.Namespace) -> None:
    here, there = Path(__file__).resolve().parents[1], Path(args.against).resolve()
    rates: dict[str, dict[str, list[float]]] = {k: {"wall": [], "cpu": []} for k in ("this", "other")}
    for _ in range(args.rounds):
        for name, checkout in (("this", here), ("other", there)):
            r = _one_process(checkout, args)
            rates[name]["wall"].append(r["agent_steps_per_s"])
            rates[name]["cpu"].append(r.get("agent_steps_per_cpu_s", float("nan")))  # older scripts lack it
    med = {k: {m: statistics.median(v) for m, v in d.items()} for k, d in rates.items()}
    mine, theirs = med["this"], med["other"]
    print(f"{args.env}: this checkout {mine['wall']:,.0f} agent-steps/s ({mine['cpu']:,.0f} per CPU-s), {there} "
          f"{theirs['wall']:,.0f} ({theirs['cpu']:,.0f}) (medians of {args.rounds} alternating rounds of "
          f"{args.steps:,} steps); ratio {mine['wall'] / theirs['wall']:.3f} wall, {mine['cpu'] / theirs['cpu']:.3f} "
          f"CPU, load average {os.getloadavg()[0]:.2f}")


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--env", default="household-v0")
    p.add_argument("--steps", type=int, default=200_000)
    p.add_argument("--resets", type=int, default=200)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--against", help="another checkout of the project to compare with, in one run")
    p.add_argument("--rounds", type=int, default=5, help="alternating rounds with --against")
    args = p.parse_args(argv)
    if args.against:
        compare(args)
        return 0
    r = measure(args.env, args.steps, args.resets, args.seed)
    print(f"{args.env}: {r['agent_steps_per_s']:,.0f} agent-steps/s ({r['agent_steps_per_cpu_s']:,.0f} per CPU-s; "
          f"{r['agent_steps']:,} steps, {r['episodes_finished']} episodes finished), "
          f"median reset {r['median_reset_ms']:.3f} ms, make {r['make_s']:.2f} s ({r['make_cpu_s']:.2f} s CPU; "
          f"{r['process_cpu_s']:.2f} s CPU from the process start), "
          f"load average {os.getloadavg()[0]:.2f}{BYTECODE_NOTE if sys.dont_write_bytecode else ''}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
