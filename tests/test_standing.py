"""Separate standing slots for two bodies (dataplan_env.household.standing) and places as resources
(dataplan_env.symbolic.interference.spacing_locks)."""

from __future__ import annotations

import hashlib
import math

import numpy as np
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
    """The robot walking past a working human is locked out (``@human:p|robot:a>b`` tokens); the human
    walking past a working robot is not (the robot pauses and steps aside, tests/test_sim_step_aside.py)."""
    base = load_household("household-1")
    h = spaced(base, CLEARANCE)
    c = compiled_for(h, "HFAS")
    g = c.grounding
    human_at = approach_points(h, 0.25, "human")["dining_table"]
    work = next(a for a in c.actions if a.actor == "human" and a.schema == "pick" and "dining_table" in a.args)
    robot_pick = next(a for a in c.actions if a.actor == "robot" and a.schema == "pick" and "dining_table" in a.args)
    locks = dict(zip((a.name for a in c.actions), spacing_locks(h, c.actions, CLEARANCE), strict=True))
    paths = geometry.travel_paths(floor_plan(h), approach_points(h, 0.3, "robot"), 0.3, 0,
                                  what="approach point of place")

    def passes(line) -> bool:  # the robot's path comes within the clearance of the human's point
        pts = np.array(line)
        fine = [pts[i] + u * (pts[i + 1] - pts[i]) for i in range(len(pts) - 1) for u in np.linspace(0, 1, 50)]
        return min(math.dist(human_at, p) for p in fine) < CLEARANCE

    moves = [a for a in c.actions if a.actor == "robot" and a.schema == "move"]
    near = [m for m in moves if passes(paths[(m.args[1], m.args[2])])]
    far = [m for m in moves if not passes(paths[(m.args[1], m.args[2])])]
    assert near and far
    for m in near[:20] + far[:20]:
        blocked = c.conflict(c.actions.index(m), c.actions.index(work))
        assert blocked == (m in near) or overlap_forbidden(footprint(work, g.is_place), footprint(m, g.is_place)), m.name
    assert all(locks[m.name] & locks[work.name] for m in near)
    assert not any(locks[m.name] & locks[work.name] for m in far)
    human_moves = [a for a in c.actions if a.actor == "human" and a.schema == "move"]
    assert not any(locks[m.name] & locks[robot_pick.name] for m in human_moves)  # walking past a working robot
    plain = compiled_for(base, "HFAS")  # without spacing: walking past a working human is allowed
    bw = plain.grounding.action(work.name)
    assert not any(plain.conflict(plain.actions.index(plain.grounding.action(m.name)), plain.actions.index(bw))
                   for m in near[:20] if not overlap_forbidden(footprint(bw, g.is_place), footprint(m, g.is_place)))
