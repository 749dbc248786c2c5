"""Separate standing slots for two bodies (dataplan_env.household.standing) and places as resources
(dataplan_env.symbolic.interference.spacing_locks)."""

from __future__ import annotations

import hashlib
import math

import pytest

import dataplan_env
from dataplan_env import geometry
from dataplan_env.env.compiled import compiled_for
from dataplan_env.household import load_household
from dataplan_env.household.standing import MARGIN, crowded_places, slot_options, spaced
from dataplan_env.layout import approach_points, floor_plan
from dataplan_env.symbolic.interference import footprint, overlap_forbidden, spacing_locks

CLEARANCE = 0.8


@pytest.fixture(scope="module", params=["household-1", "household-2"])
def pair(request):
    base = load_household(request.param)
    return base, spaced(base, CLEARANCE)


def test_the_robot_stands_at_least_the_clearance_from_the_human_at_every_place(pair) -> None:
    base, h = pair
    robot = approach_points(h, h.actors["robot"].radius, "robot")
    human = approach_points(h, h.actors["human"].radius, "human")
    plan = floor_plan(h)
    crowded = set(crowded_places(h, CLEARANCE))
    assert len(crowded) <= 1  # household-2's livingroom window (5 cm wide, in a corner) has no room
    for p in h.places:
        assert geometry.is_free(plan, *robot[p.name], h.actors["robot"].radius), p.name
        if p.name not in crowded:
            assert math.dist(robot[p.name], human[p.name]) >= CLEARANCE + MARGIN - 1e-9, p.name
    # the human keeps its points, and so its travel times
    assert human == approach_points(base, base.actors["human"].radius, "human")
    before = approach_points(base, base.actors["robot"].radius, "robot")
    assert math.dist(before["countertop"], approach_points(base, 0.25, "human")["countertop"]) < 0.1  # 5 cm


def test_slot_options_start_with_the_slot_and_keep_their_distance(pair) -> None:
    _, h = pair
    human = approach_points(h, h.actors["human"].radius, "human")
    for place, options in slot_options(h, CLEARANCE).items():
        assert options[0] == approach_points(h, 0.3, "robot")[place]
        for k, p in enumerate(options[1:], 1):
            assert math.dist(p, human[place]) >= CLEARANCE + MARGIN - 1e-9
            assert all(math.dist(p, q) >= 0.5 - 1e-9 for q in options[:k])


def test_fingerprints_change_only_with_slots(pair) -> None:
    base, h = pair
    content = (base.size, base.rooms, base.doors, base.places, base.obstacles, base.items, base.initial,
               sorted(base.actors.items()))
    assert base.fingerprint == hashlib.sha256(repr(content).encode()).hexdigest()[:16]  # unchanged digests
    assert h.fingerprint != base.fingerprint and h.spacing == CLEARANCE
    assert spaced(base, 1.0).fingerprint not in (base.fingerprint, h.fingerprint)
    with pytest.raises(ValueError, match="clearance must be a positive distance"):
        spaced(base, 0.0)


def test_make_with_avoidance_runs_in_the_spaced_household() -> None:
    env = dataplan_env.make("household-v0", avoidance=True)
    assert env.unwrapped.episode.household.spacing == CLEARANCE
    assert dataplan_env.make("household-v0", avoidance="watch").unwrapped.episode.household.spacing == 0.0
    with pytest.raises(ValueError, match="avoidance must be True, False or 'watch'"):
        dataplan_env.make("household-v0", avoidance="yes")


def test_places_are_resources_only_with_spacing() -> None:
    """A robot working at a place and the human working (or walking to stand) where its point is within
    the clearance of the robot's slot never overlap; walking past is left to the avoidance (the robot's
    moves hold no token)."""
    base = load_household("household-1")
    h = spaced(base, CLEARANCE)
    c = compiled_for(h, "HFAS")
    g = c.grounding
    robot_at = approach_points(h, 0.3, "robot")
    human_at = approach_points(h, 0.25, "human")
    locks = dict(zip((a.name for a in c.actions), spacing_locks(h, c.actions, CLEARANCE), strict=True))
    robot_work = [a for a in c.actions if a.actor == "robot" and a.schema == "pick"]
    human_work = [a for a in c.actions if a.actor == "human" and a.schema == "pick"]

    def place(a) -> str:
        return a.args[2]  # pick <actor> <item> <place> ...

    close = [(r, w) for r in robot_work for w in human_work
             if math.dist(robot_at[place(r)], human_at[place(w)]) < CLEARANCE]
    apart = [(r, w) for r in robot_work for w in human_work
             if math.dist(robot_at[place(r)], human_at[place(w)]) >= CLEARANCE]
    assert close and apart
    for r, w in close[:30] + apart[:30]:
        plain_rule = overlap_forbidden(footprint(r, g.is_place), footprint(w, g.is_place))
        assert c.conflict(c.actions.index(r), c.actions.index(w)) == ((r, w) in close or plain_rule), (r.name, w.name)
        assert bool(locks[r.name] & locks[w.name]) == ((r, w) in close)
    assert not any(locks[a.name] for a in c.actions if a.schema == "move" and a.actor == "robot")
    for r, w in close[:30]:  # the human's walk to the place it works at holds that place's tokens
        walk = next(a for a in c.actions if a.actor == "human" and a.schema == "move" and a.args[2] == place(w))
        assert locks[walk.name] == locks[w.name] and c.conflict(c.actions.index(r), c.actions.index(walk))
    far = next(a for a in c.actions if a.actor == "human" and a.schema == "move" and not locks[a.name])
    assert all(math.dist(robot_at[p], human_at[far.args[2]]) >= CLEARANCE for p in robot_at)
    plain = compiled_for(base, "HFAS")  # without spacing: working side by side is allowed
    r, w = next((r, w) for r, w in close if not overlap_forbidden(footprint(r, g.is_place), footprint(w, g.is_place)))
    assert not plain.conflict(plain.actions.index(plain.grounding.action(r.name)),
                              plain.actions.index(plain.grounding.action(w.name)))
