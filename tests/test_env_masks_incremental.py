"""The masks (and observed facts) the episode keeps up to date fact by fact equal a from-scratch recomputation.

Along seeded random episodes (resets, two env instances sharing one grounding's tables, pick-up
failures and a preference interrupt; both actors start at the countertop and prefer work to walking,
so that the other actor's running action often blocks applicable ones), every cycle's mask of each actor is recomputed from the truth
vector and the ground actions alone: wait only while busy; else preconditions hold now and the action
does not :func:`~dataplan_env.symbolic.interference.interferes` with the other actor's running action.
"""

from __future__ import annotations

import numpy as np
import pytest

import dataplan_env
from dataplan_env.symbolic.interference import footprint, overlap_forbidden


def scratch_mask(episode, agent: str, footprints) -> np.ndarray:
    c = episode.compiled
    n = c.count[agent]
    mask = np.zeros(1 + n, dtype=bool)
    mask[0] = True
    if episode.running[agent] is not None:
        return mask
    other = episode.running["human" if agent == "robot" else "robot"]
    truth = episode.truth
    for k in range(n):
        i = c.offset[agent] + k
        a = c.actions[i]
        ok = all(truth[f] for f in a.pre_pos) and not any(truth[f] for f in a.pre_neg)
        if ok and other is not None:
            ok = not overlap_forbidden(footprints[other.action], footprints[i])
        mask[k + 1] = ok
    return mask


@pytest.fixture(scope="module")
def envs():
    kwargs = {"pickup_failure_prob": 0.3, "max_time": 600.0, "starts": {"robot": "countertop", "human": "countertop"},
              "interrupts": [(40.0, "guests are coming over", ["decorate", "serve_drink/coke"])]}
    return dataplan_env.make("household-v0", **kwargs), dataplan_env.make("household-v0", **kwargs)


def test_incremental_masks_equal_a_recomputation_over_random_episodes(envs) -> None:
    first = envs[0].unwrapped.episode
    assert envs[1].unwrapped.episode.compiled is first.compiled  # the tables are shared
    c = first.compiled
    footprints = [footprint(a, c.grounding.is_place) for a in c.actions]
    moving = {a: np.array([c.actions[c.offset[a] + k].schema == "move" for k in range(c.count[a])])
              for a in ("robot", "human")}
    rng = np.random.default_rng(20)
    cycles = blocked = 0
    for episode_no, env in enumerate((envs[0], envs[1], envs[0])):
        env.reset(seed=100 + episode_no)
        episode = env.unwrapped.episode
        for _ in range(45):
            facts = c.grounding.facts
            assert episode.fluents() == tuple(facts[f] for f in np.flatnonzero(episode.truth))  # kept by _set too
            for agent in ("robot", "human"):
                expected = scratch_mask(episode, agent, footprints)
                assert np.array_equal(episode.mask(agent), expected), (agent, episode.t)
                observation = env.observe(agent)
                assert np.array_equal(observation["action_mask"].astype(bool), expected)
                assert np.array_equal(observation["observation"][: c.n_facts], episode.truth)  # written per changed fact
                other = episode.running["human" if agent == "robot" else "robot"]
                if episode.running[agent] is None and other is not None:  # applicable but blocked
                    local = np.flatnonzero(episode.need[c.offset[agent]: c.offset[agent] + c.count[agent]] == 0)
                    blocked += np.intersect1d(local, c.interference(other.action, agent)).size
            cycles += 1
            for agent in env.agent_iter(2):
                _, _, terminated, truncated, _ = env.last()
                mask = episode.mask(agent)
                work = np.flatnonzero(mask[1:] & ~moving[agent]) + 1
                legal = work if work.size and rng.random() < 0.8 else np.flatnonzero(mask)
                env.step(None if terminated or truncated else int(legal[rng.integers(len(legal))]))
            if any(env.terminations.values()) or any(env.truncations.values()):
                break
    assert cycles > 100 and blocked > 5  # the interference part of the masks was exercised
