"""Fuzz: many episodes of random masked actions never crash and keep the invariants.

Invariants checked every cycle: each item is in exactly one place (on a place, in a container or in
a hand; a disposed item may be nowhere); each actor is at exactly one place, its two hands hold two
small items or one two-handed item at most, and exactly one ``(hands-free a n)`` holds, with ``n`` the
hands its held items leave free; locks are held only by running actions and
never by both actors on one object; time is strictly increasing; masked actions are applicable.
"""

from __future__ import annotations

from collections import Counter
from itertools import pairwise

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import dataplan_env
from dataplan_env.symbolic.replay import applicable

ENV_CACHE: dict[tuple, object] = {}


def make(setting: str, prob: float, interrupt: bool):
    key = (setting, prob, interrupt)
    if key not in ENV_CACHE:
        interrupts = [(60.0, "guests are coming over", ["decorate", "serve_drink/coke"])] if interrupt else []
        ENV_CACHE[key] = dataplan_env.make("household-v0", setting=setting, pickup_failure_prob=prob,
                                           interrupts=interrupts, max_time=900.0)
    return ENV_CACHE[key]


def check_invariants(raw, info: dict, items: list[str]) -> None:
    household = raw.episode.household
    facts = [f[1:-1].split(" ") for f in info["facts"]]
    where = Counter(p[1] for p in facts if p[0] in ("on", "in") and len(p) == 3)
    where.update(p[2] for p in facts if p[0] == "holding")
    disposed = {p[1] for p in facts if p[0] == "disposed"}
    for item in items:
        assert where[item] == 1 or (item in disposed and where[item] == 0), (item, where[item])
    at = Counter(p[1] for p in facts if p[0] == "at")
    used = Counter()
    for p in facts:
        if p[0] == "holding":
            used[p[1]] += 2 if household.item(p[2]).two_handed else 1
    free = [(p[1], p[2]) for p in facts if p[0] == "hands-free"]
    for actor in ("robot", "human"):
        assert at[actor] == 1
        assert used[actor] <= 2 and [n for a, n in free if a == actor] == [f"h{2 - used[actor]}"], (actor, free)
    engine = raw.episode
    robot_locks, human_locks = set(engine.locked_objects("robot")), set(engine.locked_objects("human"))
    assert not robot_locks & human_locks
    for actor in ("robot", "human"):
        if engine.running[actor] is None:
            assert engine.locked_objects(actor) == ()
        assert (info["current_actions"][actor] is None) == (engine.running[actor] is None)


@settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(seed=st.integers(0, 2**31 - 1), setting=st.sampled_from(["HFAS", "AFHS"]),
       prob=st.sampled_from([0.0, 0.5]), interrupt=st.booleans(), wait_bias=st.floats(0.0, 0.5))
def test_random_masked_episodes_keep_the_invariants(seed: int, setting: str, prob: float, interrupt: bool,
                                                    wait_bias: float) -> None:
    env = make(setting, prob, interrupt)
    raw = env.unwrapped
    items = list(raw.episode.household.item_names)
    rng = np.random.default_rng(seed)
    env.reset(seed=seed)
    actions = raw.episode.compiled.grounding.actions
    by_agent = {a: [x for x in actions if x.actor == a] for a in ("robot", "human")}
    last_time = -1.0
    for n, agent in enumerate(env.agent_iter(max_iter=4000)):
        observation, reward, terminated, truncated, info = env.last()
        assert np.isfinite(reward)
        if agent == "robot" and not (terminated or truncated):
            assert info["time"] > last_time
            last_time = info["time"]
            check_invariants(raw, info, items)
        if terminated or truncated:
            env.step(None)
            continue
        mask = observation["action_mask"]
        legal = np.flatnonzero(mask)
        if n % 50 == 0 and mask.sum() > 1:  # masked actions really are applicable (spot check)
            state = frozenset(np.flatnonzero(raw.episode.truth).tolist())
            locked = set(raw.episode.locked_objects("human" if agent == "robot" else "robot"))
            for k in legal[1:]:
                action = by_agent[agent][k - 1]
                assert applicable(action, state) and not locked & set(action.args[1:])
        action = 0 if rng.random() < wait_bias else int(legal[rng.integers(len(legal))])
        env.step(action)
    engine = raw.episode
    assert engine.t <= raw.config.max_time
    if not env.agents:  # the episode ended: everything released, each actor's actions in sequence
        assert engine.locked_objects("robot") == engine.locked_objects("human") == ()
    for actor in ("robot", "human"):
        mine = [e for e in engine.timeline if e.actor == actor]
        assert all(a.end <= b.start for a, b in pairwise(mine))
