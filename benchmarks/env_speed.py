"""Speed of the symbolic household env: agent-steps per second with random masked actions, reset time.

    python benchmarks/env_speed.py [--env household-v0] [--steps 200000] [--resets 200] [--seed 0]

Both agents pick uniformly among their legal actions (``wait`` included) through the public AEC
API (``make`` -> ``agent_iter``/``last``/``step``, i.e. with PettingZoo's order-enforcing wrapper
and fresh observation copies every step).  One agent-step is one ``env.step`` call.  Episodes are
reset when they end; reset time is measured separately (median over ``--resets`` resets).
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np


def measure(env_id: str = "household-v0", steps: int = 200_000, resets: int = 200, seed: int = 0
            ) -> dict[str, float]:
    import dataplan_env

    t0 = time.perf_counter()
    env = dataplan_env.make(env_id)
    make_s = time.perf_counter() - t0
    rng = np.random.default_rng(seed)

    reset_times = []
    for n in range(resets):
        t = time.perf_counter()
        env.reset(seed=seed + n)
        reset_times.append(time.perf_counter() - t)

    env.reset(seed=seed)
    done_steps = episodes = 0
    t = time.perf_counter()
    while done_steps < steps:
        for agent in env.agent_iter():
            observation, _, terminated, truncated, _ = env.last()
            if terminated or truncated:
                action = None
            else:
                legal = np.flatnonzero(observation["action_mask"])
                action = int(legal[rng.integers(len(legal))])
            env.step(action)
            done_steps += 1
            if done_steps >= steps:
                break
        else:
            episodes += 1
            env.reset(seed=seed + 1000 + episodes)
    elapsed = time.perf_counter() - t
    return {"agent_steps_per_s": done_steps / elapsed, "agent_steps": done_steps, "episodes_finished": episodes,
            "median_reset_ms": 1000 * statistics.median(reset_times), "make_s": make_s}


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--env", default="household-v0")
    p.add_argument("--steps", type=int, default=200_000)
    p.add_argument("--resets", type=int, default=200)
    p.add_argument("--seed", type=int, default=0)
    args = p.parse_args(argv)
    r = measure(args.env, args.steps, args.resets, args.seed)
    print(f"{args.env}: {r['agent_steps_per_s']:,.0f} agent-steps/s "
          f"({r['agent_steps']:,} steps, {r['episodes_finished']} episodes finished), "
          f"median reset {r['median_reset_ms']:.3f} ms, make {r['make_s']:.2f} s")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
