"""One pick-up rule (``dataplan_env.symbolic.pickups``) and one outcome rule (``sim.outcomes``), shared
by the episode, the human models and the MuJoCo embodiment."""

from __future__ import annotations

from dataplan_env.env.compiled import compiled_for
from dataplan_env.household import load_household
from dataplan_env.sim.base import Outcome
from dataplan_env.sim.mujoco.acting import classify, effects_of
from dataplan_env.sim.outcomes import outcome_disagrees
from dataplan_env.symbolic.pickups import PICKUP_SCHEMAS, is_pickup


def test_the_episode_draws_failures_for_exactly_the_pick_ups_and_the_body_grasps_each_of_them() -> None:
    c = compiled_for(load_household("household-1"), "HFAS")
    atoms = c.grounding.atoms
    grasped: set[str] = set()
    for n, a in enumerate(c.actions):
        assert bool(c.pickup[n]) == (a.schema in PICKUP_SCHEMAS) == is_pickup(a.name)
        kind, item, _ = classify(a.schema, *effects_of(atoms, a.add, a.delete))
        if is_pickup(a.name):
            assert kind == "grasp" and item == a.args[1], a.name
        if kind == "grasp":
            grasped.add(a.schema)
    assert set(PICKUP_SCHEMAS) < grasped  # unload-washer is grasped too, but never fails
    assert "unload-washer" in grasped and not is_pickup("unload-washer")
    assert sum(c.pickup) > 100


def test_the_outcome_rule() -> None:
    done, failed = Outcome.DONE, Outcome.PICKUP_FAILED
    assert outcome_disagrees(failed, done, "episode") and outcome_disagrees(done, failed, "episode")
    assert not outcome_disagrees(failed, failed, "episode")
    assert not outcome_disagrees(failed, done, "physics")  # physics decides
